// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_LOCAL: NLopt SLSQP on the residual f = 1 - g with the papers' constraints, then Newton.
#include "local_refine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <nlopt.h>

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

struct Problem {
    const Rays* rays;
    double minDistance;
    double maxDistance;
    int evaluations = 0;
};

struct ConstraintData {
    const Problem* problem;
    int index;
};

double objective(unsigned, const double* x, double* grad, void* data) {
    auto* p = static_cast<Problem*>(data);
    ++p->evaluations;
    Eigen::Vector3d g;
    const double f = residual(*p->rays, Eigen::Vector3d(x[0], x[1], x[2]), grad ? &g : nullptr);
    if (grad) std::copy(g.data(), g.data() + 3, grad);
    return f;
}

// Cheirality, as NLopt's fc(x) <= 0: -w_i.(x - c_i) <= 0.
double cheirality(unsigned, const double* x, double* grad, void* data) {
    const auto* c = static_cast<ConstraintData*>(data);
    const Eigen::Vector3d& w = c->problem->rays->bearings[c->index];
    const Eigen::Vector3d d = Eigen::Vector3d(x[0], x[1], x[2]) - c->problem->rays->centers[c->index];
    if (grad) for (int k = 0; k < 3; ++k) grad[k] = -w[k];
    return -w.dot(d);
}

// Away from the centre: eps^2 - ||x - c_i||^2 <= 0.
double awayFromCenter(unsigned, const double* x, double* grad, void* data) {
    const auto* c = static_cast<ConstraintData*>(data);
    const Eigen::Vector3d d = Eigen::Vector3d(x[0], x[1], x[2]) - c->problem->rays->centers[c->index];
    if (grad) for (int k = 0; k < 3; ++k) grad[k] = -2.0 * d[k];
    const double eps = c->problem->minDistance;
    return eps * eps - d.squaredNorm();
}

// Finite: ||x||^2 - rho^2 <= 0.
double finite(unsigned, const double* x, double* grad, void* data) {
    const auto* p = static_cast<Problem*>(data);
    if (grad) for (int k = 0; k < 3; ++k) grad[k] = 2.0 * x[k];
    const double rho = p->maxDistance;
    return x[0] * x[0] + x[1] * x[1] + x[2] * x[2] - rho * rho;
}

// A start for an infeasible x0: the candidate with the largest smallest cosine among x0, the
// rig's centre, and points along each ray at a few depths.
Eigen::Vector3d feasibleStart(const Rays& rays, const Eigen::Vector3d& x0) {
    Eigen::Vector3d best = x0;
    double bestMargin = x0.allFinite() ? minCosine(rays, x0) : -2.0;
    for (int i = 0; i < rays.size(); ++i) {
        for (double depth : {0.5, 1.0, 2.0, 4.0, 10.0}) {
            const Eigen::Vector3d x = rays.centers[i] + depth * rays.bearings[i];
            const double margin = minCosine(rays, x);
            if (margin > bestMargin) {
                bestMargin = margin;
                best = x;
            }
        }
    }
    return best;
}

// Newton steps on f with a backtracking line search, kept strictly inside the constraints.
// SLSQP stops at ~1e-8 relative in x on flat optima; this brings the gradient to round-off.
int newtonPolish(const PointProblem& problem, Eigen::Vector3d* x, double* f) {
    const Rays& rays = problem.rays;
    int steps = 0;
    for (; steps < 20; ++steps) {
        Eigen::Vector3d g;
        residual(rays, *x, &g);
        const Eigen::Matrix3d H = residualHessian(rays, *x);
        Eigen::LLT<Eigen::Matrix3d> llt(H);
        if (llt.info() != Eigen::Success) break;
        const Eigen::Vector3d step = -llt.solve(g);
        if (!step.allFinite()) break;
        bool accepted = false;
        for (double t = 1.0; t > 1e-4; t *= 0.5) {
            const Eigen::Vector3d xt = *x + t * step;
            if (!problem.isFeasible(xt)) continue;
            const double ft = residual(rays, xt);
            if (ft <= *f) {
                accepted = ft < *f || t == 1.0;
                *x = xt;
                *f = ft;
                break;
            }
        }
        if (!accepted || step.norm() <= 1e-15 * (1.0 + x->norm())) break;
    }
    return steps;
}

}  // namespace

Estimate refineLocal(const PointProblem& pb, const Eigen::Vector3d& x0, const LocalOptions& options, LocalStats* stats) {
    const Rays& rays = pb.rays;
    const int n = rays.size();
    Problem problem{&rays, pb.minDistance, pb.maxDistance, 0};
    std::vector<ConstraintData> constraints(static_cast<size_t>(n));
    nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 3);
    nlopt_set_min_objective(opt, objective, &problem);
    for (int i = 0; i < n; ++i) {
        constraints[i] = ConstraintData{&problem, i};
        nlopt_add_inequality_constraint(opt, cheirality, &constraints[i], 1e-14);
        nlopt_add_inequality_constraint(opt, awayFromCenter, &constraints[i], 1e-14);
    }
    nlopt_add_inequality_constraint(opt, finite, &problem, 1e-12);
    nlopt_set_xtol_rel(opt, options.xtolRel);
    nlopt_set_ftol_rel(opt, 1e-15);
    nlopt_set_maxeval(opt, options.maxIterations);

    const bool startFeasible = pb.isFeasible(x0);
    const Eigen::Vector3d start = startFeasible ? x0 : feasibleStart(rays, x0);
    double x[3] = {start.x(), start.y(), start.z()};
    double fmin = 0.0;
    const nlopt_result code = nlopt_optimize(opt, x, &fmin);
    nlopt_destroy(opt);

    LocalStats st;
    st.nloptResult = static_cast<int>(code);
    Estimate out;
    out.point = Eigen::Vector3d(x[0], x[1], x[2]);
    out.converged = code > 0 || code == NLOPT_ROUNDOFF_LIMITED;
    if (!out.point.allFinite()) {
        out.point = start;
        out.converged = false;
    }
    out.residual = residual(rays, out.point);
    out.feasible = pb.isFeasible(out.point);
    // Keep the better of the start and the end: SLSQP may end on round-off a hair above x0.
    if (startFeasible && (!out.feasible || !(out.residual <= residual(rays, x0)))) {
        out.point = x0;
        out.residual = residual(rays, x0);
        out.feasible = true;
        st.keptStart = true;
    }
    st.evaluations = problem.evaluations;
    if (out.feasible && minCosine(rays, out.point) > kCheiralityBoundary)
        st.polishSteps = newtonPolish(pb, &out.point, &out.residual);
    out.iterations = st.evaluations + st.polishSteps;
    if (stats) *stats = st;
    return out;
}

double multiStartLocal(const PointProblem& problem, int starts, uint32_t seed, const LocalOptions& options,
                       Eigen::Vector3d* point) {
    const Rays& rays = problem.rays;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    double best = std::numeric_limits<double>::infinity();
    for (int s = 0; s < starts; ++s) {
        Eigen::Vector3d x0;
        if (s % 2 == 0) {
            const int i = s / 2 % rays.size();
            x0 = rays.centers[i] + std::pow(10.0, 1.5 * U(rng) + 0.5) * rays.bearings[i];
        } else {
            x0 = 3.0 * Eigen::Vector3d(U(rng), U(rng), U(rng));
        }
        const Estimate sol = refineLocal(problem, x0, options);
        if (sol.feasible && sol.residual < best) {
            best = sol.residual;
            if (point) *point = sol.point;
        }
    }
    return best;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
