// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Unified camera model in its alpha form (Geyer & Daniilidis 2000; Mei & Rives 2007 without
// distortion; parametrization of Usenko, Demmel & Cremers, 3DV 2018):
//   project: u = f (x, y) / (alpha d + (1 - alpha) z) + c, d = |X|;
//   valid:   z > -w(alpha) d;
//   lift:    closed form, r^2 = |m|^2 <= 1/(2 alpha - 1) when alpha > 1/2.
// Equal to UNIFIED with xi = alpha/(1-alpha), f_Mei = f/(1-alpha) and no distortion.
#ifndef FISHEYETRI_SRC_MODELS_UCM_HPP
#define FISHEYETRI_SRC_MODELS_UCM_HPP

#include <Eigen/Core>

#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace ucm {

/** Parameters in the order fx fy cx cy alpha; alpha in [0, 1]. */
struct Params {
    Focal f;
    double alpha;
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
/** arccos(-w(alpha)). */
double maxRayAngle(const Params& p);

}  // namespace ucm
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
