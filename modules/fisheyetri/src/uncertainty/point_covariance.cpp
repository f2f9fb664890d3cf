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
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& c : rays.centers) origin += c;
    origin /= n;
    double s = 0.0;
    for (const Eigen::Vector3d& c : rays.centers) s = std::max(s, (c - origin).norm());
    if (!(s > 0.0)) return false;
    const Eigen::Vector3d y = (x - origin) / s;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero(), M = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = y - (rays.centers[i] - origin) / s;
        const double r = d.norm();
        if (!(r > 0.0)) return false;
        const Eigen::Vector3d u = d / r, w = rays.bearings[i].normalized();
        const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u * u.transpose();
        const Eigen::Vector3d v = P * w;
        const double r2 = r * r;
        H += (u * v.transpose() + v * u.transpose() + u.dot(w) * P) / r2;
        M += P * noise[i].covariance() * P / r2;
    }
    Eigen::LLT<Eigen::Matrix3d> llt(H);
    if (llt.info() != Eigen::Success) return false;
    // A positive definite H to round-off only is not a minimum anyone can rely on.
    const Eigen::Vector3d diag = llt.matrixL().toDenseMatrix().diagonal();
    if (!(diag.minCoeff() > 1e-7 * diag.maxCoeff())) return false;
    const Eigen::Matrix3d Hinv = llt.solve(Eigen::Matrix3d::Identity());
    Eigen::Matrix3d c = Hinv * M * Hinv;
    const Eigen::Matrix3d sym = (0.5 * s * s) * (c + c.transpose()).eval();  // eval: no aliasing with c
    c = sym;
    if (!c.allFinite()) return false;
    *C = c;
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
