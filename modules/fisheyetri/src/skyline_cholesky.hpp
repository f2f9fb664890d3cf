// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// A symmetric matrix stored by its lower envelope (skyline), and its Cholesky factorization with
// the bits of the dense one of rigorous_pd.hpp.
#ifndef FISHEYETRI_SRC_SKYLINE_CHOLESKY_HPP
#define FISHEYETRI_SRC_SKYLINE_CHOLESKY_HPP

#include <cstddef>
#include <vector>

namespace cv {
namespace fisheyetri {
namespace detail {

/** A symmetric m x m matrix B held by its lower envelope: row i stores the columns first[i] .. i
 * (first[i] <= i), every entry left of first[i] being an exact zero.
 *
 * Why the envelope is enough, and why the factor has the dense factor's bits. The dense
 * factorization of choleskyProvesShiftedPd() (rigorous_pd.cpp) computes, column by column,
 *   r_jj = sqrt(b_jj - sum_{k<j} r_jk^2),   r_ij = (b_ij - sum_{k<j} r_ik r_jk) * (1 / r_jj)  (i > j),
 * each inner product by interleavedDot() (rigorous_pd.hpp). By induction over rows, r_ik is an
 * exact zero for k < first[i]: its b_ik is a (signed) zero and every product in its inner
 * product has a factor r_ik' with k' < k < first[i], so the numerator is a signed zero, and so is
 * the product by 1 / r_kk (Cholesky has no fill outside the envelope, George and Liu 1981). In
 * the inner product of r_ij the products with k < max(first[i], first[j]) are then exact zeros,
 * and interleavedDot(., ., k0, n) started at k0 = max(first[i], first[j]) assigns every other k
 * to the same partial sum as the dense one does, so it returns the same bits (a zero term leaves
 * a partial sum's bits unchanged). factor() visits the columns in the same order, and in column
 * j only the rows whose envelope holds j, each entry from the same operands by the same
 * operations, so every stored entry of the
 * factor, and the first pivot that is not positive (if any), are the dense factorization's of the
 * same matrix (test_certificate_pattern, SkylineCholesky.*: bit for bit). Cost: sum over the envelope's entries (i, j)
 * of j - max(first[i], first[j]), O(m w^2) for an envelope of width w; storage sum_i (i - first[i]
 * + 1). */
class SkylineMatrix {
public:
    /** Shape from first[0 .. m) (first[i] <= i; first[i] < 0 is taken as 0); the entries are
     * unspecified until setZero(). */
    void shape(const int* first, int m);
    int size() const { return m_; }
    int first(int i) const { return first_[i]; }
    /** Entry (i, j), first(i) <= j <= i. */
    double& at(int i, int j) { return data_[offset_[i] + static_cast<std::size_t>(j - first_[i])]; }
    double at(int i, int j) const { return data_[offset_[i] + static_cast<std::size_t>(j - first_[i])]; }
    /** Every stored entry to zero (the shape kept). */
    void setZero();
    /** B = R^T R in place (the lower envelope then holds R^T), the bits of the dense
     * factorization (header). False when a pivot is not positive or a diagonal entry of the
     * factor is not finite (choleskyProvesShiftedPd()'s test for success). */
    bool factor();
    std::size_t storedEntries() const { return data_.size() ? offset_[m_] : 0; }

private:
    int m_ = 0;
    std::vector<int> first_;
    std::vector<std::size_t> offset_;  //!< row i at data_[offset_[i]], m + 1 entries
    std::vector<int> columnStart_, columnRows_, fill_;  //!< column j's rows i > j in the envelope
    std::vector<double> data_;
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
