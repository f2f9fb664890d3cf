// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Enhanced unified camera model: see eucm.hpp.
#include "eucm.hpp"

#include <cmath>

#include "opencv2/fisheyetri/types.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace eucm {

namespace {
double distanceOf(const Params& p, const Eigen::Vector3d& X) {
    return std::sqrt(p.beta * (X.x() * X.x() + X.y() * X.y()) + X.z() * X.z());
}
}  // namespace

bool inValidRegion(const Params& p, const Eigen::Vector3d& X_cam) {
    const double d = distanceOf(p, X_cam);
    return d > 0.0 && std::isfinite(d) && X_cam.z() > -alphaWeight(p.alpha) * d;
}

int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel) {
    if (!inValidRegion(p, X_cam)) return LIFT_OUTSIDE_MODEL;
    const double denom = p.alpha * distanceOf(p, X_cam) + (1.0 - p.alpha) * X_cam.z();
    *pixel = p.f.toPixel(X_cam.x() / denom, X_cam.y() / denom);
    return LIFT_OK;
}

ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam) {
    // D = alpha d + (1 - alpha) z, d = sqrt(beta (x^2 + y^2) + z^2).
    const double d = distanceOf(p, X_cam);
    const double D = p.alpha * d + (1.0 - p.alpha) * X_cam.z();
    const double a = p.alpha / d;
    const Eigen::Vector3d gD(a * p.beta * X_cam.x(), a * p.beta * X_cam.y(), a * X_cam.z() + 1.0 - p.alpha);
    return toPixelJacobian(p.f, ratioJacobian(X_cam, D, gD));
}

int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J) {
    const int status = project(p, X_cam, pixel);
    if (status == LIFT_OK) *J = projectionJacobian(p, X_cam);
    return status;
}

// The ray (m, mz) with alpha sqrt(beta r^2 + mz^2) + (1 - alpha) mz = 1, i.e. the + root of
// (2 alpha - 1) mz^2 + 2 (1 - alpha) mz - (1 - alpha^2 beta r^2) = 0, without cancellation.
int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) {
    const Eigen::Vector2d m = p.f.toNormalized(pixel);
    const double r2 = m.squaredNorm();
    const double disc = 1.0 - (2.0 * p.alpha - 1.0) * p.beta * r2;
    if (!(disc >= 0.0)) return LIFT_OUTSIDE_MODEL;
    const double mz = (1.0 - p.alpha * p.alpha * p.beta * r2) / (p.alpha * std::sqrt(disc) + 1.0 - p.alpha);
    const Eigen::Vector3d X(m.x(), m.y(), mz);
    const double n = X.norm();
    if (!(n > 0.0) || !std::isfinite(n)) return LIFT_OUTSIDE_MODEL;
    *bearing = X / n;
    return LIFT_OK;
}

double maxRayAngle(const Params& p) {
    const double w2 = alphaWeight(p.alpha) * alphaWeight(p.alpha);
    return std::acos(-std::sqrt(w2 * p.beta / (1.0 - w2 + w2 * p.beta)));
}

}  // namespace eucm
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
