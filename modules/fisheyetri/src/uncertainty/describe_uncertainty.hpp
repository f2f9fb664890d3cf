// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The result's uncertainty fields: covariance, distanceInterval, direction (issue 27).
#ifndef FISHEYETRI_SRC_UNCERTAINTY_DESCRIBE_UNCERTAINTY_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_DESCRIBE_UNCERTAINTY_HPP

#include <vector>

#include "opencv2/fisheyetri/triangulation.hpp"

#include "../rays.hpp"
#include "bearing_noise.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Fills out->covariance, distanceInterval and direction from the inlier rays of the result
 * (out->status, point and inliers final). rays and noise are the rays the point was solved from
 * (the lifted views, in view order); rayOfView maps each of out->inliers' views to its ray (-1:
 * no ray). Leaves the fields NaN where they are undefined (the header of TriangulationResult). */
void describeUncertainty(const Rays& rays, const std::vector<BearingNoise>& noise, const std::vector<int>& rayOfView,
                         const TriangulationParams& params, TriangulationResult* out);

/** triangulate()'s: each view's noise through its camera's lift Jacobian (pixelSigma); `rays`
 * are the lifted views' world rays in view order, pixels every view's pixel, viewStatus the
 * result's. */
void describeCameraUncertainty(const std::vector<Camera>& cameras, const std::vector<Vec2d>& pixels, const Rays& rays,
                               const TriangulationParams& params, TriangulationResult* out);

/** triangulateRays()'s: isotropic angular noise (angularSigma) on every ray. */
void describeRayUncertainty(const Rays& rays, const TriangulationParams& params, TriangulationResult* out);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
