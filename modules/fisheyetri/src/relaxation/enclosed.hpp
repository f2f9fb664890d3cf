// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Midpoint-radius enclosures: the relaxation's coefficients as computed in floating point together
// with a proven bound on their distance to the exact ones (the coefficients of the same formulas in
// real arithmetic on the same double inputs).
#ifndef FISHEYETRI_SRC_RELAXATION_ENCLOSED_HPP
#define FISHEYETRI_SRC_RELAXATION_ENCLOSED_HPP

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace cv {
namespace fisheyetri {
namespace detail {

/** @brief A real number known to lie in [v - r, v + r].
 *
 * v is the value of the plain floating-point evaluation (the operators compute it with exactly the
 * operation the double code performs, round to nearest), r bounds the distance of the exact value of
 * the same expression from it. With u = 2^-53 and every operation rounded to nearest
 * (fl(a op b) = (a op b) / (1 + d), |d| <= u: Higham, Accuracy and Stability of Numerical
 * Algorithms, 2nd ed., eq. (2.5)), for exact x~ in x and y~ in y:
 *   x + y:  |x~ + y~ - fl(x.v + y.v)| <= x.r + y.r + |e|, e the sum's exact rounding error (TwoSum)
 *   x * y:  |x~ y~ - fl(x.v y.v)| <= |x.v| y.r + |y.v| x.r + x.r y.r + |e|, e the product's exact
 *           rounding error (TwoProduct; out of its range u |fl(x.v y.v)| + 2^-1074)
 *   x / y:  |x~ / y~ - fl(x.v / y.v)| <= (x.r + |x.v / y.v| y.r) / (|y.v| - y.r) + |x.v - v y.v| / |y.v|
 *           (|y.v| > y.r; |x.v / y.v| <= (1 + u) |fl(..)|; the remainder x.v - v y.v is exact)
 * (Knuth TAOCP 2, 4.2.2; Dekker, Numer. Math. 18 (1971) 224-242; Higham 2nd ed. Sec. 4.3.)
 *   max(c, x) for a double c: 1-Lipschitz, radius x.r.
 * The radius itself is evaluated in floating point and rounded up by up(): a sum of at most 7
 * nonnegative rounded terms is at least (1 - u)^7 of the exact one, and (1 + 2^-49) (1 - u)^8 > 1;
 * an absolute 2^-1000 covers underflow in the radius' own products. An exact operand (r = 0, e.g. a
 * double input) with an exact zero gives the exact zero (v = 0, r = 0), so a polynomial's structural
 * zeros stay zeros. */
struct Enclosed {
    double v = 0.0;  //!< the floating-point value
    double r = 0.0;  //!< |exact - v| <= r

    Enclosed() = default;
    Enclosed(double value) : v(value) {}  // NOLINT: a double input is exact
    Enclosed(double value, double radius) : v(value), r(radius) {}

    bool isZero() const { return v == 0.0 && r == 0.0; }
    double magnitude() const { return std::abs(v) + r; }  //!< >= |exact| up to one rounding (callers inflate)

    static double up(double s) {
        if (s == 0.0) return 0.0;
        return s * (1.0 + 0x1p-49) + 0x1p-1000;
    }
};

namespace enclosed_detail {
// The exact rounding error of a sum (Knuth's TwoSum): a + b = s + e exactly, s = fl(a + b).
inline double sumError(double a, double b, double s) {
    const double bb = s - a;
    return (a - (s - bb)) + (b - bb);
}
// The exact rounding error of a product (Dekker's TwoProduct with Veltkamp's split): a b = p + e
// exactly, p = fl(a b), when no intermediate overflows or underflows (|a|, |b|, |p| in
// [2^-480, 2^480] or a product of zero); else NaN (the caller falls back to u |p| + 2^-1074).
inline double productError(double a, double b, double p) {
    const auto inRange = [](double v) { return v == 0.0 || (std::abs(v) >= 0x1p-480 && std::abs(v) <= 0x1p480); };
    if (!inRange(a) || !inRange(b) || !inRange(p) || (p == 0.0 && a != 0.0 && b != 0.0))
        return std::numeric_limits<double>::quiet_NaN();
    const double split = 134217729.0;  // 2^27 + 1
    double t = split * a;
    const double ah = t - (t - a), al = a - ah;
    t = split * b;
    const double bh = t - (t - b), bl = b - bh;
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl;
}
}  // namespace enclosed_detail

// The roundings are taken exactly (TwoSum, TwoProduct: an exact operation, a product by 1 or a sum
// with 0, adds no radius), else bounded by u |result| (+ 2^-1074 for underflow).
inline Enclosed operator+(const Enclosed& x, const Enclosed& y) {
    const double v = x.v + y.v;
    const double e = std::isfinite(v) ? std::abs(enclosed_detail::sumError(x.v, y.v, v)) : std::numeric_limits<double>::infinity();
    return Enclosed(v, Enclosed::up(x.r + y.r + e));
}
inline Enclosed operator-(const Enclosed& x) { return Enclosed(-x.v, x.r); }
inline Enclosed operator-(const Enclosed& x, const Enclosed& y) { return x + (-y); }
inline Enclosed operator*(const Enclosed& x, const Enclosed& y) {
    const double v = x.v * y.v;
    double e = enclosed_detail::productError(x.v, y.v, v);
    if (std::isnan(e)) e = 0x1p-53 * std::abs(v) + 0x1p-1074;
    const double s = std::abs(x.v) * y.r + std::abs(y.v) * x.r + x.r * y.r + std::abs(e);
    return Enclosed(v, Enclosed::up(s));
}
/** +inf radius when the divisor's enclosure contains 0. */
inline Enclosed operator/(const Enclosed& x, const Enclosed& y) {
    const double v = x.v / y.v;
    const double den = (std::abs(y.v) - y.r) * (1.0 - 0x1p-49);
    if (!(den > 0.0)) return Enclosed(v, std::numeric_limits<double>::infinity());
    // The quotient's own rounding: x.v / y.v - v = (x.v - v y.v) / y.v, the remainder exact.
    const double p = v * y.v, pe = enclosed_detail::productError(v, y.v, p);
    const double rounding = std::isnan(pe) ? 0x1p-53 * std::abs(v) + 0x1p-1074 : std::abs((x.v - p) - pe) / std::abs(y.v);
    const double s = (x.r + std::abs(v) * (1.0 + 0x1p-51) * y.r) / den + rounding;
    return Enclosed(v, Enclosed::up(s));
}
inline Enclosed& operator+=(Enclosed& x, const Enclosed& y) { return x = x + y; }
inline Enclosed& operator-=(Enclosed& x, const Enclosed& y) { return x = x - y; }
inline Enclosed& operator*=(Enclosed& x, const Enclosed& y) { return x = x * y; }
inline Enclosed& operator/=(Enclosed& x, const Enclosed& y) { return x = x / y; }
/** max(c, x) for an exact c (1-Lipschitz). */
inline Enclosed maxWith(double c, const Enclosed& x) { return Enclosed(std::max(c, x.v), x.r); }

/** The radii of a relaxation's data: |A_k,e(exact) - A_k,e| <= A[k][e] for the e-th entry of
 * problem.A[k], likewise C (aligned with problem.C) and b, and the objective constant o_0. "Exact"
 * is the relaxation of MomentRelaxation::build()'s formulas in real arithmetic on its double inputs
 * (the snapped rays, the frame's x0, tau, sigma, eps, rho, dLow, dHigh, and r0_i = the double
 * frameDistance(x0, c_i)): the relaxation an exact verifier rebuilds (opencv2/fisheyetri/certificate.hpp (S4)). */
struct ProblemRadius {
    std::vector<std::vector<double>> A;
    std::vector<double> C;
    Eigen::VectorXd b;
    double objectiveConstant = 0.0;
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
