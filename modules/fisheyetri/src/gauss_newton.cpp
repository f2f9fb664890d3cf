// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Safeguarded Newton / Gauss-Newton for the residual f (METHOD_AUTO's local step).
#include "gauss_newton.hpp"

#include <cmath>
#include <limits>

#include <algorithm>

#include "linalg.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

/** n f, n grad f, n H (upper triangle mirrored) and min cos(theta_i) at x: the 1/n factor does
 * not change the steps. */
struct Model {
    double f = 0.0;
    double minCos = 1.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
};

/** The model at x, or false when x violates a constraint (cheirality w_i.(x - c_i) >= 0,
 * ||x - c_i|| >= eps, ||x|| <= rho): one pass over the rays. Without `hessian`, H stays zero
 * (the last iterate, where no further step is taken). */
bool evaluate(const PointProblem& problem, const Eigen::Vector3d& x, Model* m, bool hessian = true) {
    const Rays& rays = problem.rays;
    if (!(x.squaredNorm() <= problem.maxDistance * problem.maxDistance)) return false;
    const double eps2 = problem.minDistance * problem.minDistance;
    const int n = rays.size();
    double f = 0.0, minCos = 1.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double h00 = 0, h01 = 0, h02 = 0, h11 = 0, h12 = 0, h22 = 0;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const Eigen::Vector3d& w = rays.bearings[i];
        const double r2 = d.squaredNorm();
        if (!(r2 >= eps2) || !(r2 > 0.0) || w.dot(d) < 0.0) return false;
        const double inv_r = 1.0 / std::sqrt(r2), inv_r2 = inv_r * inv_r;
        const Eigen::Vector3d u = d * inv_r;
        const double a = u.dot(w);
        const Eigen::Vector3d v = w - a * u;  // P w
        minCos = std::min(minCos, a);
        f += 0.5 * (u - w).squaredNorm();
        g -= v * inv_r;
        if (!hessian) continue;
        // r^2 H_i = a (I - u u^T) + u v^T + v u^T = a I + u w^T + w u^T - 3 a u u^T, i.e.
        // H_i = a/r^2 I + p w^T + z p^T with p = u / r^2 and z = w - 3 a u (symmetric).
        const Eigen::Vector3d p = u * inv_r2, z = w - (3.0 * a) * u;
        const double ar = a * inv_r2;
        h00 += ar + p(0) * (w(0) + z(0));
        h11 += ar + p(1) * (w(1) + z(1));
        h22 += ar + p(2) * (w(2) + z(2));
        h01 += p(0) * w(1) + z(0) * p(1);
        h02 += p(0) * w(2) + z(0) * p(2);
        h12 += p(1) * w(2) + z(1) * p(2);
    }
    m->f = f;
    m->minCos = minCos;
    m->g = g;
    if (hessian) m->H << h00, h01, h02, h01, h11, h12, h02, h12, h22;
    else m->H.setZero();
    return true;
}

}  // namespace

/** The Newton step -H^{-1} g by the adjugate, or false when H is not positive definite by its
 * leading minors (Sylvester). One division and no square root: the Cholesky factor's chain of
 * three square roots and divisions was an iteration's longest dependency chain (about 0.1 us
 * per point at n = 4 over the usual three steps). Its rounding only shapes the step:
 * a step that is not a descent direction falls back to Gauss-Newton, every iterate passes the
 * line search, and the certificate is computed at the final point on its own. */
bool newtonStep(const Eigen::Matrix3d& H, const Eigen::Vector3d& g, Eigen::Vector3d* s) {
    const double h00 = H(0, 0), h01 = H(0, 1), h02 = H(0, 2), h11 = H(1, 1), h12 = H(1, 2), h22 = H(2, 2);
    const double c22 = h00 * h11 - h01 * h01;
    if (!(h00 > 0.0) || !(c22 > 0.0)) return false;
    const double c00 = h11 * h22 - h12 * h12, c01 = h02 * h12 - h01 * h22, c02 = h01 * h12 - h02 * h11;
    const double det = h00 * c00 + h01 * c01 + h02 * c02;
    if (!(det > 0.0)) return false;
    const double c11 = h00 * h22 - h02 * h02, c12 = h01 * h02 - h00 * h12;
    const double inv = -1.0 / det;
    *s = Eigen::Vector3d((c00 * g(0) + c01 * g(1) + c02 * g(2)) * inv, (c01 * g(0) + c11 * g(1) + c12 * g(2)) * inv,
                         (c02 * g(0) + c12 * g(1) + c22 * g(2)) * inv);
    return true;
}

namespace {

/** The Gauss-Newton matrix n J^T J = sum_i P_i / r_i^2 of the residuals u_i - w_i at x. */
Eigen::Matrix3d gaussNewtonMatrix(const Rays& rays, const Eigen::Vector3d& x) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    for (int i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r2 = d.squaredNorm();
        A += (Eigen::Matrix3d::Identity() * r2 - d * d.transpose()) / (r2 * r2);
    }
    return A;
}

/** Backtracking from *x along s, every trial point strictly feasible, with Armijo descent (or the
 * full step when `local`, the quadratic regime): true and *x, *m updated when a step is taken.
 * `hessian`: whether the new point's model needs H (not when the step is the last). */
bool lineSearch(const PointProblem& problem, const Eigen::Vector3d& s, bool local, bool hessian, Eigen::Vector3d* x,
                Model* m) {
    const double slope = m->g.dot(s);
    Model trial;
    for (double t = 1.0; t >= 1e-12; t *= 0.5) {
        const Eigen::Vector3d xt = *x + t * s;
        if (!evaluate(problem, xt, &trial, hessian)) continue;
        if ((local && t == 1.0) || trial.f <= m->f + 1e-4 * t * slope) {
            *x = xt;
            *m = trial;
            return true;
        }
    }
    return false;
}

/** The Newton step s scaled for a far point, or 0 when the model below does not apply. Along the
 * distance rho = ||x|| from the cameras' centroid (the normalized frame's origin) f behaves
 * about a far optimum rho* as A (1/rho - 1/rho*)^2: Newton's method in x moves from rho < rho*
 * by t rho with t = e / (1 + 2e), e = 1 - rho / rho*, at most rho / 3, a linear convergence of
 * about 4/3 per step from a start that underestimates the depth (the algebraic estimate of a
 * far point, a pair point of the consensus: 7.3 and 8.3 steps per solve on the forward-motion
 * tracks of bench_consensus_cost). Newton's method in q = 1/rho lands on rho* on that model,
 * i.e. moves by t / (1 - 3t) of rho: k = 1 / (1 - 3t) times the step in x. Applies when x is
 * beyond twice the cameras' extent (||x|| > 2: the centres are within 1) and s is nearly
 * radial and outward (t = s.x / ||x||^2 > 0.05, ||s|| <= 1.1 t ||x||); k is capped at 8. */
double farPointScale(const Eigen::Vector3d& x, const Eigen::Vector3d& s) {
    const double xx = x.squaredNorm();
    if (!(xx > 4.0)) return 0.0;
    const double t = s.dot(x) / xx;
    if (!(t > 0.05) || !(s.squaredNorm() <= 1.21 * t * t * xx)) return 0.0;
    return t < 0.2875 ? 1.0 / (1.0 - 3.0 * t) : 8.0;
}

/** The NLopt fallback from x, after `steps` Newton / Gauss-Newton steps. */
Estimate nloptFrom(const PointProblem& problem, const Eigen::Vector3d& x, int steps, const GaussNewtonOptions& o,
                   GaussNewtonStats* stats) {
    Estimate out = refineLocal(problem, x, o.nlopt);
    residual(problem.rays, out.point, &stats->gradient);
    out.iterations += steps;
    stats->steps = steps;
    stats->usedNlopt = true;
    stats->minCosine = minCosine(problem.rays, out.point);
    return out;
}

}  // namespace

Estimate solveGaussNewton(const PointProblem& problem, const Eigen::Vector3d& x0, const GaussNewtonOptions& o,
                          GaussNewtonStats* stats) {
    GaussNewtonStats localStats;
    GaussNewtonStats& st = stats ? *stats : localStats;
    st = GaussNewtonStats();
    const Rays& rays = problem.rays;
    Model m;
    if (!x0.allFinite() || !evaluate(problem, x0, &m)) {
        if (o.fallbackToNlopt) return nloptFrom(problem, x0, 0, o, &st);
        Estimate out;
        out.point = x0;
        out.residual = residual(rays, x0, &st.gradient);
        st.minCosine = minCosine(rays, x0);
        return out;
    }
    Eigen::Vector3d x = x0;
    int it = 0;
    bool converged = false, stalled = false;
    for (; it < o.maxIterations; ++it) {
        const double scale = 1.0 + x.norm();
        Eigen::Vector3d s;
        bool newton = newtonStep(m.H, m.g, &s);
        if (newton) newton = s.allFinite() && m.g.dot(s) < 0.0;
        if (!newton) {
            // Gauss-Newton with a Levenberg-Marquardt damping of 1e-10 of the trace.
            Eigen::Matrix3d A = gaussNewtonMatrix(rays, x);
            A.diagonal().array() += 1e-10 * A.trace();
            const Chol3 gn(A);
            if (gn.ok) s = -gn.solve(m.g);
            if (!gn.ok || !s.allFinite()) {
                stalled = true;
                break;
            }
        }
        const double sn = s.norm();
        if (sn <= 1e-13 * scale) {
            converged = true;
            break;
        }
        // Quadratic regime: f varies below its round-off, trust the Newton step.
        const bool local = newton && sn <= 1e-6 * scale;
        const bool last = local && sn <= 1e-9 * scale;  // a step taken now ends the loop below
        // A far point's scaled step first (farPointScale), taken when feasible with Armijo descent.
        const double k = newton && !local ? farPointScale(x, s) : 0.0;
        if (k > 0.0) {
            Model trial;
            const Eigen::Vector3d xt = x + k * s;
            if (evaluate(problem, xt, &trial) && trial.f <= m.f + 1e-4 * k * m.g.dot(s)) {
                x = xt, m = trial;
                continue;
            }
        }
        if (!lineSearch(problem, s, local, !last, &x, &m)) {
            // No descent possible: round-off at the optimum, or a constraint blocks the step.
            converged = sn <= 1e-8 * scale && newton;
            stalled = !converged;
            break;
        }
        if (last) {
            // After a Newton step of 1e-9, the error is ~1e-18: at round-off.
            converged = true;
            ++it;
            break;
        }
    }
    const int n = rays.size();
    Estimate out;
    out.point = x;
    out.residual = m.f / n;
    out.iterations = it;
    out.converged = converged;
    out.feasible = true;  // every iterate passed evaluate()'s constraint test
    st.gradient = m.g / n;
    st.steps = it;
    st.minCosine = m.minCos;
    const bool onBoundary = m.minCos <= kCheiralityBoundary || problem.atInfinity(x);
    if (o.fallbackToNlopt && (stalled || !converged || onBoundary)) {
        const GaussNewtonStats mine = st;
        Estimate alt = nloptFrom(problem, x, it, o, &st);
        if (alt.feasible && alt.residual <= out.residual) return alt;
        const int iterations = alt.iterations;
        st = mine;
        st.usedNlopt = true;
        out.iterations = iterations;
    }
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
