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

/** An OK point whose largest angle between two inlier rays u_i = x - c_i, u_j = x - c_j is
 * below minAngle becomes STATUS_LOW_PARALLAX (the point is kept). */
void applyMinTriangulationAngle(const Rays& worldRays, double minAngle, TriangulationResult* out);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
