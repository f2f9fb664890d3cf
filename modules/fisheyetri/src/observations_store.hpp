// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// How one group's result is laid out in an ObservationBatch (struct-of-arrays), shared by
// triangulateObservations and triangulateTracks.
#ifndef FISHEYETRI_SRC_OBSERVATIONS_STORE_HPP
#define FISHEYETRI_SRC_OBSERVATIONS_STORE_HPP

#include <cstddef>
#include <cstdint>

#include "opencv2/fisheyetri/observations_batch.hpp"

#include "batch_core.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Checks the M rows' indices at the boundary (a point index >= 0, a camera index in [0, V)), naming
 * the first bad row in a cv::Exception from `where`; returns the largest point index (-1 for no
 * rows) and, in *sorted (may be null), whether the point indices are non-decreasing. */
int64_t checkObservationRows(const char* where, size_t M, const int64_t* pid, const int32_t* cid, int V, bool* sorted);

/** Every array of *o at its default: P points, M rows. */
void resetObservationBatch(size_t P, size_t M, int method, ObservationBatch* o);

/** Group g's result `seen` into point slot p of *o and into the rows groups.row(g, j). */
void storeGroup(ObservationBatch* o, size_t p, const ObservationGroups& groups, int64_t g, const TriangulationResult& seen);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
