// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Monomial bookkeeping for the moment relaxation: a graded basis, keys and products.
#ifndef FISHEYETRI_SRC_RELAXATION_MONOMIALS_HPP
#define FISHEYETRI_SRC_RELAXATION_MONOMIALS_HPP

#include <cstdint>
#include <unordered_map>
#include <vector>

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

/** A polynomial of degree <= the basis' maxDegree, stored densely over the basis. */
struct Polynomial {
    std::vector<double> coef;

    static Polynomial constant(const MonomialBasis& basis, double c);
    static Polynomial variable(const MonomialBasis& basis, int k, double scale = 1.0);
};

/** a + b, a * s. */
void addScaled(Polynomial& a, const Polynomial& b, double s);
/** a * b; throws if the product's degree exceeds the basis' maxDegree. */
Polynomial multiply(const MonomialBasis& basis, const Polynomial& a, const Polynomial& b);
/** Highest degree with a coefficient whose magnitude exceeds 0 (-1 for the zero polynomial). */
int degreeOf(const MonomialBasis& basis, const Polynomial& p);
/** Value at z (size numVars). */
double evaluate(const MonomialBasis& basis, const Polynomial& p, const std::vector<double>& z);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
