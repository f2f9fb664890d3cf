// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The sandwich covariance of the mean-cosine optimum.
#include "point_covariance.hpp"

#include <algorithm>
#include <cmath>


namespace cv {
namespace fisheyetri {
namespace detail {

bool CovarianceSum::finish(double k, Eigen::Matrix3d* C) const {
    if (n_ < 2 || !x_.allFinite()) return false;
    const double* H = H_;
    // Cholesky of H (3 x 3, by hand): positive definite, and not to round-off only (a minimum
    // no one can rely on otherwise).
    const double l00sq = H[0];
    if (!(l00sq > 0.0)) return false;
    const double l00 = std::sqrt(l00sq), g00 = 1.0 / l00, l10 = H[1] * g00, l20 = H[2] * g00;
    const double l11sq = H[3] - l10 * l10;
    if (!(l11sq > 0.0)) return false;
    const double l11 = std::sqrt(l11sq), g11 = 1.0 / l11, l21 = (H[4] - l20 * l10) * g11;
    const double l22sq = H[5] - l20 * l20 - l21 * l21;
    if (!(l22sq > 0.0)) return false;
    const double l22 = std::sqrt(l22sq), g22 = 1.0 / l22;
    const double lmax = std::max(l00, std::max(l11, l22)), lmin = std::min(l00, std::min(l11, l22));
    if (!(lmin > 1e-7 * lmax)) return false;
    // H^-1 = L^-T L^-1 with L^-1 = (g00 0 0; g10 g11 0; g20 g21 g22), so
    // C = s^2 k H^-1 M H^-1 = s^2 k L^-T N L^-1, N = L^-1 M L^-T: triangular products on the six
    // unique entries (by hand: the zeros of L^-1 skipped).
    const double g10 = -l10 * g00 * g11, g21 = -l21 * g11 * g22, g20 = -(l20 * g00 + l21 * g10) * g22;
    const double m00 = M_[0], m01 = M_[1], m02 = M_[2], m11 = M_[3], m12 = M_[4], m22 = M_[5];
    // K = L^-1 M, its entries K(a, c), c <= a (the only ones N needs).
    const double k00 = g00 * m00;
    const double k10 = g10 * m00 + g11 * m01, k11 = g10 * m01 + g11 * m11;
    const double k20 = g20 * m00 + g21 * m01 + g22 * m02, k21 = g20 * m01 + g21 * m11 + g22 * m12,
                 k22 = g20 * m02 + g21 * m12 + g22 * m22;
    // N = K L^-T (symmetric): N(a, b) = sum_{c <= b} K(a, c) g_bc, b <= a.
    const double n00 = k00 * g00;
    const double n10 = k10 * g00, n11 = k10 * g10 + k11 * g11;
    const double n20 = k20 * g00, n21 = k20 * g10 + k21 * g11, n22 = k20 * g20 + k21 * g21 + k22 * g22;
    // Q = N L^-1: Q(a, c) = sum_{b >= c} N(a, b) g_bc.
    const double q00 = n00 * g00 + n10 * g10 + n20 * g20, q01 = n10 * g11 + n20 * g21, q02 = n20 * g22;
    const double q10 = n10 * g00 + n11 * g10 + n21 * g20, q11 = n11 * g11 + n21 * g21, q12 = n21 * g22;
    const double q20 = n20 * g00 + n21 * g10 + n22 * g20, q21 = n21 * g11 + n22 * g21, q22 = n22 * g22;
    // C = s^2 k L^-T Q: C(e, c) = s^2 k sum_{a >= e} g_ae Q(a, c).
    const double s2 = s_ * s_ * k;
    Eigen::Matrix3d sym;
    sym(0, 0) = s2 * (g00 * q00 + g10 * q10 + g20 * q20);
    sym(0, 1) = sym(1, 0) = s2 * (g00 * q01 + g10 * q11 + g20 * q21);
    sym(0, 2) = sym(2, 0) = s2 * (g00 * q02 + g10 * q12 + g20 * q22);
    sym(1, 1) = s2 * (g11 * q11 + g21 * q21);
    sym(1, 2) = sym(2, 1) = s2 * (g11 * q12 + g21 * q22);
    sym(2, 2) = s2 * (g22 * q22);
    if (!sym.allFinite()) return false;
    *C = sym;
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
