// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_TYPES_HPP
#define OPENCV_FISHEYETRI_TYPES_HPP

#include <opencv2/core.hpp>

/** @file
 * @brief The library's vocabulary: the enums every other header uses (lift statuses, lens models,
 * methods, point statuses, inlier rules, uncertainty outputs). camera.hpp and triangulation.hpp
 * include it; the lens models and the solvers include only this.
 */

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief Per-point outcome of lifting a pixel to a bearing (or of projecting a point).
 *
 * Numerical outcomes, never exceptions: a batch keeps one entry per input point.
 */
enum LiftStatus {
    LIFT_OK = 0,               //!< lifted (or projected) exactly
    LIFT_OUTSIDE_MODEL = 1,    //!< outside the model's image or valid region (e.g. unified with xi > 1: a normalized radius > 1/sqrt(xi^2-1); a ray beyond maxRayAngle(); a ray or pixel beyond the distortion's fold)
    LIFT_NOT_CONVERGED = 2,    //!< iterative undistortion did not converge (e.g. the tangential terms fold the map on the way)
    LIFT_OUTSIDE_IMAGE = 3,    //!< outside [-0.5, width - 0.5] x [-0.5, height - 0.5] (pixel centres at integers) when the camera carries an image size
    LIFT_NOT_FINITE = 4,       //!< a non-finite coordinate (NaN or Inf)
    LIFT_NOT_OBSERVED = 5      //!< triangulatePoints: the view does not see the point (NaN pixel)
};

/** @brief The central lens models a Camera can carry. Parameters, in this order (camera frame:
 * x right, y down, z forward; pixel centres at integers):
 *
 * | model | params | reference | largest ray angle |
 * |---|---|---|---|
 * | MODEL_UNIFIED | fx fy cx cy xi k1 k2 p1 p2 | cv::omnidir @cite Mei2007 | arccos(-xi), arccos(-1/xi) for xi > 1, or the fold of the radial distortion |
 * | MODEL_UCM | fx fy cx cy alpha | Mei without distortion, alpha form (basalt) | arccos(-w(alpha)) |
 * | MODEL_EUCM | fx fy cx cy alpha beta | Khomutenko et al. 2016 | past 90 degrees for alpha > 0 |
 * | MODEL_DOUBLE_SPHERE | fx fy cx cy xi alpha | Usenko et al. 2018 | arccos(-w2) |
 * | MODEL_OPENCV_FISHEYE | fx fy cx cy k1 k2 k3 k4 | Kannala-Brandt, theta = atan2(r, z) | first stationary point of d(theta), up to pi |
 * | MODEL_FOV | fx fy cx cy omega | Devernay-Faugeras, atan2 form | pi |
 * | MODEL_PINHOLE | fx fy cx cy | | pi/2 |
 * | MODEL_SIMPLE_PINHOLE | f cx cy | COLMAP | pi/2 |
 * | MODEL_SIMPLE_RADIAL | f cx cy k | COLMAP | monotone range of the distortion |
 * | MODEL_RADIAL | f cx cy k1 k2 | COLMAP | monotone range of the distortion |
 * | MODEL_OPENCV | fx fy cx cy k1 k2 p1 p2 | cv::projectPoints | monotone range of the distortion |
 * | MODEL_FULL_OPENCV | fx fy cx cy k1 k2 p1 p2 k3 k4 k5 k6 | cv::projectPoints, rational | monotone range of the distortion |
 * | MODEL_EQUIRECTANGULAR | w h | COLMAP's, with pixel centres at integers | pi (the whole sphere) |
 */
enum CameraModel {
    MODEL_UNIFIED = 0,
    MODEL_UCM = 1,
    MODEL_EUCM = 2,
    MODEL_DOUBLE_SPHERE = 3,
    MODEL_OPENCV_FISHEYE = 4,
    MODEL_FOV = 5,
    MODEL_PINHOLE = 6,
    MODEL_SIMPLE_PINHOLE = 7,
    MODEL_SIMPLE_RADIAL = 8,
    MODEL_RADIAL = 9,
    MODEL_OPENCV = 10,
    MODEL_FULL_OPENCV = 11,
    MODEL_EQUIRECTANGULAR = 12
};

//! The largest number of parameters of a model (FULL_OPENCV).
constexpr int kMaxModelParams = 12;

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

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
