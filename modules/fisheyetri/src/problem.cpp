// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// PointProblem: feasibility and the boundary tests; classify().
#include "problem.hpp"

#include <cmath>
#include <limits>

#include <opencv2/fisheyetri/triangulation.hpp>

namespace cv {
namespace fisheyetri {
namespace detail {

bool PointProblem::isFeasible(const Eigen::Vector3d& x) const {
    return detail::isFeasible(rays, x, minDistance, maxDistance);
}

bool PointProblem::atCentre(const Eigen::Vector3d& x) const {
    for (int i = 0; i < rays.size(); ++i)
        if ((x - rays.centers[i]).norm() <= kAtCentreFactor * minDistance) return true;
    return false;
}

bool PointProblem::atInfinity(const Eigen::Vector3d& x) const { return x.norm() > kInfinityFraction * maxDistance; }

bool PointProblem::onBoundary(const Eigen::Vector3d& x) const {
    return minCosine(rays, x) <= kCheiralityBoundary || atInfinity(x) || atCentre(x);
}

bool makeProblem(const Rays& worldRays, double minDistanceRel, double maxDistanceRel, PointProblem* problem) {
    problem->normalization = normalizationOf(worldRays);
    const Normalization& nrm = problem->normalization;
    if (!(nrm.scale > 1e-12 * (1.0 + nrm.origin.norm()))) return false;
    problem->rays.centers.assign(worldRays.centers.begin(), worldRays.centers.end());
    problem->rays.bearings.assign(worldRays.bearings.begin(), worldRays.bearings.end());
    // Bearings unit to round-off (every lifted pixel's) are used as given; others are normalized.
    for (Eigen::Vector3d& w : problem->rays.bearings) {
        const double norm2 = w.squaredNorm();
        if (std::abs(norm2 - 1.0) > 8.0 * std::numeric_limits<double>::epsilon()) w /= std::sqrt(norm2);
    }
    normalizeInPlace(&problem->rays, nrm);
    problem->minDistance = minDistanceRel;
    problem->maxDistance = maxDistanceRel;
    return true;
}

Estimate estimateAt(const PointProblem& problem, const Eigen::Vector3d& x) {
    Estimate e;
    e.point = x;
    e.residual = residual(problem.rays, x);
    e.feasible = problem.isFeasible(x);
    e.converged = true;
    return e;
}

Estimate farEstimateAlongTheMeanBearing(const PointProblem& problem) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& w : problem.rays.bearings) mean += w;
    const double norm = mean.norm();
    if (!(norm > 1e-12 * problem.size())) {
        Estimate none;
        none.converged = true;
        return none;
    }
    return estimateAt(problem, (kFarFraction * problem.maxDistance / norm) * mean);
}

int classify(const PointProblem& problem, const Estimate& e, const Eigen::Vector3d& x0, bool certifying) {
    if (!e.point.allFinite()) return STATUS_NOT_CONVERGED;
    if (problem.atInfinity(e.point)) {
        if (!(minCosine(problem.rays, x0) < 0.0)) return STATUS_DEGENERATE;  // nearly parallel, meeting beyond rho
        // The rays meet only behind: at infinity when every view sees the far point in front.
        return minCosine(problem.rays, e.point) > kCheiralityBoundary ? STATUS_AT_INFINITY : STATUS_BEHIND_CAMERA;
    }
    if (problem.atCentre(e.point)) return STATUS_DEGENERATE;
    if (!e.feasible && !e.converged) return STATUS_NOT_CONVERGED;
    if (minCosine(problem.rays, e.point) <= kCheiralityBoundary) return STATUS_BEHIND_CAMERA;
    if (!e.feasible) return STATUS_NOT_CONVERGED;
    if (certifying && !e.exact) return STATUS_NOT_CERTIFIED;
    return STATUS_OK;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
