// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The fast local solver of METHOD_AUTO: safeguarded Newton / Gauss-Newton on the 3 coordinates.
#ifndef FISHEYETRI_SRC_GAUSS_NEWTON_HPP
#define FISHEYETRI_SRC_GAUSS_NEWTON_HPP

#include <cmath>

#include <opencv2/core/cvdef.h>  // CV_ALWAYS_INLINE

#include "local_refine.hpp"
#include "problem.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct GaussNewtonOptions {
    int maxIterations = 40;      //!< Newton / Gauss-Newton steps before giving up
    /** On a failure (infeasible start, stalled line search, optimum on the cheirality boundary
     * or at rho, no convergence) run METHOD_LOCAL's NLopt routine (refineLocal) from the best
     * point reached. Default true. */
    bool fallbackToNlopt = true;
    LocalOptions nlopt;          //!< refineLocal's settings when it runs
};

struct GaussNewtonStats {
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  //!< grad f at the point
    int steps = 0;               //!< Newton / Gauss-Newton steps
    bool usedNlopt = false;      //!< the NLopt fallback ran
    double minCosine = -1.0;     //!< min_i cos(theta_i) at the point (minCosine())
};

/** One view's term of n f at x in solveGaussNewton's model (the terms its evaluation sums):
 * f_i = 1 - cos(theta_i), its gradient -P_i w_i / r_i and exact Hessian (below), the cosine
 * u_i.w_i and r_i = ||x - c_i|| (w unit). r = 0 (and the rest zero) at the centre. */
struct ViewModel {
    double f = 0.0, cosine = 1.0, r = 0.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
};
// Inline (always): the restart screen sums it over every view of R for every view it screens,
// and its sums then skip the Hessian entries they do not read.
CV_ALWAYS_INLINE ViewModel viewModel(const Eigen::Vector3d& center, const Eigen::Vector3d& w, const Eigen::Vector3d& x) {
    ViewModel m;
    const Eigen::Vector3d d = x - center;
    const double r2 = d.squaredNorm();
    if (!(r2 > 0.0)) return m;
    m.r = std::sqrt(r2);
    const double inv_r = 1.0 / m.r, inv_r2 = inv_r * inv_r;
    const Eigen::Vector3d u = d * inv_r;
    const double a = u.dot(w);
    m.cosine = a;
    m.f = 0.5 * (u - w).squaredNorm();
    m.g = -(w - a * u) * inv_r;
    // As evaluate(): H_i = a/r^2 I + p w^T + z p^T, p = u / r^2, z = w - 3 a u.
    const Eigen::Vector3d p = u * inv_r2, z = w - (3.0 * a) * u;
    m.H = p * w.transpose() + z * p.transpose();
    m.H.diagonal().array() += a * inv_r2;
    return m;
}

/** The Newton step s = -H^{-1} g (by the adjugate), or false when H is not positive definite
 * by its leading minors. Reads H's upper triangle only (H symmetric). */
bool newtonStep(const Eigen::Matrix3d& H, const Eigen::Vector3d& g, Eigen::Vector3d* s);

/** Minimizes f(x) = (1/2n) sum_i ||u_i(x) - w_i||^2, u_i = (x - c_i)/||x - c_i||, subject to the
 * cheirality w_i.(x - c_i) >= 0, ||x - c_i|| >= eps and ||x|| <= rho, from x0 (the algebraic
 * estimate).
 *
 * Each iteration solves H s = -grad f with the exact Hessian
 *   H = (1/n) sum_i (u_i v_i^T + v_i u_i^T + cos(theta_i) P_i) / r_i^2,  P_i = I - u_i u_i^T,
 *   v_i = P_i w_i,
 * (Cholesky); where H is not positive definite it takes the Gauss-Newton step of the residuals
 * e_i = u_i - w_i instead, whose Jacobian is J_i = P_i / r_i, so J^T J = (1/n) sum_i P_i / r_i^2
 * (positive definite unless all rays are parallel), with a small Levenberg-Marquardt damping.
 * A backtracking line search keeps every iterate strictly feasible and enforces Armijo descent;
 * once the step is below 1e-6 of ||x||+1 (quadratic regime, where f changes below its round-off)
 * the full Newton step is accepted when feasible. Stops when ||s|| <= 1e-13 (1 + ||x||).
 * No heap allocation (fixed-size Eigen) unless the NLopt fallback runs. Estimate::iterations
 * counts the steps plus NLopt's evaluations when it ran; converged means the step fell to
 * round-off (or NLopt converged); feasible that every constraint holds at the point. */
Estimate solveGaussNewton(const PointProblem& problem, const Eigen::Vector3d& x0, const GaussNewtonOptions& options,
                          GaussNewtonStats* stats = nullptr);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
