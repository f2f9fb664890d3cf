// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The verdict of a cone-feasibility question (cone_feasibility.hpp), shared by its two solvers:
// the SDP path (cone_feasibility.hpp) and the dedicated barrier (cone_barrier.hpp).
#ifndef FISHEYETRI_SRC_CONSENSUS_CONE_VERDICT_HPP
#define FISHEYETRI_SRC_CONSENSUS_CONE_VERDICT_HPP

#include <cstdint>
#include <limits>

#include <Eigen/Core>

namespace cv {
namespace fisheyetri {
namespace detail {

/** The answer of coneFeasibility(). */
enum ConeVerdict {
    CONES_FEASIBLE = 0,    //!< a finite witness point was found and checked: every angle <= tau
    CONES_INFEASIBLE = 1,  //!< a Farkas certificate was checked: no point, finite or at infinity
    CONES_UNKNOWN = 2      //!< neither could be checked (solver failure, near-tangent cones)
};

/** What coneFeasibility() found. */
struct ConeFeasibility {
    int verdict = CONES_UNKNOWN;
    Eigen::Vector3d witness = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    /** CONES_INFEASIBLE: views of the set (a bit per index into the rays) whose cones alone are
     * already certified infeasible (the certificate's support; the whole set when the support
     * alone does not certify). Every superset of it is infeasible. */
    uint64_t core = 0;
    int iterations = 0;  //!< interior-point iterations
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
