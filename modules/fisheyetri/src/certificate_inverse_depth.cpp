// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The inverse-depth certificate (certificate_inverse_depth.hpp): interval arithmetic with
// outward rounding, an ellipsoid step that shrinks the sublevel set's box, and a Hessian bound.
#include "certificate_inverse_depth.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "rigorous_pd.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/** The ellipsoid steps stop when one shrinks no side of the box by more than 1%. */
constexpr double kShrinkStop = 0.99;
/** At most this many boxes get a Hessian bound, and at most kMaxBoxWork / n of them (each box
 * costs O(n), about 25 us at 40 views: a failure then stays near 2.5 ms). */
constexpr int kMaxBoxes = 200;
constexpr int kMaxBoxWork = 4000;
/** Step (4)'s interval test (b) runs on at most this many boxes per point, those where (a) fails
 * first (b costs ~5 of a's; on 9,808 forward and real tracks it never proved a box a had failed). */
constexpr int kMaxIntervalBoxes = 4;

/** y widened by |y| 2^-50 + 2^-1000: at least 4 ulps of y (an ulp is <= 2^-52 |y|, or 2^-1074),
 * so fl(y +- that) lies beyond the exact result of the operation that produced y (within half
 * an ulp of it). Non-finite values stay non-finite (the callers then give up). */
inline double up(double y) { return y + (std::abs(y) * 0x1p-50 + 0x1p-1000); }
inline double dn(double y) { return y - (std::abs(y) * 0x1p-50 + 0x1p-1000); }

/** rad(x): an upper bound of the exact value of a radius x computed as a sum of at most 8
 * nonnegative products (at most 16 roundings, relative error below 16 u = 2^-49): x (1 + 2^-48)
 * rounded (at least x (1 + 2^-49)), plus 2^-1000 for underflow. */
inline double rad(double x) { return x * (1.0 + 0x1p-48) + 0x1p-1000; }

/** A closed interval in midpoint-radius form {m +- r} that contains an exact real number (Rump,
 * BIT 39 (1999) 534-554): each operation's midpoint is the rounded result and its radius bounds
 * the propagated radii plus the midpoint's own rounding, |m| 2^-52 (twice half an ulp). */
struct Iv {
    double m = 0.0, r = 0.0;
    Iv() = default;
    explicit Iv(double v) : m(v), r(0.0) {}
    /** The interval [l, h] (l <= h). */
    Iv(double l, double h) : m(0.5 * l + 0.5 * h), r(std::max(up(m - l), up(h - m))) {}
    /** The interval [l, h] (l <= h). */
    static Iv bounds(double l, double h) {
        Iv a;
        a.m = 0.5 * l + 0.5 * h;
        a.r = std::max(up(a.m - l), up(h - a.m));
        return a;
    }
    double lo() const { return dn(m - r); }
    double hi() const { return up(m + r); }
    double mag() const { return up(std::abs(m) + r); }
    double mid() const { return m; }
};

inline Iv make(double m, double r) {
    Iv a;
    a.m = m;
    a.r = r;
    return a;
}
inline Iv operator+(const Iv& a, const Iv& b) {
    const double m = a.m + b.m;
    return make(m, rad(a.r + b.r + std::abs(m) * 0x1p-52));
}
inline Iv operator-(const Iv& a, const Iv& b) {
    const double m = a.m - b.m;
    return make(m, rad(a.r + b.r + std::abs(m) * 0x1p-52));
}
inline Iv operator-(const Iv& a) { return make(-a.m, a.r); }
inline Iv operator*(const Iv& a, double c) {
    const double m = a.m * c;
    return make(m, rad(a.r * std::abs(c) + std::abs(m) * 0x1p-52));
}
inline Iv operator*(const Iv& a, const Iv& b) {
    const double m = a.m * b.m;
    return make(m, rad(std::abs(a.m) * b.r + a.r * std::abs(b.m) + a.r * b.r + std::abs(m) * 0x1p-52));
}
inline Iv sqr(const Iv& a) {
    const double m = a.m * a.m;
    const Iv s = make(m, rad(2.0 * std::abs(a.m) * a.r + a.r * a.r + m * 0x1p-52));
    // x^2 >= 0: clip the lower end at 0.
    if (s.m - s.r >= 0.0) return s;
    return Iv::bounds(0.0, s.hi());
}
/** 1 / a for a.lo() > 0 (the caller checks). */
inline Iv reciprocal(const Iv& a) { return Iv::bounds(dn(1.0 / a.hi()), up(1.0 / a.lo())); }
inline Iv sqrtIv(const Iv& a) { return Iv::bounds(std::max(0.0, dn(std::sqrt(std::max(0.0, a.lo())))), up(std::sqrt(a.hi()))); }

using Iv3 = std::array<Iv, 3>;

inline Iv dot(const Iv3& a, const Iv3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Iv dot(const Iv3& a, const Eigen::Vector3d& b) { return a[0] * b.x() + a[1] * b.y() + a[2] * b.z(); }

/** Upper triangle of a symmetric 3 x 3 interval matrix: (00, 01, 02, 11, 12, 22). */
using Sym3 = std::array<Iv, 6>;
constexpr int kSymIndex[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

/** A power of two near sqrt(x) (x > 0): scalings by it are exact. */
double powerOfTwoNearSqrt(double x) {
    int e = 0;
    std::frexp(x, &e);
    return std::ldexp(1.0, e / 2);
}

/** A lower bound of lambda_min(D^-1 H D^-1) for every exact H in the interval matrix, D =
 * diag(scale) (powers of two, so the scaling is exact), by a Cholesky of the midpoint minus tau I
 * (choleskyProvesShiftedPd()) and the row sums of the radii (Weyl); 0 when nothing is proved. */
double scaledLambdaLowerBound(const Sym3& H, const double scale[3]) {
    Eigen::Matrix3d mid;
    double radius[3] = {0.0, 0.0, 0.0};
    for (int j = 0; j < 3; ++j)
        for (int l = 0; l < 3; ++l) {
            const Iv& h = H[kSymIndex[j][l]];
            if (!std::isfinite(h.m) || !std::isfinite(h.r)) return 0.0;
            const double inv = 1.0 / (scale[j] * scale[l]);  // a power of two: exact
            mid(j, l) = h.m * inv;
            radius[j] = up(radius[j] + h.r * inv);
        }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(mid, Eigen::EigenvaluesOnly);
    const double tau = 0.5 * eig.eigenvalues()(0);
    if (!(tau > 0.0)) return 0.0;
    double B[9] = {mid(0, 0) - tau, 0.0, 0.0, mid(1, 0), mid(1, 1) - tau, 0.0, mid(2, 0), mid(2, 1), mid(2, 2) - tau};
    const double delta = choleskyProvesShiftedPd(B, 3, 0.0, gammaUpper(1.0));
    const double lambda = dn(dn(tau - up(delta)) - std::max({radius[0], radius[1], radius[2]}));
    return lambda > 0.0 ? lambda : 0.0;
}

/** Per-thread buffers, grown to the largest n seen. */
struct Workspace {
    std::vector<Iv3> d;       // d_i = Q^T (c_i - c0), the centres in the frame
    std::vector<Iv3> w;       // Q^T w_i, the bearings in the frame
    std::vector<Sym3> JJ;     // J_i^T J_i
    std::vector<Iv> dw;       // d_i . w_i
    // Step (3) in plain doubles, one array per channel (certificate_inverse_depth.hpp, step 3):
    // the ends of d_i's entries, the midpoints of Q's fixed coefficients (G_i: 6, Gb_i: 3, bb_i: 1,
    // channels 0-5 G_i's upper triangle in Sym3 order, 6-8 Gb_i, 9 bb_i) and the weights omega_i
    // of the current box.
    Eigen::ArrayXd dlo[3], dhi[3];
    Eigen::ArrayXd g[10];
    Eigen::ArrayXd omega;
    void reserve(int n) {
        if (static_cast<int>(d.size()) >= n) return;
        d.resize(n);
        w.resize(n);
        JJ.resize(n);
        dw.resize(n);
        for (int t = 0; t < 3; ++t) dlo[t].resize(n), dhi[t].resize(n);
        for (Eigen::ArrayXd& a : g) a.resize(n);
        omega.resize(n);
    }
};

struct Box {
    double lo[3], hi[3];
};

/** The frame of the data (certificate_inverse_depth.hpp, "Coordinates"): c0 = centres[k] and
 * M = [m0 m1 m2], doubles, m2 = w_k, near an orthogonal matrix Q (its polar factor) with
 * ||Q - M||_2 <= e. The certificate runs on the data in Q's frame, Q^T (c_i - c0) and Q^T w_i,
 * enclosed by intervals. */
struct Frame {
    int k = 0;
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    double e = 0.0;  //!< an upper bound of ||M^T M - I||_F, hence of ||Q - M||_2
};

/** v_i(z) = (p0, p1, 1) - rho d_i over a box (d_i in the frame). */
// G_i = J_i^T J_i for J_i = [e_0, e_1, -d_i] (in the frame).
Sym3 jacobianGram(const Iv3& d) {
    Sym3 G;
    G[kSymIndex[0][0]] = Iv(1.0);
    G[kSymIndex[0][1]] = Iv(0.0);
    G[kSymIndex[0][2]] = -d[0];
    G[kSymIndex[1][1]] = Iv(1.0);
    G[kSymIndex[1][2]] = -d[1];
    G[kSymIndex[2][2]] = dot(d, d);
    return G;
}

inline Iv3 vOver(const Iv3& d, const Iv& p0, const Iv& p1, const Iv& rho) {
    return {p0 - rho * d[0], p1 - rho * d[1], Iv(1.0) - rho * d[2]};
}

inline Iv widened(const Iv& a, double e) { return make(a.m, up(a.r + e)); }

/** The unit vector along t (approximately; any direction is sound). */
Eigen::Vector3d unitAlong(const Eigen::Vector3d& t) { return t / t.norm(); }

/** The frame of the data: k the centre nearest the centres' mean, m2 = w_k; m0 the direction,
 * orthogonal to w_k, of the centre c_j - c_k farthest from the line c_k + R w_k (the baseline
 * that gives the parallax), or where every centre is on that line (to 1e-9 of the spread) of the
 * bearing w_j farthest from w_k, or where those are parallel too of the world axis least aligned
 * with w_k; m1 = m2 x m0. Every choice but the last turns with the world (up to round-off and
 * ties). e bounds ||M^T M - I||_F in interval arithmetic; false when M is not near orthogonal
 * (e >= 1e-6: not with these columns, unless w_k is far from unit). */
bool makeFrame(const Rays& rays, Frame* out) {
    const int n = rays.size();
    Frame fr;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& c : rays.centers) mean += c;
    mean /= n;
    double best = kInf;
    for (int i = 0; i < n; ++i) {
        const double dist = (rays.centers[i] - mean).squaredNorm();
        if (dist < best) best = dist, fr.k = i;
    }
    const Eigen::Vector3d& wk = rays.bearings[fr.k];
    const Eigen::Vector3d e = unitAlong(wk);
    const auto across = [&](const Eigen::Vector3d& t) -> Eigen::Vector3d { return t - t.dot(e) * e; };
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    double spread = 0.0, far = 0.0;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = rays.centers[i] - rays.centers[fr.k];
        spread = std::max(spread, d.norm());
        const Eigen::Vector3d t = across(d);
        if (t.squaredNorm() > far) far = t.squaredNorm(), axis = t;
    }
    if (!(std::sqrt(far) > 1e-9 * spread)) {
        far = 0.0;
        for (int i = 0; i < n; ++i) {
            const Eigen::Vector3d t = across(rays.bearings[i]);
            if (t.squaredNorm() > far) far = t.squaredNorm(), axis = t;
        }
        if (!(std::sqrt(far) > 1e-9)) {
            int j = 0;
            wk.cwiseAbs().minCoeff(&j);
            axis = across(Eigen::Vector3d::Unit(j));
        }
    }
    const Eigen::Vector3d m0 = unitAlong(across(unitAlong(axis)));
    fr.M.col(0) = m0;
    fr.M.col(1) = wk.cross(m0);
    fr.M.col(2) = wk;
    if (!fr.M.allFinite()) return false;
    double e2 = 0.0;
    for (int j = 0; j < 3; ++j)
        for (int l = j; l < 3; ++l) {
            const Iv g = Iv(fr.M(0, j)) * fr.M(0, l) + Iv(fr.M(1, j)) * fr.M(1, l) + Iv(fr.M(2, j)) * fr.M(2, l) -
                         Iv(j == l ? 1.0 : 0.0);
            const double m = g.mag();
            e2 = up(e2 + up(up(m * m) * (j == l ? 1.0 : 2.0)));
        }
    fr.e = up(std::sqrt(e2));
    if (!(fr.e < 1e-6)) return false;
    *out = fr;
    return true;
}

/** Q^T a enclosed: M^T a in interval arithmetic, each entry widened by e |a| (|(Q - M)^T a| <= e |a|). */
Iv3 toFrame(const Frame& fr, const Iv3& a) {
    double a2 = 0.0;
    for (int t = 0; t < 3; ++t) a2 = up(a2 + up(a[t].mag() * a[t].mag()));
    const double reach = up(fr.e * up(std::sqrt(a2)));
    Iv3 out;
    for (int j = 0; j < 3; ++j) out[j] = widened(dot(a, Eigen::Vector3d(fr.M.col(j))), reach);
    return out;
}

/** The Hessian term J^T N J of ray i, N(v) = M(u) / |v|^2, and (when dH is not null) its
 * derivatives along z_k, over the intervals v. With a = J^T u, sigma = J^T s (s = w - (u.w) u),
 * G = J^T J and cw = u.w (certificate_inverse_depth.hpp, step 4):
 *   J^T M J = cw (G - a a^T) + a sigma^T + sigma a^T,
 *   d/dz_k (J^T N J) = [sigma_k (G - 3 a a^T) - 2 cw (bt a^T + a bt^T) + bt sigma^T + sigma bt^T
 *                       - 2 a_k J^T M J] / |v|^3,  bt = G e_k - a_k a
 * (from du = P dv / |v|, d(u.w) = s.du, dP = -(du u^T + u du^T), ds = -d(u.w) u - (u.w) du,
 * d|v|^-2 = -2 (u.dv) / |v|^3, dv = J e_k). Adds them to H and dH[k]; false when |v| may be 0.
 * normLo and unit (when not null) receive a lower bound of |v| and the intervals of u = v / |v|. */
bool addHessianTerm(const Iv3& d, const Sym3& G, const Iv3& w, const Iv3& v, Sym3* H, Sym3* dH, double* normLo = nullptr,
                    Iv3* unit = nullptr) {
    const Iv r2 = sqr(v[0]) + sqr(v[1]) + sqr(v[2]);
    if (!(r2.lo() > 0.0)) return false;
    const Iv norm = sqrtIv(r2);
    if (normLo) *normLo = norm.lo();
    const Iv invR = reciprocal(norm), invR2 = reciprocal(r2);
    const Iv3 u = {v[0] * invR, v[1] * invR, v[2] * invR};
    if (unit) *unit = u;
    const Iv cw = dot(u, w);
    const Iv3 sv = {w[0] - cw * u[0], w[1] - cw * u[1], w[2] - cw * u[2]};
    // J = [e_0, e_1, -d] (in the frame).
    const Iv3 a = {u[0], u[1], -dot(d, u)};
    const Iv3 sg = {sv[0], sv[1], -dot(d, sv)};
    Sym3 M;
    for (int l = 0; l < 3; ++l)
        for (int m = l; m < 3; ++m) {
            const int e = kSymIndex[l][m];
            M[e] = cw * (G[e] - a[l] * a[m]) + a[l] * sg[m] + sg[l] * a[m];
            (*H)[e] = (*H)[e] + M[e] * invR2;
        }
    if (!dH) return true;
    const Iv invR3 = invR2 * invR;
    for (int k = 0; k < 3; ++k) {
        Iv3 bt;
        for (int l = 0; l < 3; ++l) bt[l] = G[kSymIndex[k][l]] - a[k] * a[l];
        for (int l = 0; l < 3; ++l)
            for (int m = l; m < 3; ++m) {
                const int e = kSymIndex[l][m];
                const Iv t = sg[k] * (G[e] - a[l] * a[m] * 3.0) - cw * (bt[l] * a[m] + a[l] * bt[m]) * 2.0 + bt[l] * sg[m] +
                             sg[l] * bt[m] - a[k] * M[e] * 2.0;
                dH[k][e] = dH[k][e] + t * invR3;
            }
    }
    return true;
}

/** Step (4) (a), the cheap sufficient test (certificate_inverse_depth.hpp, step 4 (a)): the
 * Hessian H(z_m) at the box's midpoint in point intervals and two positive semi-definite bounds
 * B of its variation over the box, H(z) >= H(z_m) - B (the plain and the split form of the
 * header); a Cholesky of D^-1 (H(z_m) - B) D^-1 proves the Hessian positive definite on the whole
 * box. false proves nothing (the caller then runs the interval test (b), hessianPositiveOn(),
 * with the same midpoint Hessian when midpointDone). boundFactor multiplies both bounds (1; tests
 * pass 1/2 to see them fail); plainOut and splitOut (when not null) receive the two B. */
bool hessianPositiveByLipschitz(int n, const Workspace& ws, const Box& box, const double scale[3], Sym3* midpoint,
                                bool* midpointDone, double boundFactor = 1.0, Sym3* plainOut = nullptr,
                                Sym3* splitOut = nullptr) {
    *midpointDone = false;
    double zm[3], half[3];
    for (int j = 0; j < 3; ++j) {
        zm[j] = 0.5 * box.lo[j] + 0.5 * box.hi[j];
        half[j] = std::max(up(zm[j] - box.lo[j]), up(box.hi[j] - zm[j]));
    }
    const Iv m0(zm[0]), m1(zm[1]), m2(zm[2]);
    const double inv[3] = {1.0 / scale[0], 1.0 / scale[1], 1.0 / scale[2]};  // powers of two: exact
    Sym3& Hc = *midpoint;
    Hc = Sym3();
    bool bounded = true;  // false once some view's bound is not finite (Hc is still completed)
    // The plain bound B_plain = sum_i c_i G_i, c_i = 3 |w| delta_i / r_i^3, G_i = J_i^T J_i (ws.JJ),
    // and the split bound B_split = sum_i [kb_i G_i + (ka_i - kb_i) t_i t_i^T], t_i = J_i^T u^_i
    // (both unscaled, without the 1/n, as Hc; intervals).
    Sym3 Bp;
    Sym3 S;
    for (int i = 0; i < n; ++i) {
        const Iv3& d = ws.d[i];
        const Iv3& w = ws.w[i];
        const Sym3& G = ws.JJ[i];
        double vlo = 0.0;
        Iv3 u;
        if (!addHessianTerm(d, G, w, vOver(d, m0, m1, m2), &Hc, nullptr, &vlo, &u)) return false;
        if (!bounded) continue;
        const double d0 = d[0].mag(), d1 = d[1].mag(), d2 = d[2].mag();
        // v_i(z) - v_i(z_m) = (dz0 - drho d0, dz1 - drho d1, -drho d2), |dz_j| <= half_j.
        const double e0 = up(half[0] + up(half[2] * d0)), e1 = up(half[1] + up(half[2] * d1)), e2 = up(half[2] * d2);
        const double delta = up(std::sqrt(up(up(up(e0 * e0) + up(e1 * e1)) + up(e2 * e2))));
        const double rmin = dn(vlo - delta);
        const double wn = up(std::sqrt(up(up(up(w[0].mag() * w[0].mag()) + up(w[1].mag() * w[1].mag())) + up(w[2].mag() * w[2].mag()))));
        const double k = up(up(delta * boundFactor) / dn(dn(rmin * rmin) * rmin));  // delta / r^3 (times the factor)
        if (!(rmin > 0.0) || !std::isfinite(k)) {
            bounded = false;
            continue;
        }
        // 3: the sharp constant of one view's third derivative, |D^3 (w.u)[h,h,h]| <= 3 |w| |h|^3 / |v|^3
        // (doc/restart_screen.md; restart_screen.hpp's kThirdDerivative, not included: another module).
        const double ci = up(up(3.0 * wn) * k);
        for (int e = 0; e < 6; ++e) Bp[e] = Bp[e] + G[e] * ci;
        // u^ = ut / |ut|, ut = the midpoints of u's intervals; eps >= |u(v) - u^| on the box:
        // |u(v) - u(v_m)| <= 2 delta / |v_m|, |u(v_m) - u^| <= 2 |u(v_m) - ut| <= 2 sum of u's radii.
        const double ut[3] = {u[0].m, u[1].m, u[2].m};
        const double eps = up(up(up(2.0 * delta) / vlo) + up(2.0 * up(up(u[0].r + u[1].r) + u[2].r)));
        const Iv nu2 = Iv(ut[0]) * ut[0] + Iv(ut[1]) * ut[1] + Iv(ut[2]) * ut[2];
        if (!(nu2.lo() > 0.0)) {
            bounded = false;
            continue;
        }
        const Iv invU = reciprocal(sqrtIv(nu2));
        // sigma >= |P_u w| on the box: |ut x w| / |ut| + eps |w|.
        const Iv x0 = w[2] * ut[1] - w[1] * ut[2], x1 = w[0] * ut[2] - w[2] * ut[0], x2 = w[1] * ut[0] - w[0] * ut[1];
        const double cross = up(std::sqrt(up(up(up(x0.mag() * x0.mag()) + up(x1.mag() * x1.mag())) + up(x2.mag() * x2.mag()))));
        const double sigma = up(up(cross * invU.hi()) + up(eps * wn));
        // |g^T (N(v) - N(v_m)) g| <= (delta / r^3) (A gt^2 + B gr^2 + C gr gt) along the segment,
        // gr, gt the radial and transverse parts of g at v; at u^ (a, b) with gr <= (1 + eps) a +
        // eps b, gt <= (1 + eps) b + eps a: Paa a^2 + Pbb b^2 + Pab a b; a b <= (a^2 / kap + kap b^2) / 2.
        const double A = up(up(3.0 * sigma) + up(2.0 * wn)), B = up(2.0 * sigma), C = up(up(4.0 * wn) + up(4.0 * sigma));
        const double e1p = up(1.0 + eps), e1p2 = up(e1p * e1p), ee = up(eps * eps), ep = up(eps * e1p);
        const double Paa = up(up(up(B * e1p2) + up(A * ee)) + up(C * ep));
        const double Pbb = up(up(up(A * e1p2) + up(B * ee)) + up(C * ep));
        const double Pab = up(up(2.0 * up(ep * up(A + B))) + up(C * up(e1p2 + ee)));
        // t_i / |ut| scaled by D^-1 (exact: powers of two), for kap; unscaled again in S below.
        const Iv t0 = Iv(ut[0] * inv[0]) * invU, t1 = Iv(ut[1] * inv[1]) * invU;
        const Iv t2 = -(dot(d, Eigen::Vector3d(ut[0], ut[1], ut[2])) * inv[2]) * invU;
        // Any kap > 0 is sound; this one (certificate.hpp, (I5)) is max(1, |D^-1 J^T u^|).
        const double kap = std::max(1.0, std::sqrt(t0.m * t0.m + t1.m * t1.m + t2.m * t2.m));
        const double ka = up(k * up(Paa + up(Pab / (2.0 * kap)))), kb = up(k * up(Pbb + up(Pab * kap * 0.5)));
        const Iv dk = Iv(ka) - Iv(kb);
        const Iv t[3] = {t0, t1, t2};
        for (int j = 0; j < 3; ++j)
            for (int l = j; l < 3; ++l) {
                const int e = kSymIndex[j][l];
                S[e] = S[e] + G[e] * kb + t[j] * t[l] * (dk * (scale[j] * scale[l]));
            }
    }
    *midpointDone = true;
    if (!bounded) {
        const Iv nan(std::numeric_limits<double>::quiet_NaN());
        if (plainOut) plainOut->fill(nan);
        if (splitOut) splitOut->fill(nan);
        return false;
    }
    // H(z) >= H(z_m) - B on the box (B either bound, both positive semi-definite): a Cholesky of
    // D^-1 (H(z_m) - B) D^-1 minus tau I, the radii by row sums (scaledLambdaLowerBound()).
    const auto provesWith = [&](const Sym3& B) {
        Sym3 diff;
        for (int e = 0; e < 6; ++e) diff[e] = Hc[e] - B[e];
        return scaledLambdaLowerBound(diff, scale) > 0.0;
    };
    if (plainOut) *plainOut = Bp;
    if (splitOut) *splitOut = S;
    return provesWith(S) || provesWith(Bp);
}

/** Step (4): the Hessian of F is positive definite at every point of the box, by the mean-value
 * form H(z) in H(z_m) + sum_k |z_k - z_m,k| [dH_k over the box] (entrywise; H is C^1 on the box
 * when no v_i vanishes there), z_m the box's midpoint. midpoint (when not null): H(z_m) as
 * hessianPositiveByLipschitz() computed it (the same intervals this function would compute). */
bool hessianPositiveOn(int n, const Workspace& ws, const Box& box, const double scale[3], const Sym3* midpoint = nullptr) {
    const Iv p0(box.lo[0], box.hi[0]), p1(box.lo[1], box.hi[1]), rho(box.lo[2], box.hi[2]);
    double zm[3], half[3];
    for (int j = 0; j < 3; ++j) {
        zm[j] = 0.5 * box.lo[j] + 0.5 * box.hi[j];
        half[j] = std::max(up(zm[j] - box.lo[j]), up(box.hi[j] - zm[j]));
    }
    const Iv m0(zm[0]), m1(zm[1]), m2(zm[2]);
    Sym3 Hc, Hbox, dH[3];
    if (midpoint) Hc = *midpoint;
    for (int i = 0; i < n; ++i) {
        const Iv3& w = ws.w[i];
        if (!midpoint && !addHessianTerm(ws.d[i], ws.JJ[i], w, vOver(ws.d[i], m0, m1, m2), &Hc, nullptr)) return false;
        if (!addHessianTerm(ws.d[i], ws.JJ[i], w, vOver(ws.d[i], p0, p1, rho), &Hbox, dH)) return false;
    }
    Sym3 H;
    for (int e = 0; e < 6; ++e) {
        double reach = 0.0;
        for (int k = 0; k < 3; ++k) reach = up(reach + up(dH[k][e].mag() * half[k]));
        // The tighter of the mean-value form and the plain interval evaluation over the box.
        const double clo = dn(Hc[e].lo() - reach), chi = up(Hc[e].hi() + reach);
        H[e] = Iv::bounds(std::max(clo, Hbox[e].lo()), std::min(chi, Hbox[e].hi()));
    }
    return scaledLambdaLowerBound(H, scale) > 0.0;
}

/** Step (3)'s fixed data: per channel c (Workspace::g), sumAbs[c] >= sum_i |g_c,i| and sumRad[c]
 * >= sum_i (the radius of the interval whose midpoint g_c,i is), once the set-up has inflated the
 * plain sums; dmag[t] >= max_i |d_i,t| (every exact value in the intervals). */
struct QuadraticData {
    double sumAbs[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    double sumRad[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    double dmag[3] = {0, 0, 0};
};

/** Step (3) on a box Z (certificate_inverse_depth.hpp, "3a"-"3c"): the weights omega_i (doubles,
 * 0 < omega_i <= 1 / max_Z |v_i|^2, into ws.omega) and the coefficients of Q = sum_i omega_i
 * |w_i x v_i|^2 / 2 = z^T H z / 2 + h.z + cc / 2 enclosed in midpoint-radius form, in plain doubles
 * with a priori rounding bounds. False when some V_i^2 is not finite or below 1e-200. */
bool quadraticOnBox(int n, Workspace& ws, const QuadraticData& q, const Box& box, double mid[10], double radius[10]) {
    const double r0 = box.lo[2], r1 = box.hi[2];
    if (!(r0 >= 0.0 && r1 >= r0 && std::isfinite(r1))) return false;
    // (3a) max_Z |p_t - rho d_t| <= max(b_t - rho dlo_t, rho dhi_t - a_t) over rho in {r0, r1}
    // (rho >= 0; p_t in [a_t, b_t], (a_2, b_2) = (1, 1)); each candidate is computed with two
    // roundings, within 2^-51 (|p|max + r1 |d_t|max) of its exact value.
    const double a[3] = {box.lo[0], box.lo[1], 1.0}, b[3] = {box.hi[0], box.hi[1], 1.0};
    Eigen::ArrayXd& om = ws.omega;
    auto S = om.head(n);
    for (int t = 0; t < 3; ++t) {
        const double margin = up(up(std::max(std::abs(a[t]), std::abs(b[t])) + up(r1 * q.dmag[t])) * 0x1p-51);
        const auto dl = ws.dlo[t].head(n), dh = ws.dhi[t].head(n);
        const auto m = ((b[t] - r0 * dl).max(b[t] - r1 * dl)).max((r0 * dh - a[t]).max(r1 * dh - a[t])) + margin;
        if (t == 0) S = m.max(0.0).square();
        else S += m.max(0.0).square();
    }
    // (3b) V_i^2 = S_i (1 + 2^-48) >= sum_t (max_Z |v_i,t|)^2, omega_i = fl(1 / V_i^2) (1 - 2^-50) <= 1 / V_i^2.
    if (!(S.minCoeff() >= 1e-200) || !(S.maxCoeff() <= 1e300)) return false;
    S = (1.0 - 0x1p-50) / (S * (1.0 + 0x1p-48));
    const double omegaMax = S.maxCoeff();
    // (3c) Each coefficient: the exact sum_i omega_i G_i,c is within gamma_n sum_i omega_i |g_c,i| +
    // sum_i omega_i rad_c,i + n 2^-1000 of the computed sum (any order of summation).
    const double gn = gammaUpper(n);
    for (int c = 0; c < 10; ++c) {
        mid[c] = (S * ws.g[c].head(n)).sum();
        radius[c] = up(inflated(omegaMax * (gn * q.sumAbs[c] + q.sumRad[c]), 3.0) + n * 0x1p-1000);
        if (!std::isfinite(mid[c]) || !std::isfinite(radius[c])) return false;
    }
    return true;
}

/** One ellipsoid step on Q = z^T H z / 2 + h.z + cc / 2, its coefficients within `radius` of `mid`
 * (quadraticOnBox(); certificate_inverse_depth.hpp, "3d"-"3f"), in plain doubles with a priori
 * rounding bounds: zc (the midpoint system's solution), K = L^-1 for the Cholesky factor L of
 * H's midpoint, lambda <= lambda_min(K H K^T) proved, and then every z with Q(z) <= nT has
 * |z_j - zc_j| <= R |column j of K|: R returned. False when nothing is proved. */
bool ellipsoidStep(const double mid[10], const double radius[10], double nT, Eigen::Vector3d* zcOut, Eigen::Matrix3d* KOut,
                   double* lambdaOut, double* ROut) {
    Eigen::Matrix3d Hm, Hr;
    Eigen::Vector3d hm, hr;
    for (int j = 0; j < 3; ++j) {
        hm(j) = mid[6 + j];
        hr(j) = radius[6 + j];
        for (int l = 0; l < 3; ++l) Hm(j, l) = mid[kSymIndex[j][l]], Hr(j, l) = radius[kSymIndex[j][l]];
    }
    Eigen::LLT<Eigen::Matrix3d> llt(Hm);
    if (llt.info() != Eigen::Success) return false;
    // Centre: the midpoint system's solution (any point will do).
    const Eigen::Vector3d zc = llt.solve(-hm);
    // Whitening: K = L^-1, as computed (lower triangular with a nonzero diagonal: invertible,
    // which is all the argument needs); z - zc = K^T y.
    const Eigen::Matrix3d K = llt.matrixL().solve(Eigen::Matrix3d::Identity());
    if (!zc.allFinite() || !K.allFinite()) return false;
    const Eigen::Matrix3d Ka = K.cwiseAbs();
    // (3d) S = K H K^T: |S - fl(fl(K Hm) K^T)| <= |K| (Hr + gamma_6 |Hm|) |K|^T entrywise.
    const double g6 = gammaUpper(6.0);
    Eigen::Matrix3d A;
    for (int j = 0; j < 3; ++j)
        for (int l = 0; l < 3; ++l) A(j, l) = inflated(Hr(j, l) + g6 * std::abs(Hm(j, l)), 2.0);
    const Eigen::Matrix3d KH = K * Hm;
    const Eigen::Matrix3d Smid = KH * K.transpose();
    const Eigen::Matrix3d KA = Ka * A;
    const Eigen::Matrix3d Srad = KA * Ka.transpose();
    double rowSum = 0.0;
    for (int p = 0; p < 3; ++p) {
        double r = 0.0;
        for (int q = 0; q < 3; ++q) r = up(r + up(inflated(Srad(std::max(p, q), std::min(p, q)), 6.0) + 0x1p-1000));
        rowSum = std::max(rowSum, r);
    }
    if (!Smid.allFinite() || !std::isfinite(rowSum)) return false;
    // lambda: a Cholesky of Smid - tau I proves lambda_min(Smid) >= tau - delta; Weyl takes the
    // radii off. Smid is about I (K whitens H's midpoint): tau = 1/2, or where that Cholesky
    // fails, half Smid's computed least eigenvalue (any tau is sound).
    const auto proveShift = [&](double tau) {
        double B[9] = {Smid(0, 0) - tau, 0.0, 0.0, Smid(1, 0), Smid(1, 1) - tau, 0.0, Smid(2, 0), Smid(2, 1), Smid(2, 2) - tau};
        const double delta = choleskyProvesShiftedPd(B, 3, 0.0, gammaUpper(1.0));
        return std::isfinite(delta) ? dn(dn(tau - up(delta)) - rowSum) : 0.0;
    };
    double lambda = proveShift(0.5);
    if (!(lambda > 0.0)) {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
        eig.computeDirect(Smid, Eigen::EigenvaluesOnly);
        const double tau = 0.5 * eig.eigenvalues()(0);
        if (!(tau > 0.0)) return false;
        lambda = proveShift(tau);
    }
    if (!(lambda > 0.0)) return false;
    // (3e) grad Q(zc) = H zc + h: fl(Hm zc + hm) within eg = gamma_4 (|Hm||zc| + |hm|) + Hr |zc| + hr;
    // G >= |K grad Q(zc)| from |fl(K g)| + gamma_3 |K||g| + |K| eg.
    const Eigen::Vector3d za = zc.cwiseAbs();
    const Eigen::Vector3d gcm = Hm * zc + hm;
    const double g4 = gammaUpper(4.0), g3 = gammaUpper(3.0);
    const Eigen::Vector3d eg = g4 * (Hm.cwiseAbs() * za + hm.cwiseAbs()) + Hr * za + hr;
    const Eigen::Vector3d y = K * gcm, ey = g3 * (Ka * gcm.cwiseAbs()) + Ka * eg;
    double g2 = 0.0;
    for (int p = 0; p < 3; ++p) {
        const double yp = inflated(std::abs(y(p)) + inflated(ey(p), 20.0), 1.0);  // ey: at most 11 roundings
        g2 = up(g2 + up(yp * yp));
    }
    const double G = up(std::sqrt(g2));
    // (3f) Q(zc) = cc / 2 + h.zc + zc^T H zc / 2: the computed value within gamma_16 of the sum of
    // the terms' magnitudes, and the radii cr / 2 + hr.|zc| + |zc|^T Hr |zc| / 2.
    const double Qm = 0.5 * mid[9] + hm.dot(zc) + 0.5 * zc.dot(Hm * zc);
    const double Qabs = 0.5 * std::abs(mid[9]) + hm.cwiseAbs().dot(za) + 0.5 * za.dot(Hm.cwiseAbs() * za);
    const double Qrad = 0.5 * radius[9] + hr.dot(za) + 0.5 * za.dot(Hr * za);
    const double Qlo = dn(Qm - inflated(gammaUpper(16.0) * Qabs + Qrad, 20.0));
    if (!std::isfinite(G) || !std::isfinite(Qlo)) return false;
    // Q(z) <= nT with r = |y|: (lambda/2) r^2 - G r - (nT - Qc) <= 0.
    const double disc = up(up(G * G) + up(2.0 * lambda * up(nT - Qlo)));
    if (!(disc >= 0.0)) return false;
    *ROut = up(up(G + up(std::sqrt(disc))) / lambda);
    *zcOut = zc;
    *KOut = K;
    *lambdaOut = lambda;
    return std::isfinite(*ROut);
}

}  // namespace

CertificateBound inverseDepthBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options,
                                     InverseDepthStats* stats, InverseDepthProof* proof) {
    CertificateBound out;
    InverseDepthStats localStats;
    InverseDepthStats& st = stats ? *stats : localStats;
    st = InverseDepthStats();
    const int n = rays.size();
    if (proof) *proof = InverseDepthProof();
    if (n < 3 || !x.allFinite()) return out;
    thread_local Workspace ws;
    ws.reserve(n);

    // f(x*) bounded as in certificate 1, item (4).
    const double F = residual(rays, x);
    if (!std::isfinite(F)) return out;
    const double g7 = gammaUpper(7.0), Fup = inflated(F, n + 5.0), Fdown = deflated(F, n + 5.0);
    const double fUp = inflated(Fup + g7 * std::sqrt(2.0 * Fup) + g7 * g7, 17.0);
    const double fLo = std::max(0.0, deflated(Fdown - inflated(g7 * std::sqrt(2.0 * Fup) + g7 * g7, 3.0), 17.0));

    // The frame of the data (makeFrame()); z^ = the computed image of x in it (any point will do).
    Frame fr;
    if (!makeFrame(rays, &fr)) return out;
    const Eigen::Vector3d c0 = rays.centers[fr.k];
    const Eigen::Vector3d xd = fr.M.transpose() * (x - c0);
    if (!(xd(2) > 0.0)) return out;
    const double zHat[3] = {xd(0) / xd(2), xd(1) / xd(2), 1.0 / xd(2)};
    if (!std::isfinite(zHat[0]) || !std::isfinite(zHat[1]) || !std::isfinite(zHat[2])) return out;
    const Iv zp0(zHat[0]), zp1(zHat[1]), zrho(zHat[2]);

    // Per ray: d_i, Q's fixed coefficients, J_i^T J_i, d_i.w_i; and F(z^) with its gradient.
    Iv Fz(0.0);
    Iv3 grad = {Iv(0.0), Iv(0.0), Iv(0.0)};
    double dmax = 0.0;
    QuadraticData quad;
    for (int i = 0; i < n; ++i) {
        Iv3 dWorld;
        for (int t = 0; t < 3; ++t) {
            const double v = rays.centers[i](t) - c0(t);
            dWorld[t] = Iv::bounds(dn(v), up(v));
        }
        Iv3& d = ws.d[i];
        d = toFrame(fr, dWorld);
        const Eigen::Vector3d& wWorld = rays.bearings[i];
        Iv3& w = ws.w[i];
        w = toFrame(fr, Iv3{Iv(wWorld.x()), Iv(wWorld.y()), Iv(wWorld.z())});
        dmax = std::max({dmax, d[0].mag(), d[1].mag(), d[2].mag()});
        ws.dw[i] = dot(d, w);
        ws.JJ[i] = jacobianGram(d);
        // e_i(z) = w x v_i(z) = b_i + z_0 A0 + z_1 A1 + z_2 A2 (in the frame): A0 = w x e_0 =
        // (0, w2, -w1), A1 = w x e_1 = (-w2, 0, w0), b_i = w x e_2 = (w1, -w0, 0), A2 = -(w x d_i);
        // the coefficients A_j.A_l, A_j.b_i and |b_i|^2 written out (the zero entries skipped).
        const Iv3 A2 = {d[1] * w[2] - d[2] * w[1], d[2] * w[0] - d[0] * w[2], d[0] * w[1] - d[1] * w[0]};
        const Iv w00 = sqr(w[0]), w11 = sqr(w[1]), w22 = sqr(w[2]);
        Iv coef[10];
        coef[kSymIndex[0][0]] = w22 + w11;
        coef[kSymIndex[0][1]] = -(w[0] * w[1]);
        coef[kSymIndex[0][2]] = w[2] * A2[1] - w[1] * A2[2];
        coef[kSymIndex[1][1]] = w22 + w00;
        coef[kSymIndex[1][2]] = w[0] * A2[2] - w[2] * A2[0];
        coef[kSymIndex[2][2]] = sqr(A2[0]) + sqr(A2[1]) + sqr(A2[2]);
        coef[6] = -(w[0] * w[2]);
        coef[7] = -(w[1] * w[2]);
        coef[8] = A2[0] * w[1] - A2[1] * w[0];
        coef[9] = w11 + w00;
        for (int c = 0; c < 10; ++c) {
            ws.g[c](i) = coef[c].m;
            quad.sumAbs[c] += std::abs(coef[c].m);  // plain sums of nonnegative terms, inflated below
            quad.sumRad[c] += coef[c].r;
        }
        for (int t = 0; t < 3; ++t) {
            ws.dlo[t](i) = d[t].lo();
            ws.dhi[t](i) = d[t].hi();
            quad.dmag[t] = std::max({quad.dmag[t], std::abs(ws.dlo[t](i)), std::abs(ws.dhi[t](i))});
        }
        // phi_i(v) = ||v/|v| - w||^2 / 2 at v_i(z^), and J_i^T grad phi_i = J_i^T (-(w - (u.w) u) / |v|).
        const Iv3 v = vOver(d, zp0, zp1, zrho);
        const Iv nv2 = sqr(v[0]) + sqr(v[1]) + sqr(v[2]);
        if (!(nv2.lo() > 0.0)) return out;
        const Iv invNorm = reciprocal(sqrtIv(nv2));
        const Iv3 u = {v[0] * invNorm, v[1] * invNorm, v[2] * invNorm};
        Fz = Fz + (sqr(u[0] - w[0]) + sqr(u[1] - w[1]) + sqr(u[2] - w[2])) * 0.5;
        const Iv cw = dot(u, w);
        Iv3 gv;
        for (int t = 0; t < 3; ++t) gv[t] = (cw * u[t] - w[t]) * invNorm;
        grad[0] = grad[0] + gv[0];
        grad[1] = grad[1] + gv[1];
        grad[2] = grad[2] - dot(d, gv);
    }
    for (int c = 0; c < 10; ++c) {
        // Sums of n nonnegative terms: within gamma_(n-1) of the exact sums.
        quad.sumAbs[c] = inflated(quad.sumAbs[c], n);
        quad.sumRad[c] = inflated(quad.sumRad[c], n);
    }
    Fz = Iv::bounds(dn(Fz.lo() / n), up(Fz.hi() / n));
    for (Iv& g : grad) g = Iv::bounds(dn(g.lo() / n), up(g.hi() / n));
    if (!std::isfinite(Fz.lo()) || !std::isfinite(Fz.hi())) return out;

    // Step (1): the threshold T >= f(x*) and F(z^); the chord bound; the p-box.
    const double T = up(std::max(fUp, Fz.hi()));
    InverseDepthProof rec;
    if (proof) {
        for (int i = 0; i < n; ++i) {
            rec.dMid.emplace_back(ws.d[i][0].m, ws.d[i][1].m, ws.d[i][2].m);
            rec.dRad.emplace_back(ws.d[i][0].r, ws.d[i][1].r, ws.d[i][2].r);
            rec.wMid.emplace_back(ws.w[i][0].m, ws.w[i][1].m, ws.w[i][2].m);
            rec.wRad.emplace_back(ws.w[i][0].r, ws.w[i][1].r, ws.w[i][2].r);
        }
        rec.reference = fr.k;
        rec.M = fr.M;
        rec.threshold = T;
        for (int j = 0; j < 3; ++j) rec.zHat[j] = zHat[j];
    }
    const double nT = up(n * T);
    const double rc = up(std::sqrt(up(2.0 * nT)));
    if (!(rc < 0.5)) return out;
    for (int i = 0; i < n; ++i)
        if (!(dn(rays.bearings[i].squaredNorm()) > 0.81)) return out;  // |w_i| > rc (step 2), with room
    const Iv3& wk = ws.w[fr.k];
    const Iv den = Iv::bounds(dn(wk[2].lo() - rc), up(wk[2].hi() + rc));
    if (!(den.lo() > 0.0)) return out;
    Box box;
    {
        const Iv invDen = reciprocal(den);
        for (int t = 0; t < 2; ++t) {
            const Iv p = Iv::bounds(dn(wk[t].lo() - rc), up(wk[t].hi() + rc)) * invDen;
            box.lo[t] = p.lo();
            box.hi[t] = p.hi();
        }
    }
    // Step (2): rho <= w_i.q(p) / (w_i.d_i) for every i with w_i.d_i > 0.
    {
        double rhoHi = kInf;
        const Iv p0(box.lo[0], box.hi[0]), p1(box.lo[1], box.hi[1]);
        for (int i = 0; i < n; ++i) {
            const Iv& wd = ws.dw[i];
            if (!(wd.lo() > 0.0)) continue;
            const Iv3& w = ws.w[i];
            const Iv num = w[2] + p0 * w[0] + p1 * w[1];
            if (!(num.hi() > 0.0)) return out;  // no x with f(x) <= T: not the case at x*
            rhoHi = std::min(rhoHi, up(num.hi() / wd.lo()));
        }
        if (!std::isfinite(rhoHi)) return out;
        box.lo[2] = 0.0;
        box.hi[2] = rhoHi;
    }

    // Step (3): shrink the box by Q's sublevel set.
    const double zscale[3] = {1.0, 1.0, std::max(dmax, 1e-300)};
    for (int iter = 0; iter < 40; ++iter) {
        double coefMid[10], coefRadius[10];
        if (!quadraticOnBox(n, ws, quad, box, coefMid, coefRadius)) return out;
        Eigen::Vector3d zc;
        Eigen::Matrix3d K;
        double lambda = 0.0, R = 0.0;
        if (!ellipsoidStep(coefMid, coefRadius, nT, &zc, &K, &lambda, &R)) return out;
        if (proof) {
            InverseDepthProof::Step step;
            for (int j = 0; j < 3; ++j) step.lo[j] = box.lo[j], step.hi[j] = box.hi[j];
            step.zc = zc;
            step.K = K;
            step.lambda = lambda;
            step.omega.assign(ws.omega.data(), ws.omega.data() + n);
            for (int c = 0; c < 10; ++c) step.coefMid[c] = coefMid[c], step.coefRadius[c] = coefRadius[c];
            rec.steps.push_back(std::move(step));
        }
        // |z_j - zc_j| = |(K^T y)_j| <= |column j of K| r.
        double column[3];
        for (int j = 0; j < 3; ++j)
            column[j] = up(std::sqrt(up(up(up(K(0, j) * K(0, j)) + up(K(1, j) * K(1, j))) + up(K(2, j) * K(2, j)))));
        double shrink = 0.0;
        for (int j = 0; j < 3; ++j) {
            // Widened by 2^-30 of itself (any larger box is sound): room for a verifier whose
            // arithmetic rounds differently (an exported certificate, certificate.hpp).
            const double half = up(up(R * column[j]) * (1.0 + 0x1p-30));
            const double lo = std::max(box.lo[j], dn(zc(j) - half)), hi = std::min(box.hi[j], up(zc(j) + half));
            if (!(lo <= hi)) return out;  // empty: then x* itself would be outside (not the case)
            const double w0 = box.hi[j] - box.lo[j];
            shrink = std::max(shrink, w0 > 0.0 ? (hi - lo) / w0 : 0.0);
            box.lo[j] = lo;
            box.hi[j] = hi;
        }
        ++st.shrinkSteps;
        if (shrink > kShrinkStop) break;
    }
    for (int j = 0; j < 3; ++j)
        if (!(box.lo[j] <= zHat[j] && zHat[j] <= box.hi[j])) return out;
    st.regionFound = true;

    // Step (4): convexity on the box, bisecting where the interval Hessian is too wide.
    {
        // The scaling: powers of two near the square roots of the Hessian's diagonal at z^
        // (J^T P J / |v|^2 roughly; any positive powers of two are sound).
        double diag[3] = {0.0, 0.0, 0.0};
        for (int i = 0; i < n; ++i) {
            const Iv3 v = vOver(ws.d[i], Iv(zHat[0]), Iv(zHat[1]), Iv(zHat[2]));
            const double nv2 = v[0].mid() * v[0].mid() + v[1].mid() * v[1].mid() + v[2].mid() * v[2].mid();
            const Eigen::Vector3d vm(v[0].mid(), v[1].mid(), v[2].mid()), dm(ws.d[i][0].mid(), ws.d[i][1].mid(), ws.d[i][2].mid());
            diag[0] += 1.0 / nv2;
            diag[1] += 1.0 / nv2;
            diag[2] += vm.cross(dm).squaredNorm() / (nv2 * nv2);
        }
        double D[3];
        for (int j = 0; j < 3; ++j) D[j] = powerOfTwoNearSqrt(std::max(diag[j] / n, 1e-200));
        if (proof) {
            for (int j = 0; j < 3; ++j) rec.scale[j] = D[j], rec.lo[j] = box.lo[j], rec.hi[j] = box.hi[j];
        }
        const int maxBoxes = std::min(kMaxBoxes, std::max(8, kMaxBoxWork / n));
        int intervalTests = 0;
        std::vector<Box> stack(1, box);
        stack.reserve(64);
        while (!stack.empty()) {
            if (st.boxesTested >= maxBoxes) return out;
            const Box b = stack.back();
            stack.pop_back();
            ++st.boxesTested;
            Sym3 Hm;
            bool HmDone = false;
            const bool cheap = hessianPositiveByLipschitz(n, ws, b, D, &Hm, &HmDone);
            st.boxesLipschitz += cheap;
            if (cheap || (intervalTests++ < kMaxIntervalBoxes && hessianPositiveOn(n, ws, b, D, HmDone ? &Hm : nullptr))) {
                if (proof) rec.leaves.push_back({b.lo[0], b.hi[0], b.lo[1], b.hi[1], b.lo[2], b.hi[2]});
                continue;
            }
            int j = 0;
            double widest = -1.0;
            for (int t = 0; t < 3; ++t) {
                const double wdt = (b.hi[t] - b.lo[t]) * zscale[t];
                if (wdt > widest) widest = wdt, j = t;
            }
            const double m = 0.5 * b.lo[j] + 0.5 * b.hi[j];
            if (!(m > b.lo[j] && m < b.hi[j])) return out;
            Box left = b, right = b;
            left.hi[j] = m;
            right.lo[j] = m;
            stack.push_back(left);
            stack.push_back(right);
        }
    }
    st.convex = true;

    // Step (5): the tangent plane at z^ over the box.
    double slack = 0.0;
    for (int j = 0; j < 3; ++j) {
        const double reach = std::max(up(zHat[j] - box.lo[j]), up(box.hi[j] - zHat[j]));
        slack = up(slack + up(grad[j].mag() * reach));
    }
    st.slack = slack;
    const double lower = std::min(T, dn(Fz.lo() - slack));
    out.residualLowerBound = lower;
    const double gap = up(fUp - lower);
    out.certified = gap <= dn(options.relTol * fLo * (1.0 - 0x1p-50)) + options.absTol * (1.0 - 0x1p-50);
    if (proof) {
        rec.lowerBound = lower;
        *proof = std::move(rec);
    }
    return out;
}

bool inverseDepthLipschitzTest(const std::vector<Eigen::Vector3d>& d, const std::vector<Eigen::Vector3d>& w, const double lo[3],
                               const double hi[3], const double scale[3], double boundFactor, Eigen::Matrix3d* Bplain,
                               Eigen::Matrix3d* Bsplit) {
    const int n = static_cast<int>(d.size());
    if (n < 1 || static_cast<int>(w.size()) != n) return false;
    Workspace ws;
    ws.reserve(n);
    for (int i = 0; i < n; ++i) {
        ws.d[i] = Iv3{Iv(d[i].x()), Iv(d[i].y()), Iv(d[i].z())};
        ws.w[i] = Iv3{Iv(w[i].x()), Iv(w[i].y()), Iv(w[i].z())};
        ws.JJ[i] = jacobianGram(ws.d[i]);
    }
    Box box;
    for (int j = 0; j < 3; ++j) box.lo[j] = lo[j], box.hi[j] = hi[j];
    Sym3 Hm, Bp, S;
    bool done = false;
    const bool proved = hessianPositiveByLipschitz(n, ws, box, scale, &Hm, &done, boundFactor, &Bp, &S);
    for (int j = 0; j < 3; ++j)
        for (int l = 0; l < 3; ++l) {
            if (Bplain) (*Bplain)(j, l) = done ? Bp[kSymIndex[j][l]].mid() : std::numeric_limits<double>::quiet_NaN();
            if (Bsplit) (*Bsplit)(j, l) = done ? S[kSymIndex[j][l]].mid() : std::numeric_limits<double>::quiet_NaN();
        }
    return proved;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
