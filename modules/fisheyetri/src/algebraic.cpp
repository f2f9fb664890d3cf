// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Linear triangulation on bearings (the papers' baseline).
#include "algebraic.hpp"

#include <algorithm>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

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
    // The conditioning from the closed-form 3x3 eigenvalues (a few hundred instructions instead of
    // the iterative solver's thousands); the point from a Cholesky solve of the normal equations,
    // which is backward stable for any conditioning that passes the test.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(A, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d lambda = eig.eigenvalues();
    AlgebraicStats s;
    s.conditioning = lambda(2) > 0.0 ? std::max(lambda(0), 0.0) / lambda(2) : 0.0;
    s.degenerate = !(s.conditioning > degenerateTol);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    if (!s.degenerate) {
        const Eigen::LLT<Eigen::Matrix3d> llt(A);
        if (llt.info() == Eigen::Success) x = llt.solve(rhs);
        else s.degenerate = true;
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
