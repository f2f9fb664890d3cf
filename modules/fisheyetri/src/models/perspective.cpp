// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Perspective family (rational radial-tangential distortion): see perspective.hpp.
#include "perspective.hpp"

#include <array>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace cv {
namespace fisheyetri {
namespace detail {
namespace perspective {

namespace {

// R(s) and dR/ds at s = r^2.
// Without the rational part (k4 = k5 = k6 = 0: every model of the family but FULL_OPENCV) the
// denominator is 1 and the quotients below are exact: R = num, dR = dnum, bit for bit, without the
// two divisions (the lift's Newton evaluates this at every step).
void radial(const Params& p, double s, double* R, double* dR) {
    const double num = 1.0 + s * (p.k1 + s * (p.k2 + s * p.k3));
    if (p.k4 == 0.0 && p.k5 == 0.0 && p.k6 == 0.0) {
        *R = num;
        if (dR) *dR = p.k1 + s * (2.0 * p.k2 + s * 3.0 * p.k3);
        return;
    }
    const double den = 1.0 + s * (p.k4 + s * (p.k5 + s * p.k6));
    const double dnum = p.k1 + s * (2.0 * p.k2 + s * 3.0 * p.k3);
    const double dden = p.k4 + s * (2.0 * p.k5 + s * 3.0 * p.k6);
    *R = num / den;
    if (dR) *dR = (dnum * den - num * dden) / (den * den);
}

// r R(r^2) is increasing at r and the denominator is positive.
bool monotoneAt(const Params& p, double r) {
    const double s = r * r;
    const double den = 1.0 + s * (p.k4 + s * (p.k5 + s * p.k6));
    if (!(den > 0.0)) return false;
    double R, dR;
    radial(p, s, &R, &dR);
    return R + 2.0 * s * dR > 0.0;
}

}  // namespace

Params Params::from(CameraModel model, const double* p, double rMax) {
    Params q{{p[0], p[0], p[1], p[2]}, 0, 0, 0, 0, 0, 0, 0, 0, rMax};
    switch (model) {
        case MODEL_SIMPLE_PINHOLE: break;
        case MODEL_SIMPLE_RADIAL: q.k1 = p[3]; break;
        case MODEL_RADIAL: q.k1 = p[3], q.k2 = p[4]; break;
        default:  // PINHOLE, OPENCV, FULL_OPENCV: fx fy cx cy first
            q.f = Focal{p[0], p[1], p[2], p[3]};
            if (model == MODEL_OPENCV || model == MODEL_FULL_OPENCV) q.k1 = p[4], q.k2 = p[5], q.p1 = p[6], q.p2 = p[7];
            if (model == MODEL_FULL_OPENCV) q.k3 = p[8], q.k4 = p[9], q.k5 = p[10], q.k6 = p[11];
            break;
    }
    return q;
}

namespace {

constexpr int kRGridSteps = 2000;

// The scan's geometric grid r0 ratio^i, i = 0..kRGridSteps, from 1e-4 to 1e4 (ratio ~1.0093):
// computed once (the same expressions as per call before: rMaxOf's result is unchanged), not
// 2000 pow() per camera.
const double* rGrid() {
    static const std::array<double, kRGridSteps + 1> grid = [] {
        std::array<double, kRGridSteps + 1> g{};
        const double r0 = 1e-4, ratio = std::pow(1e8, 1.0 / kRGridSteps);
        for (int i = 0; i <= kRGridSteps; ++i) g[i] = r0 * std::pow(ratio, i);
        return g;
    }();
    return grid.data();
}

}  // namespace

double rMaxOf(const Params& p) {
    // Without distortion R = 1: monotone everywhere (the scan below would find no failure).
    if (p.k1 == 0.0 && p.k2 == 0.0 && p.p1 == 0.0 && p.p2 == 0.0 && p.k3 == 0.0 && p.k4 == 0.0 && p.k5 == 0.0 &&
        p.k6 == 0.0)
        return std::numeric_limits<double>::infinity();
    // Geometric grid from 1e-4 to 1e4 (ratio ~1.0093), then bisection of the first failure.
    const double* grid = rGrid();
    const double r0 = grid[0];
    if (!monotoneAt(p, r0)) return r0;  // not reachable with finite coefficients of sane size
    double prev = r0;
    for (int i = 1; i <= kRGridSteps; ++i) {
        const double r = grid[i];
        if (!monotoneAt(p, r)) {
            double lo = prev, hi = r;
            for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
                const double mid = 0.5 * (lo + hi);
                (monotoneAt(p, mid) ? lo : hi) = mid;
            }
            return lo;
        }
        prev = r;
    }
    return std::numeric_limits<double>::infinity();
}

Eigen::Vector2d distort(const Params& p, const Eigen::Vector2d& m, Eigen::Matrix2d* J) {
    const double x = m.x(), y = m.y();
    const double s = x * x + y * y;
    double R, dR;
    radial(p, s, &R, J ? &dR : nullptr);
    const Eigen::Vector2d md(x * R + 2.0 * p.p1 * x * y + p.p2 * (s + 2.0 * x * x),
                             y * R + p.p1 * (s + 2.0 * y * y) + 2.0 * p.p2 * x * y);
    if (J) {
        (*J)(0, 0) = R + 2.0 * dR * x * x + 2.0 * p.p1 * y + 6.0 * p.p2 * x;
        (*J)(0, 1) = 2.0 * dR * x * y + 2.0 * p.p1 * x + 2.0 * p.p2 * y;
        (*J)(1, 0) = (*J)(0, 1);
        (*J)(1, 1) = R + 2.0 * dR * y * y + 6.0 * p.p1 * y + 2.0 * p.p2 * x;
    }
    return md;
}

namespace {

// r < r_max and, with tangential terms, det d(md)/d(m) > 0: locally one to one.
bool normalizedValid(const Params& p, const Eigen::Vector2d& m) {
    if (!(m.squaredNorm() < p.rMax * p.rMax)) return false;
    if (p.p1 == 0.0 && p.p2 == 0.0) return true;  // radial only: r < r_max is the whole test
    Eigen::Matrix2d J;
    distort(p, m, &J);
    return J.determinant() > 0.0;
}

// Newton on md(m) = md from *m, with damped steps kept inside the monotone disc; false when it
// does not converge to |md(m) - md| <= 1e-13 (1 + |md|) or meets a fold (det J <= 0). The 2x2
// solve is J^-1 r by its adjugate times 1 / det J, the determinant the fold test has computed.
bool newton(const Params& p, const Eigen::Vector2d& md, Eigen::Vector2d* m) {
    const double tol = 1e-13 * (1.0 + md.norm());
    const double tol2 = tol * tol, rMax2 = p.rMax * p.rMax;
    Eigen::Matrix2d J;
    for (int it = 0; it < 60; ++it) {
        const Eigen::Vector2d r = distort(p, *m, &J) - md;
        if (r.squaredNorm() <= tol2) return true;
        const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
        if (!(det > 0.0)) return false;  // the distortion folds here
        const double inv = 1.0 / det;
        Eigen::Vector2d step((J(1, 1) * r.x() - J(0, 1) * r.y()) * inv, (J(0, 0) * r.y() - J(1, 0) * r.x()) * inv);
        // Damp long steps, and never let the iterate leave the monotone disc.
        const double maxStep = 0.5 * (1.0 + m->norm());
        const double step2 = step.squaredNorm();
        if (step2 > maxStep * maxStep) step *= maxStep / std::sqrt(step2);
        Eigen::Vector2d next = *m - step;
        while (!(next.squaredNorm() < rMax2) && step.norm() > 1e-300) {
            step *= 0.5;
            next = *m - step;
        }
        if (!next.allFinite()) return false;
        *m = next;
    }
    return false;
}

// newton() for a radial-only distortion (p1 = p2 = 0), on the line of md: md(m) = m R(|m|^2) maps
// m = t u (u = md / rho, rho = |md| > 0) to g(t) u with g(t) = t R(t^2), and J u = g'(t) u, so the
// 2-D iterates from a start on that line stay on it; this is that iteration in the coordinate t:
// the same residual test |g(t) - rho| <= 1e-13 (1 + rho), the same fold test (det J =
// R g'(t) <= 0), the same damping and the same halving into the disc |t| < r_max.
bool newtonRadial(const Params& p, double rho, double* t) {
    const double tol = 1e-13 * (1.0 + rho), rMax2 = p.rMax * p.rMax;
    double x = *t;
    for (int it = 0; it < 60; ++it) {
        const double s = x * x;
        double R, dR;
        radial(p, s, &R, &dR);
        const double r = x * R - rho;
        if (std::abs(r) <= tol) {
            *t = x;
            return true;
        }
        const double dg = R + 2.0 * s * dR;
        if (!(R * dg > 0.0)) return false;  // the distortion folds here
        double step = r / dg;
        const double maxStep = 0.5 * (1.0 + std::abs(x));
        if (std::abs(step) > maxStep) step = std::copysign(maxStep, step);
        double next = x - step;
        while (!(next * next < rMax2) && std::abs(step) > 1e-300) {
            step *= 0.5;
            next = x - step;
        }
        if (!std::isfinite(next)) return false;
        x = next;
    }
    return false;
}

// Distorted normalized md -> undistorted m; a LiftStatus. Radial-only distortions iterate in 1-D
// along md's direction (newtonRadial) from a fixed-point start: there the root in the disc is
// unique (r R(r^2) increases on [0, r_max)), so any start that converges returns it. Where that
// fails, and for tangential terms (where the map may fold globally and the start picks the root),
// the former iterations run: the 2-D Newton from md, then from the radial inverse. So a pixel the
// former lift returned is returned (the same root, to the residual test), and none is refused
// that it lifted.
int undistort(const Params& p, const Eigen::Vector2d& md, Eigen::Vector2d* mOut) {
    const bool distorted = p.k1 != 0.0 || p.k2 != 0.0 || p.p1 != 0.0 || p.p2 != 0.0 || p.k3 != 0.0 || p.k4 != 0.0 ||
                           p.k5 != 0.0 || p.k6 != 0.0;
    if (!distorted) {  // m = md: the valid-region test of normalizedValid without tangential terms
        if (!(md.squaredNorm() < p.rMax * p.rMax)) return LIFT_OUTSIDE_MODEL;
        *mOut = md;
        return LIFT_OK;
    }
    const bool radialOnly = p.p1 == 0.0 && p.p2 == 0.0;
    const double rho = md.norm();
    if (radialOnly && std::isfinite(p.rMax)) {
        double R;
        radial(p, p.rMax * p.rMax, &R, nullptr);
        if (!(rho < p.rMax * R)) return LIFT_OUTSIDE_MODEL;  // beyond the image of the monotone disc
    }
    const auto g = [&](double r, double* dg) {
        double R, dR;
        radial(p, r * r, &R, &dR);
        *dg = R + 2.0 * r * r * dR;
        return r * R;
    };
    Eigen::Vector2d m = md;
    bool ok = rho == 0.0;  // md = 0: m = 0
    if (!ok && radialOnly) {
        // One fixed-point step of m = md / R(|m|^2) from m = md: the start (for k1 of either sign
        // an undershoot of the radial inverse, and closer than md); md where it is not a finite
        // point inside the disc.
        double R0;
        radial(p, rho * rho, &R0, nullptr);
        double t = rho / R0;
        if (!(R0 > 0.0 && std::isfinite(t) && t * t < p.rMax * p.rMax)) t = rho;
        ok = newtonRadial(p, rho, &t);
        if (ok) m = md * (t / rho);
    }
    // The former iterations: with tangential terms, and where the 1-D one failed (near a pole of
    // the rational R the residual test is at the edge of the attainable precision, and the start
    // decides): from md, then from the inverse of the radial part.
    if (!ok) {
        ok = newton(p, md, &(m = md));
        if (!ok) {
            // Again from the inverse of the radial part: near 90 degrees md is far from m.
            m = rho > 0.0 ? Eigen::Vector2d(md * (radialInverse(g, rho, p.rMax) / rho)) : md;
            if (!m.allFinite() || !newton(p, md, &m)) return LIFT_NOT_CONVERGED;
        }
    }
    if (!normalizedValid(p, m)) return LIFT_OUTSIDE_MODEL;
    *mOut = m;
    return LIFT_OK;
}

// normalizedValid and, where the tangential terms may rival the radial part (wide angles, where
// the map can fold globally while det J > 0), the lift itself: m is valid when undistort() of
// its image returns it.
bool valid(const Params& p, const Eigen::Vector2d& m) {
    if (!normalizedValid(p, m)) return false;
    if (p.p1 == 0.0 && p.p2 == 0.0) return true;
    double R;
    const double r = m.norm();
    radial(p, r * r, &R, nullptr);
    if (!tangentialSignificant(p.p1, p.p2, r, R)) return true;
    Eigen::Vector2d back;
    return undistort(p, distort(p, m, nullptr), &back) == LIFT_OK && (back - m).norm() <= 1e-7 * (1.0 + r);
}

}  // namespace

bool inValidRegion(const Params& p, const Eigen::Vector3d& X_cam) {
    if (!X_cam.allFinite() || !(X_cam.z() > 0.0)) return false;
    return valid(p, Eigen::Vector2d(X_cam.x() / X_cam.z(), X_cam.y() / X_cam.z()));
}

int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel) {
    if (!inValidRegion(p, X_cam)) return LIFT_OUTSIDE_MODEL;
    const Eigen::Vector2d md = distort(p, Eigen::Vector2d(X_cam.x() / X_cam.z(), X_cam.y() / X_cam.z()), nullptr);
    *pixel = p.f.toPixel(md.x(), md.y());
    return LIFT_OK;
}

ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam) {
    // pixel = f distort(m) + c, m = (x, y) / z: one division (1 / z), the focal lengths folded into
    // the distortion's Jacobian, the chain through the ratio without forming it.
    const double invZ = 1.0 / X_cam.z(), mx = X_cam.x() * invZ, my = X_cam.y() * invZ;
    Eigen::Matrix2d Jd;
    distort(p, Eigen::Vector2d(mx, my), &Jd);
    Eigen::Matrix2d A;
    A << p.f.fx * Jd(0, 0), p.f.fx * Jd(0, 1), p.f.fy * Jd(1, 0), p.f.fy * Jd(1, 1);
    return ratioJacobianTimes(A, mx, my, invZ, Eigen::Vector3d::UnitZ());
}

int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J) {
    const int status = project(p, X_cam, pixel);
    if (status == LIFT_OK) *J = projectionJacobian(p, X_cam);
    return status;
}

int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) {
    Eigen::Vector2d m;
    const int status = undistort(p, p.f.toNormalized(pixel), &m);
    if (status != LIFT_OK) return status;
    const Eigen::Vector3d X(m.x(), m.y(), 1.0);
    *bearing = X / X.norm();
    return LIFT_OK;
}

double maxRayAngle(const Params& p) { return std::isfinite(p.rMax) ? std::atan(p.rMax) : 0.5 * CV_PI; }

}  // namespace perspective
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
