// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Double sphere camera model: see double_sphere.hpp.
#include "double_sphere.hpp"

#include <algorithm>
#include <cmath>

#include "opencv2/fisheyetri/types.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace double_sphere {

bool inValidRegion(const Params& p, const Eigen::Vector3d& X_cam) {
    const double d1 = X_cam.norm();
    if (!(d1 > 0.0) || !std::isfinite(d1)) return false;
    const double x = X_cam.x(), y = X_cam.y(), zeta = p.xi * d1 + X_cam.z();
    return zeta > -alphaWeight(p.alpha) * std::sqrt(x * x + y * y + zeta * zeta);
}

int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel) {
    if (!inValidRegion(p, X_cam)) return LIFT_OUTSIDE_MODEL;
    const double x = X_cam.x(), y = X_cam.y();
    const double zeta = p.xi * X_cam.norm() + X_cam.z();
    const double d2 = std::sqrt(x * x + y * y + zeta * zeta);
    const double denom = p.alpha * d2 + (1.0 - p.alpha) * zeta;
    *pixel = p.f.toPixel(x / denom, y / denom);
    return LIFT_OK;
}

ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam) {
    // D = alpha d2 + (1 - alpha) zeta, zeta = xi d1 + z, d2 = |(x, y, zeta)|, d1 = |X|.
    const double x = X_cam.x(), y = X_cam.y();
    const double d1 = X_cam.norm();
    const double zeta = p.xi * d1 + X_cam.z();
    const double d2 = std::sqrt(x * x + y * y + zeta * zeta);
    const double D = p.alpha * d2 + (1.0 - p.alpha) * zeta;
    Eigen::Vector3d gZeta = (p.xi / d1) * X_cam;
    gZeta.z() += 1.0;
    const Eigen::Vector3d gD2 = (Eigen::Vector3d(x, y, 0.0) + zeta * gZeta) / d2;
    const Eigen::Vector3d gD = p.alpha * gD2 + (1.0 - p.alpha) * gZeta;
    return toPixelJacobian(p.f, ratioJacobian(X_cam, D, gD));
}

int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J) {
    const int status = project(p, X_cam, pixel);
    if (status == LIFT_OK) *J = projectionJacobian(p, X_cam);
    return status;
}

// First the point (m, mz) on the second sphere's projection ray (the EUCM-like step with
// beta = 1), then its intersection with the unit sphere centred xi behind it: the larger root t
// of |t (m, mz) - (0, 0, xi)| = 1.
int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) {
    const Eigen::Vector2d m = p.f.toNormalized(pixel);
    const double r2 = m.squaredNorm();
    const double disc = 1.0 - (2.0 * p.alpha - 1.0) * r2;
    if (!(disc >= 0.0)) return LIFT_OUTSIDE_MODEL;
    const double mz = (1.0 - p.alpha * p.alpha * r2) / (p.alpha * std::sqrt(disc) + 1.0 - p.alpha);
    const double q = mz * mz + r2;
    const double t = (mz * p.xi + std::sqrt(mz * mz + (1.0 - p.xi * p.xi) * r2)) / q;
    const Eigen::Vector3d X(t * m.x(), t * m.y(), t * mz - p.xi);
    const double n = X.norm();
    if (!(n > 0.0) || !std::isfinite(n)) return LIFT_OUTSIDE_MODEL;
    *bearing = X / n;
    return LIFT_OK;
}

// The root c of (xi + c)^2 = w1^2 (1 + xi^2 + 2 xi c) with xi + c <= 0: the unit ray whose
// shifted point sits on the second projection's boundary zeta = -w1 d2.
double maxRayAngle(const Params& p) {
    const double w1 = alphaWeight(p.alpha), q = 1.0 - w1 * w1;
    const double c = -p.xi * q - w1 * std::sqrt(std::max(0.0, 1.0 - p.xi * p.xi * q));
    return std::acos(std::max(-1.0, std::min(1.0, c)));
}

}  // namespace double_sphere
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
