// Safeguarded Newton / Gauss-Newton for the residual f (METHOD_AUTO's local step).
#include "gauss_newton.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "local_refine.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

/** f, grad f, the Hessian H and the Gauss-Newton matrix J^T J at x, all times n (the 1/n factor
 * does not change the steps). Returns false when x hits a centre. */
struct Model {
    double f = 0.0;  // n f
    Eigen::Vector3d g;
    Eigen::Matrix3d H, JtJ;
};

bool evaluate(const Rays& rays, const Eigen::Vector3d& x, Model* m) {
    const int n = rays.size();
    double f = 0.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero(), JtJ = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r2 = d.squaredNorm();
        if (!(r2 > 0.0)) return false;
        const double inv_r = 1.0 / std::sqrt(r2), inv_r2 = inv_r * inv_r;
        const Eigen::Vector3d u = d * inv_r;
        const Eigen::Vector3d& w = rays.bearings[i];
        const double a = u.dot(w);
        const Eigen::Vector3d v = w - a * u;  // P w
        f += 0.5 * (u - w).squaredNorm();
        g -= v * inv_r;
        // P / r^2 = (I - u u^T) / r^2
        const Eigen::Matrix3d Pr = (Eigen::Matrix3d::Identity() - u * u.transpose()) * inv_r2;
        JtJ += Pr;
        H += a * Pr + (u * v.transpose() + v * u.transpose()) * inv_r2;
    }
    m->f = f;
    m->g = g;
    m->H = H;
    m->JtJ = JtJ;
    return true;
}

/** n f(x), or +inf when x violates a constraint (strictly inside the feasible set required). */
double feasibleValue(const Rays& rays, const Eigen::Vector3d& x, const GaussNewtonOptions& o) {
    if (!(x.squaredNorm() <= o.maxDistance * o.maxDistance)) return std::numeric_limits<double>::infinity();
    const double eps2 = o.minDistance * o.minDistance;
    double f = 0.0;
    for (int i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r2 = d.squaredNorm();
        const Eigen::Vector3d& w = rays.bearings[i];
        if (!(r2 >= eps2) || !(r2 > 0.0) || w.dot(d) < 0.0) return std::numeric_limits<double>::infinity();
        f += 0.5 * (d / std::sqrt(r2) - w).squaredNorm();
    }
    return f;
}

GaussNewtonSolution finish(const Rays& rays, const Eigen::Vector3d& x, int iterations, bool converged,
                           const GaussNewtonOptions& o) {
    GaussNewtonSolution out;
    out.point = x;
    out.residual = residual(rays, x, &out.gradient);
    out.iterations = iterations;
    out.converged = converged;
    out.feasible = isFeasible(rays, x, o.minDistance, o.maxDistance);
    return out;
}

GaussNewtonSolution nloptFrom(const Rays& rays, const Eigen::Vector3d& x, int iterations, const GaussNewtonOptions& o) {
    LocalOptions lo;
    lo.minDistance = o.minDistance;
    lo.maxDistance = o.maxDistance;
    lo.xtolRel = o.nloptXtolRel;
    lo.maxIterations = o.nloptMaxIterations;
    const LocalSolution s = refineLocal(rays, x, lo);
    GaussNewtonSolution out = finish(rays, s.point, iterations + s.iterations, s.converged, o);
    out.feasible = s.feasible;
    out.usedNlopt = true;
    return out;
}

}  // namespace

GaussNewtonSolution solveGaussNewton(const Rays& rays, const Eigen::Vector3d& x0, const GaussNewtonOptions& o) {
    const bool startFeasible = x0.allFinite() && std::isfinite(feasibleValue(rays, x0, o));
    if (!startFeasible) {
        if (o.fallbackToNlopt) return nloptFrom(rays, x0, 0, o);
        return finish(rays, x0, 0, false, o);
    }
    Eigen::Vector3d x = x0;
    Model m;
    evaluate(rays, x, &m);
    int it = 0;
    bool converged = false, stalled = false;
    for (; it < o.maxIterations; ++it) {
        const double scale = 1.0 + x.norm();
        Eigen::Vector3d s;
        Eigen::LLT<Eigen::Matrix3d> llt(m.H);
        bool newton = llt.info() == Eigen::Success;
        if (newton) {
            s = -llt.solve(m.g);
            newton = s.allFinite() && m.g.dot(s) < 0.0;
        }
        if (!newton) {
            // Gauss-Newton with a Levenberg-Marquardt damping of 1e-10 of the trace.
            const Eigen::Matrix3d A = m.JtJ + (1e-10 * m.JtJ.trace()) * Eigen::Matrix3d::Identity();
            s = -A.llt().solve(m.g);
            if (!s.allFinite()) {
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
        const double slope = m.g.dot(s);
        bool accepted = false;
        for (double t = 1.0; t >= 1e-12; t *= 0.5) {
            const Eigen::Vector3d xt = x + t * s;
            const double ft = feasibleValue(rays, xt, o);
            if (!std::isfinite(ft)) continue;
            if ((local && t == 1.0) || ft <= m.f + 1e-4 * t * slope) {
                x = xt;
                accepted = true;
                break;
            }
        }
        if (!accepted) {
            // No descent possible: round-off at the optimum, or a constraint blocks the step.
            converged = sn <= 1e-8 * scale && newton;
            stalled = !converged;
            break;
        }
        evaluate(rays, x, &m);
        if (local && sn <= 1e-9 * scale) {
            // After a Newton step of 1e-9, the error is ~1e-18: at round-off.
            converged = true;
            ++it;
            break;
        }
    }
    GaussNewtonSolution out = finish(rays, x, it, converged, o);
    const bool onBoundary = minCosine(rays, x) <= 1e-9 || x.norm() > 0.99 * o.maxDistance;
    if (o.fallbackToNlopt && (stalled || !converged || onBoundary)) {
        GaussNewtonSolution alt = nloptFrom(rays, x, it, o);
        if (alt.feasible && alt.residual <= out.residual) return alt;
        out.usedNlopt = true;
        out.iterations = alt.iterations;
    }
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
