// The papers' "algebraic" baseline: linear least squares on world-frame bearings.
#ifndef FISHEYETRI_SRC_ALGEBRAIC_HPP
#define FISHEYETRI_SRC_ALGEBRAIC_HPP

#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct AlgebraicSolution {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    double conditioning = 0.0;  //!< lambda_min / lambda_max of the normal matrix
    bool degenerate = true;     //!< parallel rays (conditioning below the tolerance)
};

/** Minimizes sum_i ||(I - w_i w_i^T)(x - c_i)||^2, the squared distances to the rays; the same
 * normal equations as the cross-product DLT [w_i]_x (x - c_i) = 0 (Hartley-Zisserman 12.2),
 * valid for any ray direction. Solve it on normalized rays for conditioning. */
AlgebraicSolution solveAlgebraic(const Rays& rays, double degenerateTol);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
