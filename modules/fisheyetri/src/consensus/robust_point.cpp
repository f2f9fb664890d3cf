// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The maximum-consensus views, then the per-point solve on them (see robust_point.hpp).
#include "robust_point.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "../problem.hpp"
#include "../solve_point.hpp"
#include "consensus.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

void solveRobustPoint(const Rays& worldRays, const TriangulationParams& params, const SolverOptions& options,
                      const char* where, TriangulationResult* out) {
    thread_local PointProblem problem;
    thread_local ConeWorkspace cones;
    thread_local Rays inlierRays;
    const int n = worldRays.size();
    out->method = params.method;
    out->inliers.assign(n, false);
    if (!makeProblem(worldRays, params.minDistanceRel, params.maxDistanceRel, &problem)) {
        out->status = STATUS_DEGENERATE;  // zero baseline: depth is not observable
        return;
    }
    ConsensusOptions co;
    co.tau = params.maxAngularError;
    co.maxProofViews = params.consensusMaxProofViews;
    co.local = options.automatic.local;
    const ConsensusOutcome c = findConsensus(problem, co, &cones);
    out->consensusProven = c.proven;
    if (c.count < 2) {  // no two views agree: no inlier, no point
        out->status = STATUS_NO_CONSENSUS;
        return;
    }
    for (int i = 0; i < n; ++i) out->inliers[i] = c.inliers[i] != 0;
    if (c.count == n) {  // every view agrees: exactly the solve without outlier handling
        solveAllViews(worldRays, params, options, where, out);
        return;
    }
    inlierRays.centers.clear(), inlierRays.bearings.clear();
    for (int i = 0; i < n; ++i)
        if (c.inliers[i]) inlierRays.centers.push_back(worldRays.centers[i]), inlierRays.bearings.push_back(worldRays.bearings[i]);
    solveAllViews(inlierRays, params, options, where, out);
    if (out->angularErrors.empty()) return;  // no point (degenerate inlier rays)
    // Every view's angular error at the point, the inliers' as the solve computed them.
    std::vector<double> inlierErrors = std::move(out->angularErrors);
    out->angularErrors.resize(n);
    const Eigen::Vector3d x(out->point[0], out->point[1], out->point[2]);
    for (int i = 0, k = 0; i < n; ++i)
        out->angularErrors[i] = c.inliers[i] ? inlierErrors[k++] : angularError(worldRays.centers[i], worldRays.bearings[i], x);
}

void applyMinTriangulationAngle(const Rays& worldRays, double minAngle, TriangulationResult* out) {
    if (out->status != STATUS_OK) return;
    const Eigen::Vector3d x(out->point[0], out->point[1], out->point[2]);
    double largest = 0.0;
    for (int i = 0; i < worldRays.size(); ++i) {
        if (!out->inliers[i]) continue;
        const Eigen::Vector3d ui = x - worldRays.centers[i];
        for (int j = 0; j < i; ++j) {
            if (!out->inliers[j]) continue;
            const Eigen::Vector3d uj = x - worldRays.centers[j];
            largest = std::max(largest, std::atan2(ui.cross(uj).norm(), ui.dot(uj)));
        }
    }
    if (largest < minAngle) out->status = STATUS_LOW_PARALLAX;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
