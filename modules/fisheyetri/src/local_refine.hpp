// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_LOCAL: constrained maximization of the mean cosine with NLopt, plus a Newton polish.
#ifndef FISHEYETRI_SRC_LOCAL_REFINE_HPP
#define FISHEYETRI_SRC_LOCAL_REFINE_HPP

#include <cstdint>

#include "problem.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct LocalOptions {
    double xtolRel = 1e-13;   //!< NLopt's relative tolerance on x (normalized frame)
    int maxIterations = 500;  //!< NLopt's evaluation cap
};

struct LocalStats {
    int evaluations = 0;      //!< objective evaluations by NLopt
    int polishSteps = 0;      //!< Newton steps of the polish
    int nloptResult = 0;      //!< NLopt's nlopt_result code
    bool keptStart = false;   //!< the feasible start was better than NLopt's end point
};

/** Minimizes f = 1 - g (rays.hpp) subject to the problem's constraints (cheirality
 * w_i.(x - c_i) >= 0, ||x - c_i|| >= eps, ||x|| <= rho) by NLopt's LD_SLSQP with analytic
 * gradients from x0 (or from the most feasible of a few candidates when x0 is infeasible), then
 * polished by safeguarded Newton steps while no constraint is active. Never returns a worse
 * feasible point than a feasible x0. Estimate::iterations counts evaluations plus Newton steps;
 * converged means NLopt ended on a tolerance (or roundoff_limited). */
Estimate refineLocal(const PointProblem& problem, const Eigen::Vector3d& x0, const LocalOptions& options,
                     LocalStats* stats = nullptr);

/** The best feasible local optimum over `starts` refineLocal runs, seeded: even starts along ray
 * (s/2 mod n) at depth 10^U(-1, 2), odd starts uniform in the cube [-3, 3]^3 (normalized frame).
 * The reference the tests and studies check certificates against. `point` (if not null) gets
 * the best point; returns +inf when no run ends feasible. */
double multiStartLocal(const PointProblem& problem, int starts, uint32_t seed, const LocalOptions& options,
                       Eigen::Vector3d* point = nullptr);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
