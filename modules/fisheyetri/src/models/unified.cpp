// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Unified (Mei) model: see unified.hpp (cv::omnidir numerics).
#include "unified.hpp"

#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "opencv2/fisheyetri/types.hpp"
#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace unified {

double rFoldOf(double k1, double k2) {
    // 5 k2 s^2 + 3 k1 s + 1 = 0 in s = r^2: the smallest positive root (without cancellation).
    const double inf = std::numeric_limits<double>::infinity();
    if (k2 == 0.0) return k1 < 0.0 ? std::sqrt(-1.0 / (3.0 * k1)) : inf;
    const double disc = 9.0 * k1 * k1 - 20.0 * k2;
    if (disc < 0.0) return inf;
    const double q = -0.5 * (3.0 * k1 + (k1 < 0.0 ? -1.0 : 1.0) * std::sqrt(disc));
    double s = inf;
    for (double root : {q / (5.0 * k2), q != 0.0 ? 1.0 / q : inf})
        if (root > 0.0 && root < s) s = root;
    return std::sqrt(s);
}

Eigen::Vector2d distort(const Params& in, const Eigen::Vector2d& m, Eigen::Matrix2d* J) {
    const double x = m.x(), y = m.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + in.k1() * r2 + in.k2() * r2 * r2;
    Eigen::Vector2d md(x * radial + 2.0 * in.p1() * x * y + in.p2() * (r2 + 2.0 * x * x),
                       y * radial + in.p1() * (r2 + 2.0 * y * y) + 2.0 * in.p2() * x * y);
    if (J) {
        const double dradial = 2.0 * in.k1() + 4.0 * in.k2() * r2;  // d(radial)/d(r2) * 2
        (*J)(0, 0) = radial + dradial * x * x + 2.0 * in.p1() * y + 6.0 * in.p2() * x;
        (*J)(0, 1) = dradial * x * y + 2.0 * in.p1() * x + 2.0 * in.p2() * y;
        (*J)(1, 0) = (*J)(0, 1);
        (*J)(1, 1) = radial + dradial * y * y + 6.0 * in.p1() * y + 2.0 * in.p2() * x;
    }
    return md;
}

namespace {

bool tangential(const Params& in) { return in.p1() != 0.0 || in.p2() != 0.0; }

bool positiveJacobian(const Params& in, const Eigen::Vector2d& m) {
    Eigen::Matrix2d J;
    distort(in, m, &J);
    return J.determinant() > 0.0;
}

// |m| < r_fold and, with tangential terms, det d(md)/d(m) > 0: where the distortion is one to one.
CV_ALWAYS_INLINE bool normalizedValid(const Params& in, const Eigen::Vector2d& m) {
    if (!(m.squaredNorm() < in.rFold * in.rFold)) return false;
    return !tangential(in) || positiveJacobian(in, m);
}

// Newton on distort(m) = md from *x, the iterates kept inside the disc |m| < r_fold; false when
// it does not converge to |distort(m) - md| <= 1e-13 (1 + |md|) or when the distortion folds on
// the way (det J <= 0).
bool newton(const Params& in, const Eigen::Vector2d& md, Eigen::Vector2d* xio) {
    const double tol = 1e-13 * (1.0 + md.norm());
    const double rFold2 = in.rFold * in.rFold;
    Eigen::Vector2d x = *xio;
    Eigen::Matrix2d J;
    for (int it = 0; it < 60; ++it) {
        const Eigen::Vector2d r = distort(in, x, &J) - md;
        const double det = J.determinant();
        if (!(det > 0.0)) return false;
        if (r.norm() <= tol) {
            *xio = x;
            return true;
        }
        Eigen::Vector2d step = J.inverse() * r;
        // Damp steps that would jump far, and never leave the disc where the lens is one to one.
        const double maxStep = 0.5 * (1.0 + x.norm());
        if (step.norm() > maxStep) step *= maxStep / step.norm();
        Eigen::Vector2d next = x - step;
        while (!(next.squaredNorm() < rFold2) && step.norm() > 1e-300) {
            step *= 0.5;
            next = x - step;
        }
        x = next;
        if (!x.allFinite()) return false;
    }
    return false;
}

// Inverse of distort(): Newton from md (from inside the disc when md is beyond it), and when that
// fails, again from the inverse of the radial part (at wide angles md is far from m).
bool undistort(const Params& in, const Eigen::Vector2d& md, Eigen::Vector2d* m) {
    const bool noDistortion = in.k1() == 0.0 && in.k2() == 0.0 && in.p1() == 0.0 && in.p2() == 0.0;
    if (noDistortion) {
        *m = md;
        return true;
    }
    Eigen::Vector2d x = md;
    if (!(x.squaredNorm() < in.rFold * in.rFold)) x *= 0.5 * in.rFold / x.norm();
    if (newton(in, md, &x)) {
        *m = x;
        return true;
    }
    const double rho = md.norm();
    if (!(rho > 0.0)) return false;
    const auto g = [&](double r, double* dg) {
        const double s = r * r;
        *dg = 1.0 + 3.0 * in.k1() * s + 5.0 * in.k2() * s * s;
        return r * (1.0 + in.k1() * s + in.k2() * s * s);
    };
    x = md * (radialInverse(g, rho, in.rFold) / rho);
    if (!x.allFinite() || !newton(in, md, &x)) return false;
    *m = x;
    return true;
}

// The tangential part of valid(): det J > 0 and, where the tangential terms may rival the radial
// part (the map can fold globally while det J > 0), the lift itself: m is valid when undistort()
// of its image returns it.
bool validWithTangentialTerms(const Params& in, const Eigen::Vector2d& m) {
    if (!positiveJacobian(in, m)) return false;
    const double r2 = m.squaredNorm();
    if (!tangentialSignificant(in.p1(), in.p2(), std::sqrt(r2), 1.0 + in.k1() * r2 + in.k2() * r2 * r2)) return true;
    Eigen::Vector2d back;
    return undistort(in, distort(in, m, nullptr), &back) && normalizedValid(in, back) &&
           (back - m).norm() <= 1e-7 * (1.0 + std::sqrt(r2));
}

// |m| < r_fold, and validWithTangentialTerms when there are tangential terms.
CV_ALWAYS_INLINE bool valid(const Params& in, const Eigen::Vector2d& m) {
    if (!(m.squaredNorm() < in.rFold * in.rFold)) return false;
    return !tangential(in) || validWithTangentialTerms(in, m);
}

bool rayImageable(double xi, const Eigen::Vector3d& Xs) {
    if (!(Xs.z() + xi > 0.0)) return false;
    return xi <= 1.0 || 1.0 + xi * Xs.z() > 0.0;
}

// Chesi 2014 eqs. 12-15: undistorted normalized point m -> unit bearing; false outside the
// model's image (1 + (1 - xi^2)|m|^2 < 0).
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

// The model ends at the normalized radius rEnd = min(r_fold, 1/sqrt(xi^2 - 1) for xi > 1). The
// distortion is one to one up to it, so the distorted point md is beyond the model exactly when
// it lies beyond the image of that circle in its own direction (the tangential terms turn
// directions slightly: the circle's point is found by a few fixed-point steps on its angle).
// Then the lift fails because of the model, not of Newton.
bool beyondModelRadius(const Params& in, const Eigen::Vector2d& md) {
    double rEnd = in.rFold;
    if (in.xi() > 1.0) rEnd = std::min(rEnd, 1.0 / std::sqrt(in.xi() * in.xi() - 1.0));
    if (!std::isfinite(rEnd)) return false;
    const double target = std::atan2(md.y(), md.x());
    double phi = target;
    Eigen::Vector2d edge;
    for (int it = 0; it < 8; ++it) {
        edge = distort(in, Eigen::Vector2d(rEnd * std::cos(phi), rEnd * std::sin(phi)), nullptr);
        phi += std::remainder(target - std::atan2(edge.y(), edge.x()), 2.0 * CV_PI);
    }
    return md.norm() >= edge.norm() * (1.0 - 1e-9);
}

}  // namespace

bool inValidRegion(const Params& in, const Eigen::Vector3d& X_cam) {
    const double norm = X_cam.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    const Eigen::Vector3d Xs = X_cam / norm;
    if (!rayImageable(in.xi(), Xs)) return false;
    const double denom = Xs.z() + in.xi();
    return valid(in, Eigen::Vector2d(Xs.x() / denom, Xs.y() / denom));
}

int project(const Params& in, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel) {
    const double norm = X_cam.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return LIFT_OUTSIDE_MODEL;
    const Eigen::Vector3d Xs = X_cam / norm;
    if (!rayImageable(in.xi(), Xs)) return LIFT_OUTSIDE_MODEL;
    const double denom = Xs.z() + in.xi();
    const Eigen::Vector2d m(Xs.x() / denom, Xs.y() / denom);
    if (!valid(in, m)) return LIFT_OUTSIDE_MODEL;
    const Eigen::Vector2d md = distort(in, m, nullptr);
    *pixel = Eigen::Vector2d(in.fx() * md.x() + in.skew() * md.y() + in.cx(), in.fy() * md.y() + in.cy());
    return LIFT_OK;
}

ProjectionJacobian projectionJacobian(const Params& in, const Eigen::Vector3d& X_cam) {
    // m = (x, y) / D, D = z + xi |X|; pixel = K2 distort(m) + c, K2 = (fx s; 0 fy). Two divisions
    // (1 / D, xi / |X|), distort()'s Jacobian inline (the distorted point is not needed).
    const double norm = std::sqrt(X_cam.squaredNorm());
    const double D = X_cam.z() + in.xi() * norm;
    const double invD = 1.0 / D;
    Eigen::Vector3d gD = (in.xi() / norm) * X_cam;
    gD.z() += 1.0;
    const double x = X_cam.x() * invD, y = X_cam.y() * invD;
    // d(md)/d(m), as distort() computes it.
    const double r2 = x * x + y * y;
    const double radial = 1.0 + in.k1() * r2 + in.k2() * r2 * r2;
    const double dradial = 2.0 * in.k1() + 4.0 * in.k2() * r2;
    const double j00 = radial + dradial * x * x + 2.0 * in.p1() * y + 6.0 * in.p2() * x;
    const double j01 = dradial * x * y + 2.0 * in.p1() * x + 2.0 * in.p2() * y;
    const double j11 = radial + dradial * y * y + 6.0 * in.p1() * y + 2.0 * in.p2() * x;
    Eigen::Matrix2d A;  // K2 Jd
    A << in.fx() * j00 + in.skew() * j01, in.fx() * j01 + in.skew() * j11, in.fy() * j01, in.fy() * j11;
    return ratioJacobianTimes(A, x, y, invD, gD);
}

int projectJacobian(const Params& in, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J) {
    const int status = project(in, X_cam, pixel);
    if (status == LIFT_OK) *J = projectionJacobian(in, X_cam);
    return status;
}

int lift(const Params& in, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) {
    const double yd = (pixel.y() - in.cy()) / in.fy();
    const double xd = (pixel.x() - in.cx() - in.skew() * yd) / in.fx();
    const Eigen::Vector2d md(xd, yd);
    Eigen::Vector2d m;
    if (!undistort(in, md, &m)) return beyondModelRadius(in, md) ? LIFT_OUTSIDE_MODEL : LIFT_NOT_CONVERGED;
    if (!normalizedValid(in, m)) return LIFT_OUTSIDE_MODEL;
    if (!liftNormalized(in.xi(), m, bearing)) return LIFT_OUTSIDE_MODEL;
    return LIFT_OK;
}

double maxRayAngle(const Params& in) {
    const double model = in.xi() <= 1.0 ? std::acos(-in.xi()) : std::acos(-1.0 / in.xi());
    Eigen::Vector3d b;
    if (std::isfinite(in.rFold) && liftNormalized(in.xi(), Eigen::Vector2d(in.rFold, 0.0), &b))
        return std::min(model, std::acos(std::max(-1.0, std::min(1.0, b.z()))));
    return model;
}

}  // namespace unified
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
