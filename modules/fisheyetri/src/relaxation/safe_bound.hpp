// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// A lower bound from an inexact solution of the SOS side, valid whatever the solver's accuracy.
#ifndef FISHEYETRI_SRC_RELAXATION_SAFE_BOUND_HPP
#define FISHEYETRI_SRC_RELAXATION_SAFE_BOUND_HPP

#include <Eigen/Core>

#include "sdp/sdp.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** What the safe bound is made of (scaled units f / tau^2), for diagnosis and tests. */
struct SafeBoundTerms {
    double primal = 0.0;          //!< <C, X'> of the repaired X'
    double residualTerm = 0.0;    //!< sum_k |r'_k| Ybar_k, r' = b - A(X')
    double eigenvalueTerm = 0.0;  //!< sum_j max(0, -lambda_min(X'_j)) Tbar_j, with a round-off margin
    double roundoffTerm = 0.0;    //!< a margin for the round-off of <C, X'>
    double residualBefore = 0.0;  //!< max_k |r_k| before the repair
    double residualAfter = 0.0;   //!< max_k |r'_k| after it
    bool repaired = false;        //!< the scaled repair ran (its system could be factorized)
};

/**
 * @brief Upper bound on the value of (D), max b^T y over the moments y of the true minimizer,
 * from an inexact primal X (the Gram matrices and multipliers).
 *
 * Let z* be a global minimizer and y* = y(z*) its moments. y* is feasible for (D): Z* = C - A^T y*
 * is the moment and localizing matrices at a point of the feasible set, psd. For any X with
 * r = b - A(X),
 *   b^T y* = <C, X> - <Z*, X> + r^T y* <= <C, X> + sum_k |r_k| Ybar_k + sum_j max(0, -lambda_min(X_j)) Tbar_j,
 * where Ybar_k >= |y*_k| and Tbar_j >= tr Z*_j are a priori bounds over a box known to contain z*
 * (the momentBound argument: Ybar per solver variable, from MomentRelaxation::momentBounds()).
 * The solver's X has a residual r ~ its tolerance, which the a priori bounds (degree-4 monomials
 * of a box) would magnify; so X is first repaired in the X-scaled metric,
 * X' = X + X S X, S = sum_k w_k A_k, (<A_k, X A_l X>)_kl w = r, which keeps X' psd when the
 * correction is small relative to X (the Gram matrix's kernel at the optimum stays a kernel, where
 * an unscaled projection would make it indefinite), and leaves r' at round-off.
 * The eigenvalue term is also taken per eigenvector, the smaller of the two:
 *   <Z*, X> >= -sum_{i: lambda_i < m} (m - lambda_i) min(|v_i^T C v_i| + sum_k |v_i^T A_k v_i| Ybar_k, Tbar |v_i|^2)
 * over the computed eigenpairs (lambda_i, v_i) of each block (m the eigensolver's error margin:
 * X + sum_i (m - lambda_i) v_i v_i^T is psd), since v^T Z* v = v^T C v - sum_k y*_k v^T A_k v. Where
 * a projected Gram matrix leaves the cone it does so in the optimum's kernel, the span of t(z*), of
 * low degree, which the box's degree-4 moments (most of Tbar) barely weigh: 3-500 times smaller than
 * lambda_min Tbar on the similarity run's misses (sdp_method.hpp).
 *
 * @return the upper bound on (D)'s value at y*, i.e. objectiveConstant minus it is a lower bound
 * of f / tau^2; +inf when no finite bound follows (non-finite data, unbounded box).
 * @param evaluated if not null, receives the primal (X', x'_LP) whose bound is returned (an
 * exported certificate's, opencv2/fisheyetri/certificate.hpp (S5)).
 * @param repair false: no repair and no projection, the bound of `solution`'s X as given (its
 * symmetrized blocks); verifyCertificate() re-evaluates an exported X' so.
 */
double safeDualUpperBound(const sdp::Problem& problem, const sdp::Solution& solution, const Eigen::VectorXd& momentBound,
                          SafeBoundTerms* terms = nullptr, sdp::Solution* evaluated = nullptr, bool repair = true);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
