// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#include "rigorous_pd.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

/** sum_k a_k b_k over k < n in four interleaved partial sums (independent chains: about 1.3x the
 * single running sum at m = 120, measured). Any order of evaluation keeps Higham's Lemma 8.4 and
 * so Theorem 10.3 (header). */
inline double dot4(const double* a, const double* b, int n) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int k = 0;
    for (; k + 4 <= n; k += 4) {
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
        s2 += a[k + 2] * b[k + 2];
        s3 += a[k + 3] * b[k + 3];
    }
    for (; k < n; ++k) s0 += a[k] * b[k];
    return (s0 + s1) + (s2 + s3);
}

/** Cholesky B = R^T R in place on the lower triangle of the row-major m x m array (as
 * choleskyInPlace(), linalg.hpp: r_ij = (b_ij - sum_k r_ik r_jk) * (1 / r_jj)), the inner products
 * by dot4(). False when a pivot is not positive. */
bool choleskyInPlaceInterleaved(double* A, int m) {
    for (int j = 0; j < m; ++j) {
        double* rj = A + static_cast<std::size_t>(j) * m;
        const double s = rj[j] - dot4(rj, rj, j);
        if (!(s > 0.0)) return false;
        const double d = std::sqrt(s), inv = 1.0 / d;
        rj[j] = d;
        for (int i = j + 1; i < m; ++i) {
            double* ri = A + static_cast<std::size_t>(i) * m;
            ri[j] = (ri[j] - dot4(ri, rj, j)) * inv;
        }
    }
    return true;
}

}  // namespace

double choleskyProvesShiftedPd(double* B, int m, double entryError, double diagonalError) {
    const double delta = choleskyShiftedPdDelta(B, m, entryError, diagonalError);
    if (!std::isfinite(delta)) return delta;
    if (!choleskyInPlaceInterleaved(B, m)) return std::numeric_limits<double>::infinity();
    for (int i = 0; i < m; ++i)
        if (!std::isfinite(B[static_cast<std::size_t>(i) * m + i])) return std::numeric_limits<double>::infinity();
    return delta;
}

double choleskyShiftedPdDelta(const double* B, int m, double entryError, double diagonalError) {
    const double inf = std::numeric_limits<double>::infinity();
    if (m <= 0) return inf;
    thread_local std::vector<double> rowSum;
    if (static_cast<int>(rowSum.size()) < m) rowSum.resize(m);
    std::fill(rowSum.begin(), rowSum.begin() + m, 0.0);
    // Off-diagonal absolute row sums of the symmetric B (lower triangle stored) and its trace.
    double trace = 0.0, diagMax = 0.0;
    for (int i = 0; i < m; ++i) {
        const double* bi = B + static_cast<std::size_t>(i) * m;
        for (int j = 0; j < i; ++j) {
            const double a = std::abs(bi[j]);
            rowSum[i] += a;
            rowSum[j] += a;
        }
        if (!(bi[i] > 0.0)) return inf;  // a non-positive pivot at the start: Cholesky fails
        trace += bi[i];
        diagMax = std::max(diagMax, bi[i]);
    }
    double eMax = 0.0;
    for (int i = 0; i < m; ++i) {
        if (!std::isfinite(rowSum[i])) return inf;
        eMax = std::max(eMax, diagonalError * B[static_cast<std::size_t>(i) * m + i] + entryError * rowSum[i]);
    }
    if (!std::isfinite(trace) || !std::isfinite(eMax)) return inf;
    const double g = gammaUpper(m + 2.0);
    const double traceUp = inflated(trace, m);                        // a sum of m positive terms
    const double dB = inflated(g * (1.0 + 2.0 * g) * traceUp, 3.0);   // 1 / (1 - g) <= 1 + 2g
    const double e = inflated(eMax, m + 3.0);                         // each row sum: <= m terms, two products
    return inflated(dB + e, 1.0) + 1e-290;
}

double zMatrixLowerBound(const double* B, const double* d, int m, double target, int steps, double* work) {
    const double ninf = -std::numeric_limits<double>::infinity();
    if (m <= 0) return ninf;
    double* z = work;
    double* y = work + m;
    double s = ninf;
    for (int i = 0; i < m; ++i) {
        z[i] = 1.0;
        s = std::max(s, d[i]);
    }
    if (!std::isfinite(s)) return ninf;
    double best = ninf;
    for (int step = 0; step <= steps; ++step) {
        // y = O z over the lower triangle (o_ij = -B_ij >= 0).
        std::fill(y, y + m, 0.0);
        for (int i = 1; i < m; ++i) {
            const double* bi = B + static_cast<std::size_t>(i) * m;
            const double zi = z[i];
            double yi = 0.0;
            for (int j = 0; j < i; ++j) {
                const double o = -bi[j];
                if (!(o >= 0.0)) return ninf;  // not a Z-matrix (or NaN)
                yi += o * z[j];
                y[j] += o * zi;
            }
            y[i] += yi;
        }
        // mu = min_i (d_i - (O z)_i / z_i), every step rounded toward a smaller mu.
        double mu = std::numeric_limits<double>::infinity(), zmax = 0.0;
        for (int i = 0; i < m; ++i) {
            // 1e-290 covers the underflow of the products (entries here are O(1), z_i >= 1e-150).
            const double q = inflated((inflated(y[i], m) + 1e-290) / z[i], 1.0);
            const double t = d[i] - q;
            mu = std::min(mu, t - gammaUpper(1.0) * std::abs(t));
        }
        if (!std::isfinite(mu)) return best;
        best = std::max(best, mu);
        if (best >= target || step == steps) break;
        // z <- C z = (s - d_i) z_i + (O z)_i, scaled to max 1 (a positive scaling changes no ratio).
        for (int i = 0; i < m; ++i) {
            z[i] = (s - d[i]) * z[i] + y[i];
            zmax = std::max(zmax, z[i]);
        }
        if (!(zmax > 0.0) || !std::isfinite(zmax)) break;
        const double scale = 1.0 / zmax;
        for (int i = 0; i < m; ++i) {
            z[i] *= scale;
            if (!(z[i] > 1e-150)) return best;  // z must stay positive (and its quotients finite)
        }
    }
    return best;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
