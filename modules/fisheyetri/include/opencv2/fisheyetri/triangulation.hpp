// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_TRIANGULATION_HPP
#define OPENCV_FISHEYETRI_TRIANGULATION_HPP

#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "opencv2/fisheyetri/camera.hpp"
#include "opencv2/fisheyetri/result.hpp"
#include "opencv2/fisheyetri/types.hpp"

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief Triangulates one scene point from its images in n >= 2 generalized cameras.
 *
 * Each pixel is lifted to a unit bearing b_i (camera frame) and rotated to the world frame,
 * w_i = R_i^T b_i. The estimate maximizes the mean cosine @cite Chesi2013 @cite Chesi2014
 * \f[ g(x) = \frac{1}{n}\sum_i w_i^T \frac{x - c_i}{\|x - c_i\|} \f]
 * subject to cheirality \f$ w_i^T (x - c_i) \ge 0 \f$ (the point on the observed ray's side of
 * every centre; unlike the papers' \f$ e_3^T O_i^T (x - c_i) \ge 0 \f$ it holds for any field of
 * view, also beyond 180 degrees), \f$ \|x - c_i\| \ge \varepsilon \f$ and a finite-distance bound.
 *
 * @param cameras n >= 2 valid cameras.
 * @param imagePoints n pixels, (n, 2) or (n, 1, 2) CV_64F/CV_32F, or std::vector<Point2d>; finite.
 * @param params settings.
 * @return the result; its status says what happened. Throws cv::Exception (StsBadArg) on misuse:
 * fewer than two views, a count mismatch, wrong shapes, non-finite pixels, invalid cameras or params.
 */
CV_EXPORTS TriangulationResult triangulate(const std::vector<Camera>& cameras, InputArray imagePoints,
                                           const TriangulationParams& params = TriangulationParams());

/** @brief Triangulates one scene point from n >= 2 world-frame rays: the ray-level core of
 * triangulate(), for callers who lift pixels with their own camera model.
 *
 * Ray i starts at the centre c_i and has the direction w_i (unit or not; it is normalized). The
 * estimate, the constraints, the certificates and the statuses are those of triangulate();
 * triangulate(cameras, pixels) is "lift every pixel, then triangulateRays" and gives the same
 * result bit for bit.
 *
 * @param centers (n, 3) (or (n, 1, 3), or a 3-channel vector) CV_64F/CV_32F: the centres c_i,
 * world frame; finite.
 * @param bearings (n, 3) likewise: the directions w_i, world frame; finite and non-zero.
 * @param params settings.
 * @return the result. viewStatus is LIFT_OK for every ray and reprojectionErrors are NaN (there
 * are no cameras). Throws cv::Exception (StsBadArg) on misuse: fewer than two rays, a count
 * mismatch, wrong shapes, non-finite or zero vectors, invalid params.
 */
CV_EXPORTS TriangulationResult triangulateRays(InputArray centers, InputArray bearings,
                                               const TriangulationParams& params = TriangulationParams());

/** @brief Threads used by triangulatePoints (cv::parallel_for_ over tracks, at most this many
 * stripes in flight per thread). Default 1. numThreads < 1 means one per CPU. Results do not
 * depend on it: every track is computed independently. */
CV_EXPORTS void setNumThreads(int numThreads);
/** @brief The value set by setNumThreads (default 1). */
CV_EXPORTS int getNumThreads();

/** @brief Triangulates many tracks: a loop over triangulate() that never throws per track.
 *
 * @param cameras V valid cameras.
 * @param imagePoints (P, V, 2) as a CV_64F Mat of P rows and V*2 columns (u0, v0, u1, v1, ...),
 * or P x V CV_64FC2; NaN marks a view that does not see the point.
 * @param params settings.
 * @return P results in input order, per-view arrays over all V cameras (NaN errors and
 * LIFT_NOT_OBSERVED where a view does not see the point); a track seen in fewer than two views
 * has status STATUS_DEGENERATE and NaN point.
 */
CV_EXPORTS std::vector<TriangulationResult> triangulatePoints(const std::vector<Camera>& cameras,
                                                              InputArray imagePoints,
                                                              const TriangulationParams& params = TriangulationParams());

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
