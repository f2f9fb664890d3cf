// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Enhanced unified camera model (Khomutenko, Garcia & Martinet, IEEE RA-L 1(1):137-144, 2016):
//   project: u = f (x, y) / (alpha d + (1 - alpha) z) + c, d = sqrt(beta (x^2 + y^2) + z^2);
//   valid:   z > -w(alpha) d (the denominator is positive, and for alpha > 1/2 the map does not fold);
//   lift:    closed form, r^2 = |m|^2 <= 1/(beta (2 alpha - 1)) when alpha > 1/2.
// beta = 1 is UCM.
#ifndef FISHEYETRI_SRC_MODELS_EUCM_HPP
#define FISHEYETRI_SRC_MODELS_EUCM_HPP

#include <Eigen/Core>

#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace eucm {

/** Parameters in the order fx fy cx cy alpha beta; alpha in [0, 1], beta > 0. */
struct Params {
    Focal f;
    double alpha, beta;
    static Params from(const double* p) { return Params{{p[0], p[1], p[2], p[3]}, p[4], p[5]}; }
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
/** The angle where z = -w d on the unit sphere: arccos(-sqrt(w^2 beta / (1 - w^2 + w^2 beta))). */
double maxRayAngle(const Params& p);

}  // namespace eucm
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
