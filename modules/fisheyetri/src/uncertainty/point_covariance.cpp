// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The sandwich covariance of the mean-cosine optimum.
#include "point_covariance.hpp"

#include <algorithm>
#include <cmath>


namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

// The six unique entries of a symmetric 3 x 3 matrix: 00 01 02 11 12 22.
using Sym3 = Eigen::Matrix<double, 6, 1>;
constexpr int kRow[6] = {0, 0, 0, 1, 1, 2}, kCol[6] = {0, 1, 2, 1, 2, 2};

}  // namespace

bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const Eigen::Vector3d& x,
                     Eigen::Matrix3d* C) {
    const int n = rays.size();
    if (n < 2 || static_cast<int>(noise.size()) != n || !x.allFinite()) return false;
    // Relative coordinates x - c_i in units of the distance to the first centre (the sandwich is
    // homogeneous: C scales as the square of the unit).
    const double s = (x - rays.centers[0]).norm();
    if (!(s > 0.0)) return false;
    const double invS = 1.0 / s;
    Sym3 H = Sym3::Zero(), M = Sym3::Zero();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = (x - rays.centers[i]) * invS;
        const double r2 = d.squaredNorm();
        if (!(r2 > 0.0)) return false;
        const double invR2 = 1.0 / r2;
        const Eigen::Vector3d u = d * (1.0 / std::sqrt(r2));
        const Eigen::Vector3d& w = rays.bearings[i];
        const double uw = u.dot(w);
        const Eigen::Vector3d v = w - uw * u;  // P w
        // H_i = (u v^T + v u^T + (u.w) P) / r^2, P = I - u u^T: uw I + (u v^T + v u^T - uw u u^T).
        const Eigen::Vector3d q = v - (0.5 * uw) * u;  // u q^T + q u^T = u v^T + v u^T - uw u u^T
        H[0] += invR2 * (uw + 2.0 * u[0] * q[0]);
        H[1] += invR2 * (u[0] * q[1] + q[0] * u[1]);
        H[2] += invR2 * (u[0] * q[2] + q[0] * u[2]);
        H[3] += invR2 * (uw + 2.0 * u[1] * q[1]);
        H[4] += invR2 * (u[1] * q[2] + q[1] * u[2]);
        H[5] += invR2 * (uw + 2.0 * u[2] * q[2]);
        // P S_i P / r^2 = (P T) A (P T)^T / r^2 = (b0 p0^T + b1 p1^T) / r^2, (b0 b1) = (p0 p1) A.
        const BearingNoise& e = noise[i];
        const Eigen::Vector3d t0 = e.T.col(0), t1 = e.T.col(1);
        const Eigen::Vector3d p0 = t0 - u.dot(t0) * u, p1 = t1 - u.dot(t1) * u;
        const Eigen::Vector3d b0 = invR2 * (e.A(0, 0) * p0 + e.A(1, 0) * p1);
        const Eigen::Vector3d b1 = invR2 * (e.A(0, 1) * p0 + e.A(1, 1) * p1);
        M[0] += b0[0] * p0[0] + b1[0] * p1[0];
        M[1] += b0[0] * p0[1] + b1[0] * p1[1];
        M[2] += b0[0] * p0[2] + b1[0] * p1[2];
        M[3] += b0[1] * p0[1] + b1[1] * p1[1];
        M[4] += b0[1] * p0[2] + b1[1] * p1[2];
        M[5] += b0[2] * p0[2] + b1[2] * p1[2];
    }
    // Cholesky of H (3 x 3, by hand): positive definite, and not to round-off only (a minimum
    // no one can rely on otherwise).
    const double l00sq = H[0];
    if (!(l00sq > 0.0)) return false;
    const double l00 = std::sqrt(l00sq), l10 = H[1] / l00, l20 = H[2] / l00;
    const double l11sq = H[3] - l10 * l10;
    if (!(l11sq > 0.0)) return false;
    const double l11 = std::sqrt(l11sq), l21 = (H[4] - l20 * l10) / l11;
    const double l22sq = H[5] - l20 * l20 - l21 * l21;
    if (!(l22sq > 0.0)) return false;
    const double l22 = std::sqrt(l22sq);
    const double lmax = std::max(l00, std::max(l11, l22)), lmin = std::min(l00, std::min(l11, l22));
    if (!(lmin > 1e-7 * lmax)) return false;
    // H^-1 = L^-T L^-1, L^-1 lower triangular.
    Eigen::Matrix3d Li = Eigen::Matrix3d::Zero();
    Li(0, 0) = 1.0 / l00, Li(1, 1) = 1.0 / l11, Li(2, 2) = 1.0 / l22;
    Li(1, 0) = -l10 * Li(0, 0) * Li(1, 1);
    Li(2, 1) = -l21 * Li(1, 1) * Li(2, 2);
    Li(2, 0) = -(l20 * Li(0, 0) + l21 * Li(1, 0)) * Li(2, 2);
    const Eigen::Matrix3d Hinv = Li.transpose() * Li;
    Eigen::Matrix3d Mf;
    for (int k = 0; k < 6; ++k) Mf(kRow[k], kCol[k]) = Mf(kCol[k], kRow[k]) = M[k];
    const Eigen::Matrix3d HM = Hinv * Mf;
    Eigen::Matrix3d sym;
    const double s2 = s * s;
    for (int k = 0; k < 6; ++k) {
        const int a = kRow[k], b = kCol[k];
        sym(a, b) = sym(b, a) = s2 * HM.row(a).dot(Hinv.col(b));
    }
    if (!sym.allFinite()) return false;
    *C = sym;
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
