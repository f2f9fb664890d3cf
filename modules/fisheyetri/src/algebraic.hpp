// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The papers' "algebraic" baseline: linear least squares on world-frame bearings.
#ifndef FISHEYETRI_SRC_ALGEBRAIC_HPP
#define FISHEYETRI_SRC_ALGEBRAIC_HPP

#include "problem.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct AlgebraicStats {
    /** lambda_min / lambda_max of the normal matrix, or its lower bound det / trace^3 when that
     * alone clears the tolerance (by 1e3, at least 1e-10; the eigenvalues are then not computed). */
    double conditioning = 0.0;
    bool degenerate = true;     //!< parallel rays (conditioning not above the tolerance)
};

/** Minimizes sum_i ||(I - w_i w_i^T)(x - c_i)||^2, the squared distances to the rays; the same
 * normal equations as the cross-product DLT [w_i]_x (x - c_i) = 0 (Hartley-Zisserman 12.2),
 * valid for any ray direction. The problem's rays are normalized, which conditions the normal
 * matrix. A closed-form point: converged unless the rays are degenerate (the point is then
 * zero); residual (NaN) and feasibility (false) are not evaluated, since METHOD_AUTO does not
 * need them: estimateAt() gives them. */
Estimate solveAlgebraic(const PointProblem& problem, double degenerateTol, AlgebraicStats* stats = nullptr);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
