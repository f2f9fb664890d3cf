// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The per-point dispatcher, shared by triangulate, triangulateRays, triangulatePoints and
// triangulateObservations: every view, or the outlier search; then the minimum angle.
#include "solve_point.hpp"

#include "consensus/robust_point.hpp"
#include "point_core.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

void solvePoint(const Rays& worldRays, const TriangulationParams& params, const SolverOptions& options,
                const char* where, TriangulationResult* out) {
    if (params.maxAngularError > 0.0) solveRobustPoint(worldRays, params, options, where, out);
    else {
        solveAllViews(worldRays, params, options, where, out);
        out->inliers.assign(worldRays.size(), true);
    }
    if (params.minTriangulationAngle > 0.0) applyMinTriangulationAngle(worldRays, params.minTriangulationAngle, out);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
