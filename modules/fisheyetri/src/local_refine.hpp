// METHOD_LOCAL: constrained maximization of the mean cosine with NLopt, plus a Newton polish.
#ifndef FISHEYETRI_SRC_LOCAL_REFINE_HPP
#define FISHEYETRI_SRC_LOCAL_REFINE_HPP

#include <cstdint>

#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct LocalOptions {
    double minDistance = 1e-6;   //!< eps (normalized frame)
    double maxDistance = 1e6;    //!< rho: ||x|| <= rho (normalized frame, origin at the centres' mean)
    double xtolRel = 1e-13;
    int maxIterations = 500;
};

struct LocalSolution {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    double residual = 0.0;       //!< f at point
    int iterations = 0;          //!< objective evaluations (NLopt) + Newton steps
    bool feasible = false;       //!< every constraint holds at point
    bool converged = false;      //!< NLopt ended on a tolerance (or roundoff_limited)
};

/** Minimizes f = 1 - g (rays.hpp) subject to cheirality w_i.(x - c_i) >= 0, ||x - c_i|| >= eps and
 * ||x|| <= rho, by NLopt's LD_SLSQP with analytic gradients from x0 (or from the most feasible of a
 * few candidates when x0 is infeasible), then polished by safeguarded Newton steps while no
 * constraint is active. `rays` must be normalized (rig in a unit ball). Never returns a worse
 * feasible point than a feasible x0. */
LocalSolution refineLocal(const Rays& rays, const Eigen::Vector3d& x0, const LocalOptions& options);

/** The best feasible local optimum over `starts` refineLocal runs, seeded: even starts along ray
 * (s/2 mod n) at depth 10^U(-1, 2), odd starts uniform in the cube [-3, 3]^3 (normalized frame).
 * The reference the tests and studies check certificates against. `point` (if not null) gets
 * the best point; returns +inf when no run ends feasible. */
double multiStartLocal(const Rays& rays, int starts, uint32_t seed, const LocalOptions& options,
                       Eigen::Vector3d* point = nullptr);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
