// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1 with baseline-weighted multipliers: for nearly collinear centres (a camera moving
// forward, a video's tracks), where the minimum-Frobenius multipliers leave L indefinite.
#ifndef FISHEYETRI_SRC_CERTIFICATE_WEIGHTED_HPP
#define FISHEYETRI_SRC_CERTIFICATE_WEIGHTED_HPP

#include <vector>

#include "certificate.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Certificate 1 (lagrangianCertificate(): the same relaxation, Lagrangian, inequality and
 * floating-point decision) with other coplanarity multipliers.
 *
 * Certified inequality (certificate.hpp): for every x in R^3 (also behind the cameras)
 *   f(x) >= f* + e/n - ||r||^2 / (2 n tau),   tau <= lambda_min(L(l)), r = L(l) u* - w,
 * which holds for every symmetric choice of the multipliers l_ij; certified when tau > 0 and the
 * slack is <= options.relTol f* + options.absTol, every term inflated by its round-off as in
 * certificate 1 (lagrangianBoundWithMultipliers()).
 *
 * The choice. Stationarity asks, for every i, sum_{j != i} l_ij P_i (d_ij x u_j) = -P_i w_i
 * (P_i = I - u_i u_i^T; 2n equations of rank 2n - 3 at a stationary x*), and leaves
 * n(n-1)/2 - 2n + 3 degrees of freedom (certificate 1's Pi S Pi). Certificate 1 takes the
 * solution of least Frobenius norm. When the centres are nearly collinear (forward motion) the
 * rays nearly share one plane, u_i x u_j is nearly normal to it, and the out-of-plane part of the
 * residuals is met by large multipliers on the pairs whose baselines are short, so that the
 * block-Gershgorin radii sum_j |l_ij| |d_ij| exceed cos(theta_i) and L is indefinite. Here the
 * weighted least-norm solution: minimize sum_{i<j} |d_ij|^2 l_ij^2, i.e. the least-norm solution
 * in m_ij = l_ij |d_ij| (the spectral norm of block ij), by the normal equations of the 2n
 * equations in a basis of each plane normal to u_i (a 2n x 2n positive semi-definite system,
 * lightly regularized; any inaccuracy only enlarges r, which the decision accounts for). The
 * equations' entries e.(d_kl x u_l) come from one (2n x 6)(6 x n) product (centres about their
 * mean), the 2n x 2n system is factored in place by an unblocked Cholesky. Cost O(n^3): at n = 40
 * about 4x the local solve for the least-norm solve and 1.5x for the decision since session 14
 * (its shift proofs: certificate.hpp (1a), (1b); bench_forward --profile; doc/certificates.md,
 * "Cost on forward motion").
 *
 * Measured (bench/bench_forward --diagnose, doc/hard_tail.md): it proves the forward-motion
 * points whose centres stray from a line by ~0.2% of the baseline or more; on exactly collinear
 * centres the relaxation itself is not tight (pairwise coplanar lines through collinear centres
 * need not meet in one point), and no multipliers can prove them. */
/** The centres stray from their best-fitting line by less than `ratio` of their spread (the
 * square root of the ratio of the second to the largest eigenvalue of their scatter matrix):
 * forward motion, where METHOD_AUTO tries the weighted multipliers before certificate 1's. */
bool nearlyCollinearCentres(const Rays& rays, double ratio = 0.05);

CertificateBound weightedLagrangianBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options,
                                           CertificateStats* stats = nullptr);

/** The multipliers weightedLagrangianBoundAt() uses at x (the same bits), as a row-major n x n
 * symmetric matrix with a zero diagonal: the export hook of the weighted certificate
 * (certificate_export.hpp, Certificate kind CERTIFICATE_WEIGHTED). False, leaving *multipliers
 * untouched, when weightedLagrangianBoundAt() would find none (n < 3, x on a centre). */
bool weightedMultipliersAt(const Rays& rays, const Eigen::Vector3d& x, std::vector<double>* multipliers);

/** *full = the symmetric row-major n x n matrix with a zero diagonal whose upper triangle (i < j)
 * is that of the row-major n x n array `upper` (its other entries are not read): the multipliers
 * as weightedMultipliersAt() and sparseWeightedMultipliersAt() return them. */
void symmetricFromUpper(const double* upper, int n, std::vector<double>* full);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
