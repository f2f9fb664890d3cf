// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_SDP pipeline (Chesi TAC 2014 Theorems 1-2) on the embedded solver.
#include "sdp_method.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "local_refine.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

Candidate describe(const PointProblem& problem, const Eigen::Vector3d& point) {
    Candidate c;
    c.point = point;
    c.valid = point.allFinite();
    if (!c.valid) return c;
    c.residual = residual(problem.rays, point);
    c.feasible = problem.isFeasible(point);
    return c;
}

}  // namespace

double lowerBoundFromSolution(const RelaxationFrame& frame, double objectiveConstant, const sdp::Problem& problem,
                              const sdp::Solution& solution) {
    const double minusInf = -std::numeric_limits<double>::infinity();
    const int B = problem.lpBlock();
    for (int j = 0; j < B; ++j) {
        // psd up to round-off: the Gram blocks sit on the boundary of the cone at the optimum.
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(solution.X[j], Eigen::EigenvaluesOnly);
        if (eig.info() != Eigen::Success) return minusInf;
        if (eig.eigenvalues()[0] < -1e-9 * std::max(1.0, eig.eigenvalues().maxCoeff())) return minusInf;
    }
    if (problem.lpSize > 0 && !(solution.xLp.minCoeff() >= -1e-12)) return minusInf;
    auto inner = [&](const std::vector<sdp::Entry>& entries) {
        double sum = 0.0;
        for (const sdp::Entry& e : entries) {
            if (e.block == B) sum += e.value * solution.xLp[e.row];
            else sum += e.value * solution.X[e.block](e.row, e.col) * (e.row == e.col ? 1.0 : 2.0);
        }
        return sum;
    };
    double safety = 0.0;  // 10 sum_k |y_k r_k|: the moments stand in for y*, with a tenfold margin
    for (int k = 0; k < problem.numConstraints(); ++k) {
        const double r = inner(problem.A[k]) - problem.b[k];
        safety += 10.0 * std::abs(solution.y[k] * r);
    }
    const double primal = inner(problem.C);
    const double bound = frame.tau * frame.tau * (objectiveConstant - std::max(primal, solution.y.dot(problem.b)) - safety);
    return std::isfinite(bound) ? bound : minusInf;
}

Candidate candidateFromMoments(const PointProblem& problem, const RelaxationFrame& frame,
                               const MomentRelaxation& relaxation, const sdp::Solution& solution) {
    const Eigen::VectorXd z = relaxation.firstMoments(solution.y);
    return describe(problem, frame.x0 + frame.sigma * z.head<3>());
}

Candidate candidateFromEigenvector(const PointProblem& problem, const RelaxationFrame& frame,
                                   const sdp::Solution& solution) {
    if (solution.X.empty()) return Candidate();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(solution.X[0]);
    if (eig.info() != Eigen::Success) return Candidate();
    const Eigen::VectorXd v = eig.eigenvectors().col(0);
    // Gram basis of clique 0: 1, then the variables (delta first), so t(z) = (1, delta, ...).
    Eigen::Vector3d delta;
    for (int k = 0; k < 3; ++k) delta[k] = v[1 + k] / v[0];
    return describe(problem, frame.x0 + frame.sigma * delta);
}

bool certifies(double residual, bool feasible, double residualLowerBound, const SdpOptions& options) {
    if (!feasible || !std::isfinite(residual) || !std::isfinite(residualLowerBound)) return false;
    return residual - residualLowerBound <= std::max(options.certRelTol * residual, options.certAbsTol);
}

SdpTriangulator::Shape& SdpTriangulator::shapeFor(int n, bool sparse, const RelaxationOptions& relaxation) {
    std::unique_ptr<Shape>& shape =
        shapes_[std::make_tuple(n, sparse, static_cast<int>(relaxation.cheirality), relaxation.boxLocalizers, relaxation.ballRows)];
    if (!shape) {
        shape.reset(new Shape());
        shape->relaxation.reset(new MomentRelaxation(n, sparse, relaxation));
    }
    return *shape;
}

void SdpTriangulator::solveStage(const PointProblem& problem, const RelaxationFrame& frame,
                                 const RelaxationOptions& relaxation, const SdpOptions& options, Estimate* out,
                                 SdpStats* stats) {
    const Rays& rays = problem.rays;
    Shape& shape = shapeFor(rays.size(), options.sparse, relaxation);
    const double constant = shape.relaxation->build(rays, frame, &shape.problem);
    stats->info = sdp::solve(shape.problem, options.settings, shape.workspace, &shape.solution);
    ++stats->stages;
    out->iterations = stats->info.iterations;
    out->converged = stats->info.status == sdp::SOLVED || stats->info.status == sdp::SOLVED_INACCURATE;
    if (!out->converged) return;

    // Every SOLVED stage's bound is valid: keep the largest. A SOLVED_INACCURATE stage gives no
    // bound: on far, low-parallax points its safeguarded bound was measured above the optimum.
    if (stats->info.status == sdp::SOLVED)
        out->residualLowerBound =
            std::max(out->residualLowerBound, lowerBoundFromSolution(frame, constant, shape.problem, shape.solution));

    stats->fromMoments = candidateFromMoments(problem, frame, *shape.relaxation, shape.solution);
    stats->fromEigenvector = candidateFromEigenvector(problem, frame, shape.solution);
    {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(shape.solution.Z[0], Eigen::EigenvaluesOnly);
        const Eigen::VectorXd ev = eig.eigenvalues();
        const double top = std::max(ev.maxCoeff(), 1e-300);
        stats->momentRank = static_cast<int>((ev.array() > 1e-6 * top).count());
    }
    // Best feasible point: the one so far, or a polished candidate if better.
    Candidate best = describe(problem, out->point);
    for (const Candidate* c : {&stats->fromMoments, &stats->fromEigenvector}) {
        if (!c->valid) continue;
        Candidate polished = *c;
        if (options.polish && c->feasible)
            polished = describe(problem, refineLocal(problem, c->point, options.polishOptions).point);
        if (polished.feasible && (!best.feasible || polished.residual < best.residual)) best = polished;
    }
    out->point = best.point;
    out->residual = best.residual;
    out->feasible = best.feasible;
    out->exact = certifies(best.residual, best.feasible, out->residualLowerBound, options);
}

Estimate SdpTriangulator::solve(const PointProblem& problem, const Eigen::Vector3d& x0, const SdpOptions& options,
                                SdpStats* stats) {
    SdpStats localStats;
    SdpStats& st = stats ? *stats : localStats;
    st = SdpStats();
    Estimate out = estimateAt(problem, x0);
    out.converged = false;
    // One frame for all stages: the box localizers' bounds hold on the sublevel set of f(x0).
    const RelaxationFrame frame = makeFrame(problem.rays, x0, problem.minDistance, problem.maxDistance);
    // The stages share options.iterationBudget: each gets what is left (at most its own cap).
    SdpOptions stageOptions = options;
    int left = options.iterationBudget > 0 ? options.iterationBudget : std::numeric_limits<int>::max();
    const auto stage = [&](const RelaxationOptions& relaxation) {
        if (left <= 0) {
            st.budgetSpent = true;  // the point stays uncertified
            return;
        }
        stageOptions.settings.maxIterations = std::min(options.settings.maxIterations, left);
        solveStage(problem, frame, relaxation, stageOptions, &out, &st);
        left -= st.info.iterations;
        st.totalIterations += st.info.iterations;
        // A stage that spent its whole cap without converging stalled: the tighter stages are
        // larger problems on the same data. (An early NUMERICAL_ERROR is cheap, and a later
        // stage may still certify the point.)
        const bool converged = st.info.status == sdp::SOLVED || st.info.status == sdp::SOLVED_INACCURATE;
        if (options.stopAfterStall && !converged && st.info.iterations >= stageOptions.settings.maxIterations) {
            st.stalled = true;
            left = 0;
        }
    };
    if (!(options.sparse && options.sparseTightenedOnly)) stage(options.relaxation);
    if (!out.exact && (options.tighten || (options.sparse && options.sparseTightenedOnly))) stage(options.tightened);
    if (!out.exact && options.tightenFurther) stage(options.further);
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
