// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The per-point problem every solver takes, the estimate every solver returns, and classify().
#ifndef FISHEYETRI_SRC_PROBLEM_HPP
#define FISHEYETRI_SRC_PROBLEM_HPP

#include <limits>

#include <Eigen/Core>

#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** A point whose smallest cosine min_i w_i.u_i(x) is at most this lies on the cheirality
 * boundary (an angular error of 90 degrees, up to round-off). */
constexpr double kCheiralityBoundary = 1e-9;
/** A point beyond this fraction of rho is on the finite-distance bound: at infinity. */
constexpr double kInfinityFraction = 0.99;
/** A point within this many times eps of a camera centre is on the eps constraint (the optimum
 * collapsed onto a centre, where depth is not observable). */
constexpr double kAtCentreFactor = 10.0;

/** One scene point's triangulation problem (Chesi 2013 eq. 11, 2014 eq. 9) in the normalized
 * frame: minimize f(x) = 1 - g(x) over x subject to cheirality w_i.(x - c_i) >= 0,
 * ||x - c_i|| >= eps and ||x|| <= rho. The rays are normalized (rig inside the unit ball around
 * the origin); world points are origin + scale * x. */
struct PointProblem {
    Rays rays;                    //!< normalized centres c_i and unit world-frame bearings w_i
    Normalization normalization;  //!< the similarity x_world = origin + scale * x
    double minDistance = 1e-6;    //!< eps (normalized frame)
    double maxDistance = 1e6;     //!< rho: ||x|| <= rho (normalized frame)

    int size() const { return rays.size(); }
    /** Every constraint holds at x (and x is finite). */
    bool isFeasible(const Eigen::Vector3d& x) const;
    /** x is within kAtCentreFactor * eps of some centre. */
    bool atCentre(const Eigen::Vector3d& x) const;
    /** x is beyond kInfinityFraction * rho. */
    bool atInfinity(const Eigen::Vector3d& x) const;
    /** x is against a constraint: cheirality (min cos <= kCheiralityBoundary), rho or a centre.
     * No certificate is attempted there. */
    bool onBoundary(const Eigen::Vector3d& x) const;
    /** The world point of x. */
    Eigen::Vector3d toWorld(const Eigen::Vector3d& x) const { return normalization.origin + normalization.scale * x; }
};

/** Fills *problem from world-frame rays (centres and non-zero bearings): the normalization of the
 * centres, the bearings made unit, and eps = minDistanceRel, rho = maxDistanceRel in the
 * normalized frame.
 * Returns false when the baseline is zero (every centre at the same place: depth not observable);
 * *problem is then unusable. Allocates only when problem->rays has to grow. */
bool makeProblem(const Rays& worldRays, double minDistanceRel, double maxDistanceRel, PointProblem* problem);

/** What every solver returns (normalized frame). */
struct Estimate {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    double residual = std::numeric_limits<double>::infinity();  //!< f at point
    /** A valid lower bound on f over the whole feasible set (-inf when the solver gives none). */
    double residualLowerBound = -std::numeric_limits<double>::infinity();
    bool exact = false;       //!< point proven globally optimal (bound within the solver's tolerance)
    bool feasible = false;    //!< every constraint holds at point
    bool converged = false;   //!< the solver met its stopping test
    int iterations = 0;       //!< the solver's iterations (evaluations for NLopt)
};

/** The estimate at x: residual, feasibility; converged true (a closed-form point). */
Estimate estimateAt(const PointProblem& problem, const Eigen::Vector3d& x);

/** The point at infinity of the criterion: sup over directions d of mean_i w_i.d is |mean_i w_i|,
 * at d along the mean bearing, so f tends to 1 - |mean_i w_i| there. Returns the estimate at
 * x = kFarFraction * rho * d (at infinity for classify()), with its feasibility; an infeasible
 * estimate (residual +inf) when the mean bearing is zero. */
Estimate farEstimateAlongTheMeanBearing(const PointProblem& problem);
constexpr double kFarFraction = 0.995;

/** The TriangulationStatus of an estimate, one rule for every method:
 *  - at infinity (beyond kInfinityFraction * rho): when the algebraic point x0 is behind a camera
 *    (the rays meet only behind), AT_INFINITY if every view sees the estimate strictly in front
 *    (minCosine > kCheiralityBoundary: the rays diverge in front), else BEHIND_CAMERA; when x0 is
 *    in front, DEGENERATE (nearly parallel rays meeting beyond rho);
 *  - within kAtCentreFactor * eps of a centre: DEGENERATE;
 *  - not feasible and not converged: NOT_CONVERGED;
 *  - on the cheirality boundary (or beyond): BEHIND_CAMERA (the rays diverge);
 *  - `certifying` (METHOD_SDP, METHOD_AUTO) and not exact: NOT_CERTIFIED;
 *  - else OK. */
int classify(const PointProblem& problem, const Estimate& estimate, const Eigen::Vector3d& x0, bool certifying);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
