// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The sandwich covariance of the mean-cosine optimum.
#include "point_covariance.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace cv {
namespace fisheyetri {
namespace detail {

bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const Eigen::Vector3d& x,
                     Eigen::Matrix3d* C) {
    const int n = rays.size();
    if (n < 2 || static_cast<int>(noise.size()) != n || !x.allFinite()) return false;
    // Relative coordinates x - c_i in units of the distance to the first centre (the sandwich is
    // homogeneous: C scales as the square of the unit).
    const double s = (x - rays.centers[0]).norm();
    if (!(s > 0.0)) return false;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero(), M = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = (x - rays.centers[i]) / s;
        const double r2 = d.squaredNorm();
        if (!(r2 > 0.0)) return false;
        const double r = std::sqrt(r2);
        const Eigen::Vector3d u = d / r;
        const Eigen::Vector3d& w = rays.bearings[i];
        const double uw = u.dot(w);
        const Eigen::Vector3d v = w - uw * u;  // P w
        // H_i = (u v^T + v u^T + (u.w) P) / r^2
        const Eigen::Matrix3d uv = u * v.transpose();
        H += (uv + uv.transpose() + uw * (Eigen::Matrix3d::Identity() - u * u.transpose())) / r2;
        // P S_i P / r^2 = (P T) A (P T)^T / r^2
        const Eigen::Matrix<double, 3, 2> PT = noise[i].T - u * (u.transpose() * noise[i].T);
        M += PT * noise[i].A * PT.transpose() / r2;
    }
    Eigen::LLT<Eigen::Matrix3d> llt(H);
    if (llt.info() != Eigen::Success) return false;
    // A positive definite H to round-off only is not a minimum anyone can rely on.
    const Eigen::Vector3d diag = llt.matrixLLT().diagonal();
    if (!(diag.minCoeff() > 1e-7 * diag.maxCoeff())) return false;
    const Eigen::Matrix3d Hinv = llt.solve(Eigen::Matrix3d::Identity());
    const Eigen::Matrix3d c = Hinv * M * Hinv;
    const Eigen::Matrix3d sym = (0.5 * s * s) * (c + c.transpose()).eval();  // eval: no aliasing
    if (!sym.allFinite()) return false;
    *C = sym;
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
