// The fast local solver of METHOD_AUTO: safeguarded Newton / Gauss-Newton on the 3 coordinates.
#ifndef FISHEYETRI_SRC_GAUSS_NEWTON_HPP
#define FISHEYETRI_SRC_GAUSS_NEWTON_HPP

#include <cmath>

#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct GaussNewtonOptions {
    double minDistance = 1e-6;   //!< eps: ||x - c_i|| >= eps (normalized frame)
    double maxDistance = 1e6;    //!< rho: ||x|| <= rho (normalized frame)
    int maxIterations = 40;      //!< Newton / Gauss-Newton steps before giving up
    /** On a failure (infeasible start, stalled line search, optimum on the cheirality boundary
     * or at rho, no convergence) run METHOD_LOCAL's NLopt routine (refineLocal) from the best
     * point reached. Default true. */
    bool fallbackToNlopt = true;
    double nloptXtolRel = 1e-13;  //!< refineLocal's settings when it runs
    int nloptMaxIterations = 500;
};

struct GaussNewtonSolution {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();     //!< normalized frame
    double residual = 0.0;                               //!< f at point
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();  //!< grad f at point
    int iterations = 0;          //!< Newton/GN steps (+ NLopt evaluations when it ran)
    bool converged = false;      //!< the step fell to round-off (or NLopt converged)
    bool feasible = false;       //!< every constraint holds at point
    bool usedNlopt = false;      //!< the NLopt fallback produced the point
    double minCosine = -1.0;     //!< min_i cos(theta_i) at point (minCosine())
};

/** Cholesky factor of a symmetric 3x3 matrix A = R R^T (R lower), unrolled: Eigen's generic LLT
 * path costs several times more for 3x3. ok is false when a pivot is not positive. */
struct Chol3 {
    double l00 = 0, l10 = 0, l20 = 0, l11 = 0, l21 = 0, l22 = 0;
    bool ok = false;
    explicit Chol3(const Eigen::Matrix3d& A) {
        const double a00 = A(0, 0);
        if (!(a00 > 0.0)) return;
        l00 = std::sqrt(a00);
        l10 = A(1, 0) / l00;
        l20 = A(2, 0) / l00;
        const double d1 = A(1, 1) - l10 * l10;
        if (!(d1 > 0.0)) return;
        l11 = std::sqrt(d1);
        l21 = (A(2, 1) - l20 * l10) / l11;
        const double d2 = A(2, 2) - l20 * l20 - l21 * l21;
        if (!(d2 > 0.0)) return;
        l22 = std::sqrt(d2);
        ok = true;
    }
    /** A^{-1} b (valid when ok). */
    Eigen::Vector3d solve(const Eigen::Vector3d& b) const {
        const double y0 = b(0) / l00, y1 = (b(1) - l10 * y0) / l11, y2 = (b(2) - l20 * y0 - l21 * y1) / l22;
        const double x2 = y2 / l22, x1 = (y1 - l21 * x2) / l11, x0 = (y0 - l10 * x1 - l20 * x2) / l00;
        return Eigen::Vector3d(x0, x1, x2);
    }
};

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
 * No heap allocation (fixed-size Eigen) unless the NLopt fallback runs. `rays` normalized. */
GaussNewtonSolution solveGaussNewton(const Rays& rays, const Eigen::Vector3d& x0, const GaussNewtonOptions& options);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
