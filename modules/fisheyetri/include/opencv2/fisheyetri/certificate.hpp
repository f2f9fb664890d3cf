// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Exported optimality certificates (TriangulationParams::exportCertificates) and their check.
#ifndef OPENCV_FISHEYETRI_CERTIFICATE_HPP
#define OPENCV_FISHEYETRI_CERTIFICATE_HPP

#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cv {
namespace fisheyetri {

/** @brief What a verifier needs to re-check a certified point without the solver (@cite Chesi2014
 * for the criterion), by kind.
 *
 * Kind 1, the Lagrangian dual of the bearing formulation (certificate 1, certifiedBy 1). Data (world frame of the call): n centres c_i, n unit bearings w_i (the ones the solve used),
 * the point x, multipliers mu (n) and l (n x n, symmetric, zero diagonal), tau and lowerBound.
 * With d_ij = c_j - c_i and [d]_x the cross-product matrix, let L be the symmetric 3n x 3n matrix
 *   L_ii = (1 + mu_i) I_3,   L_ij = -l_ij [d_ij]_x  (i != j),
 * and for any u* in R^{3n} (the verifier's choice; u*_i = (x - c_i) / ||x - c_i|| is the natural one)
 *   Lag(u) = sum_i ||u_i - w_i||^2 / 2 + sum_i (mu_i / 2)(||u_i||^2 - 1) + sum_{i<j} l_ij det[u_i, u_j, d_ij],
 *   r = L u* - w (the gradient of Lag at u*; w stacks the w_i),
 *   B = (Lag(u*) - ||r||^2 / (2 tau)) / n.
 * The certificate is valid when
 *   (C1) tau > 0 and L - tau I is positive definite, and
 *   (C2) lowerBound <= B.
 * Then for every x' != c_i: mean_i ||u_i(x') - w_i||^2 / 2 >= lowerBound, u_i(x') the unit vector
 * along x' - c_i, i.e. f(x') = mean_i (1 - cos theta_i(x')) >= lowerBound for unit w_i (the
 * criterion, also behind the cameras). Proof: u_i(x') is feasible for the constraints ||u_i|| = 1
 * and det[u_i, u_j, d_ij] = 0 (x' - c_i, x' - c_j and d_ij are coplanar), on which Lag = n f; Lag is
 * quadratic with Hessian L >= tau I, so Lag(u) >= Lag(u*) + r.(u - u*) + tau ||u - u*||^2 / 2 >=
 * Lag(u*) - ||r||^2 / (2 tau) for every u. The certified optimality of `point` is the further
 * claim f(point) - lowerBound <= max(relTol f(point), absTol) (the library's certificate 1
 * tolerance: relTol 1e-9, absTol 1e-15).
 *
 * Kind 2, the convexity region (certificate 2, certifiedBy 2; the inverse-depth certificate,
 * also reported as certifiedBy 2, is not exported). Data: centers, bearings, point x and
 * lowerBound; mu and l are empty and tau is 0 (unused). The claim is the same, f(x') >= lowerBound
 * for every x' != c_i, for the criterion f(x') = mean_i (1 - cos theta_i(x')) with
 * cos theta_i(x') = w_i.(x' - c_i) / (|w_i| |x' - c_i|) (the exact angle: a verifier may
 * normalize w_i exactly). A verifier re-derives the bound from the data (every quantity below an
 * exact real number, bounded by interval arithmetic with outward rounding; test/certificate_checker.py
 * uses rational intervals):
 *  (K1) T >= f(x) (an upper bound of f at the point) and c = 1 - n T > 0; s >= sqrt(1 - c^2).
 *       Let alpha = acos(c): a point y with f(y) < f(x) <= T has theta_i(y) <= alpha for every i
 *       (each term of f is at most n T), so it lies in S = the intersection of the cones
 *       {y : theta_i(y) <= alpha}, which contains x and is convex (alpha < pi / 2).
 *  (K2) Radii on S. With beta_ij = angle(w_i, w_j), delta_ij = angle(c_i - c_j, w_j) and
 *       t1 = alpha, t2 = 2 alpha, the law of sines in the triangle (c_i, c_j, y) gives
 *       |y - c_i| = |c_i - c_j| sin(gamma_j) / sin(gamma_y), gamma_y = angle(y - c_i, y - c_j) in
 *       [beta_ij - t2, beta_ij + t2], gamma_j = angle(c_i - c_j, y - c_j) in [delta_ij - t1,
 *       delta_ij + t1]. For an interval [b - t, b + t] (b in [0, pi]): sinMin = min(sin(b - t),
 *       sin(b + t)) when the interval lies inside (0, pi), else 0; sinMax = 1 when it contains
 *       pi / 2 (sin b >= cos t), else max(0, sin(b - t), sin(b + t)). Then for y in S
 *         Rlo_i = max_j |c_i - c_j| sinMin(delta, t1) / sinMax(beta, t2) <= |y - c_i|
 *                 <= Rhi_i = min_{j : sinMin(beta, t2) > 0} |c_i - c_j| sinMax(delta, t1) / sinMin(beta, t2);
 *       a bound needs Rlo_i > 0 and Rhi_i finite for every i.
 *  (K3) Convexity on S: with unit w_i, P(w) = I - w w^T,
 *         Hlb = (1/n) sum_i [ (c/2)(P(w_i) - s I) / Rhi_i^2 - (2 s^2 / c)(w_i w_i^T + s I) / Rlo_i^2 ]
 *       is below the Hessian of f everywhere on S (certificate 2, src/certificate.hpp); Hlb
 *       positive definite makes f convex on S.
 *  (K4) Then for y in S: f(y) >= f(x) + grad f(x).(y - x) >= f(x) - G D, with G >= |grad f(x)|,
 *       grad f(x) = -(1/n) sum_i (w_i - (u_i.w_i) u_i) / |x - c_i| (u_i the unit vector along
 *       x - c_i, w_i unit), and D = min_i (Rhi_i - Rlo_i + 2 Rhi_i s) >= |y - x| (both in the
 *       cone i within the shell [Rlo_i, Rhi_i]); outside S, f(y) >= f(x). So
 *         B2 = f_lo - G D <= f(y) for every y, f_lo <= f(x),
 *       and the certificate is valid when (K3) holds and lowerBound <= B2.
 * Every relaxation of the quantities in the safe direction (T, s, Rhi, G, D larger; c, Rlo, f_lo
 * smaller) keeps the proof valid, so two verifiers in different arithmetic can both accept.
 *
 * Kind CERTIFICATE_WEIGHTED (4), certificate 1 with the baseline-weighted multipliers
 * (certifiedBy 1 with forward motion; src/certificate_weighted.hpp). The same relaxation,
 * Lagrangian and inequality as kind 1, with other coplanarity multipliers: the proof of kind 1
 * holds for every symmetric l, so a verifier needs exactly kind 1's data (centers, bearings, point,
 * mu (n), l (n x n), tau, lowerBound) and checks
 *  (W1) = (C1): tau > 0 and L - tau I is positive definite, L built from mu and l as for kind 1;
 *  (W2) = (C2): lowerBound <= B = (Lag(u*) - ||r||^2 / (2 tau)) / n at a u* of its choice;
 * then f(x') = mean_i (1 - cos theta_i(x')) >= lowerBound for every x' != c_i. The kind records
 * which multipliers they are (a verifier need not re-derive them; any other symmetric l is as
 * sound): with u_i the unit vector along x - c_i, P_i = I - u_i u_i^T and m_ij = l_ij |d_ij|, the
 * least-norm solution of the stationarity equations sum_{j != i} l_ij P_i (d_ij x u_j) = -P_i w_i
 * (i = 1..n, 2n equations in a basis of each plane normal to u_i), i.e. minimizing
 * sum_{i<j} |d_ij|^2 l_ij^2 instead of kind 1's Frobenius norm (nearly collinear centres leave the
 * latter's L indefinite). They differ from kind 1's in their values, not in what they prove.
 * Exported for n >= 3.
 *
 * kind = 0: no certificate was exported (the point was not certified by certificate 1 or 2, or
 * TriangulationParams::exportCertificates is off; the inverse-depth certificate and the SDP step
 * (3) are not exported yet). */
//! Certificate::kind of certificate 1 with the baseline-weighted multipliers (certifiedBy 1).
constexpr int CERTIFICATE_WEIGHTED = 4;

struct CV_EXPORTS Certificate {
    int kind = 0;                    //!< 1, 2: the TriangulationResult::certifiedBy it proves; CERTIFICATE_WEIGHTED (4); 0 none
    std::vector<Vec3d> centers;      //!< (n) c_i, world frame
    std::vector<Vec3d> bearings;     //!< (n) unit w_i, world frame
    Vec3d point = Vec3d::all(std::numeric_limits<double>::quiet_NaN());  //!< x, world frame
    std::vector<double> mu;          //!< (n) mu_i = cos theta_i(x) - 1 (exact: cos >= 1/2, Sterbenz); kind 2: empty
    std::vector<double> l;           //!< (n x n) row-major, symmetric, zero diagonal; kind 2: empty
    double tau = 0.0;                //!< a proven lower bound of lambda_min(L); kind 2: 0
    double lowerBound = -std::numeric_limits<double>::infinity();  //!< the bound on f it proves
};

/** @brief Re-checks a certificate in the library's rigorous arithmetic (the certificates'
 * error-bounded decisions, src/certificate.hpp). Kind 1 and CERTIFICATE_WEIGHTED: the bound of (C2) recomputed from the
 * centres, bearings, point and l (mu_i recomputed as cos theta_i(x) - 1 and compared), with tau
 * proven for L again (Gershgorin or a Cholesky whose backward error is bounded). Kind 2: the bound
 * B2 of (K1)-(K4) recomputed from the centres, bearings and point (certificate 2's computation,
 * with its margins for libm's sin, cos and atan2).
 * @param certificate a Certificate of kind 1, 2 or CERTIFICATE_WEIGHTED.
 * @param lowerBound if not null, receives the recomputed bound (-inf when none follows).
 * @return true when (kind 1, CERTIFICATE_WEIGHTED) mu matches, certificate.tau does not exceed the proven lambda_min
 * bound and certificate.lowerBound does not exceed the recomputed bound, or (kind 2) a bound
 * follows and certificate.lowerBound does not exceed it. False for kind 0 or other kinds and
 * malformed certificates (wrong sizes, non-finite entries, bearings not unit to 16 eps, l not
 * symmetric or with a non-zero diagonal). */
CV_EXPORTS bool verifyCertificate(const Certificate& certificate, double* lowerBound = nullptr);

/** @brief The same, and why a certificate is rejected.
 * @param certificate, lowerBound as above.
 * @param reason if not null, receives "" for a valid certificate, else the first check that failed
 * (for example "tau <= 0", "mu_0 is not cos theta_0(point) - 1 ...", "lowerBound ... above the proven ..."). */
CV_EXPORTS bool verifyCertificate(const Certificate& certificate, double* lowerBound, std::string* reason);

}  // namespace fisheyetri
}  // namespace cv

#endif
