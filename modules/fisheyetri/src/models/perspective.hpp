// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Perspective family: PINHOLE, SIMPLE_PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV and FULL_OPENCV, all
// special cases of OpenCV's rational radial-tangential model (the model of cv::projectPoints with
// 8 coefficients; COLMAP's FULL_OPENCV):
//   m = (x, y)/z, r^2 = |m|^2, R = (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6),
//   md = m R + (2 p1 mx my + p2 (r^2 + 2 mx^2), p1 (r^2 + 2 my^2) + 2 p2 mx my), u = f md + c;
//   valid:   z > 0, r < r_max (the first stationary point of r R(r^2), or where the rational
//            denominator vanishes) and det d(md)/d(m) > 0 (no fold);
//   lift:    Newton on md(m) with damped steps and a convergence test, then the valid-region test.
// COLMAP's SIMPLE_RADIAL (f cx cy k) and RADIAL (f cx cy k1 k2) are k1 (k2) with fx = fy = f.
#ifndef FISHEYETRI_SRC_MODELS_PERSPECTIVE_HPP
#define FISHEYETRI_SRC_MODELS_PERSPECTIVE_HPP

#include <Eigen/Core>

#include "opencv2/fisheyetri/types.hpp"
#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace perspective {

/** The common form of the family, plus r_max from rMaxOf(). */
struct Params {
    Focal f;
    double k1, k2, p1, p2, k3, k4, k5, k6;
    double rMax;
    /** From the parameters of `model` (one of the family) in its own order. */
    static Params from(CameraModel model, const double* p, double rMax);
};

/** First r > 0 where d(r R(r^2))/dr <= 0 or the denominator of R is <= 0; +inf when there is
 * none up to r = 1e4 (89.994 degrees). */
double rMaxOf(const Params& p);

/** md(m) and, when J is non-null, its Jacobian. */
Eigen::Vector2d distort(const Params& p, const Eigen::Vector2d& m, Eigen::Matrix2d* J);

bool inValidRegion(const Params& p, const Eigen::Vector3d& X_cam);
int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel);
/** The Jacobian d pixel / d X_cam of project() at X_cam (2 x 3), closed form. X_cam must be in
 * the valid region (it is not tested: a bearing the lift returned, say); not finite where the
 * formula degenerates (EQUIRECTANGULAR's poles). */
ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam);
/** project() with projectionJacobian() (set when LIFT_OK): the status and the pixel are
 * project()'s. */
int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J);
int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing);
/** atan(r_max), or pi/2 (a supremum) when the distortion is monotone everywhere. */
double maxRayAngle(const Params& p);

}  // namespace perspective
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
