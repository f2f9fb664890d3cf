// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1 with baseline-weighted least-norm multipliers restricted to a sparse pattern of
// view pairs (band b + k hubs, multiplier_pattern.hpp), solved by a structured (arrowhead)
// Cholesky: METHOD_AUTO's cheap first attempt on forward motion (issue 28).
#ifndef FISHEYETRI_SRC_CERTIFICATE_SPARSE_HPP
#define FISHEYETRI_SRC_CERTIFICATE_SPARSE_HPP

#include <vector>

#include "certificate.hpp"
#include "multiplier_pattern.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Certificate 1 (the same relaxation, Lagrangian, inequality and floating-point decision as
 * lagrangianCertificate() and weightedLagrangianBoundAt()) with coplanarity multipliers l_ij that
 * are zero outside the pattern P.
 *
 * Certified inequality (certificate.hpp): for every x in R^3 (also behind the cameras)
 *   f(x) >= f* + e/n - ||r||^2 / (2 n tau),   tau <= lambda_min(L(l)), r = L(l) u* - w,
 * which holds for every symmetric choice of l; certified when tau > 0 and the slack is <=
 * options.relTol f* + options.absTol, every term inflated by its round-off as in certificate 1.
 * The decision is certificate 1's on the dense row-major n x n upper triangle (zeros outside P):
 * lagrangianBoundWithPattern() (O(|P|), the same bits as lagrangianBoundWithMultipliers() on the
 * same entries: certificate.hpp), or lagrangianBoundWithMultipliers() itself when P holds more
 * than two thirds of the pairs, where the pattern's bookkeeping costs more than the pairs it skips
 * (bench_certificate_pattern: 0.74x at 10-15 views with 4 hubs, 91% of the pairs). Nothing proven
 * here rests on the solve below, whose rounding (or outright error) only enlarges r, which the
 * decision computes from l from scratch. A zero l_ij is an ordinary choice of multiplier, so the
 * pattern changes what can be proven, never soundness.
 *
 * The choice. As in certificate_weighted.hpp, with unknowns m_ij = l_ij |d_ij| for (i, j) in P
 * only: minimize sum_{ij in P} m_ij^2 subject to the 2n stationarity equations A m = b, written in
 * a basis E_i = [e1_i, e2_i] of the plane normal to u_i: pair (i, j)'s column of A holds
 * a_ij = E_i^T (d^_ij x u_j) in block i and a_ji = E_j^T (d^_ji x u_i) in block j (d^ = d/|d|),
 * and b_i = -E_i^T w_i. The least-norm solution is m = A^T y with (A A^T + eps I) y = b, eps =
 * 1e-12 trace(A A^T) / (2n) (the same light Tikhonov term as the full weighted multipliers, here
 * on the restricted system, for the three null directions at a stationary point). With raw
 * entries r_ij = E_i^T (d_ij x u_j) and k_ij = 1 / |d_ij|^2, the normal matrix N = A A^T has
 *   N_ii = sum_{j: ij in P} k_ij r_ij r_ij^T,   N_ij = k_ij r_ij r_ji^T (ij in P),  0 otherwise,
 * 2 x 2 blocks; and l_ij = m_ij / |d_ij| = k_ij (r_ij.y_i + r_ji.y_j). Assembled pair by pair:
 * O(|P|).
 *
 * The structured solve. Number the views by the pattern's elimination order (non-hubs along the
 * track, then the 2k hubs). Block row p of N is then nonzero only from column f(p) = max(0, p - b)
 * (a non-hub: its partners are the non-hubs within b places and the hubs, which come later) or
 * f(p) = 0 (a hub: paired with everyone), up to the diagonal. That is an envelope (profile)
 * matrix, and Cholesky N = R R^T creates no fill outside an envelope: R_pq for q < p is
 *   R_pq = (N_pq - sum_{s = max(f(p), f(q))}^{q-1} R_ps R_qs^T) R_qq^{-T},
 *   R_pp = chol2(N_pp - sum_{s = f(p)}^{p-1} R_ps R_ps^T),
 * so R_pq = 0 whenever q < f(p) (N_pq = 0 and every term of the sum has s >= f(p)). The envelope
 * coincides with P (the non-hub pairs within the band and every hub pair), so nothing is wasted.
 * Cost: a non-hub row takes b blocks of O(b) each, a hub row n - 2k blocks of O(b) and 2k of O(n):
 * O(n b^2 + n k b + n k^2) 2 x 2 block operations in place of (2n)^3/6 flops; the two triangular
 * solves are O(|P|). A pivot that is not positive, or a non-finite y, gives no multipliers (the
 * caller then tries the full ones). A pair outside the envelope (a pattern not of this shape) is
 * refused the same way.
 *
 * Effectiveness (doc/multiplier_patterns.md): band b + k hubs proves most, not all, of what the
 * full weighted multipliers prove; METHOD_AUTO tries it first and the full ones when it fails
 * (auto_method.cpp), each attempt decided on its own. */
CertificateBound sparseWeightedLagrangianBoundAt(const Rays& rays, const Eigen::Vector3d& x, const MultiplierPattern& pattern,
                                                 const CertificateOptions& options, CertificateStats* stats = nullptr);

/** The multipliers sparseWeightedLagrangianBoundAt() decides at x (the same bits), as a row-major
 * n x n symmetric matrix with a zero diagonal and zeros outside the pattern (for tests). False,
 * leaving *multipliers untouched, when there are none (n < 3, x on a centre, a lost pivot). */
bool sparseWeightedMultipliersAt(const Rays& rays, const Eigen::Vector3d& x, const MultiplierPattern& pattern,
                                 std::vector<double>* multipliers);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
