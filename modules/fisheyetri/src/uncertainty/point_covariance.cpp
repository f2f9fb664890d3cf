// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The sandwich covariance of the mean-cosine optimum.
#include "point_covariance.hpp"

#include <algorithm>
#include <cmath>


namespace cv {
namespace fisheyetri {
namespace detail {

bool CovarianceSum::finish(double k, double* C) const {
    if (n_ < 2 || !x_.allFinite()) return false;
    const double h00 = H_[0], h01 = H_[1], h02 = H_[2], h11 = H_[3], h12 = H_[4], h22 = H_[5];
    // H^-1 = adj(H) / det(H), the cofactors in closed form (independent products, one division,
    // no square root on the critical path).
    const double c00 = h11 * h22 - h12 * h12, c01 = h02 * h12 - h01 * h22, c02 = h01 * h12 - h02 * h11;
    const double c11 = h00 * h22 - h02 * h02, c12 = h01 * h02 - h00 * h12, c22 = h00 * h11 - h01 * h01;
    const double det = h00 * c00 + h01 * c01 + h02 * c02;
    // Positive definite, and not to round-off only (a minimum no one can rely on otherwise): the
    // Cholesky pivots d0 = h00, d1 = c22 / h00, d2 = det / c22 (Sylvester: all positive) with the
    // smallest above 1e-14 of the largest (the factor's diagonal sqrt(d) above 1e-7 of its
    // largest), each ratio compared cross-multiplied by the positive denominators.
    if (!(h00 > 0.0) || !(c22 > 0.0) || !(det > 0.0)) return false;
    constexpr double kRatio = 1e-14;
    const double h00sq = h00 * h00, c22sq = c22 * c22, dh = det * h00, hc = h00 * c22;
    if (!(c22 > kRatio * h00sq) || !(h00sq > kRatio * c22) ||  // d1 vs d0
        !(det > kRatio * hc) || !(hc > kRatio * det) ||        // d2 vs d0
        !(dh > kRatio * c22sq) || !(c22sq > kRatio * dh))      // d2 vs d1
        return false;
    // C = k H^-1 M H^-1 = (k / det^2) adj M adj: T = adj M (3 x 3), then the six unique
    // entries of T adj.
    const double m00 = M_[0], m01 = M_[1], m02 = M_[2], m11 = M_[3], m12 = M_[4], m22 = M_[5];
    const double t00 = c00 * m00 + c01 * m01 + c02 * m02, t01 = c00 * m01 + c01 * m11 + c02 * m12,
                 t02 = c00 * m02 + c01 * m12 + c02 * m22;
    const double t10 = c01 * m00 + c11 * m01 + c12 * m02, t11 = c01 * m01 + c11 * m11 + c12 * m12,
                 t12 = c01 * m02 + c11 * m12 + c12 * m22;
    const double t20 = c02 * m00 + c12 * m01 + c22 * m02, t21 = c02 * m01 + c12 * m11 + c22 * m12,
                 t22 = c02 * m02 + c12 * m12 + c22 * m22;
    const double invDet = 1.0 / det;
    const double f = k * invDet * invDet;
    const double s00 = f * (t00 * c00 + t01 * c01 + t02 * c02), s01 = f * (t00 * c01 + t01 * c11 + t02 * c12),
                 s02 = f * (t00 * c02 + t01 * c12 + t02 * c22), s11 = f * (t10 * c01 + t11 * c11 + t12 * c12),
                 s12 = f * (t10 * c02 + t11 * c12 + t12 * c22), s22 = f * (t20 * c02 + t21 * c12 + t22 * c22);
    // Finite: the sum of the six is (a NaN or an infinity propagates; opposite infinities give NaN).
    if (!std::isfinite(s00 + s01 + s02 + s11 + s12 + s22)) return false;
    C[0] = s00, C[1] = s01, C[2] = s02;
    C[3] = s01, C[4] = s11, C[5] = s12;
    C[6] = s02, C[7] = s12, C[8] = s22;
    return true;
}

namespace {

// The sandwich on the rays ray(0..n) (ray(k) their index in rays and noise).
template <typename RayOf>
bool sandwich(const Rays& rays, const std::vector<BearingNoise>& noise, RayOf ray, int n, const Eigen::Vector3d& x,
              Eigen::Matrix3d* C) {
    if (n < 2 || !x.allFinite()) return false;
    CovarianceSum sum(x);
    for (int k = 0; k < n; ++k) {
        const int i = ray(k);
        const Eigen::Matrix<double, 3, 2>& G = noise[i].G;
        // g = G / r: 1 / r = t |w|.
        const auto factor = [&](double t, double /*invR2*/, Eigen::Vector3d* g0, Eigen::Vector3d* g1) {
            const double invR = t * std::sqrt(rays.bearings[i].squaredNorm());
            *g0 = invR * G.col(0);
            *g1 = invR * G.col(1);
            return true;
        };
        if (!sum.add(rays.centers[i], rays.bearings[i], factor)) return false;
    }
    return sum.finish(1.0, C);
}

}  // namespace

bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const Eigen::Vector3d& x,
                     Eigen::Matrix3d* C) {
    const int n = rays.size();
    if (static_cast<int>(noise.size()) != n) return false;
    return sandwich(rays, noise, [](int k) { return k; }, n, x, C);
}

bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const int* index, int count,
                     const Eigen::Vector3d& x, Eigen::Matrix3d* C) {
    return sandwich(rays, noise, [index](int k) { return index[k]; }, count, x, C);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
