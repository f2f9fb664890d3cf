// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The per-point dispatcher above the outlier search: every view (point_core.hpp) or the robust
// point (consensus/), then the minimum triangulation angle.
#ifndef FISHEYETRI_SRC_SOLVE_POINT_HPP
#define FISHEYETRI_SRC_SOLVE_POINT_HPP

#include "opencv2/fisheyetri/result.hpp"

#include "params.hpp"
#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Triangulates the point of n >= 2 world-frame rays: solveAllViews() when outlier handling is
 * off (then inliers is all true), solveRobustPoint() when params.maxAngularError > 0; then the
 * minTriangulationAngle test. The per-point entry of every public function. */
void solvePoint(const Rays& worldRays, const TriangulationParams& params, const SolverOptions& options,
                const char* where, TriangulationResult* out);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
