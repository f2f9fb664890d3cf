// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The per-point core below the outlier search: one point from every one of its world-frame rays
// (problem, method, classification, the record's fields), and the record helpers both levels use.
#ifndef FISHEYETRI_SRC_POINT_CORE_HPP
#define FISHEYETRI_SRC_POINT_CORE_HPP

#include "opencv2/fisheyetri/result.hpp"

#include "params.hpp"
#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Resets every field of *r to its default, keeping the capacity of its per-view vectors. */
void resetResult(TriangulationResult* r);

/** Copies the record's scalars (method, CV_FISHEYETRI_POINT_FIELDS, the solver's report) and the
 * exported certificate from `from` to *to; the per-view vectors are left as they are. */
inline void copyPointFields(const TriangulationResult& from, TriangulationResult* to) {
    to->method = from.method;
#define FT_COPY(Type, name, batchName, BatchType, init, doc) to->name = from.name;
    CV_FISHEYETRI_POINT_FIELDS(FT_COPY)
#undef FT_COPY
    to->solver = from.solver;
    if (from.certificate.kind != 0 || to->certificate.kind != 0) to->certificate = from.certificate;  // exportCertificates
}

/** Outlier handling with views that did not lift: solvePoint() ran on the lifted views' rays
 * only (in view order); spreads its per-ray inliers and angularErrors over the k = viewStatus.size()
 * views: a view whose status is not LIFT_OK is an outlier (inliers false) with a NaN angular
 * error (it has no ray), its status saying why. angularErrors stays empty when it was (no point). */
void spreadOverLiftedViews(const std::vector<int>& viewStatus, TriangulationResult* out);

/** Triangulates the point of n >= 2 world-frame rays (centres, non-zero bearings: they are
 * normalized) from every ray, with settings already checked, `options` being solverOptionsOf(params). Writes
 * every field of *out except viewStatus and reprojectionErrors, which it leaves empty (the
 * callers with cameras fill them). Allocates only when a per-view vector of *out, or the
 * thread's problem buffer, has to grow. Throws cv::Exception (StsInternal) naming `where` if a
 * solver fails on an internal error (never for a numerical outcome). */
void solveAllViews(const Rays& worldRays, const TriangulationParams& params, const SolverOptions& options,
                   const char* where, TriangulationResult* out);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
