// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Field-of-view model (Devernay & Faugeras, Machine Vision and Applications 13(1), 2001), in
// the atan2 form that stays valid behind the camera (as basalt's fov):
//   project: r_u = hypot(x, y), r_d = atan2(2 r_u tan(omega/2), z) / omega, u = f r_d (x, y) / r_u + c;
//   valid:   the atan2 angle is below pi (every ray but the backward axis);
//   lift:    closed form, X = normalize(m sin(r_d omega) / (2 r_d tan(omega/2)), cos(r_d omega)),
//            r_d = |m| < pi / omega.
#ifndef FISHEYETRI_SRC_MODELS_FOV_HPP
#define FISHEYETRI_SRC_MODELS_FOV_HPP

#include <Eigen/Core>

#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace fov {

/** Parameters in the order fx fy cx cy omega; omega in (0, pi). */
struct Params {
    Focal f;
    double omega;
    static Params from(const double* p) { return Params{{p[0], p[1], p[2], p[3]}, p[4]}; }
};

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
/** pi (a supremum: the backward axis itself is not imaged). */
double maxRayAngle(const Params& p);

}  // namespace fov
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
