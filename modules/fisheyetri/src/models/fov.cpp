// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Field-of-view model: see fov.hpp.
#include "fov.hpp"

#include <cmath>

#include "opencv2/fisheyetri/types.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace fov {

bool inValidRegion(const Params&, const Eigen::Vector3d& X_cam) {
    const double ru = std::sqrt(X_cam.x() * X_cam.x() + X_cam.y() * X_cam.y());
    if (!std::isfinite(ru) || !std::isfinite(X_cam.z())) return false;
    return ru > 0.0 || X_cam.z() > 0.0;  // atan2(2 ru tan(omega/2), z) < pi
}

int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel) {
    if (!inValidRegion(p, X_cam)) return LIFT_OUTSIDE_MODEL;
    const double ru = std::sqrt(X_cam.x() * X_cam.x() + X_cam.y() * X_cam.y());
    if (ru == 0.0) {
        *pixel = p.f.toPixel(0.0, 0.0);
        return LIFT_OK;
    }
    const double rd = std::atan2(2.0 * ru * std::tan(0.5 * p.omega), X_cam.z()) / p.omega;
    const double scale = rd / ru;
    *pixel = p.f.toPixel(scale * X_cam.x(), scale * X_cam.y());
    return LIFT_OK;
}

ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam) {
    // scale(ru, z) = atan2(a, z) / (omega ru), a = 2 tan(omega / 2) ru.
    const double t2 = 2.0 * std::tan(0.5 * p.omega), z = X_cam.z();
    const double ru = std::sqrt(X_cam.x() * X_cam.x() + X_cam.y() * X_cam.y());
    ProjectionJacobian Jm;
    if (ru == 0.0) {
        // On the axis (z > 0): the limit scale = t2 / (omega z), and ds/dz (x, y) = 0.
        Jm << t2 / (p.omega * z), 0.0, 0.0, 0.0, t2 / (p.omega * z), 0.0;
    } else {
        const double a = t2 * ru, q = a * a + z * z;
        const double angle = std::atan2(a, z);
        const double scale = angle / (p.omega * ru);
        const double dsdr = (t2 * z / q * ru - angle) / (p.omega * ru * ru);
        const double dsdz = -a / q / (p.omega * ru);
        Jm = radialScaleJacobian(X_cam, 1.0 / ru, scale, dsdr, dsdz);
    }
    return toPixelJacobian(p.f, Jm);
}

int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J) {
    const int status = project(p, X_cam, pixel);
    if (status == LIFT_OK) *J = projectionJacobian(p, X_cam);
    return status;
}

int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) {
    const Eigen::Vector2d m = p.f.toNormalized(pixel);
    const double rd = m.norm();
    if (rd == 0.0) {
        *bearing = Eigen::Vector3d(0.0, 0.0, 1.0);
        return LIFT_OK;
    }
    const double angle = rd * p.omega;
    if (!(angle < CV_PI)) return LIFT_OUTSIDE_MODEL;
    const double s = std::sin(angle) / (2.0 * rd * std::tan(0.5 * p.omega));
    const Eigen::Vector3d X(s * m.x(), s * m.y(), std::cos(angle));
    const double n = X.norm();
    if (!(n > 0.0) || !std::isfinite(n)) return LIFT_OUTSIDE_MODEL;
    *bearing = X / n;
    return LIFT_OK;
}

double maxRayAngle(const Params&) { return CV_PI; }

}  // namespace fov
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
