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
    if (!choleskyInPlaceInterleaved(B, m)) return inf;
    for (int i = 0; i < m; ++i)
        if (!std::isfinite(B[static_cast<std::size_t>(i) * m + i])) return inf;
    const double g = gammaUpper(m + 2.0);
    const double traceUp = inflated(trace, m);                        // a sum of m positive terms
    const double dB = inflated(g * (1.0 + 2.0 * g) * traceUp, 3.0);   // 1 / (1 - g) <= 1 + 2g
    const double e = inflated(eMax, m + 3.0);                         // each row sum: <= m terms, two products
    return inflated(dB + e, 1.0) + 1e-290;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
