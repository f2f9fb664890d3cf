// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_TRIANGULATION_HPP
#define OPENCV_FISHEYETRI_TRIANGULATION_HPP

#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "opencv2/fisheyetri/camera.hpp"
#include "opencv2/fisheyetri/point_record.hpp"
#include "opencv2/fisheyetri/certificate.hpp"

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief How triangulate() estimates the point. */
enum TriangulationMethod {
    /** Linear least squares on world-frame bearings, the papers' "algebraic" baseline:
     * \f$\min_x \sum_i \|(I - w_i w_i^T)(x - c_i)\|^2\f$ (equivalently the cross-product DLT). */
    METHOD_ALGEBRAIC = 0,
    /** Constrained local maximization of the mean cosine g (NLopt SLSQP, analytic gradients),
     * started at the algebraic estimate. The cross-check of every other method. */
    METHOD_LOCAL = 1,
    /** The SOS/LMI relaxation of @cite Chesi2014 with the exactness test of its Theorem 2. */
    METHOD_SDP = 2,
    /** Certified optimum at close to the algebraic method's speed: algebraic estimate -> a
     * safeguarded Newton / Gauss-Newton local solve (NLopt as the fallback on the constraint
     * boundary) -> certificate 1 (Lagrangian dual of the bearing formulation; with a second,
     * baseline-weighted choice of its multipliers for nearly collinear centres, as from a camera
     * moving forward) -> certificate 2 (convexity region) -> METHOD_SDP re-centred at the local
     * point, dense up to 8 views and within a work budget of about 5 ms of CPU -> otherwise
     * STATUS_NOT_CERTIFIED at the local optimum (METHOD_SDP keeps the full relaxations).
     * TriangulationResult::certifiedBy says which step proved the point optimal. */
    METHOD_AUTO = 3
};

/** @brief Per-point outcome of a triangulation (a numerical outcome, never an exception). */
enum TriangulationStatus {
    STATUS_OK = 0,                    //!< the point was estimated (and certified where the method certifies)
    STATUS_DEGENERATE = 1,            //!< parallel rays, zero baseline, or (METHOD_AUTO) an optimum on a camera centre: depth not determined
    /** No point in front of every camera fits: the best point is on the cheirality boundary
     * (some view sees it at 90 degrees or beyond), or the rays meet only behind a camera and
     * their limit at infinity is behind one too. Points that are only far are STATUS_AT_INFINITY. */
    STATUS_BEHIND_CAMERA = 2,
    STATUS_OUTSIDE_VALID_REGION = 3,  //!< a pixel lies outside its camera's valid region (see viewStatus)
    STATUS_NOT_CERTIFIED = 4,         //!< a certifying method could not prove global optimality
    STATUS_NOT_CONVERGED = 5,         //!< the local solver failed; the point is the best one known
    /** The largest angle between two inlier rays, seen from the point, is below
     * TriangulationParams::minTriangulationAngle; the point is still returned. */
    STATUS_LOW_PARALLAX = 6,
    /** Outlier handling (TriangulationParams::maxAngularError > 0): fewer than two views agree
     * within the threshold; no point. */
    STATUS_NO_CONSENSUS = 7,
    /** The rays diverge in front of the cameras: the criterion's best value is reached at infinity.
     * The test (one rule for every method): the solver's best point lies beyond 0.99 of the
     * finite-distance bound (TriangulationParams::maxDistanceRel), every view sees it strictly in
     * front (the smallest cosine w_i.u_i(x) is above 1e-9, i.e. every angular error is below 90
     * degrees), and the rays' algebraic (least-squares)
     * meeting point is behind a camera (they do not meet in front at any finite distance). The
     * point is the one at the far bound, as before; TriangulationResult::direction gives the
     * direction (for METHOD_AUTO the mean bearing of the views, where the criterion's limit
     * 1 - |mean_i w_i| is reached) and distanceInterval is (lo, inf). Earlier releases reported these points
     * as STATUS_BEHIND_CAMERA. */
    STATUS_AT_INFINITY = 8
};

/** @brief Which views count as inliers with outlier handling on
 * (TriangulationParams::maxAngularError = tau > 0). The default is INLIERS_AT_POINT_MSAC (the
 * better point: fewer outliers pulling it, on held-out tracks also more true inlier sets than
 * COLMAP's LO-RANSAC); INLIERS_MAX_CONSENSUS is the proof-first rule (the largest feasible set,
 * proven maximal). doc/inlier_rules.md compares them. */
enum InlierRule {
    /** The proof-first rule: the maximum consensus S, the largest set of views for which some
     * point has every angular error theta_i <= tau, with its maximality proven (consensusProven)
     * up to TriangulationParams::consensusMaxProofViews views. An outlier whose cone still meets
     * the inliers' cones within tau belongs to S, and the optimum on S is pulled by it. Every
     * other rule starts from S. */
    INLIERS_MAX_CONSENSUS = 0,
    /** The views within tau at the returned point, as COLMAP tests them: start from the maximum
     * consensus S and its certified point x; the set becomes {i : theta_i(x) <= tau} over every
     * lifted view and the point is re-solved on it (the same method), until the set is stable
     * (at most 8 solves; on a cycle, the set of the cycle with more views, then the lower
     * residual, then the one met first; at the cap, the last set). The iteration also stops at
     * the current set (the first time: S) when the views within tau are fewer than two, or when
     * the solve on the new set gives no point. A view that does not lift stays an outlier.
     * When the iteration ends on a stable set, the result is a fixed point: every inlier has
     * theta_i <= tau at the returned point and every other lifted view theta_i > tau; the set is
     * then feasible, but it may be smaller than a maximum consensus (consensusProven is false
     * unless it has |S| views). */
    INLIERS_AT_POINT = 1,
    /** INLIERS_AT_POINT, then the same iteration restarted from its result R minus each view of R
     * in turn (when R has three or more views and its inliers' part of the score below,
     * sum_{i in R} min(theta_i^2, tau^2), exceeds tau^2: otherwise no fixed point with fewer
     * views can score lower, but one with more views can: so they also run when R has fewer
     * views than S, from S minus each view of S when R has only two); the restarts run without
     * METHOD_AUTO's SDP step (METHOD_SDP restarts with METHOD_AUTO's fast path, which bounds the
     * cost per point), and the best of
     * them is re-solved and iterated with the full method; among R and the restarts that end on a fixed
     * point, the one with the lowest truncated quadratic (MSAC) score
     * sum_i min(theta_i^2, tau^2) over every lifted view at its point (ties: the earlier, R
     * first). It leaves a "wide" fixed point, where an outlier pulls the optimum until every
     * view is within tau, for the fixed point of the true inliers, whose score is lower. Costs
     * up to |R| more iterations per point. consensusProven as for INLIERS_AT_POINT. The default
     * of TriangulationParams::inlierRule. */
    INLIERS_AT_POINT_MSAC = 2
};

/** @brief Which uncertainty fields of TriangulationResult a call computes (bit flags). */
enum UncertaintyOutput {
    UNCERTAINTY_NONE = 0,        //!< none: covariance, distanceInterval stay NaN (direction is always set)
    UNCERTAINTY_COVARIANCE = 1,  //!< TriangulationResult::covariance
    UNCERTAINTY_INTERVAL = 2,    //!< TriangulationResult::distanceInterval for every point
    UNCERTAINTY_ALL = 3,         //!< both, for every point
    /** distanceInterval only where the covariance is a poor description: STATUS_AT_INFINITY
     * points, and points whose first-order relative distance error sqrt(d^T C d) / ||x - cbar||
     * (d the unit direction, cbar the inlier centres' centroid) exceeds 5% (with
     * UNCERTAINTY_COVARIANCE; alone: AT_INFINITY points only). */
    UNCERTAINTY_FAR_INTERVAL = 4
};

/** @brief Name of a TriangulationStatus ("OK", "DEGENERATE", ...). */
CV_EXPORTS const char* statusToString(int status);
/** @brief Name of a TriangulationMethod ("ALGEBRAIC", "LOCAL", "SDP", "AUTO"). */
CV_EXPORTS const char* methodToString(int method);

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
    /** Which uncertainty fields to compute, UncertaintyOutput bit flags, in [0, 7]. Default 5
     * (UNCERTAINTY_COVARIANCE | UNCERTAINTY_FAR_INTERVAL): the covariance costs about 1 us per point
     * at 4 views, the interval about 5-20 us (bench/bench_uncertainty cost, doc/uncertainty.md),
     * so by default the interval is computed only for far points, where the first-order
     * ellipsoid misleads; UNCERTAINTY_ALL gives it for every point. */
    int uncertainty = UNCERTAINTY_COVARIANCE | UNCERTAINTY_FAR_INTERVAL;
    /** Fill TriangulationResult::certificate with what a verifier needs to re-check the proof of a
     * point certified by certificate 1 (certifiedBy 1; n centres, bearings and an n x n multiplier
     * matrix per point, so off by default; certificate.hpp). Default false. */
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
     * certificate 1 (kind 1, world frame; verifyCertificate() re-checks it); kind 0 otherwise. */
    Certificate certificate;
};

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
