// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Monomial bookkeeping for the moment relaxation: a graded basis, keys and products.
#ifndef FISHEYETRI_SRC_RELAXATION_MONOMIALS_HPP
#define FISHEYETRI_SRC_RELAXATION_MONOMIALS_HPP

#include <cstdint>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "enclosed.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** All monomials z^alpha in `numVars` variables of total degree <= maxDegree (maxDegree <= 4),
 * in graded order: index 0 is 1, indices 1..numVars are z_0..z_{numVars-1}, then degree 2, ...
 * A monomial's key is sum_k alpha_k 5^k; since every exponent is <= 4, the key of a product of
 * two monomials whose degrees add up to <= 4 is the sum of their keys. */
class MonomialBasis {
public:
    MonomialBasis(int numVars, int maxDegree);

    int numVars() const { return numVars_; }
    int maxDegree() const { return maxDegree_; }
    int size() const { return static_cast<int>(keys_.size()); }
    /** Number of monomials of degree <= d (a prefix of the basis). */
    int sizeUpToDegree(int d) const { return countUpTo_[d]; }
    int degree(int index) const { return degrees_[index]; }
    uint64_t key(int index) const { return keys_[index]; }
    /** Index of the monomial with this key, or -1. */
    int indexOfKey(uint64_t key) const;
    /** Index of z_a z_b ... given as the product of two basis monomials; -1 if degree > maxDegree. */
    int product(int i, int j) const;
    /** Index of the variable z_k (degree-1 monomial). */
    int variable(int k) const { return 1 + k; }
    /** Exponent of variable k in monomial `index`. */
    int exponent(int index, int k) const;

private:
    int numVars_, maxDegree_;
    std::vector<uint64_t> keys_;
    std::vector<int> degrees_;
    std::vector<int> countUpTo_;
    std::unordered_map<uint64_t, int> indexOfKey_;
};

/** Whether a coefficient is exactly zero (a structural zero of the polynomial). */
inline bool isZeroCoefficient(double c) { return c == 0.0; }
inline bool isZeroCoefficient(const Enclosed& c) { return c.isZero(); }

/** A polynomial of degree <= the basis' maxDegree, stored densely over the basis; T is double or
 * Enclosed (the coefficients with their distance to the exact ones, MomentRelaxation::build()). */
template <class T>
struct PolynomialOf {
    std::vector<T> coef;

    static PolynomialOf constant(const MonomialBasis& basis, const T& c) {
        PolynomialOf p;
        p.coef.assign(basis.size(), T(0.0));
        p.coef[0] = c;
        return p;
    }
    static PolynomialOf variable(const MonomialBasis& basis, int k, const T& scale = T(1.0)) {
        PolynomialOf p;
        p.coef.assign(basis.size(), T(0.0));
        p.coef[basis.variable(k)] = scale;
        return p;
    }
};
using Polynomial = PolynomialOf<double>;

/** a + b, a * s (a structural zero of b adds nothing). */
template <class T>
void addScaled(PolynomialOf<T>& a, const PolynomialOf<T>& b, const T& s) {
    for (size_t i = 0; i < a.coef.size(); ++i)
        if (!isZeroCoefficient(b.coef[i])) a.coef[i] += s * b.coef[i];
}
/** a * b; throws if the product's degree exceeds the basis' maxDegree. */
template <class T>
PolynomialOf<T> multiply(const MonomialBasis& basis, const PolynomialOf<T>& a, const PolynomialOf<T>& b) {
    PolynomialOf<T> out = PolynomialOf<T>::constant(basis, T(0.0));
    std::vector<int> nonzeroB;
    for (int j = 0; j < basis.size(); ++j)
        if (!isZeroCoefficient(b.coef[j])) nonzeroB.push_back(j);
    for (int i = 0; i < basis.size(); ++i) {
        if (isZeroCoefficient(a.coef[i])) continue;
        for (int j : nonzeroB) {
            const int k = basis.product(i, j);
            if (k < 0) throw std::logic_error("multiply: product degree exceeds the basis");
            out.coef[k] += a.coef[i] * b.coef[j];
        }
    }
    return out;
}
/** Highest degree with a coefficient whose magnitude exceeds 0 (-1 for the zero polynomial). */
int degreeOf(const MonomialBasis& basis, const Polynomial& p);
/** Value at z (size numVars). */
double evaluate(const MonomialBasis& basis, const Polynomial& p, const std::vector<double>& z);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
