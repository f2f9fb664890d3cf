// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#include "rigorous_pd.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "linalg.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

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
    if (!choleskyInPlace(B, m)) return inf;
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
