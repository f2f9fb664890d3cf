// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Graded monomial basis with additive keys (exponents <= 4, base 5).
#include "monomials.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

uint64_t power5(int k) {
    uint64_t p = 1;
    for (int i = 0; i < k; ++i) p *= 5;
    return p;
}

}  // namespace

MonomialBasis::MonomialBasis(int numVars, int maxDegree) : numVars_(numVars), maxDegree_(maxDegree) {
    if (numVars < 1 || numVars > 24 || maxDegree < 0 || maxDegree > 4)
        throw std::invalid_argument("MonomialBasis: need 1 <= numVars <= 24 and 0 <= maxDegree <= 4");
    countUpTo_.assign(maxDegree + 1, 0);
    std::vector<int> alpha(numVars, 0);
    // Degree by degree; inside a degree, lexicographic with z_0 first (z_0^d, z_0^{d-1} z_1, ...).
    for (int d = 0; d <= maxDegree; ++d) {
        std::function<void(int, int)> emit = [&](int var, int left) {
            if (var == numVars - 1) {
                alpha[var] = left;
                uint64_t key = 0;
                for (int k = 0; k < numVars; ++k) key += static_cast<uint64_t>(alpha[k]) * power5(k);
                indexOfKey_[key] = static_cast<int>(keys_.size());
                keys_.push_back(key);
                degrees_.push_back(d);
                return;
            }
            for (int e = left; e >= 0; --e) {
                alpha[var] = e;
                emit(var + 1, left - e);
            }
        };
        emit(0, d);
        countUpTo_[d] = static_cast<int>(keys_.size());
    }
}

int MonomialBasis::indexOfKey(uint64_t key) const {
    const auto it = indexOfKey_.find(key);
    return it == indexOfKey_.end() ? -1 : it->second;
}

int MonomialBasis::product(int i, int j) const {
    if (degrees_[i] + degrees_[j] > maxDegree_) return -1;
    return indexOfKey(keys_[i] + keys_[j]);
}

int MonomialBasis::exponent(int index, int k) const {
    return static_cast<int>((keys_[index] / power5(k)) % 5);
}

int degreeOf(const MonomialBasis& basis, const Polynomial& p) {
    int d = -1;
    for (int i = 0; i < basis.size(); ++i)
        if (p.coef[i] != 0.0 && basis.degree(i) > d) d = basis.degree(i);
    return d;
}

double evaluate(const MonomialBasis& basis, const Polynomial& p, const std::vector<double>& z) {
    double sum = 0.0;
    for (int i = 0; i < basis.size(); ++i) {
        if (p.coef[i] == 0.0) continue;
        double term = p.coef[i];
        for (int k = 0; k < basis.numVars(); ++k) term *= std::pow(z[k], basis.exponent(i, k));
        sum += term;
    }
    return sum;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
