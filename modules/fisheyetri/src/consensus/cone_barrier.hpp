// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The fast path of coneFeasibility(): the margin SOCP of a set of view cones, solved by a
// barrier method specialized to its four variables, with the witness or the Farkas certificate
// checked as the SDP path checks them.
#ifndef FISHEYETRI_SRC_CONSENSUS_CONE_BARRIER_HPP
#define FISHEYETRI_SRC_CONSENSUS_CONE_BARRIER_HPP

#include <cstdint>

#include "../rays.hpp"
#include "cone_verdict.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Decides the question of coneFeasibility() (same arguments and verdicts, no workspace) with
 * a dedicated solver. The problem is the SDP path's, with each view's 3x3 arrow LMI replaced by
 * the equivalent second-order cone: in homogeneous coordinates d_i = X - lambda c_i, lambda >= 0,
 * normalized by h(X, lambda) = sum_i w_i^T d_i = 1 (three free variables v = (z1, z2, lambda)),
 *
 *     maximize gamma  s.t.  s_i = (sin(tau) w_i^T d_i - gamma, cos(tau) P_i d_i) in Q^3,
 *
 * P_i the 2x3 projection orthogonal to w_i, Q^3 = {(s0, s1) : s0 >= ||s1||}. It is solved by
 * the primal log-barrier method (Boyd & Vandenberghe, Convex Optimization, 2004, ch. 11): damped
 * Newton steps on t gamma + sum_i log(s0^2 - ||s1||^2) + log lambda, dense 4x4 systems, t
 * raised tenfold per centering. Every iterate is strictly feasible, and:
 *  - gamma > 0: x = X / lambda is checked directly (every angle <= tau): CONES_FEASIBLE;
 *  - the barrier's multipliers z_i = 2 J s_i / (t q_i) lie in Q^3 whatever the accuracy, so
 *    y_i = z_i0 sin(tau) w_i + cos(tau) P_i^T z_i1 has y_i^T d >= 0 on view i's cone: the
 *    functional phi = sum_i y_i^T d_i + lambda / (t lambda) is >= 0 on every feasible
 *    (X, lambda), and the check of the SDP path (phi = nu h + r, nu + ||r|| B < 0 with the bound
 *    B of the normalized feasible set) proves the cones disjoint: CONES_INFEASIBLE, its core
 *    the views carrying the multipliers (checked alone) or the whole set;
 *    (smallCore: a core of more than 4 views is shrunk to the 4 largest multipliers when those
 *    4 alone are certified infeasible, as on the SDP path);
 *  - otherwise (near-tangent cones, bearings that nearly cancel, the iteration cap):
 *    CONES_UNKNOWN.
 * No allocation; about 10-40 Newton steps of O(m) each. */
ConeFeasibility coneFeasibilityBarrier(const Rays& rays, uint64_t mask, double tau, bool smallCore = false);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
