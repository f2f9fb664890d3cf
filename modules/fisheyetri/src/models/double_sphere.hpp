// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Double sphere camera model (Usenko, Demmel & Cremers, 3DV 2018, arXiv 1807.08957):
//   project: d1 = |X|, zeta = xi d1 + z, d2 = |(x, y, zeta)|,
//            u = f (x, y) / (alpha d2 + (1 - alpha) zeta) + c;
//   valid:   zeta > -w1 d2 with w1 = w(alpha): the second projection has a positive denominator
//            and does not fold; on the unit sphere z > c* = -xi (1 - w1^2) - w1 sqrt(1 - xi^2 (1 - w1^2)).
//            This is the exact image of the lift's domain. The paper's z > -w2 d1,
//            w2 = (w1 + xi) / sqrt(2 w1 xi + xi^2 + 1), is tight only for w1 = 1 or xi = 0: for
//            xi > 0 it is smaller (alpha = 0, xi = 1 images up to 180 degrees, it says 135), for
//            xi < 0 it is larger and admits rays that fold (xi = -0.6, alpha = 0: 59.0 vs 53.1).
//   lift:    closed form, r^2 = |m|^2 <= 1/(2 alpha - 1) when alpha > 1/2.
// xi = 0 is UCM(alpha); alpha = 0 is UNIFIED(xi) without distortion.
#ifndef FISHEYETRI_SRC_MODELS_DOUBLE_SPHERE_HPP
#define FISHEYETRI_SRC_MODELS_DOUBLE_SPHERE_HPP

#include <Eigen/Core>

#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace double_sphere {

/** Parameters in the order fx fy cx cy xi alpha; xi in [-1, 1], alpha in [0, 1]. */
struct Params {
    Focal f;
    double xi, alpha;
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
/** arccos(c*). */
double maxRayAngle(const Params& p);

}  // namespace double_sphere
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
