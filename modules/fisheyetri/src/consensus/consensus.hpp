// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Maximum consensus of one point's views under an angular threshold: hypotheses from view
// pairs, local optimization on the inlier set, then the proof that no larger set is feasible.
#ifndef FISHEYETRI_SRC_CONSENSUS_CONSENSUS_HPP
#define FISHEYETRI_SRC_CONSENSUS_CONSENSUS_HPP

#include <cstdint>
#include <vector>

#include "../gauss_newton.hpp"
#include "../problem.hpp"
#include "cone_feasibility.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct ConsensusOptions {
    double tau = 0.0;          //!< the angular threshold, radians, in (0, pi/2)
    int maxProofViews = 16;    //!< prove maximality up to this many views (at most 64)
    int exhaustivePairViews = 20;  //!< up to this many views every pair is a hypothesis, above they are sampled
    int maxSampledPairs = 2000;    //!< the sampling's cap (adaptive stopping at confidence 0.9999)
    GaussNewtonOptions local;  //!< the local solve of the local optimization
};

struct ConsensusOutcome {
    std::vector<char> inliers;  //!< (n) the consensus set S
    int count = 0;              //!< |S|
    Eigen::Vector3d witness = Eigen::Vector3d::Zero();  //!< a point (normalized frame) with every theta_i <= tau on S
    bool proven = false;        //!< every set of |S| + 1 views is certified infeasible (no larger set; ties not excluded)
    int hypotheses = 0;         //!< pair hypotheses scored
    int coneSolves = 0;         //!< feasibility SDPs solved by the proof
};

/** The largest set of views S found for which some point x has angle(w_i, x - c_i) <= tau for
 * every i in S, with its witness point. Ties between sets of one size go to the lower residual f
 * of the local optimum on the set, among the sets the search meets.
 *
 * Search: every view pair (sampled with adaptive stopping above exhaustivePairViews, seeded from
 * the rays' bits, so the result depends only on the track) gives the midpoint of the rays'
 * common perpendicular; its inlier set is refined by the local solve on the set until it stops
 * growing (LO-RANSAC, Chum et al. 2003). Proof (n <= maxProofViews): first every pair of views
 * outside S (when there are two or more), whose infeasible ones are cores of two views; then
 * every set of |S| + 1 views that contains no set already certified infeasible is decided by
 * coneFeasibility(); a feasible
 * one replaces S by the inliers of its witness (and the proof restarts one size up), an
 * infeasible one adds its certificate's core to the known infeasible sets (supersets of an
 * infeasible set are infeasible), an undecided one ends the proof unproven. */
ConsensusOutcome findConsensus(const PointProblem& problem, const ConsensusOptions& options, ConeWorkspace* ws);

/** *sub = the views of `mask` of `problem`, in the same normalized frame. */
void subProblem(const PointProblem& problem, const std::vector<char>& mask, PointProblem* sub);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
