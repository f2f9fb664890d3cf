// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_OBSERVATIONS_BATCH_HPP
#define OPENCV_FISHEYETRI_OBSERVATIONS_BATCH_HPP

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "opencv2/fisheyetri/camera.hpp"
#include "opencv2/fisheyetri/triangulation.hpp"

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief The results of triangulateObservations(), struct-of-arrays.
 *
 * Per point: P entries, one per distinct point index, in ascending index order. Per
 * observation: M entries aligned with the input rows. Memory is O(M + P), independent of the
 * number of cameras; no per-point allocation.
 */
struct CV_EXPORTS ObservationBatch {
    int method = METHOD_AUTO;                 //!< the TriangulationMethod of every point
    // Per point (P).
    std::vector<int64_t> pointIndices;        //!< the distinct point indices, ascending
    /** The point record's arrays (CV_FISHEYETRI_POINT_FIELDS: points, status, cost, residual,
     * bound, residualLowerBound, gap, exact, certifiedBy, iterations, consensusProven; the fields
     * of TriangulationResult, with exact and consensusProven as 0 / 1), then the solver's
     * (CV_FISHEYETRI_SOLVER_FIELDS: solverStatus, solverIterations, solverPrimalObjective, ...,
     * the fields of SolverInfo), then the counts: numObservations (the point's observation count,
     * its track length) and numInliers (observations the estimate keeps:
     * TriangulationParams::maxAngularError, inlierRule; without outlier handling every
     * observation of a point that gets an estimate is kept, numInliers == numObservations; a
     * point without a solve, fewer than two observations or a pixel that does not lift, keeps
     * none). */
    CV_FISHEYETRI_POINT_FIELDS(CV_FISHEYETRI_DECLARE_ARRAY)
    CV_FISHEYETRI_SOLVER_FIELDS(CV_FISHEYETRI_DECLARE_ARRAY)
    CV_FISHEYETRI_COUNT_FIELDS(CV_FISHEYETRI_DECLARE_COUNT)
    /** Per observation (M), in input row order (CV_FISHEYETRI_VIEW_FIELDS): angularErrors
     * (radians; NaN where the point has no estimate), reprojectionErrors (pixels; NaN where the
     * point cannot be imaged), viewStatus (the LiftStatus of the observation's pixel), inliers
     * (1 when the observation is kept by the estimate, see numInliers). */
    CV_FISHEYETRI_VIEW_FIELDS(CV_FISHEYETRI_DECLARE_ROWS)
    /** With TriangulationParams::exportCertificates: per point (P) its exported certificate
     * (TriangulationResult::certificate; kind 0 where none); empty otherwise. Not a record field:
     * its size varies with the point's views. */
    std::vector<Certificate> certificates;

    size_t numPoints() const { return pointIndices.size(); }
    size_t numRows() const { return viewStatus.size(); }
};

/** @brief Called between chunks of points by triangulateObservations() on the calling thread;
 * returning false stops the call (see there). Arguments: points done, points in all. */
typedef std::function<bool(int64_t pointsDone, int64_t pointsTotal)> ObservationProgress;

/** @brief Triangulates every point of an observation list (the long format of SfM tracks).
 *
 * Row r is one observation: point pointIndices[r] seen by camera cameraIndices[r] at pixel
 * imagePoints[r], in any row order. The rows of a point are grouped (a stable counting sort
 * when the indices are dense, else a sort; none when they are already non-decreasing) and
 * each point is then exactly triangulatePoints() on the views that see it, in camera order (lift, then the
 * ray-level core @cite Chesi2014): the same result bit for bit. Points run on
 * setNumThreads() threads; results do not depend on the thread count.
 *
 * A point with fewer than two observations is STATUS_DEGENERATE with a NaN point; a pixel that
 * does not lift (outside the valid region or the image; NaN or Inf, LIFT_NOT_FINITE) makes its
 * point STATUS_OUTSIDE_VALID_REGION, with viewStatus naming the observation. Misuse throws
 * cv::Exception (StsBadArg) naming the row: a count or shape mismatch, a negative point index,
 * a camera index outside [0, V), the same (point, camera) pair in two rows, bad cameras or params.
 *
 * @param cameras V valid cameras.
 * @param pointIndices M point indices (>= 0, any order, any gaps).
 * @param cameraIndices M camera indices in [0, V).
 * @param imagePoints M pixels, (M, 2) or (M, 1, 2) CV_64F/CV_32F, or std::vector<Point2d>.
 * @param params settings.
 * @return P per-point and M per-observation results.
 */
CV_EXPORTS ObservationBatch triangulateObservations(const std::vector<Camera>& cameras,
                                                    const std::vector<int64_t>& pointIndices,
                                                    const std::vector<int>& cameraIndices, InputArray imagePoints,
                                                    const TriangulationParams& params = TriangulationParams());

/** @brief The same on caller-owned arrays (no copy of the input), into *out (its capacity is
 * reused), with an optional progress callback.
 *
 * @param cameras V valid cameras.
 * @param count M, the number of rows.
 * @param pointIndices, cameraIndices M values each. @param imagePoints 2M doubles, u0 v0 u1 v1 ...
 * @param params settings.
 * @param out the results, resized to P points and M rows (the capacity it has is reused).
 * @param progress when set, the points run in chunks of about 50 ms (from one point per thread) and progress is called
 * after each; when it returns false the call returns false at once, *out then holding the
 * results of the points done so far (the rest keep their defaults: NaN, STATUS_NOT_CONVERGED).
 * @return true when every point was triangulated.
 */
CV_EXPORTS bool triangulateObservations(const std::vector<Camera>& cameras, size_t count, const int64_t* pointIndices,
                                        const int32_t* cameraIndices, const double* imagePoints,
                                        const TriangulationParams& params, ObservationBatch* out,
                                        const ObservationProgress& progress = ObservationProgress());

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
