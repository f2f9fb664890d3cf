// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// A convexity-region certificate in inverse-depth coordinates: for many views with little
// parallax (forward motion), where the Lagrangian relaxation of certificate 1 is not tight.
#ifndef FISHEYETRI_SRC_CERTIFICATE_INVERSE_DEPTH_HPP
#define FISHEYETRI_SRC_CERTIFICATE_INVERSE_DEPTH_HPP

#include <array>
#include <limits>
#include <vector>

#include "certificate.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** What the inverse-depth certificate computed besides its bound (for benchmarks and tests). */
struct InverseDepthStats {
    int shrinkSteps = 0;      //!< ellipsoid steps that shrank the region
    int boxesTested = 0;      //!< boxes on which the Hessian was bounded
    int boxesLipschitz = 0;   //!< of those, proved by step (4)'s cheap test (a) (the others: by (b) or split)
    bool regionFound = false; //!< the sublevel set was enclosed in a box
    bool convex = false;      //!< the Hessian was proved positive semi-definite on that box
    double slack = 0.0;       //!< the tangent-plane slack sum_j |g_j| w_j
};

/** The proof of a finite inverse-depth bound, as exported (Certificate kind
 * CERTIFICATE_INVERSE_DEPTH, opencv2/fisheyetri/certificate.hpp): the frame, the threshold, each
 * ellipsoid step's box, centre, whitening and proven eigenvalue bound, the final box with the
 * scaling of step (4), and the boxes of the bisection on which the Hessian was proved positive
 * definite (in the order proved). Filled only when the bound is finite. */
struct InverseDepthProof {
    struct Step {
        double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  //!< the box Z_j on which Q_j is built
        Eigen::Vector3d zc = Eigen::Vector3d::Zero();  //!< the centre z_c
        Eigen::Matrix3d K = Eigen::Matrix3d::Zero();   //!< the whitening (K H K^T >= lambda I)
        double lambda = 0.0;
        // Not exported (for tests): the weights omega_i of step (3b), and Q's coefficients (3c)
        // in midpoint-radius form: H's upper triangle (00, 01, 02, 11, 12, 22), h, cc.
        std::vector<double> omega;
        double coefMid[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
        double coefRadius[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    };
    int reference = -1;                                   //!< k: c0 = c_k, m2 = w_k
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();      //!< the frame's matrix (columns m0, m1, m2)
    double threshold = 0.0;                               //!< T
    double zHat[3] = {0, 0, 0};                           //!< z^, the point's image
    std::vector<Step> steps;                              //!< the ellipsoid steps, in order
    /** Not exported (for tests): the data in Q's frame as enclosed (step (1)), midpoints and radii
     * of d_i = Q^T (c_i - c0) and w'_i = Q^T w_i. */
    std::vector<Eigen::Vector3d> dMid, dRad, wMid, wRad;
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};          //!< the final box Z
    double scale[3] = {1, 1, 1};                          //!< D of step (4) (powers of two)
    std::vector<std::array<double, 6>> leaves;            //!< (lo0, hi0, lo1, hi1, lo2, hi2) per box
    double lowerBound = -std::numeric_limits<double>::infinity();  //!< L
};

/** @brief The inverse-depth certificate: the sublevel set of f enclosed in a small box of
 * inverse-depth coordinates, on which f is proved convex. A convexity-region certificate like
 * certificate 2 (convexityCertificate()), in another frame: METHOD_AUTO reports it as
 * CERTIFIED_CONVEXITY (AutoStats::inverseDepth tells them apart).
 *
 * Certified inequality: for every x in R^3 other than a centre (also behind the cameras),
 *   f(x) >= L := min(T, F(z^) - sum_j |dF/dz_j (z^)| max(z^_j - lo_j, hi_j - z^_j)),
 * where T >= f(x*), z^ is the computed image of the local point x*, [lo, hi] the final box and F
 * the criterion in the coordinates below. Certified when f(x*) - L <= relTol f(x*) + absTol.
 *
 * Coordinates: a frame of the data, so that the proof turns with the world. Reference centre
 * c0 = c_k (the one nearest the centres' mean) and a 3 x 3 matrix of doubles M = [m0 m1 m2] with
 * m2 = w_k, m0 the part orthogonal to w_k of the baseline c_j - c0 farthest from the line
 * c0 + R w_k (where every centre is on that line, to 1e-9 of the spread: of the bearing farthest
 * from w_k; where those are parallel too: of the world axis least aligned with w_k), normalized,
 * m1 = w_k x m0, all rounded. Q is the orthogonal polar factor of M (M = Q H, H = (M^T M)^(1/2)),
 * an exact rotation or reflection that is never formed: ||Q - M||_2 = max_j |sigma_j(M) - 1| <=
 * max_j |sigma_j^2 - 1| <= e, e >= ||M^T M - I||_F evaluated in interval arithmetic (required
 * e < 1e-6). The certificate runs on the data in Q's frame, enclosed by intervals:
 *   d_i = Q^T (c_i - c0) in M^T [c_i - c0] +- e |[c_i - c0]|,   w'_i = Q^T w_i in M^T w_i +- e |w_i|
 * (entrywise; [.] the interval of the rounded difference). Q preserves lengths and angles, so the
 * criterion of the data in Q's frame at Q^T (x - c0) is f(x). In that frame, for y = Q^T (x - c0),
 * y_2 > 0:
 *   rho = 1 / y_2,  p = (y_0, y_1) / y_2,  z = (p_0, p_1, rho),  i.e. x = c0 + Q (p_0, p_1, 1) / rho,
 * a bijection onto the half-space {y_2 > 0} (x is the point seen from c0 in the direction
 * Q (p, 1) at inverse depth rho; rho = 0 is the plane at infinity). Then rho Q^T (x - c_i) = v_i(z)
 * := (p_0, p_1, 1) - rho d_i: AFFINE in z, with Jacobian J_i = [e_0, e_1, -d_i]. So
 *   f(x) = F(z) := (1/n) sum_i phi_i(v_i(z)),  phi_i(v) = ||v/|v| - w'_i||^2 / 2,
 * and F is smooth wherever every v_i(z) != 0, also across rho = 0 (F is then the criterion of
 * the projectively mapped rays, and equals f only for rho > 0). With far points and little
 * parallax the v_i barely change length over the region that matters, which makes F close to a
 * linear least-squares problem in z: convex where f is small.
 * Invariance: a similarity of the world (x -> s R x + t) maps M to R M up to round-off, and the
 * data in the frame (d_i / s, w'_i) are the same up to round-off and the radii e |.| (~1e-16
 * relative): the boxes below, their bisection and the decision are those of the unmoved world.
 * (Until session 11 the frame followed the world axes, axis a = the largest |w_k,a|, and the
 * number of boxes the bisection needed changed with the rotation, up to 2980x.)
 *
 * Steps (each a consequence of the previous; every computed quantity is an interval with outward
 * rounding, below; w_i stands for w'_i from here on, |w'_i| = |w_i|):
 *  (1) f(x) <= T implies ||u_i(x) - w_i|| <= rc := sqrt(2 n T) for every i (each term of f is at
 *      most n T; u_i the unit vector along y - d_i). With w_k,2 - rc > 0 (w_k,2 ~ |w_k|), y_2 > 0:
 *      rho > 0, and p_t = u_k,t / u_k,2 lies in the quotient of the intervals w_k,t +- rc and
 *      w_k,2 +- rc (t = 0, 1).
 *  (2) For every i with w_i.d_i > 0: w_i.u_i(x) >= |w_i|^2 - rc |w_i| > 0 gives w_i.v_i >= 0,
 *      i.e. rho <= w_i.(M (p, 1)) / (w_i.d_i). The least such bound over the p-box (rho >= 0
 *      below) closes the box Z0.
 *  (3) Shrinking. For unit u, ||u - w||^2 >= dist(w, span u)^2 = |w x u|^2 (any w), so on a box
 *      Z = [a, b] (a_2 >= 0), with any weights 0 < omega_i <= 1 / max_Z |v_i(z)|^2, for z in Z
 *        n F(z) >= Q(z) := (1/2) sum_i omega_i |w_i x v_i(z)|^2 = z^T H z / 2 + h.z + cc / 2,
 *      a convex quadratic: w_i x v_i(z) = b_i + z_0 A0 + z_1 A1 + z_2 A2 with A0 = w_i x e_0,
 *      A1 = w_i x e_1, b_i = w_i x e_2, A2 = -(w_i x d_i), so H = sum_i omega_i [A_j.A_l],
 *      h = sum_i omega_i [A_j.b_i], cc = sum_i omega_i |b_i|^2; the ten coefficients per ray are
 *      intervals (mid_c,i +- rad_c,i) formed once. Each step, in plain doubles (round to nearest,
 *      u = 2^-53, gamma_k = k u / (1 - k u) as in rigorous_pd.hpp, Higham (3.5): a computed sum of
 *      n products is within gamma_n of the sum of their magnitudes, in any order of summation):
 *   (3a) Z = [a_0, b_0] x [a_1, b_1] x [r0, r1] (0 <= r0 <= r1); |v_i,t(z)| = |p_t - rho d_i,t|
 *        with p_t in [a_t, b_t] (t = 0, 1) and p_2 := 1 (a_2 = b_2 := 1 in this item). For rho >= 0
 *        and d in [dlo, dhi] (the ends of d_i,t's interval), p_t - rho d lies in [a_t - rho dhi,
 *        b_t - rho dlo], linear in rho, so max_Z |v_i,t| <= max(b_t - rho dlo, rho dhi - a_t) over
 *        rho in {r0, r1}. Each candidate fl(b - fl(rho dlo)) is within 3u (|b| + |rho dlo|) <
 *        2^-51 (max(|a_t|, |b_t|) + r1 max_i max(|dlo|, |dhi|)) of its exact value (with or without
 *        a fused multiply-add): m_i,t = the computed maximum plus that margin.
 *   (3b) V_i^2 := fl(sum_t max(m_i,t, 0)^2) (1 + 2^-48), rounded: at most 5 roundings on each
 *        term (margin, square, two sums; 5u / (1 - 5u) < 2^-48 - u), so V_i^2 >= max_Z |v_i|^2;
 *        omega_i := fl((1 - 2^-50) / V_i^2) <= (1 - 2^-50)(1 + u) / V_i^2 < 1 / V_i^2. Required:
 *        1e-200 <= fl(sum_t m_i,t^2) <= 1e300 (no underflow in these relative bounds).
 *   (3c) Each coefficient C = sum_i omega_i c_i (c_i exact in mid_c,i +- rad_c,i; omega_i doubles):
 *        |C - fl(sum_i omega_i mid_c,i)| <= gamma_n sum_i omega_i |mid_c,i| + sum_i omega_i rad_c,i
 *        + n 2^-1000 (underflow) <= omega_max (gamma_n A_c + R_c) + n 2^-1000, with A_c >= sum_i
 *        |mid_c,i| and R_c >= sum_i rad_c,i summed once per call (sums of n nonnegative terms,
 *        inflated by (1 + gamma_(n+3))); the product rounded up by (1 + gamma_6). So H in Hm +- Hr,
 *        h in hm +- hr, cc in cm +- cr entrywise.
 *   (3d) zc solves Hm zc = -hm by Hm's Cholesky factor L (any point will do); K = L^-1 as computed
 *        (lower triangular, nonzero diagonal: invertible). For z - zc = K^T y, Q(z) = Q(zc) +
 *        (K grad Q(zc)).y + y^T S y / 2, S = K H K^T, and |S - fl(fl(K Hm) K^T)| <= |K| (Hr +
 *        gamma_6 |Hm|) |K|^T entrywise (Higham (3.5) twice: (1 + gamma_3)^2 <= 1 + gamma_6), the
 *        bracket rounded up by (1 + gamma_5), the triple product by (1 + gamma_9). Then lambda = tau
 *        - delta - (largest row sum of those radii), delta from choleskyProvesShiftedPd() on
 *        fl(S) - tau I, proves S >= lambda I (Weyl); tau = 1/2 (S is about I), or where that
 *        Cholesky fails, half the computed least eigenvalue of fl(S) (any tau is sound).
 *   (3e) grad Q(zc) = H zc + h is within eg = gamma_4 (|Hm| |zc| + |hm|) + Hr |zc| + hr of g =
 *        fl(Hm zc + hm), so |K grad Q(zc)| <= Gc := || |fl(K g)| + gamma_3 |K| |g| + |K| eg ||, each
 *        bound computed in at most 11 roundings and rounded up by (1 + gamma_23).
 *   (3f) Q(zc) >= Qc := fl(cm/2 + hm.zc + zc^T Hm zc / 2) - gamma_16 (cm/2 + |hm|.|zc| + |zc|^T
 *        |Hm| |zc| / 2) - (cr/2 + hr.|zc| + |zc|^T Hr |zc| / 2) (8 roundings in the value, at most 10
 *        in the bounds, rounded up by (1 + gamma_23); the difference rounded down).
 *      Then Q(z) >= Qc - Gc r + (lambda/2) r^2 with r = |y|, so Q(z) <= n T gives r <= R :=
 *      (Gc + sqrt(Gc^2 + 2 lambda (n T - Qc))) / lambda and |z_j - zc_j| <= R |column j of K|: the
 *      next box is Z intersected with that (the bounding box of the ellipsoid), each side widened
 *      by 2^-30. Repeated while it shrinks a side of the box by more than 1% (at most 40 times).
 *      On the profile tracks the steps' ratio of convergence is about 1/2 (about 9 steps); stopping
 *      at 5% instead of 1% saves two of them but leaves a larger box for step (4)
 *      (doc/inverse_depth_shrink.md).
 *  (4) Convexity on the final box Z: the Hessian of phi at v is N(v) = (1/|v|^2) [(u.w) I + u w^T +
 *      w u^T - 3 (u.w) u u^T], so that of F is H(z) / n, H(z) := sum_i J_i^T N_i(v_i(z)) J_i,
 *      J_i = [e_0, e_1, -d_i] (in the frame). Each box Y (first Z, then the bisection's) is tested
 *      by (a), and by (b) where (a) fails (on at most 4 boxes per point: (b) costs ~5 of (a)'s);
 *      a box neither proves is bisected along its widest (scaled) side and each part is tested
 *      (at most min(200, 4000 / n) boxes in all). Any box either proves is convex. A Hessian
 *      positive semi-definite at every point of the convex Z makes F convex on Z.
 *   (a) The midpoint minus the variation. z_m = Y's midpoint, h_j >= |z_j - z_m,j| on Y, and per
 *      view delta_i >= |(h_0 + h_2 |d_i0|, h_1 + h_2 |d_i1|, h_2 |d_i2|)| >= |v_i(z) - v_i(z_m)|,
 *      r_i := |v_i(z_m)| - delta_i > 0 (<= |v| on every segment [v_i(z_m), v_i(z)]). For g in R^3
 *      and v on the segment, Dv = v_i(z) - v_i(z_m), P = I - u u^T, s = P w, eta = P Dv / |v|:
 *        d/dt g^T N(v + t Dv) g = {(eta.s) (|P g|^2 - 2 (u.g)^2) - 4 (u.w)(u.g)(eta.g) + 2 (eta.g)(s.g)} / |v|^2
 *                                 - 2 (u.Dv) [(u.w) |P g|^2 + 2 (u.g)(s.g)] / |v|^3
 *      (from du = eta, d(u.w) = eta.s, ds = -(eta.s) u - (u.w) eta, d|v|^-2 = -2 (u.Dv) / |v|^3).
 *      With gr = |u.g|, gt = |P g|, |eta.g| <= |Dv| gt / |v|, |s.g| <= sigma gt, sigma = |P w|:
 *        plain: |g^T (N(v) - N(v_m)) g| <= 3 |w| delta |g|^2 / r^3 (the sharp constant of
 *               doc/restart_screen.md, |D^3 (w.u)[h,h,h]| <= 3 |w| |h|^3 / |v|^3, and the norm of a
 *               symmetric trilinear form is its sup on the diagonal);
 *        split: |...| <= (delta / r^3) (alpha gt^2 + beta gr^2 + gamma gr gt), alpha = 3 sigma + 2 |w|,
 *               beta = 2 sigma, gamma = 4 |w| + 4 sigma, with sigma <= sigma^ + eps |w| on the segment.
 *      Here u^ is a unit vector (the midpoints of u_i(z_m)'s interval, normalized), eps_i >=
 *      2 delta_i / |v_i(z_m)| + 2 (sum of u_i(z_m)'s radii) >= |u(v) - u^| on the segment, sigma^ =
 *      |u^ x w|; with a = |u^.g|, b = |P_u^ g|: gr <= (1 + eps) a + eps b, gt <= (1 + eps) b + eps a,
 *      and a b <= (a^2 / kap + kap b^2) / 2 (kap_i = max(1, |D^-1 J_i^T u^_i|); any kap > 0 is
 *      sound), which gives ka a^2 + kb b^2. For g = J_i y: a^2 = y^T t t^T y (t_i = J_i^T u^_i) and
 *      b^2 = y^T (G_i - t t^T) y, G_i = J_i^T J_i. Hence H(z) >= H(z_m) - B on Y (Loewner order),
 *      for either positive semi-definite
 *        B_plain = sum_i (3 |w_i| delta_i / r_i^3) G_i,   B_split = sum_i (delta_i / r_i^3) [kb_i G_i + (ka_i - kb_i) t_i t_i^T],
 *      and (a) proves Y convex when D^-1 (H(z_m) - B) D^-1 is proven positive definite for B_split or
 *      B_plain (a Cholesky of its midpoint minus tau I and the row sums of its radii, as in (b)).
 *      Rounding: H(z_m) is (b)'s evaluation on the point z_m (intervals); delta, |v_i(z_m)|'s lower
 *      end, r (rounded down), |w|, sigma^, eps, alpha, beta, gamma, ka, kb and kap's products are rounded outward
 *      one operation at a time (|y| 2^-50 + 2^-1000, below); B's entries are intervals. It costs one
 *      point evaluation and O(1) per view, against (b)'s two evaluations with the three dH_k. Checked
 *      in test/test_inverse_depth_lipschitz.cpp (long double at sampled points; the plain constant
 *      cannot be halved).
 *   (b) The interval Hessian. Evaluated in interval arithmetic over Y, the tighter of the plain
 *      evaluation and the mean-value form H(z_m) + sum_k |z_k - z_m,k| [dH_k over Y] gives a
 *      matrix interval [M - E, M + E]; a Cholesky of D^-1 M D^-1 - tau I and the row sums of
 *      D^-1 E D^-1 prove it positive definite on all of Y (with every |v_i| > 0 on Y).
 *  (5) z^ in Z (checked), F convex on Z: F(z) >= F(z^) + grad F(z^).(z - z^) for z in Z, which
 *      is L's second term. An x with f(x) <= T has z(x) in Z (steps 1-3), so f(x) = F(z(x)) >= L;
 *      the others have f(x) > T >= L.
 * Rigour: every quantity of steps 1-5 (d_i = c_i - c0, M^T M - I and sigma, the products with
 * M's entries (exact doubles, used as stored: M's own rounding is not an error of the proof), the v_i over boxes, Q's
 * coefficients per ray, the Hessian intervals, F(z^) and its gradient) is an interval evaluated with each
 * IEEE-754 operation's result widened outward by |y| 2^-50 + 2^-1000 (at least two ulps: the
 * exact result lies inside); the Cholesky steps use choleskyProvesShiftedPd() on the intervals'
 * midpoints, the radii entering by row sums (Weyl); f(x*) is bounded as in certificate 1, item (4).
 * Step (3)'s per-step quantities (V_i, omega_i, H, h, cc, S, grad Q(zc), Q(zc)) are plain doubles
 * with the a priori bounds of (3a)-(3f) instead (until session 15 they were intervals too: 4-7x
 * the time of the loop, doc/inverse_depth_shrink.md).
 *
 * Cost O(n) per shrinking step and per box: about 20-150 us at 10-40 views
 * (bench/bench_forward --profile). Measured on forward motion (doc/hard_tail.md): it proves the
 * points that certificate 1's multipliers cannot, also on an exactly straight path.
 * Returns the bound (valid whenever finite, certified or not) and the decision; x's feasibility
 * is not tested. */
CertificateBound inverseDepthBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options,
                                     InverseDepthStats* stats = nullptr, InverseDepthProof* proof = nullptr);

/** Test hook of step (4) (a): the data in the frame d_i, w_i (n x 3 each, taken as exact), the
 * box [lo, hi] and the scaling D (powers of two). True when (a) proves the Hessian positive
 * definite on the box. Bplain and Bsplit (when not null) receive the midpoints of the two bounds
 * B (unscaled and without the 1/n: sum_i J_i^T N_i(v_i(z)) J_i >= the same at z_m minus B on the
 * box; NaN when (a) stopped early). boundFactor multiplies both (1 in the certificate). */
bool inverseDepthLipschitzTest(const std::vector<Eigen::Vector3d>& d, const std::vector<Eigen::Vector3d>& w, const double lo[3],
                               const double hi[3], const double scale[3], double boundFactor, Eigen::Matrix3d* Bplain,
                               Eigen::Matrix3d* Bsplit);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
