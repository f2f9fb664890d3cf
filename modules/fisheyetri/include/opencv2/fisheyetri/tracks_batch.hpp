// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_TRACKS_BATCH_HPP
#define OPENCV_FISHEYETRI_TRACKS_BATCH_HPP

#include <cstddef>
#include <cstdint>
#include <vector>

#include "opencv2/fisheyetri/observations_batch.hpp"

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief How triangulateTracks() picks one observation of an image seen twice or more in a track. */
enum RepeatedImageRule {
    /** The first observation (in row order) whose pixel lifts: one solve per point. */
    REPEATED_FIRST = 0,
    /** The observation of lowest angular error at the point's prior (the input model's point; the
     * first that lifts when there is no finite prior), then checked at the solved point X1: where a
     * repeated image's other observation fits better at X1 than the chosen one, the point is solved
     * again with every such swap (X2); where none does, the closest alternative is probed (one
     * Newton step from X1 on the swapped rays) and solved (X2) only when the probe scores below X1.
     * X2 is kept only when its MSAC score is lower (see triangulateTracks). */
    REPEATED_BEST = 1,
};

/** @brief The results of triangulateTracks(): an ObservationBatch over every input row, and which
 * rows each point's kept solve used. */
struct CV_EXPORTS TrackBatch {
    /** Per point (P) the record of the solve the point keeps. Per row (M, input order): for a row
     * of that solve its angular / reprojection error and inlier flag; the other rows keep the
     * defaults (NaN, not an inlier). viewStatus is every row's LiftStatus (a row that does not
     * lift is in no solve). */
    ObservationBatch batch;
    std::vector<uchar> solved;                    //!< (M) 1 when the row is in the point's kept solve
    int64_t repeatedDecided = 0;   //!< (point, camera) pairs with two or more lifting rows, checked at a finite X1
    int64_t repeatedChanged = 0;   //!< of those, the pairs whose kept row is not their first lifting one
    int64_t repeatedResolved = 0;  //!< points solved a second time (X2)
};

/** @brief Triangulates every point of an observation list in which a (point, camera) pair may
 * appear in several rows (an SfM track holding one image twice), one observation per camera.
 *
 * Rows as in triangulateObservations(). Per point: the rows of a camera seen once go into the
 * solve (a pixel that does not lift leaves it: the point is the solve of its lifting rows alone);
 * of a camera seen in several rows, the one `rule` picks (RepeatedImageRule). With REPEATED_BEST,
 * after the solve on the picked rows (X1), each repeated camera's lowest-angle row at X1 other
 * than the picked one replaces it when it fits better there; if none does, the one of least
 * margin is probed (one Newton step from X1 on sum_i (1 - cos theta_i) over the swapped rays
 * within tau, then their truncated score with sin^2 for theta^2) and swapped in when the probe
 * scores below X1; after any swap the point is solved again (X2) and X2 is kept when its MSAC score sum_i min(theta_i^2, tau^2) over its solved rows
 * (tau = maxAngularError; tau = 0: the plain sum of squares; infinite for a point that is not a
 * valid estimate: status OK or NOT_CERTIFIED, finite, two inliers) is strictly lower than X1's.
 * Each kept solve is triangulateObservations() on its rows, bit for bit.
 *
 * @param cameras V valid cameras.
 * @param count M rows. @param pointIndices, cameraIndices M values each (as triangulateObservations).
 * @param imagePoints 2M doubles, u0 v0 u1 v1 ...
 * @param priorPoints null, or 3 * numPriors doubles: point index i's prior at 3i .. 3i + 2 (a
 * point index >= numPriors, or a non-finite prior, has none).
 * @param numPriors the priors' count.
 * @param rule a RepeatedImageRule.
 * @param params settings. @param out the results. @param progress as triangulateObservations().
 * @return true when every point was triangulated (false: stopped by progress).
 */
CV_EXPORTS bool triangulateTracks(const std::vector<Camera>& cameras, size_t count, const int64_t* pointIndices,
                                  const int32_t* cameraIndices, const double* imagePoints, const double* priorPoints,
                                  size_t numPriors, int rule, const TriangulationParams& params, TrackBatch* out,
                                  const ObservationProgress& progress = ObservationProgress());

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
