// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Small dense Cholesky factorizations shared by the local solvers and the certificates.
#ifndef FISHEYETRI_SRC_LINALG_HPP
#define FISHEYETRI_SRC_LINALG_HPP

#include <cmath>
#include <cstddef>

#include <Eigen/Core>

namespace cv {
namespace fisheyetri {
namespace detail {

/** Cholesky factor of a symmetric 3x3 matrix A = R R^T (R lower), unrolled: Eigen's generic LLT
 * path costs several times more for 3x3. The reciprocals of the pivots are kept, so that a
 * factorization costs three divisions and a solve none. ok is false when a pivot is not
 * positive (or its reciprocal not finite). */
struct Chol3 {
    double l10 = 0, l20 = 0, l21 = 0, i00 = 0, i11 = 0, i22 = 0;  //!< below the diagonal; 1 / pivots
    bool ok = false;
    explicit Chol3(const Eigen::Matrix3d& A) {
        const double a00 = A(0, 0);
        if (!(a00 > 0.0)) return;
        i00 = 1.0 / std::sqrt(a00);
        l10 = A(1, 0) * i00;
        l20 = A(2, 0) * i00;
        const double d1 = A(1, 1) - l10 * l10;
        if (!(d1 > 0.0)) return;
        i11 = 1.0 / std::sqrt(d1);
        l21 = (A(2, 1) - l20 * l10) * i11;
        const double d2 = A(2, 2) - l20 * l20 - l21 * l21;
        if (!(d2 > 0.0)) return;
        i22 = 1.0 / std::sqrt(d2);
        ok = std::isfinite(i00) && std::isfinite(i11) && std::isfinite(i22);
    }
    /** A^{-1} b (valid when ok). */
    Eigen::Vector3d solve(const Eigen::Vector3d& b) const {
        const double y0 = b(0) * i00, y1 = (b(1) - l10 * y0) * i11, y2 = (b(2) - l20 * y0 - l21 * y1) * i22;
        const double x2 = y2 * i22, x1 = (y1 - l21 * x2) * i11, x0 = (y0 - l10 * x1 - l20 * x2) * i00;
        return Eigen::Vector3d(x0, x1, x2);
    }
};

/** A^{-1} b for a symmetric positive definite 3x3 A through its Cholesky factor, in Eigen 3.4's
 * LLT<Matrix3d> order of operations (bit for bit its solve(), test_algebraic.cpp checks it),
 * without its L1 norm and generic loops. False when a pivot is not positive. */
inline bool lltSolve3(const Eigen::Matrix3d& A, const Eigen::Vector3d& b, Eigen::Vector3d* x) {
    const double a00 = A(0, 0);
    if (!(a00 > 0.0)) return false;
    const double l00 = std::sqrt(a00), l10 = A(1, 0) / l00, l20 = A(2, 0) / l00;
    const double d1 = A(1, 1) - l10 * l10;
    if (!(d1 > 0.0)) return false;
    const double l11 = std::sqrt(d1), l21 = (A(2, 1) - l20 * l10) / l11;
    const double d2 = A(2, 2) - (l20 * l20 + l21 * l21);
    if (!(d2 > 0.0)) return false;
    const double l22 = std::sqrt(d2);
    const double y0 = b(0) / l00, y1 = (b(1) - l10 * y0) / l11, y2 = (b(2) - (l20 * y0 + l21 * y1)) / l22;
    const double x2 = y2 / l22, x1 = (y1 - l21 * x2) / l11, x0 = (y0 - (l10 * x1 + l20 * x2)) / l00;
    *x = Eigen::Vector3d(x0, x1, x2);
    return true;
}

/** In-place Cholesky A = R R^T of the m x m row-major symmetric matrix (lower triangle used; the
 * factor overwrites it). Returns false when a pivot is not positive, i.e. A is not (numerically)
 * positive definite. */
inline bool choleskyInPlace(double* A, int m) {
    for (int j = 0; j < m; ++j) {
        double* rj = A + static_cast<std::size_t>(j) * m;
        double s = rj[j];
        for (int k = 0; k < j; ++k) s -= rj[k] * rj[k];
        if (!(s > 0.0)) return false;
        const double d = std::sqrt(s), inv = 1.0 / d;
        rj[j] = d;
        for (int i = j + 1; i < m; ++i) {
            double* ri = A + static_cast<std::size_t>(i) * m;
            double t = ri[j];
            for (int k = 0; k < j; ++k) t -= ri[k] * rj[k];
            ri[j] = t * inv;
        }
    }
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
