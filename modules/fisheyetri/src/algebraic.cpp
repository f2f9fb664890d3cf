// Linear triangulation on bearings (the papers' baseline).
#include "algebraic.hpp"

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
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
    const Eigen::Vector3d lambda = eig.eigenvalues();
    out.conditioning = lambda(2) > 0.0 ? lambda(0) / lambda(2) : 0.0;
    out.degenerate = !(out.conditioning > degenerateTol);
    if (!out.degenerate)
        out.point = eig.eigenvectors() * ((eig.eigenvectors().transpose() * rhs).cwiseQuotient(lambda));
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
