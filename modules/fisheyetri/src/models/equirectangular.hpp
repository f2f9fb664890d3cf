// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Equirectangular (longitude-latitude) panorama, COLMAP's EQUIRECTANGULAR (model 17) in OpenCV's
// pixel convention (pixel centres at integers; COLMAP's x, y are ours + 0.5):
//   lon = atan2(x, z), lat = atan2(-y, hypot(x, z)),
//   u = (lon + pi) w / (2 pi) - 0.5, v = (pi/2 - lat) h / pi - 0.5;
//   valid:   every non-zero point; the lift takes u in [-0.5, w - 0.5], v in [-0.5, h - 0.5];
//   lift:    closed form, (cos lat sin lon, -sin lat, cos lat cos lon).
#ifndef FISHEYETRI_SRC_MODELS_EQUIRECTANGULAR_HPP
#define FISHEYETRI_SRC_MODELS_EQUIRECTANGULAR_HPP

#include <Eigen/Core>

#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace equirectangular {

/** Parameters in the order w h (the image width and height in pixels, > 0). */
struct Params {
    double w, h;
    static Params from(const double* p) { return Params{p[0], p[1]}; }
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
/** pi: the whole sphere. */
double maxRayAngle(const Params& p);

}  // namespace equirectangular
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
