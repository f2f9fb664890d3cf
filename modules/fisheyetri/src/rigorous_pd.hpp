// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Floating-point error bounds that turn the certificates' double-precision tests into proofs: a
// Cholesky factorization that, when it runs to completion, proves a lower bound on the smallest
// eigenvalue, and the gamma_k constants of a priori rounding-error analysis.
#ifndef FISHEYETRI_SRC_RIGOROUS_PD_HPP
#define FISHEYETRI_SRC_RIGOROUS_PD_HPP

#include <algorithm>
#include <cmath>
#include <limits>

namespace cv {
namespace fisheyetri {
namespace detail {

/** The unit round-off of double, u = 2^-53 (IEEE 754 binary64, round to nearest). */
constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2.0;

/** An upper bound of gamma_k = k u / (1 - k u) (Higham, Accuracy and Stability of Numerical
 * Algorithms, 2nd ed., Lemma 3.1: a product of k factors (1 + d_i)^{+-1}, |d_i| <= u, is 1 + t
 * with |t| <= gamma_k), rounded up: it is meant to multiply nonnegative quantities. +inf when
 * k u >= 1/2. Without a division: 1 / (1 - t) <= 1 + 2t for t <= 1/2, and 8u more covers the
 * three roundings of ku (1 + 2ku + 8u) (ku itself is exact: u is a power of 2). */
inline double gammaUpper(double k) {
    const double ku = k * kUnitRoundoff;
    if (!(ku < 0.5)) return std::numeric_limits<double>::infinity();
    return ku * (1.0 + 2.0 * ku + 8.0 * kUnitRoundoff);
}

/** x (>= 0) times (1 + gamma_k), rounded up: an upper bound of an exact nonnegative quantity whose
 * computed value x carries at most k roundings (relative). (fl(1 + g) and the product lose at
 * most 2u; gamma_{k+3} - gamma_k >= 3u pays for it.) */
inline double inflated(double x, double k) { return x * (1.0 + gammaUpper(k + 3.0)); }

/** x (>= 0) times (1 - gamma_k), rounded down: the matching lower bound. */
inline double deflated(double x, double k) { return x * (1.0 - gammaUpper(k + 3.0)); }

/** @brief Proves lambda_min(M) >= -delta for an exact symmetric M from a floating-point Cholesky
 * factorization of its stored approximation B (Rump, BIT 46 (2006) 433-452; Higham Thm 10.3).
 *
 * B is m x m, the lower triangle of a row-major array (the upper one is not read), factored in
 * place. Its entries relate to the exact matrix by |M_ij - B_ij| <= entryError |B_ij| (off the
 * diagonal) and |M_ii - B_ii| <= diagonalError |B_ii| (the rounding of forming B from M's data;
 * 0 when B holds M exactly). If the factorization runs to completion (every pivot positive and
 * finite), then with t = sum_i B_ii:
 *  - Higham Thm 10.3 (Demmel): the computed factor is exact for B + dB, |dB| <= gamma_{m+1} |R^T||R|,
 *    for r_ij computed by one division by r_jj, whatever the order in which each inner product
 *    sum_k r_ik r_jk is evaluated (Lemma 8.4, on which the theorem rests, holds "no matter what
 *    the order of evaluation"; here four interleaved partial sums); the factorization multiplies
 *    by the reciprocal, one more rounding per entry, so gamma_{m+2}. With d_i = ||column i of R||,
 *    (|R^T||R|)_ij <= d_i d_j and sum d_i^2 = tr(B + dB) <= t / (1 - gamma_{m+2}), hence
 *    ||dB||_2 <= || |dB| ||_2 <= gamma_{m+2} ||d d^T||_2 <= gamma_{m+2} t / (1 - gamma_{m+2});
 *  - B + dB = R^T R >= 0, so lambda_min(B) >= -||dB||_2;
 *  - M - B = E, ||E||_2 <= max_i sum_j |E_ij| <= max_i (diagonalError |B_ii| + entryError sum_{j != i} |B_ij|);
 *  - so lambda_min(M) >= -(||dB||_2 + ||E||_2) =: -delta (Weyl), delta evaluated rounding up
 *    (the sums of at most m terms by inflated(.., m + 2)); underflow is covered by an absolute
 *    1e-290 (entries here are O(1); the bound then holds with gradual underflow too).
 * @return delta (>= 0, finite) on success; +inf when a pivot is not positive or an entry is not
 *         finite (nothing is proved, and B is left partly factored).
 */
double choleskyProvesShiftedPd(double* B, int m, double entryError, double diagonalError);

/** @brief The delta that choleskyProvesShiftedPd() returns on success (the same bits), without
 * factoring: from the trace and the off-diagonal absolute row sums of B alone. +inf when a
 * diagonal entry of B is not positive or an entry is not finite. B is not modified. */
double choleskyShiftedPdDelta(const double* B, int m, double entryError, double diagonalError);

/** @brief Proves lambda_min(M) >= mu for a symmetric Z-matrix from one positive vector
 * (Collatz-Wielandt), in O(m^2).
 *
 * M is m x m with diagonal d_i and off-diagonal entries -o_ij <= 0, o_ij = -B_ij read from the
 * lower triangle of the row-major array B (j < i; the diagonal and the upper triangle of B are not
 * read), d and o held exactly by the stored doubles. For every z > 0, with s = max_i d_i, the
 * nonnegative C = s I - M has rho(C) <= max_i (C z)_i / z_i (Collatz-Wielandt), rho(C) =
 * lambda_max(C) (C symmetric and nonnegative: Perron-Frobenius), so
 *   lambda_min(M) = s - lambda_max(C) >= min_i (M z)_i / z_i = min_i (d_i - (O z)_i / z_i).
 * Rounding (u = 2^-53): (O z)_i is a sum of at most m - 1 nonnegative products, so its exact value
 * is at most fl((O z)_i) (1 + gamma_{m+3}) (inflated(., m)); the quotient by z_i one more rounding
 * up; d_i - q_i one rounding, taken down. Hence mu = min_i deflated-down(d_i - q_i^up) is a lower
 * bound of the exact lambda_min(M).
 *
 * z: a few power steps z <- C z from z = 1 (C's Perron vector is M's lowest eigenvector), each
 * step one product O z, the bound evaluated at every step and the loop left as soon as it reaches
 * `target` (or after `steps` steps). Returns the best mu seen (-inf when nothing is finite or an
 * o_ij is negative). work: 3m doubles of scratch. */
double zMatrixLowerBound(const double* B, const double* d, int m, double target, int steps, double* work);

/** zMatrixLowerBound() with the product y = O z given by the caller (the same bound, the same
 * steps, the same roundings): product(z, y) writes y_i = (O z)_i for the m x m nonnegative O and
 * returns false when an o_ij is negative or NaN (not a Z-matrix: -inf). zMatrixLowerBound() is
 * this with the product over the lower triangle of B; a sparse M passes its pairs'
 * (certificate_pattern.cpp). The rounding argument above needs only that each fl((O z)_i) is a
 * recursive sum of at most m - 1 nonnegative products o_ij z_j, in any order. */
template <class Product>
double zMatrixLowerBoundOf(const double* d, int m, double target, int steps, double* work, Product&& product);

/** The delta of choleskyProvesShiftedPd() from its two sums: trace = the computed sum of B's m
 * diagonal entries (all positive), eMax = max_i of the computed diagonalError B_ii + entryError
 * (sum_{j != i} |B_ij|). Both sums are inflated for any order of summation (a recursive sum of m
 * positive terms in any order is within gamma_{m-1} of the exact one), so the bound holds
 * whatever order the caller summed in; choleskyShiftedPdDelta() sums B's lower triangle row by
 * row. +inf when a sum is not finite. */
double shiftedPdDeltaFromSums(double trace, double eMax, int m);

/** sum_{k0 <= k < n} a_k b_k, rounded exactly as the Cholesky of choleskyProvesShiftedPd() rounds
 * its inner products sum_{k < n} a_k b_k when a_k b_k = 0 for k < k0: four interleaved partial
 * sums s_(k mod 4) over the k below the largest multiple of 4 <= n, the remaining k in s_0, then
 * (s_0 + s_1) + (s_2 + s_3) (a term that is an exact zero leaves a partial sum's bits as they are:
 * x + (+-0) = x for x != -0, and no partial sum is -0). For the envelope Cholesky
 * (skyline_cholesky.hpp), which skips the zeros. a[k] and b[k] must be readable for k from k0
 * rounded down to a multiple of 4 (when k0 is below the largest multiple of 4 <= n). */
inline double interleavedDot(const double* a, const double* b, int k0, int n) {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    const int blocked = n - n % 4;
    int k = k0;
    if (k < blocked) {
        // The block of 4 holding k0, its terms below k0 replaced by +0 (selected, not multiplied:
        // a[k], b[k] below k0 may be any double; they are read, in bounds of the caller's arrays
        // by the contract below, but not used), without a branch on k0's alignment.
        const int kb = k0 - (k0 & 3);
        s0 += kb >= k0 ? a[kb] * b[kb] : 0.0;
        s1 += kb + 1 >= k0 ? a[kb + 1] * b[kb + 1] : 0.0;
        s2 += kb + 2 >= k0 ? a[kb + 2] * b[kb + 2] : 0.0;
        s3 += a[kb + 3] * b[kb + 3];
        k = kb + 4;
        for (; k + 4 <= blocked; k += 4) {
            s0 += a[k] * b[k];
            s1 += a[k + 1] * b[k + 1];
            s2 += a[k + 2] * b[k + 2];
            s3 += a[k + 3] * b[k + 3];
        }
    }
    for (; k < n; ++k) s0 += a[k] * b[k];
    return (s0 + s1) + (s2 + s3);
}

template <class Product>
double zMatrixLowerBoundOf(const double* d, int m, double target, int steps, double* work, Product&& product) {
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
        if (!product(static_cast<const double*>(z), y)) return ninf;  // not a Z-matrix (or NaN)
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

#endif
