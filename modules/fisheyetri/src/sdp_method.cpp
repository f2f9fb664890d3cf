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
                              const sdp::Solution& solution, const Eigen::VectorXd& momentBound, SafeBoundTerms* terms) {
    const double upper = safeDualUpperBound(problem, solution, momentBound, terms);
    const double bound = frame.tau * frame.tau * (objectiveConstant - upper);
    return std::isfinite(bound) ? bound : -std::numeric_limits<double>::infinity();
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

    // Every stage's bound is valid, however inexact its solve (safe_bound.hpp): keep the largest.
    out->residualLowerBound = std::max(
        out->residualLowerBound, lowerBoundFromSolution(frame, constant, shape.problem, shape.solution,
                                                        shape.relaxation->momentBounds(rays, frame), &stats->bound));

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
    // f is a mean of 1 - cos >= 0: 0 is a bound before any relaxation (it certifies noise-free
    // points, f <= certAbsTol, whatever the solver's accuracy).
    out.residualLowerBound = 0.0;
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
