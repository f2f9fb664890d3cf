// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Which statuses get which uncertainty field, and the inlier rays they come from.
#include "describe_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "../camera_access.hpp"
#include "../models/models.hpp"
#include "distance_interval.hpp"
#include "point_covariance.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

constexpr double kFarRelativeError = 0.05;

bool hasPoint(int status) {
    return status == STATUS_OK || status == STATUS_LOW_PARALLAX || status == STATUS_NOT_CERTIFIED ||
           status == STATUS_AT_INFINITY || status == STATUS_NOT_CONVERGED;
}

// An interior stationary point: the IFT applies.
bool hasCovariance(int status) {
    return status == STATUS_OK || status == STATUS_LOW_PARALLAX || status == STATUS_NOT_CERTIFIED;
}

// The direction from the point x towards which the inlier centres' centroid (their sum over
// count >= 2) looks: out->direction is its unit vector (left NaN when x is the centroid).
// Returns x - centroid. Every path computes it so: one sum in view order, one division.
Eigen::Vector3d setDirection(const Eigen::Vector3d& x, Eigen::Vector3d cbar, int count, TriangulationResult* out) {
    cbar /= count;
    const Eigen::Vector3d dir = x - cbar;
    // dir.norm() > 0 and dir.normalized() (dir / sqrt(|dir|^2)) with one square root.
    const double norm = std::sqrt(dir.squaredNorm());
    if (norm > 0.0) {
        const Eigen::Vector3d u = dir / norm;
        out->direction = Vec3d(u.x(), u.y(), u.z());
    }
    return dir;
}

void resetUncertainty(TriangulationResult* out) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out->covariance = Matx33d::all(nan);
    out->distanceInterval = Vec2d::all(nan);
    out->direction = Vec3d::all(nan);
}

}  // namespace

void describeDirection(int k, const Rays& rays, TriangulationResult* out) {
    resetUncertainty(out);
    const Eigen::Vector3d x(out->point[0], out->point[1], out->point[2]);
    if (!hasPoint(out->status) || !x.allFinite()) return;
    Eigen::Vector3d cbar = Eigen::Vector3d::Zero();
    int count = 0;
    const int* status = out->viewStatus.data();  // read once: the loop's stores do not alias them
    const int numStatus = static_cast<int>(out->viewStatus.size());
    const std::vector<bool>& inliers = out->inliers;
    const int numInliers = static_cast<int>(inliers.size());
    const Eigen::Vector3d* centers = rays.centers.data();
    const int numRays = rays.size();
    if (numRays == k && numStatus == k && numInliers == k) {
        // Every view has its ray (ray j is view j): the same sum in the same order, without the
        // per-view status and bound tests (the batch loop's common case).
        auto in = inliers.begin();
        for (int j = 0; j < k; ++j, ++in)
            if (*in) {
                cbar += centers[j];
                ++count;
            }
    } else
        for (int v = 0, j = 0; v < k && j < numRays; ++v) {
            if (v < numStatus && status[v] != LIFT_OK) continue;  // no ray
            if (!(v < numInliers && !inliers[v])) {
                cbar += centers[j];
                ++count;
            }
            ++j;
        }
    if (count >= 2) setDirection(x, cbar, count, out);
}

void describeUncertainty(const Rays& rays, const std::vector<BearingNoise>& noise, const std::vector<int>& rayOfView,
                         const TriangulationParams& params, TriangulationResult* out) {
    resetUncertainty(out);
    const Eigen::Vector3d x(out->point[0], out->point[1], out->point[2]);
    if (!hasPoint(out->status) || !x.allFinite()) return;
    if (!needsBearingNoise(*out, params)) {
        // Only the direction is asked for (the default outside STATUS_AT_INFINITY): from the
        // inlier centres where they are, the same sum in the same order as below, nothing copied
        // and the noise not read.
        Eigen::Vector3d cbar = Eigen::Vector3d::Zero();
        int count = 0;
        for (size_t v = 0; v < rayOfView.size(); ++v) {
            const int j = rayOfView[v];
            if (j < 0 || (v < out->inliers.size() && !out->inliers[v])) continue;
            cbar += rays.centers[j];
            ++count;
        }
        if (count >= 2) setDirection(x, cbar, count, out);
        return;
    }
    // The inlier rays' indices: the covariance reads them where they are; only the interval
    // (when asked) gets copies.
    thread_local std::vector<int> inlierRay;
    inlierRay.clear();
    bool noiseKnown = true;
    Eigen::Vector3d cbar = Eigen::Vector3d::Zero();
    for (size_t v = 0; v < rayOfView.size(); ++v) {
        const int j = rayOfView[v];
        if (j < 0 || (v < out->inliers.size() && !out->inliers[v])) continue;
        inlierRay.push_back(j);
        cbar += rays.centers[j];
        noiseKnown = noiseKnown && noise[j].known();
    }
    const int count = static_cast<int>(inlierRay.size());
    if (count < 2) return;
    const Eigen::Vector3d dir = setDirection(x, cbar, count, out);
    if (!noiseKnown) return;
    Eigen::Matrix3d C;
    // METHOD_ALGEBRAIC's point is not the criterion's optimum: the formula does not apply.
    const bool covariance = (params.uncertainty & UNCERTAINTY_COVARIANCE) && hasCovariance(out->status) &&
                            out->method != METHOD_ALGEBRAIC &&
                            pointCovariance(rays, noise, inlierRay.data(), count, x, &C);
    if (covariance)
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) out->covariance(r, c) = C(r, c);
    const bool atInfinity = out->status == STATUS_AT_INFINITY;
    bool interval = (params.uncertainty & UNCERTAINTY_INTERVAL) != 0;
    if (!interval && (params.uncertainty & UNCERTAINTY_FAR_INTERVAL)) {
        // Far: at infinity, or a first-order relative distance error above kFarRelativeError:
        // sqrt(u^T C u) > k |dir| with u = dir / |dir|, squared: dir^T C dir > k^2 |dir|^4 (no
        // square root, no division).
        const double dist2 = dir.squaredNorm();
        interval = atInfinity || (covariance && dir.dot(C * dir) > kFarRelativeError * kFarRelativeError * dist2 * dist2);
    }
    if (!interval) return;
    thread_local Rays inlier;
    thread_local std::vector<BearingNoise> inlierNoise;
    inlier.centers.clear(), inlier.bearings.clear(), inlierNoise.clear();
    for (int j : inlierRay) {
        inlier.centers.push_back(rays.centers[j]);
        inlier.bearings.push_back(rays.bearings[j].normalized());
        inlierNoise.push_back(noise[j]);
    }
    const DistanceInterval di = distanceInterval(inlier, inlierNoise, x, atInfinity, params.confidence);
    if (di.valid) out->distanceInterval = Vec2d(di.lo, atInfinity ? std::numeric_limits<double>::infinity() : di.hi);
}

bool covarianceOnly(const TriangulationResult& out, const TriangulationParams& params) {
    return (params.uncertainty & UNCERTAINTY_COVARIANCE) && !(params.uncertainty & UNCERTAINTY_INTERVAL) &&
           hasCovariance(out.status) && out.method != METHOD_ALGEBRAIC && std::isfinite(out.point[0]) &&
           std::isfinite(out.point[1]) && std::isfinite(out.point[2]);
}

bool finishCovarianceOnly(const CovarianceSum& sum, bool noiseKnown, const Eigen::Vector3d& cbar, int count,
                          const TriangulationParams& params, TriangulationResult* out) {
    // resetUncertainty()'s fields, each written once: the covariance by finish() when it is defined.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out->distanceInterval = Vec2d::all(nan);
    out->direction = Vec3d::all(nan);
    if (count < 2 || !noiseKnown) {
        out->covariance = Matx33d::all(nan);
        if (count >= 2) setDirection(Eigen::Vector3d(out->point[0], out->point[1], out->point[2]), cbar, count, out);
        return true;
    }
    const Eigen::Vector3d x(out->point[0], out->point[1], out->point[2]);
    const Eigen::Vector3d dir = setDirection(x, cbar, count, out);
    double* C = out->covariance.val;  // symmetric: row-major as finish() writes it
    if (!sum.finish(params.pixelSigma * params.pixelSigma, C)) {
        out->covariance = Matx33d::all(nan);
        return true;
    }
    if (!(params.uncertainty & UNCERTAINTY_FAR_INTERVAL)) return true;
    // Far (describeUncertainty()'s test): the general path computes the interval.
    const double dist2 = dir.squaredNorm();
    const Eigen::Vector3d Cdir(C[0] * dir.x() + C[1] * dir.y() + C[2] * dir.z(),
                               C[3] * dir.x() + C[4] * dir.y() + C[5] * dir.z(),
                               C[6] * dir.x() + C[7] * dir.y() + C[8] * dir.z());
    return !(dir.dot(Cdir) > kFarRelativeError * kFarRelativeError * dist2 * dist2);
}

bool needsBearingNoise(const TriangulationResult& out, const TriangulationParams& params) {
    if (!hasPoint(out.status)) return false;
    // The fields describeUncertainty() will compute: the covariance (not for METHOD_ALGEBRAIC's
    // point), every interval, or the far points' intervals (only STATUS_AT_INFINITY's without
    // the covariance, which decides "far" for the others).
    const bool covariance = (params.uncertainty & UNCERTAINTY_COVARIANCE) && out.method != METHOD_ALGEBRAIC;
    const bool interval = (params.uncertainty & UNCERTAINTY_INTERVAL) != 0;
    const bool farOnly = (params.uncertainty & UNCERTAINTY_FAR_INTERVAL) && out.status == STATUS_AT_INFINITY;
    return covariance || interval || farOnly;
}

void describeRayUncertainty(const Rays& rays, const TriangulationParams& params, TriangulationResult* out) {
    if (!needsBearingNoise(*out, params)) return describeDirection(rays.size(), rays, out);
    thread_local std::vector<BearingNoise> noise;
    thread_local std::vector<int> rayOfView;
    noise.resize(rays.size());
    rayOfView.resize(rays.size());
    for (int j = 0; j < rays.size(); ++j) {
        noise[j] = isotropicBearingNoise(rays.bearings[j].normalized(), params.angularSigma);
        rayOfView[j] = j;
    }
    describeUncertainty(rays, noise, rayOfView, params, out);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
