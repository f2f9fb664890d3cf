#!/usr/bin/env python3
# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""An independent checker of exported certificates (kinds 1, 2, 3, 4 and 5), written from the inequalities
of modules/fisheyetri/include/opencv2/fisheyetri/certificate.hpp alone: no library code, the
standard library only, exact rational arithmetic (fractions) on the certificate's doubles.

Kind 1:

    L_ii = (1 + mu_i) I_3,  L_ij = -l_ij [d_ij]_x,  d_ij = c_j - c_i
    Lag(u) = sum_i ||u_i - w_i||^2 / 2 + sum_i (mu_i / 2)(||u_i||^2 - 1) + sum_{i<j} l_ij det[u_i, u_j, d_ij]
    r = L u* - w,  B = (Lag(u*) - ||r||^2 / (2 tau)) / n
    valid iff (C1) tau > 0 and L - tau I is positive definite and (C2) lowerBound <= B.

u*_i is the double nearest (x - c_i) / ||x - c_i|| as computed here (any u* is allowed). (C1) is
decided by an exact LDL^T: every pivot > 0.

Kind 2 (the convexity region): the bound B2 of (K1)-(K4) in rational interval arithmetic. Every
square root is enclosed by rationals [lo, hi] with lo^2 <= v <= hi^2 (integer square roots of the
scaled value, a relative width ~2^-100), every other operation is exact and its interval's ends
are rounded outward to 160 significant bits, so each interval holds the exact real quantity; the bearings are normalized inside the intervals (w_i / |w_i|). The
case tests of (K2) are decided only when an interval decides them, otherwise in the safe
direction (sinMin 0, sinMax 1). (K3) is decided by an exact LDL^T of M - rho I, M the midpoint of
the Hlb interval matrix and rho the largest row sum of its radii (Weyl). Accepted when Hlb is
proven positive definite and lowerBound <= the lower end of B2.

Kind 5 (the inverse-depth certificate, CERTIFICATE_INVERSE_DEPTH): (I1)-(I6) in interval
arithmetic on doubles (each result moved one step outward by math.nextafter), the data rotated
into the proof's frame enclosed as the header says, positive definiteness by an exact LDL^T of
the intervals' midpoints minus their largest row sum of radii, the boxes' cover by exact volumes
and pairwise disjoint interiors; (I5) by its (a) (the midpoint Hessian minus a bound of its variation) or
else (b) (the interval Hessian). It needs the field "proof" (the header's numbers).

Kind 3 (the SDP step, CERTIFICATE_SDP): (S1)-(S2)'s distances and (S4)-(S7) exactly: the moment
relaxation rebuilt in rationals from the proof's snapped rays and solver frame, U of the proof's
primal X' computed exactly (its eigenvalue term from computed eigenvectors, the shifted X' proven
positive definite), the carry-back with outward-rounded square roots (check_sdp; what it does not
re-derive is listed there). Accepted when lowerBound <= the bound proven here; --bounds prints that
bound after each verdict (a tab, then the bound).

Usage: certificate_checker.py [--bounds] FILE, FILE holding {"certificates": [{...}, ...]} or JSON Lines (one
certificate object per line: the CLI's --certificates-json) with the fields kind, centers (n x 3),
bearings (n x 3), point (3), mu (n), l (n x n), tau, lowerBound (floats as JSON numbers that read
back to the exported doubles: 17 significant digits or Python's repr; other keys are ignored).
Prints one line per certificate, "accept" or "reject <reason>", in order.
"""
import json
import math
import sys
from fractions import Fraction as Q


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def positive_definite(M):
    """Exact LDL^T (Gaussian elimination without pivoting on a symmetric matrix): all pivots > 0."""
    A = [row[:] for row in M]
    m = len(A)
    for k in range(m):
        p = A[k][k]
        if p <= 0:
            return False
        for i in range(k + 1, m):
            if A[i][k] == 0:
                continue
            f = A[i][k] / p
            row_k, row_i = A[k], A[i]
            for j in range(k + 1, m):
                if row_k[j] != 0:
                    row_i[j] -= f * row_k[j]
    return True


# ---------------------------------------------------------------------------- rational intervals


def sqrt_lo_hi(v):
    """[lo, hi] rationals with lo^2 <= v <= hi^2, v a Fraction >= 0, relative width ~2^-100."""
    if v <= 0:
        if v < 0:
            raise ValueError("square root of a negative number")
        return Q(0), Q(0)
    # v = p / q; sqrt(v) = sqrt(p q) / q; scale p q by 4^k for ~100 significant bits.
    p, q = v.numerator, v.denominator
    k = max(0, 100 - (p * q).bit_length() // 2)
    m = p * q << (2 * k)
    r = math.isqrt(m)  # r^2 <= m < (r + 1)^2
    return Q(r, q << k), Q(r + 1, q << k)


BITS = 160  # significant bits kept by the outward rounding of interval ends


def _round(v, up):
    """v rounded outward (up or down) to a dyadic rational of BITS significant bits: keeps the
    ends' sizes bounded (exact Fractions grow without bound) at a relative cost of 2^-BITS."""
    if v == 0:
        return v
    p, q = v.numerator, v.denominator
    shift = BITS - (abs(p).bit_length() - q.bit_length())  # v * 2^shift has ~BITS bits
    if shift >= 0:
        num, den = p << shift, q
    else:
        num, den = p, q << -shift
    m = -((-num) // den) if up else num // den  # ceil or floor
    return Q(m, 1 << shift) if shift >= 0 else Q(m << -shift)


class I:
    """A closed interval [lo, hi] of rationals holding one exact real number (ends rounded
    outward to BITS significant bits; the input doubles are kept exactly)."""

    __slots__ = ("lo", "hi")

    def __init__(self, lo, hi=None):
        lo = Q(lo)
        hi = lo if hi is None else Q(hi)
        self.lo = _round(lo, False)
        self.hi = _round(hi, True)

    def __add__(self, o):
        o = o if isinstance(o, I) else I(o)
        return I(self.lo + o.lo, self.hi + o.hi)

    __radd__ = __add__

    def __neg__(self):
        return I(-self.hi, -self.lo)

    def __sub__(self, o):
        return self + (-(o if isinstance(o, I) else I(o)))

    def __rsub__(self, o):
        return I(o) - self

    def __mul__(self, o):
        o = o if isinstance(o, I) else I(o)
        p = (self.lo * o.lo, self.lo * o.hi, self.hi * o.lo, self.hi * o.hi)
        return I(min(p), max(p))

    __rmul__ = __mul__

    def inverse(self):
        if self.lo <= 0 <= self.hi:
            raise ZeroDivisionError("interval division by an interval holding 0")
        return I(1 / self.hi, 1 / self.lo)

    def __truediv__(self, o):
        return self * (o if isinstance(o, I) else I(o)).inverse()

    def __rtruediv__(self, o):
        return I(o) * self.inverse()

    def sq(self):
        if self.lo >= 0:
            return I(self.lo * self.lo, self.hi * self.hi)
        if self.hi <= 0:
            return I(self.hi * self.hi, self.lo * self.lo)
        return I(0, max(self.lo * self.lo, self.hi * self.hi))

    def sqrt(self):
        lo = sqrt_lo_hi(max(self.lo, Q(0)))[0]
        if self.hi < 0:
            raise ValueError("square root of a negative interval")
        return I(lo, sqrt_lo_hi(self.hi)[1])


def imax(a, b):
    return I(max(a.lo, b.lo), max(a.hi, b.hi))


def imin(a, b):
    return I(min(a.lo, b.lo), min(a.hi, b.hi))


def vsub(a, b):
    return [a[k] - b[k] for k in range(3)]


def vdot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def vcross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def vnorm(a):
    return (a[0].sq() + a[1].sq() + a[2].sq()).sqrt()


def sin_min(cos_b, sin_b, cos_t, sin_t):
    """(K2) sinMin over [b - t, b + t] as an interval's lower end (0 unless proven inside (0, pi))."""
    inside = cos_b.hi < cos_t.lo and cos_b.lo > -cos_t.hi  # b > t and b < pi - t, decided
    if not inside:
        return Q(0)
    lo1 = (sin_b * cos_t - cos_b * sin_t).lo  # sin(b - t)
    lo2 = (sin_b * cos_t + cos_b * sin_t).lo  # sin(b + t)
    return max(Q(0), min(lo1, lo2))


def sin_max(cos_b, sin_b, cos_t, sin_t):
    """(K2) sinMax over [b - t, b + t] as an upper end (1 unless pi / 2 is proven outside)."""
    if not sin_b.hi < cos_t.lo:  # sin b >= cos t not excluded: pi / 2 may be inside
        return Q(1)
    hi1 = (sin_b * cos_t - cos_b * sin_t).hi
    hi2 = (sin_b * cos_t + cos_b * sin_t).hi
    return min(Q(1), max(Q(0), hi1, hi2))


def check_convexity(c):
    n = len(c["centers"])
    if n < 2 or len(c["bearings"]) != n:
        return "reject shape"
    C = [[I(v) for v in row] for row in c["centers"]]
    W = []
    for row in c["bearings"]:
        w = [I(v) for v in row]
        norm = vnorm(w)
        W.append([w[k] / norm for k in range(3)])  # exactly unit inside the intervals
    x = [I(v) for v in c["point"]]
    lower = Q(c["lowerBound"])
    # f(x) and grad f(x).
    f = I(0)
    g = [I(0), I(0), I(0)]
    for i in range(n):
        d = vsub(x, C[i])
        r = vnorm(d)
        if not r.lo > 0:
            return "reject point on a centre"
        u = [d[k] / r for k in range(3)]
        cos_i = vdot(W[i], u)
        f = f + (1 - cos_i)
        for k in range(3):
            g[k] = g[k] - (W[i][k] - cos_i * u[k]) / r
    f = f / n
    g = [v / n for v in g]
    # (K1) T, c = cos(alpha), s = sin(alpha); t2 = 2 alpha: cos t2 = 2 c^2 - 1, sin t2 = 2 s c.
    T = f.hi
    cA = 1 - n * T
    if not cA > 0:
        return "reject no cone: 1 - n f(x) <= 0"
    sA = I(1 - cA * cA).sqrt()
    cos1, sin1 = I(cA), sA
    cos2, sin2 = I(2 * cA * cA - 1), 2 * sA * cA
    s_up = sA.hi
    # (K2) radii.
    Rlo, Rhi = [], []
    for i in range(n):
        rlo, rhi = Q(0), None
        for j in range(n):
            if j == i:
                continue
            cij = vsub(C[i], C[j])
            dist = vnorm(cij)
            if not dist.lo > 0:
                continue
            cos_b = vdot(W[i], W[j])
            sin_b = vnorm(vcross(W[i], W[j]))
            cos_d = vdot(cij, W[j]) / dist
            sin_d = vnorm(vcross(cij, W[j])) / dist
            sy_min = sin_min(cos_b, sin_b, cos2, sin2)
            sy_max = sin_max(cos_b, sin_b, cos2, sin2)
            sj_min = sin_min(cos_d, sin_d, cos1, sin1)
            sj_max = sin_max(cos_d, sin_d, cos1, sin1)
            if sy_min > 0:
                h = dist.hi * sj_max / sy_min
                rhi = h if rhi is None else min(rhi, h)
            if sy_max > 0:
                rlo = max(rlo, dist.lo * sj_min / sy_max)
        if rhi is None or not rlo > 0:
            return "reject no radius bounds for view %d" % i
        Rlo.append(rlo)
        Rhi.append(rhi)
    # (K3) Hlb as an interval matrix; M - rho I positive definite.
    H = [[I(0) for _ in range(3)] for _ in range(3)]
    for i in range(n):
        w = W[i]
        for a in range(3):
            for b in range(3):
                eye = 1 if a == b else 0
                P = eye - w[a] * w[b]
                term = (cA / 2) * (P - s_up * eye) / (Rhi[i] * Rhi[i])
                term = term - (2 * s_up * s_up / cA) * (w[a] * w[b] + s_up * eye) / (Rlo[i] * Rlo[i])
                H[a][b] = H[a][b] + term
    M = [[(H[a][b].lo + H[a][b].hi) / (2 * n) for b in range(3)] for a in range(3)]
    rho = max(sum((H[a][b].hi - H[a][b].lo) / (2 * n) for b in range(3)) for a in range(3))
    if not positive_definite([[M[a][b] - (rho if a == b else 0) for b in range(3)] for a in range(3)]):
        return "reject Hlb not proven positive definite"
    # (K4) the bound.
    G = vnorm(g).hi
    D = min(Rhi[i] - Rlo[i] + 2 * Rhi[i] * s_up for i in range(n))
    B2 = f.lo - G * D
    if not lower <= B2:
        return "reject lowerBound %.17g above the proven %.17g" % (float(lower), float(B2))
    return "accept"


# ------------------------------------------------------------------------------------ kind 1


def check(c):
    if c.get("kind") == 2:
        return check_convexity(c)
    if c.get("kind") == 5:
        return check_inverse_depth(c)
    if c.get("kind") == 3:
        return check_sdp(c)
    if c.get("kind") == KIND_WEIGHTED:
        return check_weighted(c)
    if c.get("kind") != 1:
        return "reject kind"
    return check_lagrangian_scaled(c)


def check_lagrangian_exact(c):
    """Kind 1 by exact rational LDL^T of the 3n x 3n L - tau I (the first checker; slow for n >> 10:
    check() uses check_lagrangian_scaled(), and the tests compare both on small n)."""
    n = len(c["centers"])
    if n < 2 or len(c["bearings"]) != n or len(c["mu"]) != n or len(c["l"]) != n:
        return "reject shape"
    C = [[Q(v) for v in row] for row in c["centers"]]
    W = [[Q(v) for v in row] for row in c["bearings"]]
    mu = [Q(v) for v in c["mu"]]
    l = [[Q(v) for v in row] for row in c["l"]]
    tau, lower = Q(c["tau"]), Q(c["lowerBound"])
    for i in range(n):
        if l[i][i] != 0 or any(l[i][j] != l[j][i] for j in range(n)):
            return "reject l not symmetric with zero diagonal"
    if tau <= 0:
        return "reject tau <= 0"
    # L - tau I, 3n x 3n.
    m = 3 * n
    M = [[Q(0)] * m for _ in range(m)]
    for i in range(n):
        for k in range(3):
            M[3 * i + k][3 * i + k] = 1 + mu[i] - tau
        for j in range(n):
            if i == j:
                continue
            d = [C[j][k] - C[i][k] for k in range(3)]
            # -l [d]_x, [d]_x = [[0, -d3, d2], [d3, 0, -d1], [-d2, d1, 0]]
            X = [[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]]
            for a in range(3):
                for b in range(3):
                    M[3 * i + a][3 * j + b] = -l[i][j] * X[a][b]
    if not positive_definite(M):
        return "reject L - tau I not positive definite"
    # u*: the doubles nearest the unit vectors (x - c_i) / ||x - c_i||.
    x = [float(v) for v in c["point"]]
    U = []
    for i in range(n):
        d = [x[k] - float(c["centers"][i][k]) for k in range(3)]
        r = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
        if not r > 0:
            return "reject point on a centre"
        U.append([Q(d[k] / r) for k in range(3)])
    lag = Q(0)
    for i in range(n):
        lag += sum((U[i][k] - W[i][k]) ** 2 for k in range(3)) / 2
        lag += mu[i] / 2 * (dot(U[i], U[i]) - 1)
        for j in range(i + 1, n):
            d = [C[j][k] - C[i][k] for k in range(3)]
            lag += l[i][j] * dot(U[i], cross(U[j], d))  # det[u_i, u_j, d] = u_i . (u_j x d)
    # r = L u* - w.
    r2 = Q(0)
    for i in range(n):
        for a in range(3):
            v = (1 + mu[i]) * U[i][a] - W[i][a]
            for j in range(n):
                if j == i:
                    continue
                v += sum(M[3 * i + a][3 * j + b] * U[j][b] for b in range(3))
            r2 += v * v
    B = (lag - r2 / (2 * tau)) / n
    if not lower <= B:
        return "reject lowerBound %.17g above the proven %.17g" % (float(lower), float(B))
    return "accept"


# ---------------------------------------------------------------- kind 5 (the inverse-depth certificate)
# certificate.hpp, CERTIFICATE_INVERSE_DEPTH, (I1)-(I6), in interval arithmetic on doubles: each
# operation's result is rounded to nearest by Python (IEEE 754) and then moved one step outward
# (math.nextafter), so each interval holds the exact real value; the positive-definiteness tests
# are exact LDL^T in rationals on the intervals' midpoints minus their largest row sum of radii.

_INF = float("inf")


def _dn(x):
    return math.nextafter(x, -_INF)


def _up(x):
    return math.nextafter(x, _INF)


class FI:
    """A closed interval [lo, hi] of doubles holding one exact real number."""

    __slots__ = ("lo", "hi")

    def __init__(self, lo, hi=None):
        hi = lo if hi is None else hi
        if lo != lo or hi != hi or lo > hi:
            raise ValueError("not an interval")
        self.lo, self.hi = lo, hi

    def __add__(self, o):
        o = o if isinstance(o, FI) else FI(o)
        return FI(_dn(self.lo + o.lo), _up(self.hi + o.hi))

    __radd__ = __add__

    def __neg__(self):
        return FI(-self.hi, -self.lo)

    def __sub__(self, o):
        o = o if isinstance(o, FI) else FI(o)
        return FI(_dn(self.lo - o.hi), _up(self.hi - o.lo))

    def __rsub__(self, o):
        return FI(o) - self

    def __mul__(self, o):
        o = o if isinstance(o, FI) else FI(o)
        p = (self.lo * o.lo, self.lo * o.hi, self.hi * o.lo, self.hi * o.hi)
        return FI(_dn(min(p)), _up(max(p)))

    __rmul__ = __mul__

    def inv(self):
        if self.lo <= 0.0 <= self.hi:
            raise ZeroDivisionError("interval division by an interval holding 0")
        return FI(_dn(1.0 / self.hi), _up(1.0 / self.lo))

    def sq(self):
        if self.lo >= 0:
            return FI(_dn(self.lo * self.lo), _up(self.hi * self.hi))
        if self.hi <= 0:
            return FI(_dn(self.hi * self.hi), _up(self.lo * self.lo))
        return FI(0.0, _up(max(self.lo * self.lo, self.hi * self.hi)))

    def sqrt(self):
        if self.hi < 0:
            raise ValueError("square root of a negative interval")
        return FI(max(0.0, _dn(math.sqrt(max(self.lo, 0.0)))), _up(math.sqrt(self.hi)))

    def mag(self):
        return max(abs(self.lo), abs(self.hi))


def _fdot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _up_sum_sq(values):
    """An upper bound of sum v^2 for non-negative doubles v."""
    s = 0.0
    for v in values:
        s = _up(s + _up(v * v))
    return s


def _pd_interval(H, scale):
    """D^-1 H D^-1 positive definite for every matrix in the symmetric interval matrix H (3 x 3),
    D = diag(scale): its midpoint minus the largest row sum of its radii, by an exact LDL^T."""
    m = len(H)
    mid = [[None] * m for _ in range(m)]
    rows = [Q(0)] * m
    for j in range(m):
        for l in range(m):
            s = Q(scale[j]) * Q(scale[l])
            lo, hi = Q(H[j][l].lo) / s, Q(H[j][l].hi) / s
            mid[j][l] = (lo + hi) / 2
            rows[j] += (hi - lo) / 2
    r = max(rows)
    return positive_definite([[mid[j][l] - (r if j == l else 0) for l in range(m)] for j in range(m)])


def _hessian_term(d, w, v, H, dH):
    """Adds ray i's J^T N J over the intervals v to H, and (dH not None) its derivatives along z_t
    to dH[t] (certificate.hpp, (I5)); False when |v| may be 0."""
    r2 = v[0].sq() + v[1].sq() + v[2].sq()
    if not r2.lo > 0:
        return False
    inv_r = r2.sqrt().inv()
    inv_r2 = r2.inv()
    u = [v[t] * inv_r for t in range(3)]
    cw = _fdot(u, w)
    s = [w[t] - cw * u[t] for t in range(3)]
    a = [u[0], u[1], -_fdot(d, u)]
    sg = [s[0], s[1], -_fdot(d, s)]
    G = [[FI(1.0), FI(0.0), -d[0]], [FI(0.0), FI(1.0), -d[1]], [-d[0], -d[1], _fdot(d, d)]]
    Mt = [[None] * 3 for _ in range(3)]
    for l in range(3):
        for m in range(l, 3):
            Mt[l][m] = cw * (G[l][m] - a[l] * a[m]) + a[l] * sg[m] + sg[l] * a[m]
            H[l][m] = H[l][m] + Mt[l][m] * inv_r2
    if dH is None:
        return True
    inv_r3 = inv_r2 * inv_r
    for t in range(3):
        bt = [G[t][l] - a[t] * a[l] for l in range(3)]
        for l in range(3):
            for m in range(l, 3):
                term = (sg[t] * (G[l][m] - a[l] * a[m] * 3.0) - cw * (bt[l] * a[m] + a[l] * bt[m]) * 2.0 + bt[l] * sg[m]
                        + sg[l] * bt[m] - a[t] * Mt[l][m] * 2.0)
                dH[t][l][m] = dH[t][l][m] + term * inv_r3
    return True


def _lipschitz_pd(d, w, zm, half, Hc, D):
    """(I5)'s first alternative: H(z) >= H(zm) - B on the box for either positive semi-definite B of
    certificate.hpp, and D^-1 (H(zm) - B) D^-1 proven positive definite. Hc: H(zm) enclosed."""
    n = len(d)
    pm = (FI(zm[0]), FI(zm[1]), FI(zm[2]))
    Bp = [[FI(0.0)] * 3 for _ in range(3)]
    S = [[FI(0.0)] * 3 for _ in range(3)]
    for i in range(n):
        di, wi = d[i], w[i]
        v = _v_over(di, *pm)
        r2 = v[0].sq() + v[1].sq() + v[2].sq()
        if not r2.lo > 0:
            return False
        norm = r2.sqrt()
        vlo = norm.lo
        u = [v[t] * norm.inv() for t in range(3)]
        dm = [di[t].mag() for t in range(3)]
        e = [_up(half[0] + _up(half[2] * dm[0])), _up(half[1] + _up(half[2] * dm[1])), _up(half[2] * dm[2])]
        delta = _up(math.sqrt(_up_sum_sq(e)))
        rmin = _dn(vlo - delta)
        if not rmin > 0:
            return False
        wn = _up(math.sqrt(_up_sum_sq([wi[t].mag() for t in range(3)])))
        k = _up(delta / _dn(_dn(rmin * rmin) * rmin))
        G = [[FI(1.0), FI(0.0), -di[0]], [FI(0.0), FI(1.0), -di[1]], [-di[0], -di[1], _fdot(di, di)]]
        ci = _up(_up(3.0 * wn) * k)
        ut = [0.5 * u[t].lo + 0.5 * u[t].hi for t in range(3)]
        ur = 0.0
        for t in range(3):
            ur = _up(ur + max(_up(ut[t] - u[t].lo), _up(u[t].hi - ut[t])))
        eps = _up(_up(_up(2.0 * delta) / vlo) + _up(2.0 * ur))
        nu2 = FI(ut[0]).sq() + FI(ut[1]).sq() + FI(ut[2]).sq()
        if not nu2.lo > 0:
            return False
        inv_u = nu2.sqrt().inv()
        x = [wi[2] * ut[1] - wi[1] * ut[2], wi[0] * ut[2] - wi[2] * ut[0], wi[1] * ut[0] - wi[0] * ut[1]]
        sigma = _up(_up(_up(math.sqrt(_up_sum_sq([x[t].mag() for t in range(3)]))) * inv_u.hi) + _up(eps * wn))
        A = _up(_up(3.0 * sigma) + _up(2.0 * wn))
        B = _up(2.0 * sigma)
        C = _up(_up(4.0 * wn) + _up(4.0 * sigma))
        e1 = _up(1.0 + eps)
        e12, ee, ep = _up(e1 * e1), _up(eps * eps), _up(eps * e1)
        Paa = _up(_up(_up(B * e12) + _up(A * ee)) + _up(C * ep))
        Pbb = _up(_up(_up(A * e12) + _up(B * ee)) + _up(C * ep))
        Pab = _up(_up(2.0 * _up(ep * _up(A + B))) + _up(C * _up(e12 + ee)))
        tv = [FI(ut[0]) * inv_u, FI(ut[1]) * inv_u, -(_fdot(di, [FI(ut[0]), FI(ut[1]), FI(ut[2])])) * inv_u]
        # any kap > 0 is sound; certificate.hpp names max(1, |D^-1 J^T u^|) (midpoints)
        ts = [0.5 * tv[t].lo / D[t] + 0.5 * tv[t].hi / D[t] for t in range(3)]
        kap = max(1.0, math.sqrt(ts[0] * ts[0] + ts[1] * ts[1] + ts[2] * ts[2]))
        ka = _up(k * _up(Paa + _up(Pab / (2.0 * kap))))
        kb = _up(k * _up(Pbb + _up(Pab * kap * 0.5)))
        for l in range(3):
            for m in range(l, 3):
                Bp[l][m] = Bp[l][m] + G[l][m] * ci
                S[l][m] = S[l][m] + G[l][m] * kb + tv[l] * tv[m] * (FI(ka) - FI(kb))
    for Bm in (S, Bp):
        H = [[None] * 3 for _ in range(3)]
        for l in range(3):
            for m in range(l, 3):
                H[l][m] = H[m][l] = Hc[l][m] - Bm[l][m]
        if _pd_interval(H, D):
            return True
    return False


def _v_over(d, p0, p1, rho):
    return [p0 - rho * d[0], p1 - rho * d[1], FI(1.0) - rho * d[2]]


def check_inverse_depth(c):
    n = len(c["centers"])
    if n < 3 or len(c["bearings"]) != n:
        return "reject shape"
    C = [[float(v) for v in row] for row in c["centers"]]
    W = [[float(v) for v in row] for row in c["bearings"]]
    lower = float(c["lowerBound"])
    P = [float(v) for v in c["proof"]]
    if len(P) < 18:
        return "reject proof too short"
    k = P[0]
    if k != int(k) or not 0 <= k < n:
        return "reject proof: reference view"
    k = int(k)
    M = [P[1:4], P[4:7], P[7:10]]
    T = P[10]
    zh = P[11:14]
    D = P[14:17]
    m = P[17]
    if m != int(m) or m < 0 or len(P) < 18 + 19 * int(m) + 7:
        return "reject proof: steps"
    m = int(m)
    steps = []
    at = 18
    for _ in range(m):
        s = P[at:at + 19]
        steps.append(([s[0], s[2], s[4]], [s[1], s[3], s[5]], s[6:9], [s[9:12], s[12:15], s[15:18]], s[18]))
        at += 19
    zlo, zhi = [P[at], P[at + 2], P[at + 4]], [P[at + 1], P[at + 3], P[at + 5]]
    q = P[at + 6]
    at += 7
    if q != int(q) or q < 1 or len(P) != at + 6 * int(q):
        return "reject proof: boxes"
    leaves = [([P[b], P[b + 2], P[b + 4]], [P[b + 1], P[b + 3], P[b + 5]]) for b in range(at, len(P), 6)]
    if not all(math.isfinite(v) for v in P) or not all(v > 0 for v in D) or not T > 0:
        return "reject proof: non-finite numbers, D or T not positive"

    # (I1) the frame: e >= ||M^T M - I||_F, the data in Q's frame.
    e2 = Q(0)
    for j in range(3):
        for l in range(3):
            g = sum(Q(M[t][j]) * Q(M[t][l]) for t in range(3)) - (1 if j == l else 0)
            e2 += g * g
    e = float(sqrt_lo_hi(e2)[1])
    e = _up(e)
    if not e < 1e-6:
        return "reject (I1): M is not near orthogonal"

    def to_frame(a):
        reach = _up(e * _up(math.sqrt(_up_sum_sq([t.mag() for t in a]))))
        out = []
        for j in range(3):
            y = a[0] * M[0][j] + a[1] * M[1][j] + a[2] * M[2][j]
            out.append(FI(_dn(y.lo - reach), _up(y.hi + reach)))
        return out

    d = [to_frame([FI(C[i][t]) - FI(C[k][t]) for t in range(3)]) for i in range(n)]
    w = [to_frame([FI(W[i][t]) for t in range(3)]) for i in range(n)]

    # (I2) the first box.
    nT = FI(float(n)) * FI(T)
    rc = (nT * 2.0).sqrt().hi
    for i in range(n):
        if not (FI(W[i][0]).sq() + FI(W[i][1]).sq() + FI(W[i][2]).sq()).lo > _up(rc * rc):
            return "reject (I2): |w_%d| <= rc" % i
    wk = w[k]
    den = FI(_dn(wk[2].lo - rc), _up(wk[2].hi + rc))
    if not den.lo > 0:
        return "reject (I2): w'_k2 - rc <= 0"
    Pt = [FI(_dn(wk[t].lo - rc), _up(wk[t].hi + rc)) * den.inv() for t in range(2)]
    rho_max = _INF
    for i in range(n):
        dw = _fdot(d[i], w[i])
        if not dw.lo > 0:
            continue
        num = Pt[0] * w[i][0] + Pt[1] * w[i][1] + w[i][2]
        if not num.hi > 0:
            return "reject (I2): no point in front of view %d" % i
        rho_max = min(rho_max, _up(num.hi / dw.lo))
    if not math.isfinite(rho_max):
        return "reject (I2): no bound on rho"
    z0lo, z0hi = [Pt[0].lo, Pt[1].lo, 0.0], [Pt[0].hi, Pt[1].hi, rho_max]
    first = (steps[0][0], steps[0][1]) if steps else (zlo, zhi)
    if not all(first[0][t] <= z0lo[t] and z0hi[t] <= first[1][t] for t in range(3)):
        return "reject (I2): the first box does not contain Z0"

    # (I3) the ellipsoid steps.
    for j, (blo, bhi, zc, K, lam) in enumerate(steps):
        nlo, nhi = (steps[j + 1][0], steps[j + 1][1]) if j + 1 < m else (zlo, zhi)
        if not all(blo[t] <= bhi[t] for t in range(3)) or not lam > 0:
            return "reject (I3): step %d box or lambda" % j
        p0, p1, rho = FI(blo[0], bhi[0]), FI(blo[1], bhi[1]), FI(blo[2], bhi[2])
        H = [[FI(0.0)] * 3 for _ in range(3)]
        h = [FI(0.0)] * 3
        cc = FI(0.0)
        for i in range(n):
            v = _v_over(d[i], p0, p1, rho)
            V2 = _up_sum_sq([t.mag() for t in v])
            if not 0 < V2 < _INF:
                return "reject (I3): step %d, |v_%d| unbounded or 0" % (j, i)
            om = FI(_dn(1.0 / V2), _up(1.0 / V2))
            wi, di = w[i], d[i]
            A = [[FI(0.0), wi[2], -wi[1]], [-wi[2], FI(0.0), wi[0]],
                 [di[1] * wi[2] - di[2] * wi[1], di[2] * wi[0] - di[0] * wi[2], di[0] * wi[1] - di[1] * wi[0]]]
            b = [wi[1], -wi[0], FI(0.0)]
            for a1 in range(3):
                for a2 in range(3):
                    H[a1][a2] = H[a1][a2] + om * _fdot(A[a1], A[a2])
                h[a1] = h[a1] + om * _fdot(A[a1], b)
            cc = cc + om * _fdot(b, b)
        Qc = cc * 0.5
        gc = list(h)
        for a1 in range(3):
            Qc = Qc + h[a1] * zc[a1]
            for a2 in range(3):
                t = H[a1][a2] * zc[a2]
                gc[a1] = gc[a1] + t
                Qc = Qc + t * (0.5 * zc[a1])
        S = [[FI(0.0)] * 3 for _ in range(3)]
        for p in range(3):
            for r in range(3):
                acc = FI(0.0)
                for a1 in range(3):
                    for a2 in range(3):
                        acc = acc + H[a1][a2] * K[p][a1] * K[r][a2]
                S[p][r] = acc
        S = [[S[p][r] - (lam if p == r else 0.0) for r in range(3)] for p in range(3)]
        if not _pd_interval(S, [1.0, 1.0, 1.0]):
            return "reject (I3): step %d, K H K^T - lambda I not proven positive definite" % j
        G = _up(math.sqrt(_up_sum_sq([(gc[0] * K[p][0] + gc[1] * K[p][1] + gc[2] * K[p][2]).mag() for p in range(3)])))
        disc = _up(_up(G * G) + _up(2.0 * lam * _up(nT.hi - Qc.lo)))
        if not disc >= 0:
            return "reject (I3): step %d, empty ellipsoid" % j
        R = _up(_up(G + _up(math.sqrt(disc))) / _dn(lam))
        for t in range(3):
            col = _up(math.sqrt(_up_sum_sq([abs(K[0][t]), abs(K[1][t]), abs(K[2][t])])))
            half = _up(R * col)
            if not (nlo[t] <= max(blo[t], _dn(zc[t] - half)) and min(bhi[t], _up(zc[t] + half)) <= nhi[t]):
                return "reject (I3): step %d, the next box does not contain the ellipsoid's slab %d" % (j, t)

    # (I4) zh in Z; the boxes cover Z.
    if not all(zlo[t] < zhi[t] for t in range(3)):
        return "reject (I4): the final box is flat"
    if not all(zlo[t] <= zh[t] <= zhi[t] for t in range(3)):
        return "reject (I4): zh outside the final box"
    volume = Q(0)
    for blo, bhi in leaves:
        if not all(zlo[t] <= blo[t] <= bhi[t] <= zhi[t] for t in range(3)):
            return "reject (I4): a box outside the final box"
        volume += (Q(bhi[0]) - Q(blo[0])) * (Q(bhi[1]) - Q(blo[1])) * (Q(bhi[2]) - Q(blo[2]))
    if volume != (Q(zhi[0]) - Q(zlo[0])) * (Q(zhi[1]) - Q(zlo[1])) * (Q(zhi[2]) - Q(zlo[2])):
        return "reject (I4): the boxes' volume is not the final box's"
    for a in range(len(leaves)):
        for b in range(a + 1, len(leaves)):
            (alo, ahi), (blo, bhi) = leaves[a], leaves[b]
            if not any(ahi[t] <= blo[t] or bhi[t] <= alo[t] for t in range(3)):
                return "reject (I4): boxes %d and %d overlap" % (a, b)

    # (I5) the Hessian on each box.
    for index, (blo, bhi) in enumerate(leaves):
        zm = [0.5 * blo[t] + 0.5 * bhi[t] for t in range(3)]
        if not all(blo[t] <= zm[t] <= bhi[t] for t in range(3)):
            return "reject (I5): box %d" % index
        half = [max(_up(zm[t] - blo[t]), _up(bhi[t] - zm[t])) for t in range(3)]
        Hc = [[FI(0.0)] * 3 for _ in range(3)]
        Hb = [[FI(0.0)] * 3 for _ in range(3)]
        dH = [[[FI(0.0)] * 3 for _ in range(3)] for _ in range(3)]
        pm = (FI(zm[0]), FI(zm[1]), FI(zm[2]))
        pb = (FI(blo[0], bhi[0]), FI(blo[1], bhi[1]), FI(blo[2], bhi[2]))
        for i in range(n):
            if not _hessian_term(d[i], w[i], _v_over(d[i], *pm), Hc, None):
                return "reject (I5): box %d, |v_%d| may be 0" % (index, i)
        # (I5) (a): the midpoint Hessian minus a bound of its variation.
        if _lipschitz_pd(d, w, zm, half, Hc, D):
            continue
        # (I5) (b): the interval Hessian over the box.
        for i in range(n):
            if not _hessian_term(d[i], w[i], _v_over(d[i], *pb), Hb, dH):
                return "reject (I5): box %d, |v_%d| may be 0" % (index, i)
        H = [[None] * 3 for _ in range(3)]
        for l in range(3):
            for mm in range(l, 3):
                reach = 0.0
                for t in range(3):
                    reach = _up(reach + _up(dH[t][l][mm].mag() * half[t]))
                lo = max(_dn(Hc[l][mm].lo - reach), Hb[l][mm].lo)
                hi = min(_up(Hc[l][mm].hi + reach), Hb[l][mm].hi)
                if not lo <= hi:
                    return "reject (I5): box %d, empty Hessian enclosure" % index
                H[l][mm] = H[mm][l] = FI(lo, hi)
        if not _pd_interval(H, D):
            return "reject (I5): box %d, the Hessian is not proven positive definite" % index

    # (I6) the tangent plane at zh.
    Fz = FI(0.0)
    grad = [FI(0.0)] * 3
    pz = (FI(zh[0]), FI(zh[1]), FI(zh[2]))
    for i in range(n):
        v = _v_over(d[i], *pz)
        r2 = v[0].sq() + v[1].sq() + v[2].sq()
        if not r2.lo > 0:
            return "reject (I6): zh on a centre's ray"
        inv = r2.sqrt().inv()
        u = [v[t] * inv for t in range(3)]
        Fz = Fz + ((u[0] - w[i][0]).sq() + (u[1] - w[i][1]).sq() + (u[2] - w[i][2]).sq()) * 0.5
        cw = _fdot(u, w[i])
        gv = [(cw * u[t] - w[i][t]) * inv for t in range(3)]
        grad = [grad[0] + gv[0], grad[1] + gv[1], grad[2] - _fdot(d[i], gv)]
    Fz = FI(_dn(Fz.lo / n), _up(Fz.hi / n))
    grad = [FI(_dn(g.lo / n), _up(g.hi / n)) for g in grad]
    slack = 0.0
    for t in range(3):
        slack = _up(slack + _up(grad[t].mag() * max(_up(zh[t] - zlo[t]), _up(zhi[t] - zh[t]))))
    L = min(T, _dn(Fz.lo - slack))
    if not lower <= L:
        return "reject lowerBound %.17g above the proven %.17g" % (lower, L)
    return "accept"


# ----------------------------------------------------------- kind 4 (the weighted multipliers)
#
# certificate.hpp, kind CERTIFICATE_WEIGHTED: (W1) tau > 0 and L - tau I positive definite,
# (W2) lowerBound <= B = (Lag(u*) - ||r||^2 / (2 tau)) / n, with L, Lag and r as for kind 1. Its
# L is 3n x 3n with n 10..40 (forward tracks), where an exact LDL^T of rationals is slow (their
# sizes grow with every elimination step); (W1) is decided instead by a floating-point Cholesky
# whose error is bounded exactly: with R any upper-triangular matrix of dyadic rationals (the
# float factor of A - s I, A = L - tau I, rounded to multiples of 2^-FIX_BITS), the exact
# E = A - s I - R^T R gives A = R^T R + s I + E >= (s - max_a sum_b |E_ab|) I (R^T R >= 0,
# Gershgorin on the symmetric E), so A is positive definite when that row sum is below s. When no
# such s is found, the exact LDL^T decides.

KIND_WEIGHTED = 4
FIX_BITS = 64


def _float_cholesky(A):
    """Upper-triangular R (lists of floats) with R^T R ~ A, or None when a pivot is not > 0."""
    m = len(A)
    R = [[0.0] * m for _ in range(m)]
    for k in range(m):
        Rk = R[k]
        v = A[k][k] - sum(R[i][k] * R[i][k] for i in range(k))
        if not v > 0.0:
            return None
        Rk[k] = math.sqrt(v)
        inv = 1.0 / Rk[k]
        for j in range(k + 1, m):
            Rk[j] = (A[k][j] - sum(R[i][k] * R[i][j] for i in range(k))) * inv
    return R


def _proven_positive_definite(A, exact_fallback=True):
    """(W1) for the exact symmetric rational matrix A: the float Cholesky of A - s I with its error
    bounded exactly (see above), s halved from mean(diag A) until it is proven; else exact LDL^T."""
    m = len(A)
    Af = [[float(v) for v in row] for row in A]
    s = sum(Af[k][k] for k in range(m)) / m
    scale = 1 << FIX_BITS
    for _ in range(60):
        if not s > 0.0:
            break
        s /= 2.0
        R = _float_cholesky([[Af[a][b] - (s if a == b else 0.0) for b in range(m)] for a in range(m)])
        if R is None:
            continue
        # A - s I with one more halving of s (a margin for the exact test), and its factor.
        s /= 2.0
        R = _float_cholesky([[Af[a][b] - (s if a == b else 0.0) for b in range(m)] for a in range(m)])
        if R is None:
            continue
        Ri = [[round(v * scale) for v in row] for row in R]  # R as integers times 2^-FIX_BITS
        cols = [[Ri[k][a] for k in range(m)] for a in range(m)]
        sq = Q(1, scale * scale)
        sq_s = Q(s)
        worst = Q(0)
        for a in range(m):
            ca = cols[a]
            row = Q(0)
            for b in range(m):
                cb = cols[b]
                top = min(a, b) + 1  # R upper triangular: R_ka R_kb = 0 for k > min(a, b)
                S = sum(ca[k] * cb[k] for k in range(top))
                e = A[a][b] - (sq_s if a == b else 0) - S * sq
                row += abs(e)
            worst = max(worst, row)
            if worst >= sq_s:
                break
        if worst < sq_s:
            return True
        break
    return exact_fallback and positive_definite(A)


def _dyadic(v):
    """A double as (integer mantissa, exponent): v = m 2^e exactly."""
    m, e = math.frexp(v)
    return int(m * (1 << 53)), e - 53


def check_lagrangian_scaled(c):
    """Kinds 1 and 4, (C1)/(W1) and (C2)/(W2), exactly, in integer arithmetic: every input double is
    an integer times 2^E (E the least exponent among them, so the integers are exact), and the sums
    and products of the inequalities are integers at scales 2^(kE); only B's last division is a
    Fraction. (C1) by the cheapest sufficient test, each exact: block Gershgorin with |d_ij| rounded
    up (L - tau I >= min_i (1 + mu_i - tau - sum_j |l_ij| |d_ij|) I), else the n x n comparison
    matrix K (K_ii = 1 + mu_i - tau, K_ij = -|l_ij| |d_ij|_up: v^T (L - tau I) v >= z^T K z with
    z_i = |v_i|, as ||l_ij [d_ij]_x||_2 = |l_ij| |d_ij|) proven positive definite, else L - tau I
    itself (_proven_positive_definite)."""
    n = len(c["centers"])
    if n < 2 or len(c["bearings"]) != n or len(c["mu"]) != n or len(c["l"]) != n or any(len(r) != n for r in c["l"]):
        return "reject shape"
    fl = lambda v: float(v)  # noqa: E731
    centers = [[fl(v) for v in row] for row in c["centers"]]
    bearings = [[fl(v) for v in row] for row in c["bearings"]]
    mu = [fl(v) for v in c["mu"]]
    l = [[fl(v) for v in row] for row in c["l"]]
    tau, lower = fl(c["tau"]), fl(c["lowerBound"])
    values = [v for row in centers + bearings + l for v in row] + mu + [tau, lower]
    if not all(math.isfinite(v) for v in values) or not all(math.isfinite(fl(v)) for v in c["point"]):
        return "reject non-finite entries"
    if any(l[i][i] != 0 or any(l[i][j] != l[j][i] for j in range(n)) for i in range(n)):
        return "reject l not symmetric with zero diagonal"
    if not tau > 0:
        return "reject tau <= 0"
    x = [fl(v) for v in c["point"]]
    U = []  # u*_i: the doubles nearest (x - c_i) / |x - c_i| as computed here (any u* is allowed)
    for i in range(n):
        dv = [x[k] - centers[i][k] for k in range(3)]
        r = math.sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2])
        if not r > 0:
            return "reject point on a centre"
        U.append([dv[k] / r for k in range(3)])
    scaled = [v for row in centers + bearings + l + U for v in row] + mu
    allv = [v for v in scaled if v != 0] + [1.0]
    E = min(_dyadic(v)[1] for v in allv)

    def z(v):  # v as an integer at scale 2^E
        if v == 0:
            return 0
        m, e = _dyadic(v)
        return m << (e - E)

    Ci = [[z(v) for v in row] for row in centers]
    Wi = [[z(v) for v in row] for row in bearings]
    Ui = [[z(v) for v in row] for row in U]
    Mi = [z(v) for v in mu]
    Li = [[z(v) for v in row] for row in l]
    one = z(1.0)
    D = {}  # d_ij = c_j - c_i, scale E
    for i in range(n):
        for j in range(n):
            if j != i and Li[i][j] != 0:
                D[i, j] = [Ci[j][k] - Ci[i][k] for k in range(3)]
    # r = L u* - w at scale 3E: (1 + mu_i) u_i - w_i - sum_j l_ij [d_ij]_x u_j = ... - l_ij (d_ij x u_j).
    r2 = 0
    for i in range(n):
        ri = [((one + Mi[i]) * Ui[i][k]) * one - Wi[i][k] * one * one for k in range(3)]
        for j in range(n):
            if (i, j) in D:
                d, u = D[i, j], Ui[j]
                cr = [d[1] * u[2] - d[2] * u[1], d[2] * u[0] - d[0] * u[2], d[0] * u[1] - d[1] * u[0]]
                for k in range(3):
                    ri[k] -= Li[i][j] * cr[k]
        r2 += ri[0] * ri[0] + ri[1] * ri[1] + ri[2] * ri[2]  # scale 6E
    # Lag(u*) at scale 4E.
    lag = 0
    for i in range(n):
        du = [Ui[i][k] - Wi[i][k] for k in range(3)]
        lag += (du[0] * du[0] + du[1] * du[1] + du[2] * du[2]) * one * one  # /2 below
        uu = Ui[i][0] * Ui[i][0] + Ui[i][1] * Ui[i][1] + Ui[i][2] * Ui[i][2]
        lag += Mi[i] * (uu - one * one) * one  # /2 below
        for j in range(i + 1, n):
            if (i, j) in D:
                d, uj = D[i, j], Ui[j]
                cr = [uj[1] * d[2] - uj[2] * d[1], uj[2] * d[0] - uj[0] * d[2], uj[0] * d[1] - uj[1] * d[0]]
                lag += 2 * Li[i][j] * (Ui[i][0] * cr[0] + Ui[i][1] * cr[1] + Ui[i][2] * cr[2])  # det[u_i, u_j, d_ij]
    s = Q(2) ** E
    B = (Q(lag) * s ** 4 / 2 - Q(r2) * s ** 6 / (2 * Q(tau))) / n
    if not Q(lower) <= B:
        return "reject lowerBound %.17g above the proven %.17g" % (lower, float(B))
    # (C1): |l_ij| |d_ij| rounded up, exactly (scale E for d, so |d| = isqrt(...) + 1 times 2^E).
    R = [[Q(0)] * n for _ in range(n)]
    for (i, j), d in D.items():
        dn = math.isqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1
        R[i][j] = abs(Q(l[i][j])) * dn * s
    diag = [1 + Q(mu[i]) - Q(tau) for i in range(n)]
    if all(diag[i] > sum(R[i]) for i in range(n)):
        return "accept"
    K = [[diag[i] if i == j else -R[i][j] for j in range(n)] for i in range(n)]
    if _proven_positive_definite(K, exact_fallback=False):
        return "accept"
    m = 3 * n
    A = [[Q(0)] * m for _ in range(m)]
    for i in range(n):
        for k in range(3):
            A[3 * i + k][3 * i + k] = diag[i]
        for j in range(n):
            if (i, j) in D:
                d = [Q(v) * s for v in D[i, j]]
                X = [[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]]
                lij = Q(l[i][j])
                for a in range(3):
                    for b in range(3):
                        if X[a][b] != 0:
                            A[3 * i + a][3 * j + b] = -lij * X[a][b]
    if not _proven_positive_definite(A):
        return "reject L - tau I not positive definite"
    return "accept"


def check_weighted(c):
    """Kind 4: (W1) and (W2) of certificate.hpp, kind 1's (C1) and (C2) verbatim."""
    return check_lagrangian_scaled(c)



# ---------------------------------------------------------------------------- kind 3 (the SDP step)
#
# certificate.hpp, CERTIFICATE_SDP, (S1)-(S7). The relaxation is rebuilt here in exact rationals
# from the snapped rays and the solver frame of the proof (polynomials as dicts: exponent tuple over
# (delta_0..2, eta_0..n-1) -> Fraction), the certificate's primal X' is paired with it and its
# bound U of (S5) is computed exactly: r = the coefficients of Phi - p (Phi = sum of X'-weighted
# block entries, p the objective), <C, X'> = Phi's constant, delta_j by a proven positive
# definite X'_j + delta_j I (float Cholesky with its residual bounded exactly). Not re-derived here:
# the distance bounds (S3) (taken from the proof), the angle terms of the moment box (math.acos with
# the header rule's relative margin 1e-9) and the level test of (S2).

SDP_LAYOUT = 2


def _padd(p, q, f=1):
    for m, v in q.items():
        t = p.get(m, 0) + f * v
        if t == 0:
            p.pop(m, None)
        else:
            p[m] = t
    return p


def _pmul(p, q):
    out = {}
    for a, x in p.items():
        for b, y in q.items():
            m = tuple(i + j for i, j in zip(a, b))
            t = out.get(m, 0) + x * y
            if t == 0:
                out.pop(m, None)
            else:
                out[m] = t
    return out


def _sdp_parse(c):
    p = [Q(v) for v in c["proof"]]
    pf = list(c["proof"])
    at = [0]

    def take(k=1):
        if at[0] + k > len(p):
            raise ValueError("the proof is truncated")
        v = p[at[0]:at[0] + k]
        at[0] += k
        return v if k > 1 else v[0]

    d = {}
    if take() != SDP_LAYOUT:
        raise ValueError("the proof is not of layout 2")
    n = int(take())
    if n != len(c["centers"]):
        raise ValueError("the proof's view count is not the certificate's")
    d["n"] = n
    d["sparse"], d["cheirality"], d["box"], d["ball"] = [int(v) for v in take(4)]
    d["minRel"], d["maxRel"] = take(2)
    d["origin"], d["scale"] = take(3), take()
    d["R"] = take(9)
    d["x0c"] = take(3)
    d["snapped"] = int(take())
    d["D"], d["unitSlack"] = take(2)
    if d["snapped"] != 1:
        raise ValueError("not snapped data")
    d["cs"] = [take(3) for _ in range(n)]
    d["ws"] = [take(3) for _ in range(n)]
    d["givenLow"] = [take() for _ in range(n)]
    d["x0"] = take(3)
    d["tau"], d["sigma"], d["eps"], d["rho"], d["f0"] = take(5)
    for name in ("dLow", "dHigh", "dLowT", "dHighT"):
        d[name] = [take() for _ in range(n)]
    d["o0"], d["U"], d["Ls"] = take(3)
    B = int(take())
    sizes = [int(take()) for _ in range(B)]
    d["X"] = [[[take() for _ in range(m)] for _ in range(m)] for m in sizes]
    lp = int(take())
    d["xLp"] = [take() for _ in range(lp)]
    # (S5) the completions: per PSD block the diagonal t (m), k, then k times (s_i, v_i)
    d["shifts"] = []
    for m in sizes:
        t = [take() for _ in range(m)]
        k = int(take())
        if not 0 <= k <= m:
            raise ValueError("a completion's vector count is malformed")
        vs = []
        for _ in range(k):
            s = take()
            vs.append((s, [take() for _ in range(m)]))
        d["shifts"].append((t, vs))
    if at[0] != len(p):
        raise ValueError("the proof has trailing numbers")
    d["float"] = pf
    return d


def _sdp_relaxation(d):
    """The blocks of (S4) as lists of entries: PSD blocks [(basis size, {(a, b): linear functional})],
    LP rows [functional], the objective functional; a functional is {monomial: coef} with the
    eliminated first moments of eta substituted (monomial () the constant)."""
    n, N = d["n"], 3 + d["n"]
    tau, sigma = d["tau"], d["sigma"]
    zero = (0,) * N

    def mono(**e):
        m = [0] * N
        for k, v in e.items():
            m[int(k[1:])] += v
        return tuple(m)

    def var(k):
        m = [0] * N
        m[k] = 1
        return tuple(m)

    def const(v):
        return {zero: Q(v)} if v != 0 else {}

    objective, equality, ineq = {}, [], []
    for i in range(n):
        d0 = [d["x0"][k] - d["cs"][i][k] for k in range(3)]
        r0 = Q(math.sqrt(float(d0[0]) ** 2 + float(d0[1]) ** 2 + float(d0[2]) ** 2))  # any r0 > 0 is valid
        u0 = [v / r0 for v in d0]
        a = sigma / r0
        q = [_padd(const(u0[k]), {var(k): a}) for k in range(3)]
        s_ = _padd(const(1), {var(3 + i): tau})
        w = d["ws"][i]
        for k in range(3):
            e = _padd(const(w[k]), _pmul(s_, q[k]), -1)
            _padd(objective, _pmul(e, e), Q(1, 2) / (n * tau * tau))
        qq = {}
        for k in range(3):
            _padd(qq, _pmul(q[k], q[k]))
        l = _padd(_pmul(_pmul(s_, s_), qq), const(-1))
        equality.append({m: v / tau for m, v in l.items()})
        wq = {}
        for k in range(3):
            _padd(wq, q[k], w[k])
        away = _padd(dict(qq), const(-(d["eps"] / r0) ** 2))
        ineq.append(("lp", i, s_))
        ineq.append(("cheir", i, wq))
        ineq.append(("lp", i, away))
        d.setdefault("r0", []).append(r0)
        d.setdefault("qq", []).append(qq)
    m = const(1)
    for k in range(3):
        xk = _padd(const(d["x0"][k] / d["rho"]), {var(k): sigma / d["rho"]})
        _padd(m, _pmul(xk, xk), -1)
    ineq.append(("lp", 0, m))
    if d["ball"]:
        for i in range(n):
            R = max(Q(1), d["dHigh"][i] / d["r0"][i])
            ineq.append(("lp", i, _padd(const(R * R), d["qq"][i], -1)))
    if d["box"]:
        for i in range(n):
            r0 = d["r0"][i]
            L = max(Q(0), (1 - r0 / d["dHigh"][i]) / tau)
            H = max(Q(0), (r0 / d["dLow"][i] - 1) / tau)
            ineq.append(("box", i, _pmul(_padd(const(L), {var(3 + i): 1}), _padd(const(H), {var(3 + i): -1}))))
    # normalized by the largest |coefficient| (a positive scaling, as the library's)
    ineq = [(t, i, {mm: v / max(abs(x) for x in pol.values()) for mm, v in pol.items()}) for t, i, pol in ineq]
    # elimination of eta_i's first moment: L(l_i) = 0
    elim = {}
    for i in range(n):
        e = var(3 + i)
        piv = equality[i][e]
        elim[e] = {mm: -v / piv for mm, v in equality[i].items() if mm != e}

    def L(poly, f=1):
        out = {}
        for mm, v in poly.items():
            if mm in elim:
                _padd(out, elim[mm], v * f)
            else:
                _padd(out, {mm: v * f})
        return out

    def clique_vars(ci):
        return list(range(N)) if not d["sparse"] else [0, 1, 2, 3 + ci]

    def gram(ci):
        vs = clique_vars(ci)
        basis = [(zero, 1)] + [(var(v), 1) for v in vs]
        for e in vs:
            if e >= 3:
                for k in range(3):
                    basis.append((tuple(x + y for x, y in zip(var(e), var(k))), tau))
        return basis

    psd, lp = [], []
    for ci in range(n if d["sparse"] else 1):
        basis = gram(ci)
        entries = {}
        for a in range(len(basis)):
            for b in range(a, len(basis)):
                mm = tuple(x + y for x, y in zip(basis[a][0], basis[b][0]))
                entries[(a, b)] = L({mm: basis[a][1] * basis[b][1]})
        psd.append((len(basis), entries))
    boxes = []
    for t, i, pol in ineq:
        ci = i if d["sparse"] else 0
        if t == "cheir" and d["cheirality"] != 0:
            vs = clique_vars(ci)
            basis = [(zero, 1)] + [(var(v), 1) for v in vs if d["cheirality"] == 2 or v >= 3]
        elif t == "box":
            basis = [(zero, 1)] + [(var(k), tau) for k in range(3)]
        else:
            lp.append(L(pol))
            continue
        entries = {}
        for a in range(len(basis)):
            for b in range(a, len(basis)):
                mm = tuple(x + y for x, y in zip(basis[a][0], basis[b][0]))
                entries[(a, b)] = L(_pmul(pol, {mm: 1}), basis[a][1] * basis[b][1])
        (boxes if t == "box" else psd).append((len(basis), entries))
    return psd + boxes, lp, L(objective)


def _sdp_moment_box(d):
    """zmax of (S4) (MomentRelaxation::momentBounds()'s rule): |delta_k| <= D, |eta_i| <= ..."""
    n = d["n"]
    f0 = float(d["f0"])
    cmin = 1.0 - n * f0 * (1.0 + 1e-9) - 1e-15
    theta = math.acos(min(1.0, cmin)) if cmin > -1.0 else math.pi
    xf = [float(v) for v in d["x0"]]
    D = float(d["rho"]) + math.sqrt(sum(v * v for v in xf))
    for i in range(n):
        d0 = [xf[k] - float(d["cs"][i][k]) for k in range(3)]
        r0 = math.sqrt(sum(v * v for v in d0))
        off = math.acos(max(-1.0, min(1.0, sum(float(d["ws"][i][k]) * d0[k] for k in range(3)) / r0)))
        radial = max(float(d["dHighT"][i]) - r0, r0 - float(d["dLowT"][i]))
        D = min(D, radial + r0 * min(2.0, (theta + off) * (1.0 + 1e-9)) + 1e-12 * r0)
    zmax = [Q(D) / d["sigma"] * Q(1000000001, 1000000000)] * 3
    for i in range(n):
        r0 = d["r0"][i]
        lo = (r0 / d["dHighT"][i] - 1) / d["tau"]
        hi = (r0 / d["dLowT"][i] - 1) / d["tau"]
        zmax.append(max(abs(lo), abs(hi)))
    return zmax


def _lambda_shift(X):
    """The least delta >= 0 found with X + delta I proven positive definite (None when none is)."""
    m = len(X)
    top = max(abs(float(X[a][a])) for a in range(m)) or 1.0
    for k in range(60, 0, -2):
        delta = Q(top) * Q(1, 1 << k) if k < 60 else Q(0)
        A = [[X[a][b] + (delta if a == b else 0) for b in range(m)] for a in range(m)]
        if _proven_positive_definite(A, exact_fallback=False):
            return delta
    return None


def _jacobi_eigen(A):
    """Eigenpairs of the symmetric float matrix A by cyclic Jacobi: (values, vectors as columns)."""
    m = len(A)
    a = [row[:] for row in A]
    V = [[1.0 if i == j else 0.0 for j in range(m)] for i in range(m)]
    for _ in range(100):
        off = sum(a[i][j] * a[i][j] for i in range(m) for j in range(m) if i != j)
        if off <= 1e-60 * max(1e-300, sum(a[i][i] * a[i][i] for i in range(m))):
            break
        for p_ in range(m - 1):
            for q in range(p_ + 1, m):
                if a[p_][q] == 0.0:
                    continue
                theta = (a[q][q] - a[p_][p_]) / (2.0 * a[p_][q])
                t = (1.0 if theta >= 0 else -1.0) / (abs(theta) + math.sqrt(theta * theta + 1.0))
                cs = 1.0 / math.sqrt(t * t + 1.0)
                sn = t * cs
                for k in range(m):
                    akp, akq = a[k][p_], a[k][q]
                    a[k][p_], a[k][q] = cs * akp - sn * akq, sn * akp + cs * akq
                for k in range(m):
                    apk, aqk = a[p_][k], a[q][k]
                    a[p_][k], a[q][k] = cs * apk - sn * aqk, sn * apk + cs * aqk
                for k in range(m):
                    vkp, vkq = V[k][p_], V[k][q]
                    V[k][p_], V[k][q] = cs * vkp - sn * vkq, sn * vkp + cs * vkq
    return [a[i][i] for i in range(m)], V


def _direction_bound(entries, v, ybar, zero):
    """|v^T C v| + sum_k |v^T A_k v| Ybar_k >= v^T Z* v (S5), exactly."""
    fn = {}
    for (a, b), f in entries.items():
        w = v[a] * v[b] * (1 if a == b else 2)
        if w:
            _padd(fn, f, w)
    return abs(fn.get(zero, 0)) + sum(abs(x) * ybar(mm) for mm, x in fn.items() if mm != zero)


def _exported_eigenvalue_term(X, entries, ybar, zero, shift):
    """(S5) with the certificate's completion (t, [(s_i, v_i)]): X + sum_i s_i v_i v_i^T + diag(t)
    proven positive definite here (exactly), then -<Z*, X> <= sum_a t_a Tbar_a + sum_i s_i
    min(v_i^T Z* v_i bound, tr Z* |v_i|^2), Tbar_a = |C_aa| + sum_k |A_k,aa| Ybar_k >= Z*_aa. None when
    it is not proven (or a number is negative)."""
    t, vs = shift
    m = len(X)
    if len(t) != m or any(x < 0 for x in t) or any(s < 0 for s, _ in vs):
        return None
    A = [[X[a][b] + (t[a] if a == b else 0) + sum(s * v[a] * v[b] for s, v in vs) for b in range(m)] for a in range(m)]
    if not _proven_positive_definite(A, exact_fallback=True):
        return None
    diag = [abs(entries[(a, a)].get(zero, 0)) + sum(abs(v) * ybar(mm) for mm, v in entries[(a, a)].items() if mm != zero)
            for a in range(m)]
    tr = sum(diag)
    term = sum(x * g for x, g in zip(t, diag))
    for s, v in vs:
        term += s * min(_direction_bound(entries, v, ybar, zero), tr * sum(x * x for x in v))
    return term


def _eigenvalue_term(X, entries, ybar, zero):
    """An upper bound of -<Z*, X> for every psd Z* = Z(y*) with |y*_k| <= Ybar_k (S5): X + sum_i s_i
    v_i v_i^T + g I proven positive definite (v_i the computed eigenvectors of X with eigenvalues
    below a margin, s_i their shortfall), then -<Z*, X> <= sum_i s_i v_i^T Z* v_i + g tr Z*, with
    v^T Z* v <= min(|v^T C v| + sum_k |v^T A_k v| Ybar_k, tr Z* |v|^2) and tr Z* <= Tbar."""
    m = len(X)
    tr = sum(abs(entries[(a, a)].get(zero, 0)) + sum(abs(v) * ybar(mm) for mm, v in entries[(a, a)].items() if mm != zero)
             for a in range(m))
    Xf = [[float(v) for v in row] for row in X]
    lam, V = _jacobi_eigen(Xf)
    top = max(abs(v) for v in lam) or 1.0
    margin = 16.0 * m * 2.220446049250313e-16 * top
    low = [i for i in range(m) if lam[i] < margin]
    if not low:
        if _proven_positive_definite(X, exact_fallback=False):
            return Q(0)
    shifts = [(Q(margin - lam[i]), [Q(V[k][i]) for k in range(m)]) for i in low]
    for g in [Q(0)] + [Q(margin) * Q(4) ** k for k in range(-10, 4, 2)]:
        A = [[X[a][b] + (g if a == b else 0) + sum(si * v[a] * v[b] for si, v in shifts) for b in range(m)] for a in range(m)]
        if _proven_positive_definite(A, exact_fallback=False):
            term = g * tr
            for si, v in shifts:
                fn = {}
                for (a, b), f in entries.items():
                    w = v[a] * v[b] * (1 if a == b else 2)
                    if w:
                        _padd(fn, f, w)
                bound = abs(fn.get(zero, 0)) + sum(abs(x) * ybar(mm) for mm, x in fn.items() if mm != zero)
                term += si * min(bound, tr * sum(x * x for x in v))
            return term
    delta = _lambda_shift(X)
    return None if delta is None else delta * tr


def check_sdp(c):
    """Kind 3 (CERTIFICATE_SDP): (S4)-(S7) exactly on the proof's snapped data and frame, with the
    (S1)-(S2) distances of the snapping. "accept" when lowerBound <= the bound proven here."""
    d = _sdp_parse(c)
    n = d["n"]
    # (S1)-(S2): e >= ||R^T R - I||_F, the world data in the canonical frame by R^T, the snapping's
    # distances dc_i and d_i, then D^2 >= mean d_i^2 and eps' <= eps - max dc_i.
    R = [d["R"][0:3], d["R"][3:6], d["R"][6:9]]
    E2 = sum((sum(R[k][a] * R[k][b] for k in range(3)) - (1 if a == b else 0)) ** 2 for a in range(3) for b in range(3))
    e = sqrt_lo_hi(E2)[1]
    if not e < Q(1, 10 ** 6):
        return "reject R is not a rotation to 1e-6"
    dsum, dcmax = Q(0), Q(0)
    for i in range(n):
        ci = [(Q(c["centers"][i][k]) - d["origin"][k]) / d["scale"] for k in range(3)]
        wi = [Q(v) for v in c["bearings"][i]]
        C = [sum(R[k][a] * ci[k] for k in range(3)) for a in range(3)]
        W = [sum(R[k][a] * wi[k] for k in range(3)) for a in range(3)]
        dc = sqrt_lo_hi(sum((d["cs"][i][a] - C[a]) ** 2 for a in range(3)))[1] + e * sqrt_lo_hi(dot(ci, ci))[1]
        dw = sqrt_lo_hi(sum((d["ws"][i][a] - W[a]) ** 2 for a in range(3)))[1] + e * sqrt_lo_hi(dot(wi, wi))[1]
        if not d["givenLow"][i] > 0:
            return "reject l_%d <= 0" % i
        di = dw + 2 * dc / d["givenLow"][i]
        dsum += di * di
        dcmax = max(dcmax, dc)
    if not d["D"] * d["D"] * n >= dsum:
        return "reject D is below sqrt(mean d_i^2): the snapped data are not the rays' (S2)"
    if not d["eps"] <= d["minRel"] - dcmax:
        return "reject eps' above eps - max dc_i (S2)"
    # (S4)-(S5)
    psd, lp, objective = _sdp_relaxation(d)
    if len(psd) != len(d["X"]) or any(m != len(X) for (m, _), X in zip(psd, d["X"])) or len(lp) != len(d["xLp"]):
        return "reject the primal's blocks are not the relaxation's"
    zmax = _sdp_moment_box(d)

    def ybar(mm):
        v = Q(1)
        for k, ex in enumerate(mm):
            if ex:
                v *= zmax[k] ** ex
        return v

    zero = (0,) * (3 + n)
    phi = {}
    tbar = Q(0)
    for (m, entries), X, shift in zip(psd, d["X"], d["shifts"]):
        for a in range(m):
            for b in range(m):
                if X[a][b] != X[b][a]:
                    return "reject a primal block is not symmetric"
        for (a, b), fn in entries.items():
            _padd(phi, fn, X[a][b] * (1 if a == b else 2))
        # the certificate's completion, else one found here (either is proven here)
        term = _exported_eigenvalue_term(X, entries, ybar, zero, shift)
        if term is None:
            term = _eigenvalue_term(X, entries, ybar, zero)
        if term is None:
            return "reject a primal block's lambda_min is not bounded"
        tbar += term
    for fn, x in zip(lp, d["xLp"]):
        _padd(phi, fn, x)
        if x < 0:
            tbar += -x * (abs(fn.get(zero, 0)) + sum(abs(v) * ybar(mm) for mm, v in fn.items() if mm != zero))
    residual = dict(phi)
    _padd(residual, objective, -1)
    rterm = sum(abs(v) * ybar(mm) for mm, v in residual.items() if mm != zero)
    U = phi.get(zero, 0) + rterm + tbar
    o0 = objective.get(zero, 0)
    Ls = d["tau"] ** 2 * (o0 - U)  # (S6)
    # (S7): L = (sqrt(L') - D / sqrt 2)^2 - unitSlack, rounded down.
    if Ls <= 0:
        L = min(Ls, Q(0))
    else:
        root = sqrt_lo_hi(Ls)[0] - sqrt_lo_hi(d["D"] * d["D"] / 2)[1]
        L = root * root - d["unitSlack"] if root > 0 else -d["unitSlack"]
    c["_proven"] = float(L)
    c["_U"] = (float(U), float(d["U"]))
    if not Q(c["lowerBound"]) <= L:
        return "reject lowerBound %r above the proven %r (U %r: residual term %r, eigenvalue term %r; the certificate's U %r)" % (
            c["lowerBound"], float(L), float(U), float(rterm), float(tbar), float(d["U"]))
    return "accept"


def certificates_of(text):
    """The certificates of a file: {"certificates": [...]} (one JSON document) or JSON Lines (one
    object per line, as the CLI's --certificates-json writes; blank lines ignored)."""
    try:
        data = json.loads(text)
    except ValueError:
        return [json.loads(line) for line in text.splitlines() if line.strip()]
    if isinstance(data, dict) and "certificates" in data:
        return data["certificates"]
    return [data] if isinstance(data, dict) else data


def main():
    # --bounds: each line also gets a tab and the bound proven here (kind 3; "nan" when none).
    bounds = "--bounds" in sys.argv[1:]
    path = [a for a in sys.argv[1:] if a != "--bounds"][0]
    with open(path) as f:
        text = f.read()
    for c in certificates_of(text):
        try:
            verdict = check(c)
        except (KeyError, TypeError, ValueError, ZeroDivisionError) as e:
            verdict = "reject malformed: %s" % e
        print(verdict + ("\t%r" % c.get("_proven", float("nan")) if bounds else ""))


if __name__ == "__main__":
    main()
