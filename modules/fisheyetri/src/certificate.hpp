// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Cheap global-optimality certificates for a local optimum of f (the criterion alone, no SDP).
#ifndef FISHEYETRI_SRC_CERTIFICATE_HPP
#define FISHEYETRI_SRC_CERTIFICATE_HPP

#include <limits>
#include <vector>

#include "multiplier_pattern.hpp"
#include "problem.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct CertificateOptions {
    /** Certified when f* - f_lower <= relTol f* + absTol: the bound's slack (from the KKT
     * residual, round-off and the stationarity error) is negligible. Default 1e-9, 1e-15. */
    double relTol = 1e-9;
    double absTol = 1e-15;
    /** Certificate 1 tries its O(n) factored path first on tracks of 6 views or more (header of
     * lagrangianCertificate(): "Factored path"); false: the pair loop alone (for tests). */
    bool factored = true;
    /** Certificate 1's cheap shift proofs (header, "Rigorous decision" (1a), (1b)): the
     * Collatz-Wielandt bound of the comparison matrix before its Cholesky, and that matrix's proof
     * at the certifying shift taken as the 3n x 3n Cholesky's is; false: as before session 14
     * (the comparison matrix by its Cholesky alone, its proof at the floor shift not taken; tests). */
    bool cheapShiftProofs = true;
};

/** What a certificate computed besides its bound. */
struct CertificateStats {
    double lambdaLowerBound = 0.0;  //!< 1: tau with L - tau I > 0; 2: lambda_min of the Hessian bound
    double kktResidual = std::numeric_limits<double>::infinity();  //!< 1: ||L u* - w|| (+ round-off); 2: ||grad f||
    /** Certificate 1: which step proved lambdaLowerBound (bench_forward --profile). */
    enum ShiftProof { NONE = 0, FACTORED_GERSHGORIN, GERSHGORIN, COLLATZ_WIELANDT, COMPARISON_CHOLESKY, FULL_CHOLESKY };
    int shiftProof = NONE;
};

/** Certificate 1: the Lagrangian dual of the bearing formulation.
 *
 * Relaxation: minimize n F(u) = (1/2) sum_i ||u_i - w_i||^2 over u = (u_1..u_n) in R^{3n} subject
 * to ||u_i||^2 = 1 and det[u_i, u_j, d_ij] = 0, d_ij = c_j - c_i (i < j). Every x != c_i gives a
 * feasible u_i(x) = (x - c_i)/||x - c_i|| with F(u(x)) = f(x), so a lower bound of the relaxation
 * bounds f everywhere (also behind the cameras). With det[a, b, d] = a.(b x d) = -a^T [d]_x b,
 * the Lagrangian with multipliers mu_i (norms) and l_ij (coplanarity) is the quadratic
 *   Lag(u) = (1/2) u^T L u - w^T u + (1/2) sum_i (1 - mu_i),
 *   L_ii = (1 + mu_i) I_3,  L_ij = -l_ij [d_ij]_x (i != j, l symmetric; [d_ji]_x = -[d_ij]_x makes
 *   L_ji = L_ij^T automatically),
 * and Lag(u) = n F(u) on the feasible set. If L >= tau I, tau > 0, then for feasible u
 *   n F(u) = Lag(u) >= Lag(u*) + r^T (u - u*) + (tau/2) ||u - u*||^2 >= Lag(u*) - ||r||^2 / (2 tau),
 * r = grad Lag(u*) = L u* - w; Lag(u*) = n F(u*) + e, e = sum_i (mu_i/2)(||u_i||^2 - 1) +
 * sum_{i<j} l_ij det[u_i, u_j, d_ij] (zero up to round-off at u* = u(x*)). Hence for every x
 *   f(x) >= f* + e/n - ||r||^2 / (2 n tau).
 * Multipliers at x*: u_i^T (grad_i Lag) = 0 gives 1 + mu_i = u_i.w_i = cos(theta_i) (the
 * coplanarity terms vanish at u*); with d_ij x u_j = r_i u_i x u_j (since d_ij = r_i u_i - r_j u_j)
 * the rest of grad_i Lag = 0 reads sum_j l_ij u_i x u_j = -P_i w_i / r_i = u_i x q_i,
 * q_i = (u_i x w_i) / r_i, i.e. u_i x ((K U)_i - q_i) = 0 for the symmetric K with off-diagonal
 * l_ij (its diagonal is free since u_i x u_i = 0): K U = Q + diag(alpha) U, equivalently (absorbing
 * alpha into the free diagonal) K U = Q. A symmetric solution exists iff U^T Q is symmetric; its
 * antisymmetric part is sum_i u_i x q_i = -sum_i P_i w_i / r_i = n grad f(x*), so iff x* is
 * stationary (U of rank 3). All solutions: K0 + Pi S Pi, Pi = I - U G U^T, S symmetric, G =
 * (U^T U)^{-1}, with the minimum-Frobenius one (checked: K0 U = Q when U^T Q is symmetric, and
 * Pi K0 Pi = 0)
 *   K0 = Q G U^T + U G Q^T - U G (U^T Q) G U^T    (U^T Q symmetrized).
 * n = 2: the single l_12 by least squares of the two 3-vector equations.
 * Decision: tau = min_i (cos_i - sum_j |l_ij| |d_ij|) (block Gershgorin, ||l [d]_x||_2 = |l||d|)
 * when positive, else Cholesky of L - tau I with tau from the required slack; certified when tau
 * > 0 and the slack e/n + ||r||^2/(2 n tau) is <= relTol f* + absTol.
 *
 * Rigorous decision (every quantity below is an exact real number bounded from the computed
 * doubles; u = 2^-53, gamma_k = k u / (1 - k u), rigorous_pd.hpp). The multipliers are the stored
 * doubles: 1 + mu_i := cos_i and l_ij exactly as stored, so L's diagonal is exact and only
 * d_ij = c_j - c_i is rounded; u* is the stored (near-unit) u, so e and r are exact functions of
 * stored data and the argument above holds verbatim for them.
 *  (1) lambda_min(L) >= tau_lb: Gershgorin with R_i(exact) <= R_i (1 + gamma_{n+4}) (n - 1 terms
 *      of 6 roundings) and the difference rounded down; or, on the Cholesky path, the stored
 *      B = fl(L - tau I) (off-diagonal entries within gamma_2, diagonal within gamma_1, relative)
 *      factored to completion proves lambda_min(L) >= tau - delta, delta = gamma_{3n+2} tr(B) /
 *      (1 - gamma_{3n+2}) + max_i (gamma_1 B_ii + gamma_2 sum_{j != i} |B_ij|) (Higham Thm 10.3,
 *      Rump 2006, with one extra rounding for the reciprocal pivot; choleskyProvesShiftedPd()).
 *      Which tau (for this Cholesky and for the n x n comparison matrix's before it, whose
 *      off-diagonal -|l_ij||d_ij| rounded up bound L's blocks): for the bound alone (lagrangianBoundAt(), lagrangianBoundWithMultipliers():
 *      METHOD_AUTO's calls) first the smallest that certifies, tau_c = max(4 tau_req, 1e-9)
 *      (tau_req = ||r||^2 / (2 n budget), the budget relTol f* + absTol - |e|/n), and nothing
 *      more when it fails (lambda_min(L) < tau_c then, up to the round-off of the factorization:
 *      a larger tau cannot succeed); when multipliers are asked back (the exported certificates,
 *      lagrangianBoundWithTerms()) first 1/4 of min_i cos_i, then tau_c. The certified points
 *      are the same (WeightedCertificate.TheCholeskyShiftOrder...: 120 of 120 forward tracks);
 *      a certified point's bound from tau_c sits within the tolerance of f* by construction.
 *  (1a) Before the comparison matrix's Cholesky (CertificateOptions::cheapShiftProofs): M is a
 *      symmetric Z-matrix held exactly by the stored doubles (diagonal cos_i, off-diagonal
 *      -m_ij, m_ij the rounded-up |l_ij| ||fl(d_ij)||), so for every z > 0, lambda_min(M) >= min_i
 *      (cos_i - (O z)_i / z_i), O = (m_ij) (Collatz-Wielandt on the nonnegative s I - M,
 *      Perron-Frobenius); computed with (O z)_i rounded up by gamma_{n+3} (n - 1 nonnegative
 *      products), the quotient and the difference rounded toward a smaller bound
 *      (zMatrixLowerBound(), rigorous_pd.hpp), z from up to 8 power steps of s I - M from z = 1,
 *      O(n^2) each. When that proves lambda_min(M) >= tau, the bound taken is tau - delta, delta
 *      being what the Cholesky of M - tau I would prove on success (choleskyShiftedPdDelta(), from
 *      the trace and row sums alone: the same bits), which is below tau and so holds. On the
 *      forward tracks it proves every shift the Cholesky proves (119 of 119, bench_forward).
 *  (1b) For the bound alone, a proof from the comparison matrix at the certifying shift tau_c is
 *      accepted on the 3n x 3n Cholesky's terms (tau_c - delta > tau_req, to the decision (5)):
 *      at the same shift that Cholesky proves at most tau_c - delta_3n < tau_c - delta_n, so it
 *      has nothing more to give. (Before session 14 the comparison matrix's bound had to exceed
 *      max(1e-9, tau_req) like Gershgorin's, so at the floor shift tau_c = 1e-9 its 1e-9 - delta_n
 *      never did, and the 3n x 3n Cholesky ran for a smaller bound: on bench_forward's wide tracks
 *      50 of its 91 runs.)
 *  (2) ||r|| <= ||fl(r)|| (1 + gamma_{3n+2}) + sqrt(3n) gamma_{n+6} (2 + max_i R_i) (1 + gamma_10):
 *      each component of r is a sum of n + 1 terms of at most 6 roundings each, of magnitude
 *      <= |cos_i| + |w_i| + sum_j |l_ij| |d_ij| |u_j|.
 *  (3) |e| <= |fl(e)| + 2 gamma_10 eScale + gamma_N sum_k |fl(t_k)|: N = n(n+1)/2 terms t_k, each
 *      within gamma_10 of 2 |l_ij| |d_ij| (or |cos_i - 1|), and the recursive sum's error at most
 *      gamma_N times the computed terms' magnitudes (each ~ u |l||d|: e vanishes in exact
 *      arithmetic, so this last term is second order).
 *  (4) F(u*) in [F (1 - gamma_{n+5}), F (1 + gamma_{n+5})]; f(x*) <= (1 + gamma_16)(F(u*) +
 *      gamma_7 sqrt(2 F) + gamma_7^2) (|u* - u(x*)| <= gamma_7; the bearings unit to 8 eps).
 *  (5) lower = (F (1 - gamma_{n+5}) - slack)(1 - gamma_17 sign), slack = (e/n + ||r||^2 / (2 n tau_lb))
 *      rounded up; certified iff f(x*)_up - lower <= relTol f(x*)_down + absTol, both sides
 *      rounded toward failure. Protocol (10080 instances): the same 10080 certified as with the
 *      plain double comparisons before (10060 by this certificate, 20 by certificate 2).
 *  On a sparse pattern (lagrangianBoundWithPattern()) (1)-(5) are computed from the same terms in
 *  the same order (the omitted pairs' terms are signed zeros), so every bound above holds as
 *  written (its counts n, N = n(n+1)/2 still bound the terms summed); the Cholesky factorizations
 *  of (1) run on a symmetric permutation of the same stored matrix (header there).
 * Factored path (n >= 6, minimum-Frobenius multipliers, no multipliers asked back; O(n)). The
 * multipliers are the exact reals l_ij = q_i.v_j + v_i.q_j - v_i^T Ns v_j of the stored q_i, v_i
 * and Ns = fl((N + N^T)/2) (exactly symmetric: fl(a + b) = fl(b + a)), never formed; the pair
 * loop below uses their roundings fl(l_ij) instead, so the two paths prove the inequality for
 * multipliers a few ulps apart, each rigorously. With P_i = q_i - Ns v_i, l_ij = v_j.P_i + q_j.v_i,
 * and d_ii = 0 making the j = i term vanish,
 *  (F1) r_i = cos_i u_i - w_i - (M^v P_i + M^q v_i) + c_i x (U^v P_i + U^q v_i), M^v = sum_j m_j v_j^T,
 *       M^q = sum_j m_j q_j^T, m_j = c_j x u_j, U^v = sum_j u_j v_j^T, U^q = sum_j u_j q_j^T (3x3 each).
 *       fl(r) is a polynomial in stored doubles with at most n + 8 roundings on any path, so each
 *       component is within gamma_{n+10} of the same expression evaluated on absolute values
 *       (Higham Lemma 3.1 on each monomial), whose norm is E_i <= |cos_i||u_i| + |w_i| + sMv pi_i
 *       + sMq |v_i| + sqrt 2 |c_i| (sUv pi_i + sUq |v_i|), pi_i = |q_i| + ||Ns||_F |v_i| >= |abs(P_i)|,
 *       sMv = sqrt 2 sum_j |c_j||u_j||v_j| (|abs(c x u)| <= sqrt 2 |c||u|), sMq likewise with q_j,
 *       sUv = sum_j |u_j||v_j|, sUq = sum_j |u_j||q_j|. Hence ||r|| <= ||fl(r)|| + gamma_{n+10}
 *       sqrt(sum_i E_i^2): relative to the accumulated products' magnitudes, not per pair; r enters
 *       the slack squared, so this coarser bound costs nothing in practice.
 *  (F2) the block-Gershgorin radius R_i = sum_{j != i} |l_ij||d_ij| <= |P_i| (rho_i V0 + V1) +
 *       |v_i| (rho_i Q0 + Q1) (Cauchy-Schwarz on l_ij and |d_ij| <= rho_i + rho_j, rho_i = |c_i -
 *       cbar| for any point cbar, here the centres' mean; V0 = sum_j |v_j|, V1 = sum_j |v_j| rho_j,
 *       Q0, Q1 likewise with q_j), |P_i| <= |fl(P_i)| + gamma_4 pi_i; lambda_min(L) >= min_i (cos_i -
 *       R_i) as above. On the softmurata model every track of 5 views or more passes it (the exact
 *       radii are 1.5-2.5x smaller; bench_forward --rays).
 *  (F2') and, Cauchy-Schwarz over j instead, R_i <= sqrt(sum_j l_ij^2) sqrt(D_i) + gamma_1 Rsep_i
 *       (Rsep_i the bound of (F2)), D_i = sum_j |e_j - e_i|^2 = n |e_i|^2 - 2 e_i.sum_j e_j +
 *       sum_j |e_j|^2 with e_j = fl(c_j - cbar) (|d_ij - (e_j - e_i)| <= gamma_1 (rho_i + rho_j)),
 *       and sum_j l_ij^2 = a_i^T B a_i, a_i = (P_i, v_i), b_j = (v_j, q_j), B = sum_j b_j b_j^T (6x6):
 *       sqrt(a_i^T B a_i) <= sqrt(fl(a~_i^T B a~_i) + gamma_{n+13} |a~_i|^2 tr B) + sqrt(tr B)
 *       gamma_4 pi_i (a~_i with fl(P_i)), D_i <= fl(D_i) + gamma_{n+8} (n rho_i^2 + 2 rho_i sum_j
 *       rho_j + sum_j rho_j^2). R_i is bounded by the smaller of the two. On the synthetic forward
 *       tracks of test_certificate_factored.cpp (larger residual angles) the factored path then
 *       certifies 60 of 80 (34 with (F2) alone); the rest take the pair loop.
 *  (F3) e without computing it: u* = u(x*) + delta_i with |delta_i| <= gamma_7 (as in (4)) and
 *       det[u_i(x*), u_j(x*), d_ij] = 0 exactly (d_ij = r_i u_i(x*) - r_j u_j(x*)), so by
 *       multilinearity and Hadamard |det[u_i, u_j, d_ij]| <= (2 gamma_7 + gamma_7^2) |d_ij| and
 *       | ||u_i||^2 - 1 | <= 2 gamma_7 + gamma_7^2; hence |e| <= (2 gamma_7 + gamma_7^2)
 *       ((1/2) sum_i R_i + (1/2) sum_i |cos_i - 1|), below the pair loop's bound (3).
 *  Every norm, sum and product of these bounds is rounded up (inflated(), counting its roundings).
 *  The decision is (5) with tau_lb from (F2), required > max(1e-9, tau_req) as on the pair path.
 *  When it does not certify, the pair loop runs (so every point the pair loop certifies is still
 *  certified).
 * An active cheirality constraint makes cos(theta_k) = 0, so L_kk = 0 and L is never positive
 * definite: such points are not certified here (METHOD_AUTO reports them BEHIND_CAMERA, as
 * METHOD_LOCAL does). Buffers are per thread and grow to the largest n seen (at least 8), so no
 * allocation happens per point. Cost O(n) on the factored path, O(n^2) on the pair loop's
 * Gershgorin path, O(n^3) when the Cholesky of the 3n x 3n L runs.
 *
 * Both certificates return the estimate at x (estimateAt()) with residualLowerBound set (valid:
 * f(y) >= it for every y, also behind the cameras, whenever finite, certified or not), and exact
 * when x is feasible and the slack is within the tolerance. */
Estimate lagrangianCertificate(const PointProblem& problem, const Eigen::Vector3d& x, const CertificateOptions& options,
                               CertificateStats* stats = nullptr);

/** Certificate 1's bound and decision alone. */
struct CertificateBound {
    bool certified = false;  //!< the slack is within the tolerance (x's feasibility not tested)
    double residualLowerBound = -std::numeric_limits<double>::infinity();  //!< valid whenever finite
};

/** The bound and decision of lagrangianCertificate() (the same computation, the same bits)
 * without the estimate around them (f and the feasibility test at x): for METHOD_AUTO, whose
 * local point is known feasible and whose f is known. lagrangianCertificate(...).exact equals
 * certified && problem.isFeasible(x). */
CertificateBound lagrangianBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options);

/** Certificate 1's bound and decision with the caller's coplanarity multipliers l_ij (row-major
 * n x n, the upper triangle i < j read) in place of the minimum-Frobenius ones: the inequality
 * f(x) >= f* + e/n - ||r||^2 / (2 n tau) above holds for every symmetric l, r = L u* - w being
 * computed from the given l (with its round-off), so any choice is sound; a non-finite l_ij
 * gives no bound. For certificate_weighted.hpp. */
CertificateBound lagrangianBoundWithMultipliers(const Rays& rays, const Eigen::Vector3d& x, const double* multipliers,
                                                const CertificateOptions& options, CertificateStats* stats = nullptr);

/** lagrangianBoundWithMultipliers() for multipliers that vanish outside a pattern P of view
 * pairs (multiplier_pattern.hpp), in O(|P|) per pass instead of O(n^2): multipliers is row-major
 * n x n as there, but only P's entries (i < j) are read, the others taken as zero. Returns the
 * same bound, decision and stats, bit for bit, as lagrangianBoundWithMultipliers() on the same
 * entries with zeros outside P, whenever the two Cholesky factorizations it may run succeed or
 * fail together (below; they did on every test case). No bound when the pattern is not one of
 * n views (MultiplierPattern's invariants). For the sparse-first weighted certificate (issue 28).
 *
 * Why the bits are the same (certificate_pattern.cpp, certificate_internal.hpp):
 *  - the pair loop (r, R_i, e and their sums; (1)-(3)) visits P's pairs in the dense loop's
 *    order (i ascending, then j): a pair with l_ij = 0 contributes signed zeros, and x + (+-0) = x
 *    up to the sign of a zero x, which r (through r_i^2) and e (through |e|) never see;
 *  - the Collatz-Wielandt products (1a) y = O z run over P with every component's terms in the
 *    dense product's order (zMatrixLowerBoundOf(), the same steps and roundings);
 *  - each delta of choleskyProvesShiftedPd() (trace and off-diagonal row sums) is summed in the
 *    views' own order over the entries that may be nonzero (shiftedPdDeltaFromSums(): the same
 *    final steps), so it has the dense delta's bits.
 * The factorizations (the comparison matrix's and the 3n x 3n L - tau I's) run on the
 * symmetrically permuted matrix Pi^T B Pi, Pi the pattern's elimination order (views; L's rows by
 * blocks of 3), stored by its envelope, which has no fill outside the band and the border
 * (SkylineMatrix: the dense factorization's bits for Pi^T B Pi). Why that proves the same thing:
 * choleskyProvesShiftedPd()'s argument (Higham Thm 10.3, Rump 2006) applies to Pi^T B Pi, whose
 * entries are B's (exactly: a permutation moves doubles, and the transposed blocks are B's upper
 * triangle, l_ij [d_ij]_x^T, held exactly), so M - B = E gives Pi^T M Pi - Pi^T B Pi = Pi^T E Pi
 * with the same entrywise bounds; its delta is a function of the entries' multiset (the trace and
 * the set of row sums are permutation invariant; its sums are inflated for any order of
 * summation, so the dense order's delta bounds it); and lambda_min(Pi^T M Pi) = lambda_min(M)
 * (an orthogonal similarity). Hence a factorization that runs to completion proves
 * lambda_min(M) >= tau - delta exactly as the dense one does. What may differ: the rounding of
 * the factor itself, so when a pivot is within round-off of zero one order can succeed where
 * the other fails (a different, equally rigorous outcome: a proved tau or none); whenever both
 * succeed or both fail every output bit is the same. */
CertificateBound lagrangianBoundWithPattern(const Rays& rays, const Eigen::Vector3d& x, const double* multipliers,
                                            const MultiplierPattern& pattern, const CertificateOptions& options,
                                            CertificateStats* stats = nullptr);

/** lagrangianBoundWithMultipliers() (multipliers null: the minimum-Frobenius ones, as
 * lagrangianBoundAt()) that also writes the multipliers its bound used, when it found one:
 * cosine (n) = 1 + mu_i and l (n x n row-major, symmetric, zero diagonal); stats gets tau (the
 * proven lambda_min bound). For the exported certificates (certificate_export.hpp). */
CertificateBound lagrangianBoundWithTerms(const Rays& rays, const Eigen::Vector3d& x, const double* multipliers,
                                          const CertificateOptions& options, CertificateStats* stats,
                                          std::vector<double>* cosine, std::vector<double>* l);

/** What certificate 1's factored path computed (lagrangianBoundFactored(); for tests). */
struct FactoredTerms {
    std::vector<Eigen::Vector3d> u, q, v;  //!< the stored u*, and the factors of the multipliers
    std::vector<double> cosine;            //!< 1 + mu_i
    Eigen::Matrix3d Ns = Eigen::Matrix3d::Zero();  //!< symmetric: l_ij = q_i.v_j + v_i.q_j - v_i^T Ns v_j
    std::vector<Eigen::Vector3d> kkt;      //!< fl(r_i) by (F1)
    double kktError = 0.0;                 //!< (F1): ||fl(r) - r|| <= kktError (r exact)
    double kktNorm = 0.0;                  //!< the bound on ||r|| the decision uses
    std::vector<double> radius;            //!< (F2): R_i <= radius[i]
    double feasibilityError = 0.0;         //!< (F3): |e| <= feasibilityError
    double tau = 0.0;                      //!< min_i (cos_i - radius[i]) rounded down, 0 if not positive
};

/** Certificate 1's factored path alone (lagrangianCertificate(): "Factored path"), n >= 3, with
 * the caller's factors where given (q, v: n vectors each; Ns, symmetrized): l_ij = q_i.v_j +
 * v_i.q_j - v_i^T Ns v_j is symmetric for every choice, so every choice gives a valid bound (and
 * a wrong one a large KKT residual); null: the minimum-Frobenius factors q_i = (u_i x w_i) / r_i,
 * v_i = (U^T U)^{-1} u_i, Ns = sym(U^T Q). No pair-loop fallback. terms: what it computed. */
CertificateBound lagrangianBoundFactored(const Rays& rays, const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>* q,
                                         const std::vector<Eigen::Vector3d>* v, const Eigen::Matrix3d* Ns,
                                         const CertificateOptions& options, CertificateStats* stats = nullptr,
                                         FactoredTerms* terms = nullptr);

/** Certificate 2: a convexity region (in the spirit of Hartley-Seo's L-infinity bounds).
 *
 * Let f* = f(x*). Every term of f is (1 - cos theta_i)/n >= 0, so a point y with f(y) < f* has
 * cos theta_i(y) > 1 - n f* =: cos(alpha) for every i: y lies in S = intersection of the cones
 * C_i = {y : angle(y - c_i, w_i) <= alpha}, convex for alpha < pi/2 (and so does x*). On S:
 * - r_i(y) = ||y - c_i|| lies in [Rlo_i, Rhi_i]: in the triangle (c_i, c_j, y) the law of sines
 *   gives r_i = |d_ij| sin(gamma_j) / sin(gamma_y), gamma_y = angle(u_i, u_j) within 2 alpha of
 *   beta_ij = angle(w_i, w_j), gamma_j = angle(c_i - c_j, u_j) within alpha of
 *   angle(c_i - c_j, w_j); sin over an interval in (0, pi) is bounded by its ends (and by 1 at
 *   pi/2). Best over j.
 * - The i-th Hessian term r^2 H_i = cos(theta) P + u v^T + v u^T, v = P w, |v| = sin(theta), obeys
 *   (with 2ab >= -(a^2/k + k b^2), k = cos/(2 sin)) r^2 H_i >= (cos/2) P - (2 sin^2 / cos) u u^T;
 *   and ||u u^T - w w^T||_2 = sin angle(u, w) <= sin(alpha), so P(u) >= P(w) - sin(alpha) I.
 * Hence for all y in S
 *   H(y) >= Hlb = (1/n) sum_i [ (cos a / 2)(P(w_i) - sin a I) / Rhi_i^2
 *                               - (2 sin^2 a / cos a)(w_i w_i^T + sin a I) / Rlo_i^2 ].
 * If Hlb > 0, f is convex on S, so f(y) >= f* + grad f(x*).(y - x*) >= f* - ||grad f(x*)|| D for
 * all y in S, D = min_i (Rhi_i - Rlo_i + 2 Rhi_i sin a) >= ||y - x*||; outside S, f >= f*; so
 * f(x) >= f* - ||grad|| D for every x. Certified when additionally its slack
 * ||grad|| D <= relTol f* + absTol. Sound but conservative; for small residuals.
 *
 * Rigorous decision (u, gamma_k as for certificate 1): alpha, Rlo, Rhi and D carry relative
 * margins (n f rounded up by 4 n eps, radii by 1e-12) far above the round-off of libm's sin, cos
 * and atan2 (within an ulp or two); the sum Hlb is within gamma_{n+12} Habs (entrywise, Habs the
 * sum of its terms' absolute values) of the exact one, so lambda_min >= tau - delta -
 * gamma_{n+12} max_i sum_j (Habs)_ij > 0 with tau - delta proved by the Cholesky of Hlb - tau I,
 * tau = lambda_min(computed) / 2 (choleskyProvesShiftedPd()); ||grad f|| is rounded up by
 * gamma_{n+12} 2 sqrt(3) mean_i(1 / r_i) (each term (w - (u.w) u) / r within 12 roundings of
 * 2 / r per component); the slack adds 2 gamma_{n+8} f for f's own error; certified iff the
 * slack (rounded up) <= relTol f (1 - gamma_{n+11}) + absTol. */
Estimate convexityCertificate(const PointProblem& problem, const Eigen::Vector3d& x, const CertificateOptions& options,
                              CertificateStats* stats = nullptr);

/** Certificate 2's bound and decision on the caller's rays (convexityCertificate()'s computation
 * without the estimate around it; stats: lambdaLowerBound of Hlb, kktResidual the bound on
 * ||grad f||). For the exported certificates (certificate_export.hpp). */
CertificateBound convexityBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options,
                                  CertificateStats* stats = nullptr);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
