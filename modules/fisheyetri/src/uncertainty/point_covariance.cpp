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

}  // namespace

namespace {

// The sandwich on the rays ray(0..n) (ray(k) their index in rays and noise); `unit`: the bearings
// are unit already (else each is normalized here).
template <typename RayOf>
bool sandwich(const Rays& rays, const std::vector<BearingNoise>& noise, RayOf ray, int n, bool unit,
              const Eigen::Vector3d& x, Eigen::Matrix3d* C) {
    if (n < 2 || !x.allFinite()) return false;
    // Relative coordinates x - c_i in units of the distance to the first centre (the sandwich is
    // homogeneous: C scales as the square of the unit).
    const Eigen::Vector3d* centers = rays.centers.data();
    const Eigen::Vector3d* bearings = rays.bearings.data();
    const BearingNoise* noiseOf = noise.data();
    const double s = (x - centers[ray(0)]).norm();
    if (!(s > 0.0)) return false;
    const double invS = 1.0 / s;
    Sym3 H = Sym3::Zero(), M = Sym3::Zero();
    for (int k = 0; k < n; ++k) {
        const int i = ray(k);
        const Eigen::Vector3d d = (x - centers[i]) * invS;
        const double r2 = d.squaredNorm();
        if (!(r2 > 0.0)) return false;
        // One square root and one division per ray: t = 1 / (|d| |w|), 1 / r^2 = t^2 |w|^2. With
        // u = d / |d|, u.w = (d.w) / |d|, P = I - d d^T / r^2, and H_i (linear in w: a bearing of
        // length |w| is normalized by the factor 1 / |w|) is
        // H_i = (1 / (r^2 |d| |w|)) ((d.w) I + d q^T + q d^T), q = w - 1.5 (d.w) d / r^2
        // (u v^T + v u^T - (u.w) u u^T = (d q^T + q d^T) / |d|, v = P w).
        const Eigen::Vector3d& w = bearings[i];
        const double ww = unit ? 1.0 : w.squaredNorm();
        const double t = 1.0 / std::sqrt(r2 * ww);
        const double invR2 = t * t * ww;
        const double hs = invR2 * t;
        const double dw = d.dot(w);
        const Eigen::Vector3d q = w - (1.5 * dw * invR2) * d;
        H[0] += hs * (dw + 2.0 * d[0] * q[0]);
        H[1] += hs * (d[0] * q[1] + q[0] * d[1]);
        H[2] += hs * (d[0] * q[2] + q[0] * d[2]);
        H[3] += hs * (dw + 2.0 * d[1] * q[1]);
        H[4] += hs * (d[1] * q[2] + q[1] * d[2]);
        H[5] += hs * (dw + 2.0 * d[2] * q[2]);
        // P S_i P / r^2 = (P T) A (P T)^T / r^2 = (b0 p0^T + b1 p1^T) / r^2, (b0 b1) = (p0 p1) A.
        const BearingNoise& e = noiseOf[i];
        const Eigen::Vector3d t0 = e.T.col(0), t1 = e.T.col(1);
        const Eigen::Vector3d p0 = t0 - (invR2 * d.dot(t0)) * d, p1 = t1 - (invR2 * d.dot(t1)) * d;
        const double a00 = invR2 * e.A(0, 0), a01 = invR2 * e.A(0, 1), a10 = invR2 * e.A(1, 0), a11 = invR2 * e.A(1, 1);
        const Eigen::Vector3d b0 = a00 * p0 + a10 * p1;
        const Eigen::Vector3d b1 = a01 * p0 + a11 * p1;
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
    // C = s^2 H^-1 M H^-1 = s^2 L^-T N L^-1, N = L^-1 M L^-T: triangular products on the six
    // unique entries (by hand: the zeros of L^-1 skipped).
    const double g10 = -l10 * g00 * g11, g21 = -l21 * g11 * g22, g20 = -(l20 * g00 + l21 * g10) * g22;
    const double m00 = M[0], m01 = M[1], m02 = M[2], m11 = M[3], m12 = M[4], m22 = M[5];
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
    // C = s^2 L^-T Q: C(e, c) = s^2 sum_{a >= e} g_ae Q(a, c).
    const double s2 = s * s;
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

}  // namespace

bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const Eigen::Vector3d& x,
                     Eigen::Matrix3d* C) {
    const int n = rays.size();
    if (static_cast<int>(noise.size()) != n) return false;
    return sandwich(rays, noise, [](int k) { return k; }, n, true, x, C);
}

bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const int* index, int count,
                     const Eigen::Vector3d& x, Eigen::Matrix3d* C) {
    return sandwich(rays, noise, [index](int k) { return index[k]; }, count, false, x, C);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
