// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Unified (Mei) camera model: distortion, its Newton inverse, projection and lift (cv::omnidir numerics).
#include "unified.hpp"

#include <cmath>

#include <Eigen/LU>

#include "opencv2/fisheyetri/camera.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

Eigen::Vector2d distort(const Intrinsics& in, const Eigen::Vector2d& m, Eigen::Matrix2d* J) {
    const double x = m.x(), y = m.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + in.k1 * r2 + in.k2 * r2 * r2;
    Eigen::Vector2d md(x * radial + 2.0 * in.p1 * x * y + in.p2 * (r2 + 2.0 * x * x),
                       y * radial + in.p1 * (r2 + 2.0 * y * y) + 2.0 * in.p2 * x * y);
    if (J) {
        const double dradial = 2.0 * in.k1 + 4.0 * in.k2 * r2;  // d(radial)/d(r2) * 2
        (*J)(0, 0) = radial + dradial * x * x + 2.0 * in.p1 * y + 6.0 * in.p2 * x;
        (*J)(0, 1) = dradial * x * y + 2.0 * in.p1 * x + 2.0 * in.p2 * y;
        (*J)(1, 0) = (*J)(0, 1);
        (*J)(1, 1) = radial + dradial * y * y + 6.0 * in.p1 * y + 2.0 * in.p2 * x;
    }
    return md;
}

bool undistort(const Intrinsics& in, const Eigen::Vector2d& md, Eigen::Vector2d* m) {
    const bool noDistortion = in.k1 == 0.0 && in.k2 == 0.0 && in.p1 == 0.0 && in.p2 == 0.0;
    if (noDistortion) {
        *m = md;
        return true;
    }
    const double tol = 1e-13 * (1.0 + md.norm());
    Eigen::Vector2d x = md;
    Eigen::Matrix2d J;
    for (int it = 0; it < 60; ++it) {
        const Eigen::Vector2d r = distort(in, x, &J) - md;
        const double det = J.determinant();
        if (!(det > 0.0)) return false;
        if (r.norm() <= tol) {
            *m = x;
            return true;
        }
        Eigen::Vector2d step = J.inverse() * r;
        // Damp steps that would jump far: keeps Newton inside the monotone part of the lens.
        const double maxStep = 0.5 * (1.0 + x.norm());
        if (step.norm() > maxStep) step *= maxStep / step.norm();
        x -= step;
        if (!x.allFinite()) return false;
    }
    return false;
}

bool rayImageable(double xi, const Eigen::Vector3d& Xs) {
    if (!(Xs.z() + xi > 0.0)) return false;
    return xi <= 1.0 || 1.0 + xi * Xs.z() > 0.0;
}

bool liftNormalized(double xi, const Eigen::Vector2d& m, Eigen::Vector3d* bearing) {
    const double r2 = m.squaredNorm();
    const double disc = 1.0 + (1.0 - xi * xi) * r2;
    if (!(disc >= 0.0)) return false;
    // Point on the unit sphere whose projection from (0, 0, -xi) is (m, 1).
    const double factor = (xi + std::sqrt(disc)) / (r2 + 1.0);
    Eigen::Vector3d Xs(factor * m.x(), factor * m.y(), factor - xi);
    const double norm = Xs.norm();
    if (!(norm > 0.0)) return false;
    *bearing = Xs / norm;
    return true;
}

// With xi > 1 the model ends at the normalized radius rMax = 1/sqrt(xi^2 - 1). When the radial
// distortion r (1 + k1 r^2 + k2 r^4) rises all the way to rMax (no fold before it), the distorted point
// md is beyond the model exactly when it lies beyond the image of that circle in its own direction
// (the tangential terms turn directions slightly: the circle's point is found by a few fixed-point
// steps on its angle). Then the lift fails because of the model, not of Newton.
bool beyondModelRadius(const Intrinsics& in, const Eigen::Vector2d& md) {
    if (!(in.xi > 1.0)) return false;
    const double rMax = 1.0 / std::sqrt(in.xi * in.xi - 1.0);
    for (int i = 1; i <= 64; ++i) {
        const double r2 = rMax * rMax * i * i / (64.0 * 64.0);
        if (!(1.0 + 3.0 * in.k1 * r2 + 5.0 * in.k2 * r2 * r2 > 0.0)) return false;  // folds first
    }
    const double target = std::atan2(md.y(), md.x());
    double phi = target;
    Eigen::Vector2d edge;
    for (int it = 0; it < 8; ++it) {
        edge = distort(in, Eigen::Vector2d(rMax * std::cos(phi), rMax * std::sin(phi)), nullptr);
        phi += std::remainder(target - std::atan2(edge.y(), edge.x()), 2.0 * CV_PI);
    }
    return md.norm() >= edge.norm() * (1.0 - 1e-9);
}

int liftPixel(const Intrinsics& in, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) {
    if (!pixel.allFinite()) return LIFT_NOT_FINITE;
    const double yd = (pixel.y() - in.cy) / in.fy;
    const double xd = (pixel.x() - in.cx - in.skew * yd) / in.fx;
    Eigen::Vector2d m;
    if (!undistort(in, Eigen::Vector2d(xd, yd), &m))
        return beyondModelRadius(in, Eigen::Vector2d(xd, yd)) ? LIFT_OUTSIDE_MODEL : LIFT_NOT_CONVERGED;
    if (!liftNormalized(in.xi, m, bearing)) return LIFT_OUTSIDE_MODEL;
    return LIFT_OK;
}

int projectCamPoint(const Intrinsics& in, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel) {
    const double norm = X_cam.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return LIFT_OUTSIDE_MODEL;
    const Eigen::Vector3d Xs = X_cam / norm;
    if (!rayImageable(in.xi, Xs)) return LIFT_OUTSIDE_MODEL;
    const double denom = Xs.z() + in.xi;
    const Eigen::Vector2d m(Xs.x() / denom, Xs.y() / denom);
    const Eigen::Vector2d md = distort(in, m, nullptr);
    *pixel = Eigen::Vector2d(in.fx * md.x() + in.skew * md.y() + in.cx, in.fy * md.y() + in.cy);
    return LIFT_OK;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
