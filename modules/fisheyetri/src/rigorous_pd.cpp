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

/** Cholesky B = R^T R in place on the lower triangle of the row-major m x m array (as
 * choleskyInPlace(), linalg.hpp: r_ij = (b_ij - sum_k r_ik r_jk) * (1 / r_jj)), the inner products
 * by interleavedDot() (four interleaved partial sums, independent chains: about 1.3x the single
 * running sum at m = 120, measured; any order of evaluation keeps Higham's Lemma 8.4 and so
 * Theorem 10.3, header). False when a pivot is not positive. */
bool choleskyInPlaceInterleaved(double* A, int m) {
    for (int j = 0; j < m; ++j) {
        double* rj = A + static_cast<std::size_t>(j) * m;
        const double s = rj[j] - interleavedDot(rj, rj, 0, j);
        if (!(s > 0.0)) return false;
        const double d = std::sqrt(s), inv = 1.0 / d;
        rj[j] = d;
        for (int i = j + 1; i < m; ++i) {
            double* ri = A + static_cast<std::size_t>(i) * m;
            ri[j] = (ri[j] - interleavedDot(ri, rj, 0, j)) * inv;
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
    return shiftedPdDeltaFromSums(trace, eMax, m);
}

double shiftedPdDeltaFromSums(double trace, double eMax, int m) {
    if (!std::isfinite(trace) || !std::isfinite(eMax)) return std::numeric_limits<double>::infinity();
    const double g = gammaUpper(m + 2.0);
    const double traceUp = inflated(trace, m);                        // a sum of m positive terms
    const double dB = inflated(g * (1.0 + 2.0 * g) * traceUp, 3.0);   // 1 / (1 - g) <= 1 + 2g
    const double e = inflated(eMax, m + 3.0);                         // each row sum: <= m terms, two products
    return inflated(dB + e, 1.0) + 1e-290;
}

double zMatrixLowerBound(const double* B, const double* d, int m, double target, int steps, double* work) {
    // y = O z over the lower triangle (o_ij = -B_ij >= 0).
    return zMatrixLowerBoundOf(d, m, target, steps, work, [B, m](const double* z, double* y) {
        std::fill(y, y + m, 0.0);
        for (int i = 1; i < m; ++i) {
            const double* bi = B + static_cast<std::size_t>(i) * m;
            const double zi = z[i];
            double yi = 0.0;
            for (int j = 0; j < i; ++j) {
                const double o = -bi[j];
                if (!(o >= 0.0)) return false;  // not a Z-matrix (or NaN)
                yi += o * z[j];
                y[j] += o * zi;
            }
            y[i] += yi;
        }
        return true;
    });
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
