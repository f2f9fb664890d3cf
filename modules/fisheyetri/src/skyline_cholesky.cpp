// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Envelope (skyline) storage and Cholesky factorization (skyline_cholesky.hpp).
#include "skyline_cholesky.hpp"

#include <algorithm>
#include <cmath>

#include "rigorous_pd.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

void SkylineMatrix::shape(const int* first, int m) {
    m_ = m;
    // resize() keeps the capacity: no allocation once the largest shape has been seen.
    first_.resize(m);
    offset_.resize(static_cast<std::size_t>(m) + 1);
    offset_[0] = 0;
    for (int i = 0; i < m; ++i) {
        first_[i] = std::min(std::max(first[i], 0), i);
        offset_[i + 1] = offset_[i] + static_cast<std::size_t>(i - first_[i] + 1);
    }
    data_.resize(offset_[m]);
    // Column j's rows below the diagonal: the i > j with first[i] <= j, ascending (a counting
    // sort of the envelope by column).
    columnStart_.assign(static_cast<std::size_t>(m) + 1, 0);
    for (int i = 0; i < m; ++i)
        for (int j = first_[i]; j < i; ++j) ++columnStart_[j + 1];
    for (int j = 0; j < m; ++j) columnStart_[j + 1] += columnStart_[j];
    columnRows_.resize(columnStart_[m]);
    fill_.assign(columnStart_.begin(), columnStart_.end() - 1);
    for (int i = 0; i < m; ++i)
        for (int j = first_[i]; j < i; ++j) columnRows_[fill_[j]++] = i;
}

void SkylineMatrix::setZero() { std::fill(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(offset_[m_]), 0.0); }

bool SkylineMatrix::factor() {
    // Column by column as the dense factorization (its entries of a column are independent, which
    // keeps the pipeline full; row by row each entry waited for its left neighbour).
    for (int j = 0; j < m_; ++j) {
        const int fj = first_[j];
        // Row j indexed by its absolute column k: rj[k], fj <= k <= j (rj stays inside data_:
        // offset_[j] >= j >= fj, every earlier row holding at least one entry).
        double* rj = data_.data() + offset_[j] - fj;
        const double s = rj[j] - interleavedDot(rj, rj, fj, j);
        if (!(s > 0.0)) return false;
        const double d = std::sqrt(s), inv = 1.0 / d;
        rj[j] = d;
        for (int c = columnStart_[j]; c < columnStart_[j + 1]; ++c) {
            const int i = columnRows_[c], fi = first_[i];
            double* ri = data_.data() + offset_[i] - fi;
            ri[j] = (ri[j] - interleavedDot(ri, rj, std::max(fi, fj), j)) * inv;
        }
    }
    for (int i = 0; i < m_; ++i)
        if (!std::isfinite(at(i, i))) return false;
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
