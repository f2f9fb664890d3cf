// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_RESULT_HPP
#define OPENCV_FISHEYETRI_RESULT_HPP

#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "opencv2/fisheyetri/certificate.hpp"
#include "opencv2/fisheyetri/point_record.hpp"
#include "opencv2/fisheyetri/types.hpp"

/** @file
 * @brief The settings and the record of one point: TriangulationParams, SolverInfo and
 * TriangulationResult (its fields are the lists of point_record.hpp). triangulation.hpp includes
 * it; the library's per-point code includes only this.
 */

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief Settings of triangulate(). Every field documents its range and default; the settings
 * table (params_table.hpp, triangulationParamFields()) holds them, check() reads it, and a test
 * checks that these comments state the table's ranges and defaults (doc/settings.md lists them). */
struct CV_EXPORTS TriangulationParams {
    /** Method, a TriangulationMethod. Default METHOD_AUTO (certified at close to LOCAL's speed). */
    int method = METHOD_AUTO;
    /** The papers' eps: the point keeps a distance >= minDistanceRel * scale from every centre,
     * scale being the largest distance of a centre from the centres' mean. METHOD_AUTO reports a
     * local optimum within 10 * minDistanceRel * scale of a centre as STATUS_DEGENERATE.
     * In [1e-12, 1e-2]. Default 1e-6. */
    double minDistanceRel = 1e-6;
    /** The papers' rho: the point stays within maxDistanceRel * scale of the centres' mean
     * (the papers bound ||x||; we bound the distance from the rig, which is origin-free).
     * A local optimum on this sphere is reported as STATUS_DEGENERATE. In [10, 1e12]. Default 1e6. */
    double maxDistanceRel = 1e6;
    /** Rays whose normal matrix sum_i (I - w_i w_i^T) has lambda_min / lambda_max below this are
     * reported as STATUS_DEGENERATE (parallel rays). In [0, 1). Default 1e-12. */
    double degenerateTol = 1e-12;
    /** Local solver: relative tolerance on x (normalized frame), in (0, 1e-2]. Default 1e-13. */
    double localXtolRel = 1e-13;
    /** Local solver: iteration (evaluation) cap, in [10, 100000]. Default 500. */
    int localMaxIterations = 500;
    /** METHOD_SDP: use the correlatively sparse relaxation (cliques {x, y_i}) instead of the
     * dense one. The sparse one is used anyway from 10 views on, where the dense relaxation
     * would exceed the per-point SDP work budget (about 0.5 s of CPU; a point whose budget runs
     * out is STATUS_NOT_CERTIFIED); beyond 64 views METHOD_SDP does not run the relaxation and
     * reports STATUS_NOT_CERTIFIED.
     * Default false. */
    bool sdpSparse = false;
    /** METHOD_SDP, Theorem 2 test on the residual f = 1 - g: certified ("exact") when the point
     * is feasible and f - f_lower <= max(certRelTol * f, certAbsTol). In [0, 1). Default 1e-5: the
     * relaxation is solved to ~1e-8 of f, and the bound carries a safeguard for the solver's
     * residual (see doc), so 1e-5 leaves a margin above the solver's accuracy. */
    double certRelTol = 1e-5;
    /** See certRelTol. In [0, 1). Default 1e-14. */
    double certAbsTol = 1e-14;
    /** METHOD_SDP: interior-point iteration cap per relaxation, in [1, 500]. Default 100. */
    int sdpMaxIterations = 100;
    /** METHOD_SDP: the solver's relative gap / infeasibility tolerance, in [1e-12, 1e-3]. The
     * relaxation is scaled so that its optimum is ~1 (f / f(x0)), so 1e-8 means f_lower to ~1e-8 f.
     * A looser tolerance still gives a valid bound (it is safeguarded against the solver's
     * residuals), only a weaker one. Default 1e-8. */
    double sdpTolerance = 1e-8;
    /** Outlier views: the angular threshold tau (radians). 0 (the default) turns outlier handling
     * off. When positive, the search starts from a maximum consensus S, the largest set of views
     * for which some point has every angular error theta_i <= tau, i in S (ties: the lower
     * residual among the sets found), and inlierRule decides the inlier set from it (by default
     * INLIERS_AT_POINT_MSAC; INLIERS_MAX_CONSENSUS returns S itself); the point is the method's
     * optimum of the criterion on the inlier set (`exact`, `cost`, `residual` and the bound refer
     * to it); TriangulationResult::inliers marks the set and consensusProven says whether it is
     * proven a maximum consensus. A view whose pixel does not lift
     * (outside the lens model's valid region or image, NaN) is an outlier: the point comes from
     * the others (its viewStatus says why, its angular error is NaN); with outlier handling off
     * such a view makes the point STATUS_OUTSIDE_VALID_REGION. In [0, pi/2). Default 0. */
    double maxAngularError = 0.0;
    /** When the largest angle between two inlier rays, seen from the point, is below this
     * (radians), an otherwise OK point is STATUS_LOW_PARALLAX (COLMAP's min_tri_angle). Applies
     * with outlier handling on or off (then every view is an inlier). In [0, pi). Default 0. */
    double minTriangulationAngle = 0.0;
    /** Outlier handling: the maximality of S is proven (every set of |S| + 1 views certified
     * infeasible by a second-order-cone feasibility problem, solved by a dedicated four-variable
     * barrier method with the SDP as fallback) for tracks of up to this many views; above,
     * consensusProven is false. In [0, 64]. Default 16: the proof's mean / worst cost per track is
     * about 1 / 10 ms at n = 16 with 8-12 outlier views, 3.6 ms mean at n = 20
     * (bench/bench_consensus_proof). */
    int consensusMaxProofViews = 16;
    /** Outlier handling: which views are the inliers, an InlierRule. INLIERS_AT_POINT_MSAC (the
     * default: the fixed point of lowest truncated quadratic score among INLIERS_AT_POINT's
     * result and the restarts from it minus each view), INLIERS_AT_POINT (the views within
     * maxAngularError of the returned point, iterated from the maximum consensus: fewer outliers
     * pulling the point, at the price of a set that is no longer always a maximum consensus) or
     * INLIERS_MAX_CONSENSUS (the proof-first rule: the maximum consensus S itself, proven
     * maximal; an outlier whose cone meets the inliers' within tau is kept and pulls the point).
     * No effect with maxAngularError = 0. Default INLIERS_AT_POINT_MSAC (it used to be
     * INLIERS_MAX_CONSENSUS: set that to keep the former results). */
    int inlierRule = INLIERS_AT_POINT_MSAC;
    /** Uncertainty (TriangulationResult::covariance, distanceInterval): the standard deviation
     * of each pixel coordinate (pixels), independent and isotropic, carried through each view's
     * lift Jacobian. Finite, in (0, 10000]. Default 1.0. */
    double pixelSigma = 1.0;
    /** The same for triangulateRays (no camera): the standard deviation (radians) of each
     * bearing's angle along each of the two directions of its tangent plane. Finite, in
     * (0, 0.5]. Default 1e-3. */
    double angularSigma = 1e-3;
    /** The level of the confidence region TriangulationResult::distanceInterval bounds, in
     * [0.5, 0.999999]. Default 0.95. */
    double confidence = 0.95;
    /** Which uncertainty fields to compute, UncertaintyOutput bit flags, in [0, 7]. Default 4
     * (UNCERTAINTY_FAR_INTERVAL alone: the distance interval of STATUS_AT_INFINITY points, whose
     * lift Jacobians are then taken; no other point pays for it). The covariance is asked for
     * with UNCERTAINTY_COVARIANCE (5 = covariance and the far points' intervals): it costs
     * about 0.7 us per point at 4 views (+55% on METHOD_AUTO, bench_auto n = 4; 2-4% on 10-40
     * view tracks), the interval about 5-20 us (bench/bench_uncertainty cost,
     * doc/uncertainty.md); UNCERTAINTY_ALL gives both for every point. */
    int uncertainty = UNCERTAINTY_FAR_INTERVAL;
    /** Fill TriangulationResult::certificate (and ObservationBatch::certificates) with what a
     * verifier needs to re-check the proof of a point certified by certificate 1 or by the
     * convexity region (certifiedBy 1 or 2; n centres, bearings and an n x n multiplier matrix
     * per point, so off by default; certificate.hpp, doc/certificates.md). Default false. */
    bool exportCertificates = false;

    /** @brief Checks every field; throws cv::Exception (StsBadArg) naming the first invalid one
     * and its valid range, prefixed by `where` (the calling function's name). Every public entry
     * point calls it, so a misuse never reaches a solver. */
    void check(const char* where = "TriangulationParams") const;
};

/** @brief What the embedded SDP solver reported (METHOD_SDP, METHOD_AUTO's SDP step); status -1
 * when it did not run. The scalars are the list CV_FISHEYETRI_SOLVER_FIELDS (point_record.hpp):
 * status (cv::fisheyetri::sdp::Status as int), iterations, primalObjective, dualObjective (scaled
 * units of the relaxation), primalResidual, dualResidual, gap, solveTime (seconds). */
struct CV_EXPORTS SolverInfo {
    std::string statusName = "NOT_RUN";  //!< the name of status
    CV_FISHEYETRI_SOLVER_FIELDS(CV_FISHEYETRI_DECLARE_MEMBER)
};

/** @brief Everything triangulate() knows about one point: the point record (point_record.hpp).
 *
 * method, then the scalar fields of CV_FISHEYETRI_POINT_FIELDS with their defaults:
 * - point (NaN), status (STATUS_NOT_CONVERGED, a TriangulationStatus);
 * - cost: the papers' g(x) = mean_i cos(theta_i) (maximized), NaN when no point is known;
 *   residual: f(x) = 1 - g(x) = mean_i ||u_i(x) - b_i||^2 / 2, computed without cancellation;
 * - bound: certified upper bound q* >= g* (METHOD_SDP, METHOD_AUTO), residualLowerBound = 1 - q*,
 *   gap = residual - residualLowerBound (>= 0 up to round-off); NaN when the method gives none;
 * - exact: proven globally optimal; certifiedBy (METHOD_AUTO): the step that proved it, 0 none,
 *   1 Lagrangian certificate, 2 convexity region, 3 SDP relaxation; 0 for the other methods;
 * - iterations: solver iterations (0 for ALGEBRAIC);
 * - consensusProven: with outlier handling, the inlier set is proven a maximum consensus (every
 *   larger set of views is certified to have no point within maxAngularError of all its rays).
 *   False otherwise. With INLIERS_AT_POINT and INLIERS_AT_POINT_MSAC (the default): true when the
 *   proof held for the maximum consensus S and the returned set is S itself, or has |S| views and
 *   is feasible (the returned point has every one of them within maxAngularError); false when the
 *   rule dropped views of S;
 * - covariance (3 x 3, world frame), distanceInterval (lo, hi) and direction (unit, world frame):
 *   how well the point is known (TriangulationParams::pixelSigma, angularSigma, confidence,
 *   uncertainty; doc/uncertainty.md); NaN where undefined;
 *
 * then the per-view arrays of CV_FISHEYETRI_VIEW_FIELDS, each of n entries: angularErrors
 * (theta_i, radians), reprojectionErrors (pixels; NaN where the point cannot be imaged),
 * viewStatus (the LiftStatus of each view's pixel), inliers (the views the point is estimated
 * from: with outlier handling on, TriangulationParams::maxAngularError > 0, the set
 * TriangulationParams::inlierRule chose; every view otherwise; false for unseen views); and
 * solver, the SDP solver's report. */
struct CV_EXPORTS TriangulationResult {
    int method = METHOD_AUTO;  //!< the TriangulationMethod that produced the point
    CV_FISHEYETRI_POINT_FIELDS(CV_FISHEYETRI_DECLARE_MEMBER)
    CV_FISHEYETRI_VIEW_FIELDS(CV_FISHEYETRI_DECLARE_VIEWS)
    SolverInfo solver;  //!< the SDP solver's report (METHOD_SDP)
    /** With TriangulationParams::exportCertificates: the proof of a point certified by
     * certificate 1 (kind 1, or CERTIFICATE_WEIGHTED with the baseline-weighted multipliers), the
     * convexity region (kind 2) or the inverse-depth certificate (CERTIFICATE_INVERSE_DEPTH), world
     * frame (with outlier handling, of the inlier views); verifyCertificate() re-checks it. Kind 0
     * otherwise (not certified, or the SDP step). */
    Certificate certificate;
};

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
