// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The point record: the one list of the fields every result of the library carries.
#ifndef OPENCV_FISHEYETRI_POINT_RECORD_HPP
#define OPENCV_FISHEYETRI_POINT_RECORD_HPP

#include <limits>
#include <vector>

/** @file
 * @brief The point record as X-macro lists (doc/layout.md, "The point record").
 *
 * Each list calls X once per field, in a fixed order. TriangulationResult, SolverInfo and
 * ObservationBatch declare their members from these lists; the library's copies between them
 * (the batch layouts, the outlier search), the Python attributes, numpy views and pickles, the
 * exported field table fisheyetri._core.RECORD_FIELDS and through it the CLI's CSV,
 * certificates.csv and the Dask frame's columns all walk them. A field added to a list appears on
 * every one of those surfaces; a field of any type with a default (double, int, bool, Vec2d,
 * Vec3d, Matx33d, ...) is one entry.
 *
 * X(Type, name, batchName, BatchType, init, doc):
 * - Type name = init: the member of TriangulationResult (of SolverInfo for the solver list);
 * - std::vector<BatchType> batchName: the per-point array of ObservationBatch (and the
 *   TriangulationBatch array in Python), filled with init where a point has no result;
 * - doc: what the field is (the Python docstrings).
 *
 * In flat tables (the CLI's CSV, certificates.csv, the Dask frame) a vector field becomes one
 * column per component (batchName_x, _y, _z; batchName_0, _1) and a square field, which is
 * symmetric, its upper triangle only: batchName_ij for i <= j (covariances_00, _01, _02, _11,
 * _12, _22). fisheyetri.record.symmetric_from_columns rebuilds the matrices.
 */

//! NaN, the default of the record's floating-point fields.
#define CV_FISHEYETRI_NAN std::numeric_limits<double>::quiet_NaN()

/** The scalar point fields (one value per point). */
#define CV_FISHEYETRI_POINT_FIELDS(X)                                                                                 \
    X(cv::Vec3d, point, points, cv::Vec3d, cv::Vec3d::all(CV_FISHEYETRI_NAN), "the world point; NaN when none is known")          \
    X(int, status, status, int, cv::fisheyetri::STATUS_NOT_CONVERGED, "a STATUS_* code")                                              \
    X(double, cost, cost, double, CV_FISHEYETRI_NAN, "g(x) = mean_i cos(theta_i) (maximized); NaN when no point")     \
    X(double, residual, residual, double, CV_FISHEYETRI_NAN, "f(x) = 1 - g(x), computed without cancellation")        \
    X(double, bound, bound, double, CV_FISHEYETRI_NAN,                                                                \
      "certified upper bound q* >= g* (METHOD_SDP, METHOD_AUTO); NaN without one")                                    \
    X(double, residualLowerBound, residualLowerBound, double, CV_FISHEYETRI_NAN,                                      \
      "certified lower bound 1 - q* on f; NaN without a bound")                                                       \
    X(double, gap, gap, double, CV_FISHEYETRI_NAN, "residual - residualLowerBound (>= 0 up to round-off); NaN without a bound") \
    X(bool, exact, exact, uchar, false, "the point is proven globally optimal")                                       \
    X(int, certifiedBy, certifiedBy, int, 0,                                                                          \
      "METHOD_AUTO's certifying step: 0 none, 1 Lagrangian certificate, 2 convexity region, 3 SDP")                   \
    X(int, iterations, iterations, int, 0, "solver iterations (0 for METHOD_ALGEBRAIC)")                              \
    X(bool, consensusProven, consensusProven, uchar, false,                                                           \
      "maxAngularError > 0: the inlier set is proven a maximum consensus (every larger set infeasible; "              \
      "INLIERS_AT_POINT_MSAC, the default, and INLIERS_AT_POINT: false when the rule dropped a view of the "          \
      "maximum consensus)")                                                                                          \
    X(cv::Matx33d, covariance, covariances, cv::Matx33d, cv::Matx33d::all(CV_FISHEYETRI_NAN),                        \
      "first-order covariance of the point (3 x 3, world frame, units squared) for pixelSigma (angularSigma for "     \
      "rays) through each inlier view's lift Jacobian; NaN where undefined (doc/uncertainty.md)")                     \
    X(cv::Vec2d, distanceInterval, distanceIntervals, cv::Vec2d, cv::Vec2d::all(CV_FISHEYETRI_NAN),                 \
      "(lo, hi) bounds on the distance from the inlier centres' centroid over the confidence region; hi = inf when " \
      "the data allow a point at infinity; NaN where not computed (TriangulationParams::uncertainty)")                \
    X(cv::Vec3d, direction, directions, cv::Vec3d, cv::Vec3d::all(CV_FISHEYETRI_NAN),                                \
      "unit vector (world frame) from the inlier centres' centroid towards the point; for STATUS_AT_INFINITY the "   \
      "direction of the point at infinity; NaN without a point")

/** The scalars of the SDP solver's report (SolverInfo; besides its statusName text). */
#define CV_FISHEYETRI_SOLVER_FIELDS(X)                                                                                \
    X(int, status, solverStatus, int, -1, "the SDP solver's status (cv::fisheyetri::sdp::Status); -1 = not run")      \
    X(int, iterations, solverIterations, int, 0, "the SDP solver's interior-point iterations")                        \
    X(double, primalObjective, solverPrimalObjective, double, 0.0, "the SDP's primal objective (scaled units)")       \
    X(double, dualObjective, solverDualObjective, double, 0.0, "the SDP's dual objective (scaled units)")             \
    X(double, primalResidual, solverPrimalResidual, double, 0.0, "the SDP's primal residual")                         \
    X(double, dualResidual, solverDualResidual, double, 0.0, "the SDP's dual residual")                               \
    X(double, gap, solverGap, double, 0.0, "the SDP's relative gap")                                                  \
    X(double, solveTime, solverSolveTime, double, 0.0, "the SDP's solve time, seconds")

/** The per-view (per-observation) fields: TriangulationResult holds std::vector<Type> over its n
 * views, ObservationBatch std::vector<BatchType> over the M input rows. X(Type, name, BatchType,
 * missing, doc): missing is the value of a view that does not see the point, or of a point
 * without an estimate. */
#define CV_FISHEYETRI_VIEW_FIELDS(X)                                                                                  \
    X(double, angularErrors, double, CV_FISHEYETRI_NAN,                                                               \
      "angle between each measured ray and the point, radians; NaN where the point has no estimate")                  \
    X(double, reprojectionErrors, double, CV_FISHEYETRI_NAN,                                                          \
      "pixels; NaN where the point cannot be imaged (always NaN from triangulateRays)")                               \
    X(int, viewStatus, int, cv::fisheyetri::LIFT_NOT_OBSERVED, "the LIFT_* status of each view's pixel (LIFT_OK for rays)")           \
    X(bool, inliers, uchar, false,                                                                                    \
      "the views the point is estimated from: with maxAngularError > 0 the views within maxAngularError at the "      \
      "point (inlierRule INLIERS_AT_POINT_MSAC, the default, or INLIERS_AT_POINT) or the maximum consensus "          \
      "(INLIERS_MAX_CONSENSUS), else every view; False where unseen")

/** The per-point counts over the views (ObservationBatch; counted from viewStatus and inliers). */
#define CV_FISHEYETRI_COUNT_FIELDS(X)                                                                                 \
    X(numObservations, "the point's observation count (its track length)")                                            \
    X(numInliers, "observations the estimate keeps (every observation of a solved point without outlier handling)")

/** Member declarations from the lists (TriangulationResult, SolverInfo, ObservationBatch). */
#define CV_FISHEYETRI_DECLARE_MEMBER(Type, name, batchName, BatchType, init, doc) Type name = init;
#define CV_FISHEYETRI_DECLARE_ARRAY(Type, name, batchName, BatchType, init, doc) std::vector<BatchType> batchName;
#define CV_FISHEYETRI_DECLARE_VIEWS(Type, name, BatchType, missing, doc) std::vector<Type> name;
#define CV_FISHEYETRI_DECLARE_ROWS(Type, name, BatchType, missing, doc) std::vector<BatchType> name;
#define CV_FISHEYETRI_DECLARE_COUNT(name, doc) std::vector<int> name;

#endif
