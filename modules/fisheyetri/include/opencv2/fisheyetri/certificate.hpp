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
 * also reported as certifiedBy 2, is kind CERTIFICATE_INVERSE_DEPTH below). Data: centers, bearings, point x and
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
 * Kind CERTIFICATE_SDP (3), the SDP step (certifiedBy 3): centers, bearings, point, lowerBound and
 * `proof` (layout and inequalities (S1)-(S7) below CERTIFICATE_SDP).
 *
 * kind = 0: no certificate was exported (the point was not certified, or
 * TriangulationParams::exportCertificates is off). The inverse-depth certificate is kind
 * CERTIFICATE_INVERSE_DEPTH (5, below). */
//! Certificate::kind of certificate 1 with the baseline-weighted multipliers (certifiedBy 1).
constexpr int CERTIFICATE_WEIGHTED = 4;

struct CV_EXPORTS Certificate {
    int kind = 0;                    //!< 1, 2, 3 (CERTIFICATE_SDP): the TriangulationResult::certifiedBy it proves; CERTIFICATE_WEIGHTED (4); 0 none
    std::vector<Vec3d> centers;      //!< (n) c_i, world frame
    std::vector<Vec3d> bearings;     //!< (n) unit w_i, world frame
    Vec3d point = Vec3d::all(std::numeric_limits<double>::quiet_NaN());  //!< x, world frame
    std::vector<double> mu;          //!< (n) mu_i = cos theta_i(x) - 1 (exact: cos >= 1/2, Sterbenz); kind 2: empty
    std::vector<double> l;           //!< (n x n) row-major, symmetric, zero diagonal; kind 2: empty
    double tau = 0.0;                //!< a proven lower bound of lambda_min(L); kind 2: 0
    double lowerBound = -std::numeric_limits<double>::infinity();  //!< the bound on f it proves
    std::vector<double> proof;       //!< kinds CERTIFICATE_INVERSE_DEPTH, CERTIFICATE_SDP: the proof's numbers (below); else empty
};

/** @brief Certificate::kind of the inverse-depth certificate (certifiedBy 2, AutoStats::inverseDepth).
 *
 * Data: centers c_i, unit bearings w_i (n >= 3), point, lowerBound, and `proof`, the numbers
 * (doubles, in this order; counts and the index stored as doubles):
 *   k (the reference view), M (3 x 3, row-major), T, zh (3), D (3), m, then m steps of 19 numbers
 *   (box Z_j as lo0, hi0, lo1, hi1, lo2, hi2; zc (3); K (3 x 3, row-major); lambda_j), the final
 *   box Z (6), q, then q boxes B_l (6 each).
 * The claim: g(x') = (1/n) sum_i ||u_i(x') - w_i||^2 / 2 >= lowerBound for every x' != c_i, u_i(x')
 * the unit vector along x' - c_i (g = f = mean(1 - cos theta_i) for unit w_i). A verifier checks,
 * in any arithmetic that encloses the exact real values (intervals with outward rounding):
 *  (I1) The frame. e >= ||M^T M - I||_F with e < 1e-6. Q, the orthogonal polar factor of M, has
 *       ||Q - M||_2 <= e, so the data in Q's frame are enclosed entrywise by
 *         d_i = Q^T (c_i - c_k) in M^T (c_i - c_k) +- e |c_i - c_k|,   w'_i = Q^T w_i in M^T w_i +- e |w_i|.
 *       With z = (p0, p1, rho) and x' = c_k + Q (p0, p1, 1) / rho (rho > 0), v_i(z) = (p0, p1, 1) - rho d_i
 *       = rho Q^T (x' - c_i), and g(x') = F(z) := (1/n) sum_i ||v_i / |v_i| - w'_i||^2 / 2.
 *  (I2) The first box. rc >= sqrt(2 n T); |w_i| > rc for every i; w'_k2 - rc > 0. Z0 = P0 x P1 x
 *       [0, rhoMax] with P_t the quotient of the intervals w'_kt +- rc and w'_k2 +- rc (t = 0, 1) and
 *       rhoMax = min over i with d_i.w'_i > 0 of max over p in P0 x P1 of (p0 w'_i0 + p1 w'_i1 +
 *       w'_i2) / (d_i.w'_i) (none: no bound). Check Z_0 (the first step's box; the final box when
 *       m = 0) contains Z0. (g(x') <= T implies |u_i - w_i| <= rc, so x' is in front of c_k along
 *       w'_k, p in P, and w_i.v_i >= 0 bounds rho.)
 *  (I3) Each step j (Z_{m} := Z): with V_i >= max over Z_j of |v_i(z)| and omega_i = 1 / V_i^2,
 *       Q_j(z) = (1/2) sum_i omega_i |w'_i x v_i(z)|^2 = z^T H z / 2 + h.z + c / 2 is below n F on Z_j
 *       (|u - w|^2 >= |w x u|^2). Check: K H K^T - lambda_j I positive semi-definite (lambda_j > 0);
 *       then with G >= |K (H zc + h)|, Qc <= Q_j(zc) and R >= (G + sqrt(G^2 + 2 lambda_j (n T - Qc))) / lambda_j,
 *       every z in Z_j with Q_j(z) <= n T has |z_t - zc_t| <= R |column t of K| (z - zc = K^T y, |y| <= R);
 *       check Z_{j+1} contains Z_j intersected with those slabs. So every x' with g(x') <= T has z in Z.
 *  (I4) zh in Z. The boxes B_l lie in Z, have pairwise disjoint interiors and total volume vol(Z),
 *       so they cover Z.
 *  (I5) On each B_l the Hessian of F is positive definite (then F is convex on Z): for u = v / |v|
 *       and w = w'_i, the Hessian of phi(v) = ||v/|v| - w||^2 / 2 is N(v) = [(u.w) I + u w^T + w u^T
 *       - 3 (u.w) u u^T] / |v|^2; with J = J_i = [e_0, e_1, -d_i], a = J^T u, s = w - (u.w) u,
 *       sg = J^T s and G_i = J^T J:
 *         J^T N J = [ (u.w) (G_i - a a^T) + a sg^T + sg a^T ] / |v|^2,
 *       and its derivative along z_t
 *         [ sg_t (G_i - 3 a a^T) - 2 (u.w) (bt a^T + a bt^T) + bt sg^T + sg bt^T - 2 a_t J^T N J |v|^2 ] / |v|^3,
 *         bt = G_i e_t - a_t a.
 *       Either (a) or (b) must hold on each B_l (zm its midpoint, h_t >= |z_t - zm_t| on it):
 *       (a) With H(zm) = sum_i J^T N J at zm enclosed (no 1/n), D^-1 (H(zm) - B) D^-1 proven positive
 *       definite for B = B_plain or B_split of src/certificate_inverse_depth.hpp, step (4) (a): per view
 *       delta >= |(h_0 + h_2 |d_0|, h_1 + h_2 |d_1|, h_2 |d_2|)|, r = |v(zm)| - delta > 0, k = delta / r^3,
 *       B_plain = sum_i 3 |w| k G_i; u^ = the normalized midpoints of u(zm)'s enclosure, eps = 2 delta /
 *       |v(zm)| + 2 (sum of its radii), sigma = |u^ x w| + eps |w|, alpha = 3 sigma + 2 |w|, beta =
 *       2 sigma, gamma = 4 |w| + 4 sigma, Paa = beta (1+eps)^2 + alpha eps^2 + gamma eps (1+eps),
 *       Pbb = alpha (1+eps)^2 + beta eps^2 + gamma eps (1+eps), Pab = 2 eps (1+eps)(alpha + beta) +
 *       gamma ((1+eps)^2 + eps^2), t = J^T u^, kap = max(1, |D^-1 t|), ka = k (Paa + Pab / (2 kap)),
 *       kb = k (Pbb + kap Pab / 2), B_split = sum_i [kb G_i + (ka - kb) t t^T]. (H(z) >= H(zm) - B on B_l.)
 *       (b) H(B) = (1/n) sum_i J^T N J over B must be enclosed by an interval matrix, the tighter of the
 *       plain evaluation over B and the mean-value form H(zm) + sum_t |B_t - zm_t| dH_t(B) (zm the
 *       midpoint, every |v_i| > 0 on B); D^-1 H(B) D^-1 (D = diag of the proof's D > 0) proven positive
 *       definite (e.g. its midpoint minus the largest row sum of its radii, by an exact LDL^T).
 *  (I6) L = min(T, F(zh) - sum_t |dF/dz_t (zh)| max(zh_t - lo_t, hi_t - zh_t)) over Z, with
 *       dF/dz = (1/n) sum_i J^T (((u.w) u - w) / |v|) at v = v_i(zh). Valid when lowerBound <= L:
 *       F convex on Z gives F(z) >= F(zh) + grad F(zh).(z - zh) on Z; an x' outside has g(x') > T.
 * The library's own boxes are widened by 2^-30 of the steps' half-widths so that a verifier's
 * different rounding finds them containing. */
constexpr int CERTIFICATE_INVERSE_DEPTH = 5;

/** @brief Certificate::kind of the SDP step (certifiedBy 3: METHOD_SDP, or METHOD_AUTO's SDP step).
 *
 * The claim: f(x') = mean_i (1 - cos theta_i(x')) >= lowerBound for every x' of the feasible set
 *   F = { x' : w_i.(x' - c_i) >= 0 and |x' - c_i| >= eps s for every i, |x' - o| <= rho s }
 * (world frame; o, s, eps, rho below), in which the SDP step solves. Unlike kinds 1, 2, 4 and 5
 * the claim is over F, not over every x'. Data: centers c_i and bearings w_i (the unit bearings
 * the solve used), point, lowerBound and `proof`, doubles in this order (counts and flags stored
 * as doubles; "blocks" row-major):
 *   [0] 2 (the layout's version); n; sparse (0/1); cheirality (0 constant, 1 eta, 2 full);
 *       boxLocalizers (0/1); ballRows (0/1); minDistanceRel; maxDistanceRel   (8 numbers)
 *   the normalization: o (3), s; R (9): the canonical rotation; x0c (3): the local estimate in
 *       the canonical frame before snapping                                     (16)
 *   snapped (0/1); D; unitSlack; then, when snapped, c'_i (3n) and w'_i (3n): the snapped rays;
 *       l_i (n): the lower distances of the data as given                       (3 + 7n or 3)
 *   the solver frame: x0 (3), tau, sigma, eps', rho, f0 (the level), then dLow, dHigh, dLowTight,
 *       dHighTight (n each)                                                     (9 + 4n)
 *   o_0 (the objective constant); U (the upper bound of (S5)); L' (the snapped data's bound)  (3)
 *   the primal X': the PSD block count B, the B block sizes s_j, each block s_j x s_j in full;
 *       the LP size p and x_LP (p);
 *   the completions of (S5), per PSD block j: t_j (s_j numbers, a diagonal), k_j, then k_j times
 *       (s_i, v_i (s_j numbers)): X'_j + sum_i s_i v_i v_i^T + diag(t_j) is positive semi-definite
 *       (a verifier proves it).
 * A verifier checks (real numbers; the library in rigorous floating point, the independent
 * checker exactly):
 *  (S1) The frame. The normalized data are (c_i - o) / s and w_i; the canonical data
 *       C_i = Q^T (c_i - o) / s and W_i = Q^T w_i with Q the orthogonal polar factor of R,
 *       |Q - R|_2 <= e >= ||R^T R - I||_F (e < 1e-6). f and F are invariant under x' -> Q^T (x' - o) / s.
 *  (S2) The snapping (snapped = 1: exported only for a stage on snapped data). With h = 2^-40:
 *       |c'_i - C_i| <= dc_i and d_i >= |w'_i - W_i| + 2 dc_i / l_i; D >= sqrt(mean_i d_i^2); the
 *       relaxation's eps' <= eps - max_i dc_i; x0 is feasible for both data; 1 - n f(x0) - max d_i > 0
 *       (f of the data as given); f0 >= (sqrt(g'(x0)) + sqrt2 D + sqrt(2 t))^2 + t, t = 64 eps_mach,
 *       g'(x) = (1/2n) sum_i |w'_i - (x - c'_i)/|x - c'_i||^2. Then the global minimizer x* over F
 *       (canonical frame) is feasible for the snapped data with eps' and g'(x*) <= f0
 *       (doc/proofs.md "Snapped data"); l_i must be a valid lower bound of |x - C_i| at x* and x0
 *       (distanceBounds() of the data as given at level f(x0): (S3)'s rule).
 *  (S3) The distance bounds: dLow_i <= |x - c'_i| <= dHigh_i (and the Tight pair) for every x
 *       feasible for the snapped data with f'(x) <= f0, by the rule of distanceBounds()
 *       (src/relaxation/moment_relaxation.hpp: cones of half-angle acos(1 - n f0), the sine rule
 *       per pair, a second view, the other views' budget near a centre).
 *  (S4) The relaxation. A, b, C of the moment relaxation of the snapped data in the frame
 *       (x0, tau, sigma; src/relaxation/moment_relaxation.hpp, Chesi 2014 eqs. 16-22, with the
 *       stage's options: the cheirality multipliers, box localizers from dLow/dHigh, ball rows),
 *       exactly: its formulas in real arithmetic on the proof's doubles, with r0_i =
 *       sqrt((d_0^2 + d_1^2) + d_2^2) evaluated in double for d = fl(x0 - c'_i) (a parameter of the
 *       change of variables: any r0_i > 0 gives a valid relaxation), o_0 its objective constant, and the box Ybar_k >= |y*_k| (MomentRelaxation::momentBounds()'s
 *       rule from dLowTight/dHighTight) over the moments y* of x*. Tbar_j = sum_p (|C_j,pp| + sum_k
 *       |A_k,j,pp| Ybar_k) >= tr Z*_j, Z* = C - A^T y* (psd: the moment and localizing matrices of x*).
 *  (S5) The bound of the primal X' (any X'): with r = b - A(X') and delta_j >= 0 such that
 *       X'_j + delta_j I is positive semi-definite,
 *         b^T y* = <C, X'> - <Z*, X'> + r^T y* <= U := <C, X'> + sum_k |r_k| Ybar_k
 *                  + sum_j delta_j Tbar_j + sum_q max(0, -x_LP,q) Tbar_LP,q;
 *       or, with X'_j + sum_i s_i v_i v_i^T + diag(t_j) positive semi-definite (s_i, t_ja >= 0),
 *       sum_j (sum_a t_ja Tbar_ja + sum_i s_i min(v_i^T Z*_j v_i bound, Tbar_j |v_i|^2)) in place of
 *       sum_j delta_j Tbar_j, where Tbar_ja = |C_j,aa| + sum_k |A_kj,aa| Ybar_k >= Z*_j,aa (so
 *       Tbar_j = sum_a Tbar_ja) and v^T Z*_j v <= |v^T C_j v| + sum_k |v^T A_kj v| Ybar_k.
 *       Check: the certificate's U is at least the verifier's.
 *       The library's U is such an upper bound of the exact relaxation's (rigorous floating point):
 *       (a) it builds A, b, C, o_0 in floating point with a proven radius per coefficient
 *       (src/relaxation/enclosed.hpp: |A~ - A| <= rA, likewise rC, rb, r_o; A~ the exact data) and
 *       charges them: <C~, X'> <= <C, X'> + sum_e rC_e |X'_e|, |r~_k| <= |r_k| + rb_k +
 *       sum_e rA_k,e |X'_e| (off-diagonal entries twice), Tbar_j and the v^T Z* v bounds with |C| + rC
 *       and |A| + rA, and U + r_o in (S6) (o~_0 >= o_0 - r_o); (b) its t_j are proven: the stored
 *       M = X'_j + sum_i s_i v_i v_i^T + g I (v_i its computed eigenvectors with eigenvalues below a
 *       margin, s_i their shortfall, g >= 0) has a floating-point Cholesky R^T R = M + dM that runs
 *       to completion, |dM_ab| <= gamma[m+2] d_a d_b (d_a = |column a of R|; src/rigorous_pd.hpp:
 *       Demmel, Higham Thm 10.3), so dM <= gamma (sum_b d_b^2 / w_b) diag(w) for any w > 0
 *       (Cauchy-Schwarz; w_a = d_a / sqrt(Tbar_ja), the least charge); M's own rounding E by the
 *       w-weighted Gershgorin rows; t_ja = 2 (g + that + that), doubled as a margin for a
 *       verifier's proof; (c) every sum of the bound is rounded up (gamma_k of Higham Lemma 3.1). So L' of (S6) is a bound of the exact relaxation of the
 *       snapped data.
 *  (S6) L' = tau^2 (o_0 - U) <= min f' over the snapped set (f' the snapped data's criterion).
 *  (S7) The carry-back: L = (sqrt(L') - D / sqrt 2)^2 - unitSlack when sqrt(L') > D / sqrt 2, else
 *       -unitSlack, is at most f(x*) (sqrt(g) >= sqrt(g') - D / sqrt 2 on the triangle inequality
 *       in R^n, f >= g - unitSlack). Valid when lowerBound <= L.
 * Every quantity relaxed in the safe direction keeps the proof. Exported when a relaxation stage on
 * snapped data raised the bound above 0 (a point certified by the bound 0, f <= absTol, has none).
 * verifyCertificate() rebuilds it in the library's floating point, bit for bit, and requires the
 * rebuilt frame, snapping, rotation and o_0 equal to the certificate's. */
constexpr int CERTIFICATE_SDP = 3;

/** @brief Re-checks a certificate in the library's rigorous arithmetic (the certificates'
 * error-bounded decisions, src/certificate.hpp). Kind 1 and CERTIFICATE_WEIGHTED: the bound of (C2) recomputed from the
 * centres, bearings, point and l (mu_i recomputed as cos theta_i(x) - 1 and compared), with tau
 * proven for L again (Gershgorin or a Cholesky whose backward error is bounded). Kind 2: the bound
 * B2 of (K1)-(K4) recomputed from the centres, bearings and point (certificate 2's computation,
 * with its margins for libm's sin, cos and atan2). CERTIFICATE_INVERSE_DEPTH: the proof recomputed
 * and required equal. CERTIFICATE_SDP: (S1)-(S7) with the rotation, snapping, frame and relaxation
 * recomputed from the rays and x0c and required equal to the certificate's, the primal's U evaluated
 * anew (no repair) and required not above the certificate's U, and L carried back from it.
 * @param certificate a Certificate of kind 1, 2, CERTIFICATE_SDP, CERTIFICATE_WEIGHTED or CERTIFICATE_INVERSE_DEPTH.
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
