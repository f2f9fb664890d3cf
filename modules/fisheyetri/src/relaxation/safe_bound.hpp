// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// A lower bound from an inexact solution of the SOS side, valid whatever the solver's accuracy.
#ifndef FISHEYETRI_SRC_RELAXATION_SAFE_BOUND_HPP
#define FISHEYETRI_SRC_RELAXATION_SAFE_BOUND_HPP

#include <vector>

#include <Eigen/Core>

#include "enclosed.hpp"
#include "sdp/sdp.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** A PSD block's proven completion: X'_j + sum_i s_i v_i v_i^T + diag(t) is positive semi-definite
 * (proven: safeDualUpperBound()'s (E1)/(E2)); s empty for (E1). Exported with an SDP certificate so
 * that a verifier can check the same completion (opencv2/fisheyetri/certificate.hpp (S5)). */
struct EigenvalueShift {
    Eigen::VectorXd t;  //!< the diagonal (size of the block)
    std::vector<double> s;
    Eigen::MatrixXd V;  //!< size x s.size(): the v_i
};

/** What the safe bound is made of (scaled units f / tau^2), for diagnosis and tests. */
struct SafeBoundTerms {
    double primal = 0.0;          //!< <C, X'> of the repaired X'
    double residualTerm = 0.0;    //!< sum_k |r'_k| Ybar_k, r' = b - A(X')
    double eigenvalueTerm = 0.0;  //!< sum_j max(0, -lambda_min(X'_j)) Tbar_j, with a round-off margin
    double roundoffTerm = 0.0;    //!< a margin for the round-off of <C, X'>
    double residualBefore = 0.0;  //!< max_k |r_k| before the repair
    double residualAfter = 0.0;   //!< max_k |r'_k| after it
    bool repaired = false;        //!< the scaled repair ran (its system could be factorized)
    std::vector<EigenvalueShift> shifts;  //!< per PSD block, the completion the eigenvalue term used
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
 * The eigenvalue term is proven, never read off computed eigenpairs: for block j,
 *   (E1) X_j + t I proven psd (a floating-point Cholesky of the stored X_j + g I that runs to
 *        completion: lambda_min >= -delta_chol, rigorous_pd.hpp, with g's rounding e_row by
 *        Gershgorin; t = g + delta_chol + e_row) gives <Z*, X_j> >= -t tr Z* >= -t Tbar_j;
 *   (E2) X_j + sum_i s_i v_i v_i^T + t I proven psd the same way (v_i the computed eigenvectors with
 *        eigenvalues below the margin m = 16 size eps ||X_j||, s_i = m - lambda_i, exact as the
 *        doubles stored; the stored sum's rounding, gamma_(k+4) of |X_ab| + sum_i s_i |v_ia v_ib|,
 *        in e_row) gives
 *        <Z*, X_j> >= -sum_i s_i min(|v_i^T C v_i| + sum_k |v_i^T A_k v_i| Ybar_k, Tbar |v_i|^2) - t Tbar_j,
 *        since v^T Z* v = v^T C v - sum_k y*_k v^T A_k v and v^T Z* v <= tr Z* |v|^2;
 * the smaller of the two is taken (g from 0 up a ladder of multiples of m until a factorization
 * succeeds; +inf when none does). Where
 * a projected Gram matrix leaves the cone it does so in the optimum's kernel, the span of t(z*), of
 * low degree, which the box's degree-4 moments (most of Tbar) barely weigh: 3-500 times smaller than
 * lambda_min Tbar on the similarity run's misses (sdp_method.hpp).
 *
 * The data: with `radius` (MomentRelaxation::build()'s ProblemRadius), the bound is that of the exact
 * relaxation A~, b~, C~ within the radii of the stored one: U charges
 *   <C~, X> <= <C, X> + sum_e rC_e |X_e|,   |r~_k| <= |r_k| + rb_k + sum_e rA_k,e |X_e|,
 * (off-diagonal entries twice), and Tbar, v^T Z* v with |C| + rC and |A| + rA in place of |C|, |A|.
 * Without it (planted SDPs) the stored data are the exact ones. Every sum is rounded up (gamma_k,
 * rigorous_pd.hpp); <C, X> itself within gamma_(|C| + 2) of its magnitudes.
 *
 * @return the upper bound on (D)'s value at y*, i.e. objectiveConstant minus it is a lower bound
 * of f / tau^2; +inf when no finite bound follows (non-finite data, unbounded box).
 * @param evaluated if not null, receives the primal (X', x'_LP) whose bound is returned (an
 * exported certificate's, opencv2/fisheyetri/certificate.hpp (S5)).
 * @param repair false: no repair and no projection, the bound of `solution`'s X as given (its
 * symmetrized blocks); verifyCertificate() re-evaluates an exported X' so.
 */
double safeDualUpperBound(const sdp::Problem& problem, const sdp::Solution& solution, const Eigen::VectorXd& momentBound,
                          SafeBoundTerms* terms = nullptr, sdp::Solution* evaluated = nullptr, bool repair = true,
                          const ProblemRadius* radius = nullptr);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
