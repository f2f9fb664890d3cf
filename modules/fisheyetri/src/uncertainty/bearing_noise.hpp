// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The noise of one lifted bearing: a covariance on its tangent plane, from the pixel noise through
// the lens model (issue 27).
#ifndef FISHEYETRI_SRC_UNCERTAINTY_BEARING_NOISE_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_BEARING_NOISE_HPP

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "opencv2/fisheyetri/camera.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** The first-order noise of a unit bearing w (world frame): w + T e, e ~ N(0, A) on the tangent
 * plane, T = [t1 t2] an orthonormal basis of it (3 x 2), A (2 x 2, radians^2). */
struct BearingNoise {
    Eigen::Matrix<double, 3, 2> T = Eigen::Matrix<double, 3, 2>::Zero();
    Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
    /** The 3 x 3 covariance T A T^T of w (rank 2). */
    Eigen::Matrix3d covariance() const { return T * A * T.transpose(); }
};

/** An orthonormal basis of the plane orthogonal to the unit vector w (3 x 2): the axis least
 * aligned with w, made orthogonal to it, then w x t1. Inline: one per view on the covariance
 * path. */
inline Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& w) {
    int k = 0;
    if (std::abs(w.y()) < std::abs(w[k])) k = 1;
    if (std::abs(w.z()) < std::abs(w[k])) k = 2;
    // e_k - w_k w, normalized.
    Eigen::Vector3d t1 = -w[k] * w;
    t1[k] += 1.0;
    t1 *= 1.0 / t1.norm();
    Eigen::Matrix<double, 3, 2> T;
    T.col(0) = t1;
    T.col(1) = w.cross(t1);
    return T;
}

/** Isotropic noise of standard deviation sigma (radians) along each tangent direction of the unit
 * world bearing w (triangulateRays' model). */
BearingNoise isotropicBearingNoise(const Eigen::Vector3d& w, double sigma);

/** The noise of the bearing `camera` lifts from a pixel with independent isotropic noise of
 * standard deviation pixelSigma per coordinate. bearingCam is the lifted unit bearing (camera
 * frame). The lift's Jacobian d bearing / d pixel on the tangent plane is the inverse of the
 * projection's there, J = (d pixel / d X_cam) Tc (2 x 2, pixels per radian; Tc = tangentBasis of
 * bearingCam), with d pixel / d X_cam in closed form from the lens model's own file (the
 * projectionJacobian of Camera::projectCamJacobian, without its projection: bearingCam is a
 * bearing this camera lifted, in its valid region). A = pixelSigma^2 (J^T J)^-1 =
 * pixelSigma^2 J^-1 J^-T, T = R^T Tc (world frame). `pixel` (the pixel bearingCam was lifted
 * from) is not needed by the closed form and may be null. Returns false when J is singular or not
 * finite (the bearing's noise is then unknown). */
bool liftedBearingNoise(const Camera& camera, const Eigen::Vector3d& bearingCam, const Vec2d* pixel, double pixelSigma,
                        BearingNoise* noise);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
