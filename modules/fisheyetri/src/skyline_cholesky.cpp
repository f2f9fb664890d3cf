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
    inverse_.resize(m);
    setZero();
}

void SkylineMatrix::setZero() { std::fill(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(offset_[m_]), 0.0); }

bool SkylineMatrix::factor() {
    for (int i = 0; i < m_; ++i) {
        const int fi = first_[i];
        // Row i indexed by its absolute column k: ri[k], fi <= k <= i (ri stays inside data_:
        // offset_[i] >= i >= fi, every earlier row holding at least one entry).
        double* ri = data_.data() + offset_[i] - fi;
        for (int j = fi; j < i; ++j) {
            const int fj = first_[j];
            const double* rj = data_.data() + offset_[j] - fj;
            ri[j] = (ri[j] - interleavedDot(ri, rj, std::max(fi, fj), j)) * inverse_[j];
        }
        const double s = ri[i] - interleavedDot(ri, ri, fi, i);
        if (!(s > 0.0)) return false;
        const double d = std::sqrt(s);
        inverse_[i] = 1.0 / d;
        ri[i] = d;
    }
    for (int i = 0; i < m_; ++i)
        if (!std::isfinite(at(i, i))) return false;
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
