// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Does some point see a set of rays within an angle tau? An intersection of second-order cones,
// decided by a dedicated barrier solver (cone_barrier.hpp), else by the embedded SDP solver,
// with a checked certificate either way.
#ifndef FISHEYETRI_SRC_CONSENSUS_CONE_FEASIBILITY_HPP
#define FISHEYETRI_SRC_CONSENSUS_CONE_FEASIBILITY_HPP

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "../rays.hpp"
#include "../sdp/sdp.hpp"
#include "cone_verdict.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Per-thread solver memory of coneFeasibility(). */
struct ConeWorkspace {
    sdp::Problem problem;
    /** One solver workspace per number of views (the proof alternates set sizes; a workspace
     * re-sized on every change of structure would allocate on every solve). */
    std::vector<sdp::Workspace> workspaces;
    sdp::Solution solution;
    sdp::Settings settings;
    ConeWorkspace();
};

/** Decides whether the views `mask` (bits into rays, at most 64 rays, at least 2 set) have a
 * common point x with angle(w_i, x - c_i) <= tau for every i in the mask, 0 < tau < pi/2.
 * First by coneFeasibilityBarrier() (the same problem and checks with second-order cones, see
 * cone_barrier.hpp); only when that one is undecided, by the SDP described here.
 *
 * Each view's set is the second-order cone cos(tau) ||(I - w w^T) d|| <= sin(tau) w^T d,
 * d = x - c_i, the 3x3 arrow LMI [[s, 0, u], [0, s, v], [u, v, s]] >= 0 with s = sin(tau) w^T d,
 * (u, v) = cos(tau) times the coordinates of d orthogonal to w. In homogeneous coordinates
 * d_i = X - lambda c_i, lambda >= 0 (lambda = 0: a point at infinity), normalized by
 * sum_i w_i^T d_i = 1, the SDP maximizes the margin gamma with every arrow >= gamma I
 * (always strictly feasible; its optimal set is bounded). Then:
 *  - gamma > 0 and lambda > 0: x = X / lambda is checked directly; CONES_FEASIBLE if every
 *    angle is <= tau;
 *  - otherwise the primal blocks Y_i >= 0 and the multiplier mu of lambda >= 0 (clipped to the
 *    PSD cone) define phi(X, lambda) = sum_i <arrow_i(d_i), Y_i> + mu lambda, which is >= 0 on
 *    every feasible (X, lambda). With h the normalization, phi = nu h + r, and on the normalized
 *    feasible set ||(X, lambda)|| <= B (every w_i^T d_i <= 1, ||d_i|| <= w_i^T d_i / cos(tau),
 *    lambda ||c_i - c_j|| = ||d_i - d_j||). nu + ||r|| B < 0 proves the set empty
 *    (CONES_INFEASIBLE) whatever the solver's accuracy, up to rounding.
 * With smallCore, a core of more than 4 views is shrunk: by Helly's theorem (convex sets in R^3)
 * some 4 of the views are already infeasible; the 4 with the largest multipliers are decided
 * alone (one more SDP), and their core replaces the larger one when they are infeasible. */
ConeFeasibility coneFeasibility(const Rays& rays, uint64_t mask, double tau, ConeWorkspace* ws,
                                bool smallCore = false);

/** The SDP path of coneFeasibility() alone (the description above). coneFeasibility() first asks
 * the dedicated barrier solver of cone_barrier.hpp (the same problem with second-order cones in
 * place of the arrow LMIs, the same checks, no allocation, tens of microseconds) and falls back to
 * this path only when that one returns CONES_UNKNOWN. Exposed for the cross-check tests. */
ConeFeasibility coneFeasibilitySdp(const Rays& rays, uint64_t mask, double tau, ConeWorkspace* ws,
                                   bool smallCore = false);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
