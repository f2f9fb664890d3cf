// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// One point with outlier views: the maximum consensus, then the method on its views.
#ifndef FISHEYETRI_SRC_CONSENSUS_ROBUST_POINT_HPP
#define FISHEYETRI_SRC_CONSENSUS_ROBUST_POINT_HPP

#include "opencv2/fisheyetri/result.hpp"

#include "../params.hpp"
#include "../rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** solveAllViews() on the maximum-consensus views (findConsensus() with tau =
 * params.maxAngularError > 0): writes inliers (n) and consensusProven; the point, cost,
 * residual, bound and exactness are those of the inlier views, angularErrors (n) are every
 * view's at the point. STATUS_NO_CONSENSUS (no point) when fewer than two views agree. With
 * params.inlierRule = INLIERS_AT_POINT or INLIERS_AT_POINT_MSAC (the default) the set is then
 * iterated to the views within tau at the point (see InlierRule); consensusProven stays true only for S itself or a set of |S| views
 * whose point has each of them within tau. Settings already checked; throws like solveAllViews(). */
void solveRobustPoint(const Rays& worldRays, const TriangulationParams& params, const SolverOptions& options,
                      const char* where, TriangulationResult* out);

/** What solveRobustPoint() did on this thread since the last reset (benchmarks only: counts,
 * no effect on the results). A solve is one solveAllViews() of the at-point iteration: "full"
 * with the caller's method and options, "explore" with METHOD_AUTO's local solve only. */
struct RobustPointCounters {
    long points = 0;         //!< solveRobustPoint() calls that reached the consensus search
    long hypotheses = 0;     //!< pair hypotheses scored by findConsensus()
    long fullSolves = 0;     //!< solves with the caller's method (certificates included)
    long exploreSolves = 0;  //!< solves without certificates or SDP step
    long restartsRun = 0;    //!< MSAC restarts run (not screened out)
    long restartsScreened = 0;  //!< MSAC restarts the screen showed to come back
    long movedOnUncertified = 0;  //!< at-point solves that skipped their certificates (AutoOptions::movesOn)
    long deferredRedone = 0;      //!< deferred sets the iteration ended on, solved again in full
};
RobustPointCounters& robustPointCounters();
/** On this thread, whether the at-point iteration's solves skip their certificates where their
 * point does not keep the set (AutoOptions::movesOn): 1 (the default) yes, 0 no (bench_consensus_cost
 * --move-on-ab), 2 every set is guessed to move on (tests: the worst case of a wrong guess). The
 * outputs are the same in all three. */
int& atPointMoveOnGuess();

/** An OK point whose largest angle between two inlier rays u_i = x - c_i, u_j = x - c_j is
 * below minAngle becomes STATUS_LOW_PARALLAX (the point is kept). */
void applyMinTriangulationAngle(const Rays& worldRays, double minAngle, TriangulationResult* out);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
