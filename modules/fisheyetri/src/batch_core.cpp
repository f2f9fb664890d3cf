// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Groups of observation rows -> per-point results: lift, the ray-level core, per-row errors.
#include "batch_core.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "input.hpp"
#include "parallel.hpp"
#include "rays.hpp"
#include "point_core.hpp"
#include "solve_point.hpp"
#include "uncertainty/describe_uncertainty.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

void checkCameras(const std::vector<Camera>& cameras, const char* where) {
    for (size_t i = 0; i < cameras.size(); ++i) {
        try {
            cameras[i].validate(where);
        } catch (const cv::Exception&) {
            // Only on failure: validate again with the camera's index in the message.
            cameras[i].validate(format("%s: camera %d", where, static_cast<int>(i)).c_str());
        }
    }
}

PreparedCameras::PreparedCameras(const std::vector<Camera>& cams, bool precompute)
    : cameras(cams), precomputed_(precompute) {
    if (!precompute) return;
    R_world_from_cam_.reserve(cams.size());
    centers_.reserve(cams.size());
    for (const Camera& c : cams) {
        R_world_from_cam_.push_back(c.R_world_from_cam());
        centers_.push_back(c.center());
    }
}

void triangulateGroup(const PreparedCameras& pc, const ObservationGroups& groups, int64_t g,
                      const TriangulationParams& params, const SolverOptions& options, const char* where,
                      Rays* rays, TriangulationResult* seen) {
    triangulateGroup(pc, groups, g, params, options, where, rays, seen, nullptr, nullptr);
}

void triangulateGroup(const PreparedCameras& pc, const ObservationGroups& groups, int64_t g,
                      const TriangulationParams& params, const SolverOptions& options, const char* where,
                      Rays* rays, TriangulationResult* seen, const int* liftStatus, const Vec3d* liftBearings) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const int k = groups.size(g);
    resetResult(seen);
    seen->method = params.method;
    // Filled by push_back into room for k (resize() on the reset, empty vectors zero-fills them
    // out of line first).
    if (seen->viewStatus.capacity() < static_cast<size_t>(k)) seen->viewStatus.reserve(k);
    rays->centers.clear();
    rays->bearings.clear();
    bool allLifted = true;
    for (int j = 0; j < k; ++j) {
        const int64_t r = groups.row(g, j);
        const int c = groups.cameraIndices[r];
        Vec3d b;
        const int status = liftStatus ? liftStatus[j]
                                      : pc.cameras[c].liftPixel(Vec2d(groups.imagePoints[2 * r], groups.imagePoints[2 * r + 1]), b);
        if (liftStatus && status == LIFT_OK) b = liftBearings[j];
        seen->viewStatus.push_back(status);
        if (status != LIFT_OK) {
            allLifted = false;
            continue;
        }
        const Vec3d w = pc.toWorld(c, b);
        const Vec3d center = pc.center(c);
        rays->bearings.emplace_back(w[0], w[1], w[2]);
        rays->centers.emplace_back(center[0], center[1], center[2]);
    }
    if (k < 2) seen->status = STATUS_DEGENERATE;
    else if (allLifted) solvePoint(*rays, params, options, where, seen);
    else if (params.maxAngularError > 0.0 && rays->size() >= 2) {
        // Outlier handling: a view that does not lift is an outlier; the others decide.
        solvePoint(*rays, params, options, where, seen);
        spreadOverLiftedViews(seen->viewStatus, seen);
    } else seen->status = STATUS_OUTSIDE_VALID_REGION;
    if (seen->inliers.empty()) seen->inliers.assign(k, false);  // no solve: no view is kept
    describeCameraUncertainty(
        k, [&](int j) -> const Camera& { return pc.cameras[groups.cameraIndices[groups.row(g, j)]]; },
        [&](int j) {
            const int64_t r = groups.row(g, j);
            return Vec2d(groups.imagePoints[2 * r], groups.imagePoints[2 * r + 1]);
        },
        *rays, params, seen);
    if (seen->angularErrors.empty()) return;  // no point: degenerate, or a pixel that did not lift
    if (seen->reprojectionErrors.capacity() < static_cast<size_t>(k)) seen->reprojectionErrors.reserve(k);
    for (int j = 0; j < k; ++j) {
        const int64_t r = groups.row(g, j);
        const int c = groups.cameraIndices[r];
        const Camera& cam = pc.cameras[c];
        Vec2d p;
        seen->reprojectionErrors.push_back(
            cam.projectCam(cam.R_cam_from_world * seen->point + cam.t_cam_from_world, p) == LIFT_OK
                ? norm(p - Vec2d(groups.imagePoints[2 * r], groups.imagePoints[2 * r + 1]))
                : nan);
    }
}

void triangulateGroups(const PreparedCameras& cameras, const ObservationGroups& groups, int64_t begin, int64_t end,
                       const TriangulationParams& params, const SolverOptions& options, const char* where,
                       GroupSink* sink) {
    // cv::Range is int: windows of at most 2^30 groups.
    const int64_t window = int64_t(1) << 30;
    const int threads = fisheyetri::getNumThreads();  // not cv::getNumThreads()
    for (int64_t first = begin; first < end; first += window) {
        const int64_t last = std::min(end, first + window);
        auto range = [&](const Range& rg) {
            thread_local Rays rays;               // per thread: no allocation per point once warm
            thread_local TriangulationResult seen;
            for (int i = rg.start; i < rg.end; ++i) {
                const int64_t g = first + i;
                triangulateGroup(cameras, groups, g, params, options, where, &rays, &seen);
                sink->store(g, groups, seen);
            }
        };
        const int n = static_cast<int>(last - first);
        if (threads <= 1 || n < 64) range(Range(0, n));
        else parallelFor(Range(0, n), range, static_cast<double>(threads) * 4.0);
    }
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
