// Linear triangulation on bearings (the papers' baseline).
#include "algebraic.hpp"

#include <algorithm>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace cv {
namespace fisheyetri {
namespace detail {

AlgebraicSolution solveAlgebraic(const Rays& rays, double degenerateTol) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    for (int i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d& w = rays.bearings[i];
        const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - w * w.transpose();
        A += P;
        rhs += P * rays.centers[i];
    }
    AlgebraicSolution out;
    // The conditioning from the closed-form 3x3 eigenvalues (a few hundred instructions instead of
    // the iterative solver's thousands); the point from a Cholesky solve of the normal equations,
    // which is backward stable for any conditioning that passes the test.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(A, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d lambda = eig.eigenvalues();
    out.conditioning = lambda(2) > 0.0 ? std::max(lambda(0), 0.0) / lambda(2) : 0.0;
    out.degenerate = !(out.conditioning > degenerateTol);
    if (!out.degenerate) {
        const Eigen::LLT<Eigen::Matrix3d> llt(A);
        if (llt.info() == Eigen::Success) out.point = llt.solve(rhs);
        else out.degenerate = true;
    }
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
