// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Equirectangular panorama: see equirectangular.hpp.
#include "equirectangular.hpp"

#include <cmath>

#include "opencv2/fisheyetri/types.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace equirectangular {

bool inValidRegion(const Params&, const Eigen::Vector3d& X_cam) {
    const double n = X_cam.norm();
    return n > 0.0 && std::isfinite(n);
}

int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel) {
    if (!inValidRegion(p, X_cam)) return LIFT_OUTSIDE_MODEL;
    const double lon = std::atan2(X_cam.x(), X_cam.z());
    const double lat = std::atan2(-X_cam.y(), std::sqrt(X_cam.x() * X_cam.x() + X_cam.z() * X_cam.z()));
    *pixel = Eigen::Vector2d((lon + CV_PI) * p.w / (2.0 * CV_PI) - 0.5, (0.5 * CV_PI - lat) * p.h / CV_PI - 0.5);
    return LIFT_OK;
}

ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam) {
    // lon = atan2(x, z), lat = atan2(-y, q), q = |(x, z)|; u = lon w / (2 pi) + .., v = -lat h / pi + ..
    // (at the poles, q = 0, the longitude is undefined: the Jacobian is not finite there).
    const double x = X_cam.x(), y = X_cam.y(), z = X_cam.z();
    const double q2 = x * x + z * z, q = std::sqrt(q2), n2 = q2 + y * y;
    const double su = p.w / (2.0 * CV_PI), sv = -p.h / CV_PI;
    ProjectionJacobian J;
    J << su * z / q2, 0.0, -su * x / q2,  //
        sv * y * x / (q * n2), -sv * q / n2, sv * y * z / (q * n2);
    return J;
}

int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J) {
    const int status = project(p, X_cam, pixel);
    if (status == LIFT_OK) *J = projectionJacobian(p, X_cam);
    return status;
}

int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) {
    const double u = pixel.x(), v = pixel.y();
    if (!(u >= -0.5 && u <= p.w - 0.5 && v >= -0.5 && v <= p.h - 0.5)) return LIFT_OUTSIDE_MODEL;
    const double lon = (u + 0.5) * 2.0 * CV_PI / p.w - CV_PI;
    const double lat = 0.5 * CV_PI - (v + 0.5) * CV_PI / p.h;
    const double c = std::cos(lat);
    *bearing = Eigen::Vector3d(c * std::sin(lon), -std::sin(lat), c * std::cos(lon));
    return LIFT_OK;
}

double maxRayAngle(const Params&) { return CV_PI; }

}  // namespace equirectangular
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
