// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The result's uncertainty fields: covariance, distanceInterval, direction (issue 27).
#ifndef FISHEYETRI_SRC_UNCERTAINTY_DESCRIBE_UNCERTAINTY_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_DESCRIBE_UNCERTAINTY_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "opencv2/fisheyetri/camera.hpp"
#include "opencv2/fisheyetri/result.hpp"

#include "../rays.hpp"
#include "bearing_noise.hpp"
#include "lifted_ray.hpp"
#include "point_covariance.hpp"

#if defined(__GNUC__) || defined(__clang__)
#define FISHEYETRI_NOINLINE __attribute__((noinline))
#elif defined(_MSC_VER)
#define FISHEYETRI_NOINLINE __declspec(noinline)
#else
#define FISHEYETRI_NOINLINE
#endif

namespace cv {
namespace fisheyetri {
namespace detail {

/** Fills out->covariance, distanceInterval and direction from the inlier rays of the result
 * (out->status, point and inliers final). rays and noise are the rays the point was solved from
 * (the lifted views, in view order); rayOfView maps each of out->inliers' views to its ray (-1:
 * no ray). Leaves the fields NaN where they are undefined (the header of TriangulationResult). */
void describeUncertainty(const Rays& rays, const std::vector<BearingNoise>& noise, const std::vector<int>& rayOfView,
                         const TriangulationParams& params, TriangulationResult* out);

/** What describeUncertainty() gives when needsBearingNoise() is false (covariance and
 * distanceInterval NaN, the direction from the inlier centres), read from the rays where they
 * are: the k views of out->viewStatus map to the rays in order, those LIFT_OK (every view when
 * viewStatus is shorter), as describeCameraUncertainty() maps them. */
void describeDirection(int k, const Rays& rays, TriangulationResult* out);

/** Whether the lift Jacobians are needed for this result (a point, and not METHOD_ALGEBRAIC's
 * unless every interval is asked for): without them the lifts' noise is left NaN. */
bool needsBearingNoise(const TriangulationResult& out, const TriangulationParams& params);

/** Whether the covariance alone is asked of this result and defined (an interior optimum of
 * METHOD_AUTO's criterion, a finite point), the interval not for every point: the one-pass path of
 * describeCameraUncertainty(). */
bool covarianceOnly(const TriangulationResult& out, const TriangulationParams& params);

/** The end of the one-pass path: resets the fields, sets the direction from the inlier centres'
 * sum cbar (count of them) and, when `noiseKnown`, the covariance from `sum` (pixelSigma^2 times
 * it). Returns false when this point is far (UNCERTAINTY_FAR_INTERVAL: its relative distance
 * error above 5%) and needs the interval: the caller then runs the general path. */
bool finishCovarianceOnly(const CovarianceSum& sum, bool noiseKnown, const Eigen::Vector3d& cbar, int count,
                          const TriangulationParams& params, TriangulationResult* out);

/** describeCameraUncertainty()'s one-pass path (covarianceOnly()): the fields set, true, unless
 * this point is far and needs the interval (false: the general path follows). Out of line (one
 * call per point; the per-view work inline in it), so that the batch loop's own code is the same
 * with or without the covariance. */
template <typename CameraOf>
FISHEYETRI_NOINLINE bool covarianceOnePass(int k, CameraOf cameraOf, const Rays& rays, const TriangulationParams& params,
                                   TriangulationResult* out) {
    const int numStatus = static_cast<int>(out->viewStatus.size());
    // One pass over the inlier views: each view's noise goes into the sandwich as it is formed
    // (no noise stored), the centres into their centroid; describeUncertainty()'s sums (on the
    // lanes below, added up lane by lane: the same to round-off).
    CovarianceSum sum(Eigen::Vector3d(out->point[0], out->point[1], out->point[2]));
    Eigen::Vector3d cbar = Eigen::Vector3d::Zero();
    int count = 0;
    bool known = true;
    const int numInliers = static_cast<int>(out->inliers.size());
    const int numRays = rays.size();
    if (numRays == k && numStatus == k && numInliers == k) {
        // Every view has its ray (ray j is view j): without the per-view status and bound tests
        // (the batch loop's common case). Four views at a time, side by side (LiftedLanes): each
        // view's Jacobian (scalar, its lens model's), then the four views' terms of the sums in
        // SIMD packets.
        LiftedLanes lanes;
        int lane = 0;
        auto in = out->inliers.begin();
        for (int j = 0; j < k; ++j, ++in)
            if (*in) {
                cbar += rays.centers[j];
                ++count;
                lanes.set(lane, cameraOf(j), rays.centers[j], rays.bearings[j]);
                if (++lane == LiftedLanes::kLanes) {
                    known = lanes.add(lane, sum.point()) && known;
                    lane = 0;
                }
            }
        if (lane > 0) {
            lanes.pad(lane);
            known = lanes.add(lane, sum.point()) && known;
        }
        if (known) lanes.addTo(&sum, count);
    } else
        for (int v = 0, j = 0; v < k && j < numRays; ++v) {
            if (v < numStatus && out->viewStatus[v] != LIFT_OK) continue;  // no ray
            if (!(v < numInliers && !out->inliers[v])) {
                cbar += rays.centers[j];
                ++count;
                known = known && addLiftedRay(cameraOf(v), rays.centers[j], rays.bearings[j], &sum);
            }
            ++j;
        }
    return finishCovarianceOnly(sum, known, cbar, count, params, out);
}

/** The batch loop's (triangulate, triangulatePoints, triangulateObservations: one group of k views):
 * each view's noise through its camera's lift Jacobian (pixelSigma). cameraOf(v) and pixelOf(v) give
 * view v's Camera and pixel; `rays` are the lifted views' world rays in view order (the views whose
 * out->viewStatus is LIFT_OK). */
template <typename CameraOf, typename PixelOf>
void describeCameraUncertainty(int k, CameraOf cameraOf, PixelOf pixelOf, const Rays& rays,
                               const TriangulationParams& params, TriangulationResult* out) {
    if (!needsBearingNoise(*out, params)) return describeDirection(k, rays, out);  // no lift Jacobian
    const int numStatus = static_cast<int>(out->viewStatus.size());
    if (covarianceOnly(*out, params) && covarianceOnePass(k, cameraOf, rays, params, out)) return;
    thread_local std::vector<BearingNoise> noise;
    thread_local std::vector<int> rayOfView;
    noise.resize(rays.size());
    rayOfView.resize(k);
    int v = 0;
    for (int j = 0; v < k && j < rays.size(); ++v) {
        if (v < numStatus && out->viewStatus[v] != LIFT_OK) {
            rayOfView[v] = -1;
            continue;
        }
        rayOfView[v] = j;
        const Camera& cam = cameraOf(v);
        const Eigen::Vector3d w = rays.bearings[j] * (1.0 / std::sqrt(rays.bearings[j].squaredNorm()));
        const Eigen::Vector3d b = cameraBearing(cam, w);
        const Vec2d pixel = pixelOf(v);
        if (!liftedBearingNoise(cam, b, &pixel, params.pixelSigma, &noise[j]))
            noise[j].G.setConstant(std::numeric_limits<double>::quiet_NaN());
        ++j;
    }
    for (; v < k; ++v) rayOfView[v] = -1;  // views past the last ray
    describeUncertainty(rays, noise, rayOfView, params, out);
}

/** triangulateRays()'s: isotropic angular noise (angularSigma) on every ray. */
void describeRayUncertainty(const Rays& rays, const TriangulationParams& params, TriangulationResult* out);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
