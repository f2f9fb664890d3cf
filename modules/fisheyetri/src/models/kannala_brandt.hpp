// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Kannala-Brandt equidistant model with four coefficients (Kannala & Brandt, IEEE TPAMI 28(8),
// 2006), the model of cv::fisheye, COLMAP's OPENCV_FISHEYE, basalt's kb4 and Kalibr's equidistant:
//   project: theta = atan2(r, z) with r = hypot(x, y) (not atan(r/z): valid behind the camera),
//            d(theta) = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8),
//            u = f d(theta) (x, y) / r + c;
//   valid:   theta < theta_max, the first stationary point of d (or pi);
//   lift:    d(theta) = |m| solved by Newton safeguarded by bisection on [0, theta_max] (d is
//            increasing there), with a convergence test; bearing (sin theta m/|m|, cos theta).
#ifndef FISHEYETRI_SRC_MODELS_KANNALA_BRANDT_HPP
#define FISHEYETRI_SRC_MODELS_KANNALA_BRANDT_HPP

#include <Eigen/Core>

#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace kannala_brandt {

/** Parameters in the order fx fy cx cy k1 k2 k3 k4, plus theta_max from thetaMaxOf(). */
struct Params {
    Focal f;
    double k1, k2, k3, k4;
    double thetaMax;
    static Params from(const double* p, double thetaMax) {
        return Params{{p[0], p[1], p[2], p[3]}, p[4], p[5], p[6], p[7], thetaMax};
    }
};

/** The first theta in (0, pi] where d'(theta) = 1 + 3 k1 theta^2 + ... + 9 k4 theta^8 vanishes;
 * pi when d is increasing on all of [0, pi]. k = (k1, k2, k3, k4). */
double thetaMaxOf(const double* k);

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
/** theta_max. */
double maxRayAngle(const Params& p);

}  // namespace kannala_brandt
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
