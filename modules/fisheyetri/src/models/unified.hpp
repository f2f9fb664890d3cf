// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Unified (Mei) camera model on Eigen fixed-size types: the maths behind Camera.
#ifndef FISHEYETRI_SRC_MODELS_UNIFIED_HPP
#define FISHEYETRI_SRC_MODELS_UNIFIED_HPP

#include <Eigen/Core>

namespace cv {
namespace fisheyetri {
namespace detail {

/** Intrinsics in the order K, D, xi (cv::omnidir's meaning). */
struct Intrinsics {
    double fx, fy, skew, cx, cy;
    double k1, k2, p1, p2;
    double xi;
};

/** Radial-tangential distortion of cv::omnidir (Mei 2007 eq. 6): undistorted normalized
 * point m -> distorted md, with its 2x2 Jacobian d(md)/d(m) when J is non-null. */
Eigen::Vector2d distort(const Intrinsics& in, const Eigen::Vector2d& m, Eigen::Matrix2d* J);

/** Inverse of distort() by Newton's method from md; false when it does not converge to
 * |distort(m) - md| <= 1e-13 (1 + |md|) or when the distortion folds there (det J <= 0). */
bool undistort(const Intrinsics& in, const Eigen::Vector2d& md, Eigen::Vector2d* m);

/** True when the unit ray Xs (camera frame) can be imaged: Xs_z + xi > 0 and, for xi > 1,
 * 1 + xi Xs_z > 0 (rays up to arccos(-1/xi); past it the projection folds). */
bool rayImageable(double xi, const Eigen::Vector3d& Xs);

/** Unified-model inverse (Chesi 2014 eqs. 12-15): undistorted normalized point m -> unit
 * bearing; false outside the model's image (1 + (1 - xi^2)|m|^2 < 0). */
bool liftNormalized(double xi, const Eigen::Vector2d& m, Eigen::Vector3d* bearing);

/** Pixel -> unit bearing (camera frame); returns a LiftStatus (without the image-size test). */
int liftPixel(const Intrinsics& in, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing);

/** Camera-frame point -> pixel; returns LIFT_OK or LIFT_OUTSIDE_MODEL. */
int projectCamPoint(const Intrinsics& in, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
