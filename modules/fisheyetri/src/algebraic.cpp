// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Linear triangulation on bearings (the papers' baseline).
#include "algebraic.hpp"

#include <algorithm>
#include <limits>

#include <Eigen/Eigenvalues>

#include "linalg.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

Estimate solveAlgebraic(const PointProblem& problem, double degenerateTol, AlgebraicStats* stats) {
    const Rays& rays = problem.rays;
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d& w = rays.bearings[i];
        const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - w * w.transpose();
        A += P;
        rhs += P * rays.centers[i];
    }
    // The conditioning test, then the point from a Cholesky solve of the normal equations (backward
    // stable for any conditioning that passes the test). A is a sum of projectors, positive
    // semidefinite with eigenvalues l0 <= l1 <= l2 and l2 <= tr A, so l0 / l2 >= det A / l2^3 >=
    // det A / (tr A)^3. When that trig-free lower bound clears max(1e3 tol, 1e-10) (far above
    // the round-off of det, ~1e-15 (tr A)^3), the exact conditioning is above the tolerance and
    // the closed-form eigenvalues are not computed; otherwise they decide, as before.
    AlgebraicStats s;
    const double tr = A.trace();
    const double det = A(0, 0) * (A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1)) -
                       A(0, 1) * (A(1, 0) * A(2, 2) - A(1, 2) * A(2, 0)) +
                       A(0, 2) * (A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0));
    const double cheap = tr > 0.0 ? det / (tr * tr * tr) : 0.0;
    if (cheap > std::max(1e3 * degenerateTol, 1e-10)) {
        s.conditioning = cheap;
        s.degenerate = false;
    } else {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
        eig.computeDirect(A, Eigen::EigenvaluesOnly);
        const Eigen::Vector3d lambda = eig.eigenvalues();
        s.conditioning = lambda(2) > 0.0 ? std::max(lambda(0), 0.0) / lambda(2) : 0.0;
        s.degenerate = !(s.conditioning > degenerateTol);
    }
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    if (!s.degenerate) {
        // Eigen's LLT solve bit for bit (the start the local solvers always had), unrolled.
        if (!lltSolve3(A, rhs, &x)) {
            x.setZero();
            s.degenerate = true;
        }
    }
    if (stats) *stats = s;
    Estimate e;
    e.point = x;
    e.residual = std::numeric_limits<double>::quiet_NaN();
    e.converged = !s.degenerate;
    return e;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
