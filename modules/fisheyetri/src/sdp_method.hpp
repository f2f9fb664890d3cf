// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_SDP: relaxation -> embedded SDP solve -> candidate extraction -> Theorem 2 test.
#ifndef FISHEYETRI_SRC_SDP_METHOD_HPP
#define FISHEYETRI_SRC_SDP_METHOD_HPP

#include <map>
#include <memory>
#include <string>
#include <tuple>

#include "local_refine.hpp"
#include "method_options.hpp"
#include "problem.hpp"
#include "relaxation/moment_relaxation.hpp"
#include "relaxation/safe_bound.hpp"
#include "sdp/sdp.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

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

/** What an exported SDP certificate holds (opencv2/fisheyetri/certificate.hpp, CERTIFICATE_SDP):
 * the stage whose bound is the point's, in the canonical frame of the normalized rays. */
struct SdpCertificateData {
    bool valid = false;             //!< a stage raised the bound above 0 (SdpOptions::keepCertificate)
    bool sparse = false;
    RelaxationOptions relaxation;   //!< the stage's
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  //!< canonicalRotationOf() of the normalized rays
    Eigen::Vector3d x0c = Eigen::Vector3d::Zero();    //!< the local estimate in the canonical frame
    bool snapped = false;
    double snapDistance = 0.0, unitSlack = 0.0;
    Rays snappedRays;               //!< when snapped
    std::vector<double> givenLow;   //!< when snapped: the l_i of Frames::givenBound()'s argument
    RelaxationFrame frame;          //!< the solver frame
    double objectiveConstant = 0.0; //!< o_0
    double upper = 0.0;             //!< U = safeDualUpperBound()
    double snappedBound = 0.0;      //!< L' = lowerBoundFromSolution()
    double bound = 0.0;             //!< Frames::givenBound(L')
    sdp::Solution primal;           //!< X', x'_LP (safeDualUpperBound()'s evaluated)
    std::vector<EigenvalueShift> shifts;  //!< the proven completions of X' (SafeBoundTerms::shifts)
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
    /** The interior-point solver ran on the snapped data (snapToSolverGrid()); false when solveInFrame()
     * ran on the data as given (a caller's frame, or a snapped x0 that is not feasible). */
    bool snapped = false;
    /** FNV-1a hash of the bits of the last stage's solver input (A, b, C): equal in two frames of a
     * similarity when they gave the solver the identical problem (tests, diagnosis). */
    unsigned long long solverInputHash = 0;
    /** SdpOptions::keepCertificate: the data of the stage whose bound is the estimate's. */
    SdpCertificateData certificate;
};

/** f_lower from the SOS (P) side of a solved relaxation, valid whatever the solver's accuracy.
 *
 * f_lower = tau^2 (o_0 - safeDualUpperBound()): the repaired Gram matrices' <C, X'> plus the
 * residual and eigenvalue terms weighted by the a priori moment bounds of a box that holds the
 * global minimizer (MomentRelaxation::momentBounds()); see safe_bound.hpp for the argument.
 * With `radius` (MomentRelaxation::build()'s), the bound is that of the exact relaxation: U is
 * safeDualUpperBound() with the data's radii charged, plus the radius of o_0 (so `upper` receives it).
 * -inf when no finite bound follows. (The safeguard before, 10 sum_k |y_k r_k| with the computed
 * moments y in place of the minimizer's, was measured above the optimum on far, low-parallax
 * points: Properties.FarLowParallaxScenesOfTheLongRunAreNotFalselyCertified.) */
double lowerBoundFromSolution(const RelaxationFrame& frame, double objectiveConstant, const sdp::Problem& problem,
                              const sdp::Solution& solution, const Eigen::VectorXd& momentBound,
                              SafeBoundTerms* terms = nullptr, sdp::Solution* evaluated = nullptr,
                              double* upper = nullptr, bool repair = true, const ProblemRadius* radius = nullptr);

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

/** The solver's grid in the canonical frame: centres and bearings are rounded to multiples of
 * 2^kSolverGridExponent (the rig lies in a unit ball about the origin), x0 to multiples of
 * 2^(kSolverCentreGridExponent + ilogb(sigma)), sigma the frame's scale at x0 (makeFrame()). In two
 * frames of a similarity the canonical rays differ by ~3e-16 and x0 by 1e-9 sigma (median;
 * 1.2e-6 sigma at most over 2000 instances: the local solve's stopping point), so each
 * coordinate rounds alike with probability ~1 - 3e-16 / 2^-40 = 1 - 3e-4, resp. 1 - 1e-9 / 2^-12. */
constexpr int kSolverGridExponent = -40;
constexpr int kSolverCentreGridExponent = -12;

/** v rounded to the nearest multiple of 2^e (halves away from zero): exact in floating point (a
 * power-of-two scaling and an integer rounding), so equal inputs give equal bits, and two inputs
 * within d of each other round alike unless a grid midpoint lies between them (probability
 * ~ d / 2^e for data that do not sit on the grid). */
double roundToGrid(double v, int e);

/** The data the interior-point solver sees: `rays` (canonical frame) with every centre and bearing
 * coordinate on the grid 2^kSolverGridExponent (bearings normalized after rounding), and x0 on the
 * grid 2^(kSolverCentreGridExponent + ilogb(sigma)). Deterministic: the same inputs give the same bits. */
void snapToSolverGrid(const Rays& rays, const Eigen::Vector3d& x0, double sigma, Rays* snappedRays, Eigen::Vector3d* snappedX0);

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
     * bearings that the bound does not account for; doc/proofs.md). In that frame the relaxation
     * is built, solved and bounded on the data snapped to a grid (snapToSolverGrid(): the same bits
     * in two frames of a similarity, so the same interior-point path and bound), and the bound is
     * carried back to the data as given by the snapping's distance (Frames::givenBound(),
     * doc/proofs.md "Snapped data"). SdpStats' candidates are in the caller's frame. */
    Estimate solve(const PointProblem& problem, const Eigen::Vector3d& x0, const SdpOptions& options,
                   SdpStats* stats = nullptr);

    /** Re-checks an exported SDP certificate's data (certificate.hpp (S1)-(S7)) against `problem`
     * (makeProblem() of the certificate's rays): the canonical rotation, the snapping, the frame and
     * the relaxation recomputed and required equal, the bound of the data's primal evaluated anew
     * (safeDualUpperBound() without repair) and carried back. Returns the bound (-inf and the
     * reason in *why when a check fails). */
    double recheck(const PointProblem& problem, const SdpCertificateData& data, std::string* why);

private:
    /** solve() in the frame of `problem` as given; solve() calls it in the canonical frame
     * (canonicalRotationOf()), so that a similarity of the world does not change its path. */
    Estimate solveInFrame(const PointProblem& problem, const Eigen::Vector3d& x0, const SdpOptions& options,
                          SdpStats* stats);
    /** The data of one solve: the relaxation is built, solved and bounded on `solverRays` in
     * `solverFrame` (the snapped data, or the data as given); givenBound() turns its bound into one
     * for the data as given. */
    struct Frames {
        const Rays* solverRays = nullptr;
        RelaxationFrame solverFrame;
        bool snapped = false;
        double snapDistance = 0.0;  //!< D: sqrt(mean_i d_i^2) rounded up to a power of two (framesFor())
        double unitSlack = 0.0;     //!< max_i |1 - |w_i|^2| / 2 of the data as given, plus round-off
        std::vector<double> givenLow;  //!< max(dLow_i, dLowTight_i) of the data as given (the l_i of givenBound())
        /** A lower bound of f over the data as given from one of g' (the snapped data's SOS
         * objective) over the snapped relaxation's set: (sqrt(L') - D / sqrt 2)^2 - unitSlack. */
        double givenBound(double snappedBound) const;
    };
    Frames framesFor(const PointProblem& problem, const Eigen::Vector3d& x0, bool snap);
    /** canonical_ := problem's rays in the frame x' = R^T x (bearings normalized after the rotation). */
    void canonicalize(const PointProblem& problem, const Eigen::Matrix3d& R);
    PointProblem canonical_;  //!< the rays in the canonical frame (reused: no allocation per point)
    Rays snapped_;            //!< canonical_'s rays on the solver's grid (snapToSolverGrid())
    bool snapping_ = false;   //!< solveInFrame() runs on canonical_, whose solver data are snapped_
    bool retried_ = false;    //!< inside the near-miss re-solve of solve() (at most one)
    struct Shape {
        std::unique_ptr<MomentRelaxation> relaxation;
        sdp::Problem problem;
        sdp::Workspace workspace;
        sdp::Solution solution;
        ProblemRadius radius;         //!< the data's rounding (MomentRelaxation::build())
        double iterationWork = -1.0;  //!< sdpIterationWork() of the structure (< 0: not yet known)
    };
    Shape& shapeFor(int n, bool sparse, const RelaxationOptions& relaxation);
    /** One relaxation: build, solve, bound, candidates; updates `out` (best point, max bound).
     * At most as many iterations as `*workLeft` pays for (SdpOptions::workBudget; decreased by the
     * work done); returns false, without solving, when that is below kMinBudgetedIterations. */
    bool solveStage(const PointProblem& problem, const Frames& frames, const RelaxationOptions& relaxation,
                    const SdpOptions& options, double* workLeft, Estimate* out, SdpStats* stats);
    std::map<std::tuple<int, bool, int, bool, bool>, std::unique_ptr<Shape>> shapes_;
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
