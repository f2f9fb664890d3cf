// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Rotation vectors (axis times angle, the convention of cv::Rodrigues) and rotation matrices.
// Ours so that the library needs only OpenCV's core module at run time (calib3d, which holds
// cv::Rodrigues, pulls imgproc, features2d and flann into every program and wheel).
#ifndef FISHEYETRI_SRC_ROTATION_HPP
#define FISHEYETRI_SRC_ROTATION_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace fisheyetri {
namespace detail {

/** The rotation matrix of the rotation vector r (angle |r| about r / |r|; the identity for r = 0). */
Matx33d rotationFromVector(const Vec3d& r);

/** The rotation vector of the rotation matrix R (assumed orthonormal with det +1), angle in
 * [0, pi]. Accurate near angle 0 and near angle pi (axis from the diagonal there). */
Vec3d vectorFromRotation(const Matx33d& R);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif  // FISHEYETRI_SRC_ROTATION_HPP
