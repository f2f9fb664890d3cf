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
        // Every ray an inlier. Into a vector with room for them (the batch loop's scratch result),
        // one push_back each: assign() on an empty vector<bool> goes through its general insertion
        // (~130 instructions a point).
        const int n = worldRays.size();
        std::vector<bool>& inliers = out->inliers;
        if (inliers.capacity() >= static_cast<size_t>(n)) {
            inliers.clear();
            for (int i = 0; i < n; ++i) inliers.push_back(true);
        } else
            inliers.assign(n, true);
    }
    if (params.minTriangulationAngle > 0.0) applyMinTriangulationAngle(worldRays, params.minTriangulationAngle, out);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
