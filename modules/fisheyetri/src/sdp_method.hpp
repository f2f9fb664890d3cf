// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_SDP: relaxation -> embedded SDP solve -> candidate extraction -> Theorem 2 test.
#ifndef FISHEYETRI_SRC_SDP_METHOD_HPP
#define FISHEYETRI_SRC_SDP_METHOD_HPP

#include <map>
#include <memory>
#include <tuple>

#include "local_refine.hpp"
#include "problem.hpp"
#include "relaxation/moment_relaxation.hpp"
#include "relaxation/safe_bound.hpp"
#include "sdp/sdp.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** The default SdpOptions::workBudget, in sdpIterationWork() units: its value and its calibration
 * (bench/sdp_work_study, bench/bench_pathological) are in sdp_method.cpp. A build that defines
 * FISHEYETRI_SDP_WORK_BUDGET uses that value instead (the fuzz build: its instrumentation runs
 * ~40x slower, and libFuzzer's timeout is 10 s per input). */
double defaultSdpWorkBudget();

/** How a point is solved: up to three relaxations in the same frame, each only when the previous
 * ones did not certify; every stage's bound is valid, the largest is kept.
 *  1. `relaxation`: the papers' lowest-degree relaxation (skipped for sparse, see below);
 *  2. `tightened` (if `tighten`): + box localizers on the sublevel set {f <= f(x0)};
 *  3. `further` (if `tightenFurther`): + SOS multipliers over (1, eta) for the cheirality
 *     constraints.
 * Stages 2 and 3 use only moments the moment matrix already has. On the papers' protocol
 * (bench/sdp_method_study --cells=test) stage 1 certifies 96-100% per cell, stage 2 is solved for
 * 0-4% of the points and brings every cell to >= 99.2%, stage 3 to >= 99.6%. */
struct SdpOptions {
    bool sparse = false;          //!< correlatively sparse relaxation (cliques {x, y_i})
    RelaxationOptions relaxation;  //!< stage 1 (default: the papers' lowest-degree multipliers)
    bool tighten = true;           //!< stage 2
    RelaxationOptions tightened = withBox(CheiralityMultiplier::CONSTANT);
    bool tightenFurther = true;    //!< stage 3
    RelaxationOptions further = withBox(CheiralityMultiplier::ETA);
    /** Sparse: skip stage 1 and start with `tightened`. The sparse lowest-degree relaxation
     * certifies 0-32% of the papers' protocol (its cliques share only the moments of delta of
     * degree <= 2); with box localizers it certifies 99.6-100% outside the outlier cells, in less
     * time than the dense lowest-degree relaxation. */
    bool sparseTightenedOnly = true;
    static RelaxationOptions withBox(CheiralityMultiplier cheirality) {
        RelaxationOptions o;
        o.boxLocalizers = true;
        o.cheirality = cheirality;
        return o;
    }
    /** Theorem 2 test: f(x) - f_lower <= max(certRelTol f(x), certAbsTol). */
    double certRelTol = 1e-5;
    double certAbsTol = 1e-14;
    bool polish = true;           //!< local polish of the extracted candidate before the test
    LocalOptions polishOptions;   //!< the polish's settings (the caller's local settings)
    sdp::Settings settings;
    /** Interior-point iterations of all stages of one point together: each stage gets what is
     * left, at most settings.maxIterations. Bounds the time of a point whose relaxations stall
     * (every view seeing the same pixel: 13 s at n = 8 with three stages of 100). A point whose
     * budget is spent stays uncertified (STATUS_NOT_CERTIFIED). 0 (default): only the per-stage
     * cap; a budget of 100 (= sdpMaxIterations) cost the dense protocol the same 3 cells. */
    int iterationBudget = 0;
    /** A stage that spends its whole iteration cap without converging ends the point
     * (uncertified): the stages after it are larger relaxations of the same data. Default false:
     * on the papers' protocol a first stage that runs to its cap is often followed by a second
     * that certifies (with it on, 3 dense cells fell to 241-245/250, below the 99.5% floor); on
     * every view seeing the same pixel it cuts 8.8 s to 2.3 s per point at n = 8. */
    bool stopAfterStall = false;
    /** Work of all stages of one point together, in the units of sdpIterationWork() (about one
     * floating-point operation each): every interior-point iteration of a stage costs its shape's
     * sdpIterationWork(), and a stage may run only as many iterations as the work left pays for
     * (at most settings.maxIterations). A stage that could not get kMinBudgetedIterations (or its
     * whole cap, if smaller) is not run, and the point stays uncertified (STATUS_NOT_CERTIFIED;
     * SdpStats::budgetSpent). Weighting by the cost of an iteration keeps the full iterations of
     * the small relaxations that certify the papers' protocol (n <= 4: three stages of 100
     * iterations are below 30% of the default) and cuts only the large stalled ones (every view
     * seeing the same pixel: 8.8 s per point at n = 8 before). A dense relaxation too large for
     * the budget is replaced by the sparse one (kTypicalStageIterations). Default
     * defaultSdpWorkBudget(); <= 0: unbounded. */
    double workBudget = defaultSdpWorkBudget();
};

/** A stage that could not run this many iterations within SdpOptions::workBudget is skipped: the
 * relaxations here need 15-40 to converge, so fewer would spend the work for no bound. */
constexpr int kMinBudgetedIterations = 10;
/** A dense relaxation whose first stage would spend SdpOptions::workBudget in fewer iterations than
 * this is not run: the sparse one is (SdpStats::denseOverBudget). */
constexpr int kTypicalStageIterations = 40;

/** Work of one interior-point iteration on problems of the structure of `problem`, in about
 * floating-point operations: the Cholesky factorization of the m x m Schur complement (m^3 / 3)
 * plus, per PSD block of size s with `nnz` constraint entries touched by `nc` constraints, the
 * Schur assembly (nnz (s^2 + nc)) and the block factorizations and eigenvalues (~10 s^3), plus the
 * LP block's entries. A model, calibrated against measured time per iteration by
 * bench/sdp_work_study (within a factor ~3 across the relaxations' shapes). */
double sdpIterationWork(const sdp::Problem& problem);

/** The dense relaxation's largest view count (MomentRelaxation refuses more). */
constexpr int kMaxDenseSdpViews = 21;

/** A candidate point from the relaxation and how good it is. */
struct Candidate {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  //!< normalized frame
    double residual = std::numeric_limits<double>::infinity();
    bool feasible = false;
    bool valid = false;           //!< extraction produced a finite point
};

/** What the SDP method computed besides its estimate. */
struct SdpStats {
    sdp::Info info;               //!< the last relaxation solved
    int stages = 0;               //!< relaxations solved (> 1: a tightened one was needed)
    Candidate fromMoments;        //!< first-order moments, before polish
    Candidate fromEigenvector;    //!< smallest eigenvector of the Gram matrix (the papers' way)
    int momentRank = 0;           //!< numerical rank of the (clique 0) moment matrix
    SafeBoundTerms bound;         //!< the terms of the last stage's bound
    int totalIterations = 0;      //!< interior-point iterations of all stages
    bool budgetSpent = false;     //!< a stage was skipped or cut: SdpOptions::iterationBudget or workBudget was spent, or a stage stalled
    double work = 0.0;            //!< work of all stages (iterations x sdpIterationWork(), SdpOptions::workBudget)
    /** The dense relaxation's first stage did not fit SdpOptions::workBudget, so the point was
     * solved with the sparse one (the stats are the sparse run's). */
    bool denseOverBudget = false;
    bool stalled = false;         //!< a stage spent its cap without converging (SdpOptions::stopAfterStall)
    bool nearMissRetried = false; //!< a near miss was solved once more (SdpTriangulator::solve())
};

/** f_lower from the SOS (P) side of a solved relaxation, valid whatever the solver's accuracy.
 *
 * f_lower = tau^2 (o_0 - safeDualUpperBound()): the repaired Gram matrices' <C, X'> plus the
 * residual and eigenvalue terms weighted by the a priori moment bounds of a box that holds the
 * global minimizer (MomentRelaxation::momentBounds()); see safe_bound.hpp for the argument.
 * -inf when no finite bound follows. (The safeguard before, 10 sum_k |y_k r_k| with the computed
 * moments y in place of the minimizer's, was measured above the optimum on far, low-parallax
 * points: Properties.FarLowParallaxScenesOfTheLongRunAreNotFalselyCertified.) */
double lowerBoundFromSolution(const RelaxationFrame& frame, double objectiveConstant, const sdp::Problem& problem,
                              const sdp::Solution& solution, const Eigen::VectorXd& momentBound,
                              SafeBoundTerms* terms = nullptr);

/** Candidate from the first-order moments y_delta: x = x0 + sigma delta. */
Candidate candidateFromMoments(const PointProblem& problem, const RelaxationFrame& frame,
                               const MomentRelaxation& relaxation, const sdp::Solution& solution);

/** Candidate from the Gram matrix of p (primal block 0): its smallest eigenvector ~ t(z*), the
 * extraction of TAC 2014 Sec. III; delta = v[1..3] / v[0]. */
Candidate candidateFromEigenvector(const PointProblem& problem, const RelaxationFrame& frame,
                                   const sdp::Solution& solution);

/** Theorem 2 test relative to f: candidate feasible and f - f_lower <= max(rel f, abs). */
bool certifies(double residual, bool feasible, double residualLowerBound, const SdpOptions& options);

/** A point that misses the Theorem 2 test by at most this factor times its threshold is solved
 * once more on another interior-point path (SdpTriangulator::solve()). */
constexpr double kNearMissFactor = 100.0;

/** The canonical rotation of the SDP step: orthonormal columns (e1, e2, e3) in the frame of `rays`
 * (normalized: centred at the centres' mean, scaled), and the step runs on x' = R^T x. e1 is the
 * mean bearing (the first bearing when |sum w_i| <= 1e-3 n); e2 the part across e1 of the first
 * centre, in view order, whose part across e1 is at least a quarter of the largest (else of a
 * bearing, else an axis); e3 = e1 x e2. Every choice depends on the data and the view order
 * only, so for the rays of a rotated world it is the rotated R, up to round-off. */
Eigen::Matrix3d canonicalRotationOf(const Rays& rays);

/** Holds one relaxation structure, solver workspace and solution per (n, sparse): one per thread. */
class SdpTriangulator {
public:
    /** Runs the pipeline re-centred at the local estimate x0 (feasible). The estimate is the best
     * feasible point known (x0 or a polished candidate), the largest bound of the stages that ended
     * SOLVED or SOLVED_INACCURATE (each a proof whatever the solve's accuracy: safe_bound.hpp),
     * exact when Theorem 2 holds within the stated tolerance; iterations and converged are the
     * last stage's (converged: SOLVED or SOLVED_INACCURATE). The stages together stay within
     * SdpOptions::workBudget (a point whose budget runs out is not exact). Throws std::invalid_argument on
     * invalid solver settings (TriangulationParams::check() keeps them valid).
     * Solved in the canonical frame of the rays (canonicalRotationOf()); the point, f, feasibility
     * and the decision are evaluated on the caller's rays. The rotation rounds the data once
     * more (like makeProblem()'s normalization: a relative ~1e-16 change of the centres and
     * bearings that the bound does not account for; doc/proofs.md). SdpStats' candidates are in
     * the caller's frame. */
    Estimate solve(const PointProblem& problem, const Eigen::Vector3d& x0, const SdpOptions& options,
                   SdpStats* stats = nullptr);

private:
    /** solve() in the frame of `problem` as given; solve() calls it in the canonical frame
     * (canonicalRotationOf()), so that a similarity of the world does not change its path. */
    Estimate solveInFrame(const PointProblem& problem, const Eigen::Vector3d& x0, const SdpOptions& options,
                          SdpStats* stats);
    PointProblem canonical_;  //!< the rays in the canonical frame (reused: no allocation per point)
    bool retried_ = false;    //!< inside the near-miss re-solve of solve() (at most one)
    struct Shape {
        std::unique_ptr<MomentRelaxation> relaxation;
        sdp::Problem problem;
        sdp::Workspace workspace;
        sdp::Solution solution;
        double iterationWork = -1.0;  //!< sdpIterationWork() of the structure (< 0: not yet known)
    };
    Shape& shapeFor(int n, bool sparse, const RelaxationOptions& relaxation);
    /** One relaxation: build, solve, bound, candidates; updates `out` (best point, max bound).
     * At most as many iterations as `*workLeft` pays for (SdpOptions::workBudget; decreased by the
     * work done); returns false, without solving, when that is below kMinBudgetedIterations. */
    bool solveStage(const PointProblem& problem, const RelaxationFrame& frame, const RelaxationOptions& relaxation,
                    const SdpOptions& options, double* workLeft, Estimate* out, SdpStats* stats);
    std::map<std::tuple<int, bool, int, bool, bool>, std::unique_ptr<Shape>> shapes_;
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
