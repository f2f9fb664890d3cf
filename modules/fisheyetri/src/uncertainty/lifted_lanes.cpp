// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The lanes' kernel (lifted_lanes.hpp): one formula (lanesKernel), compiled twice, for the portable
// x86-64 baseline (SSE2: two lanes per instruction) and for AVX (four lanes per instruction, three-
// operand forms: about half the instructions), the AVX one chosen at run time when the CPU has it.
// No fused multiply-add on either (AVX without FMA): each lane's operations are the same IEEE
// operations in the same order, so the two give the same bytes.
#include "lifted_lanes.hpp"

#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>

// Eigen for the portable kernel only (this file is compiled with the default flags, like every
// other; the AVX function uses Lane4 alone, so no Eigen code is compiled for AVX).
#include <Eigen/Core>

#include "../models/perspective.hpp"
#include "../models/unified.hpp"

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
#include <emmintrin.h>
#define FISHEYETRI_LANES_X86 1
#if defined(__has_attribute)
#if __has_attribute(target)
#define FISHEYETRI_LANES_AVX 1
#endif
#endif
#endif

#if defined(__GNUC__)
// The four-lane vector type is 32 bytes: its ABI note ("AVX vector return without AVX enabled")
// concerns calls across translation units; every Lane4 function here is inline in this one.
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

constexpr int kLanes = LanesData::kLanes;

#if defined(__GNUC__)
// GCC / clang vector extensions: the compiler emits each operation for the function's instruction
// set (two SSE2 packets, or one AVX register).
typedef double V4 __attribute__((vector_size(32)));
typedef long long M4 __attribute__((vector_size(32)));
#if defined(FISHEYETRI_LANES_X86)
typedef double V2 __attribute__((vector_size(16)));
#endif

/** Four doubles, one per lane, with the arithmetic unified::projectionJacobianLanes and the
 * kernel use (Eigen::Array's names: sqrt(), inverse()). */
struct Lane4 {
    V4 v;
    static CV_ALWAYS_INLINE Lane4 load(const double* p) {
        Lane4 r;
        std::memcpy(&r.v, p, sizeof r.v);
        return r;
    }
    CV_ALWAYS_INLINE void store(double* p) const { std::memcpy(p, &v, sizeof v); }
    CV_ALWAYS_INLINE Lane4 sqrt() const {
#if defined(FISHEYETRI_LANES_X86)
        const V2 lo = {v[0], v[1]}, hi = {v[2], v[3]};
        const V2 a = (V2)_mm_sqrt_pd((__m128d)lo), b = (V2)_mm_sqrt_pd((__m128d)hi);
        return {V4{a[0], a[1], b[0], b[1]}};
#else
        return {V4{__builtin_sqrt(v[0]), __builtin_sqrt(v[1]), __builtin_sqrt(v[2]), __builtin_sqrt(v[3])}};
#endif
    }
    CV_ALWAYS_INLINE Lane4 inverse() const { return {1.0 / v}; }
    CV_ALWAYS_INLINE Lane4& operator+=(const Lane4& o) {
        v += o.v;
        return *this;
    }
    CV_ALWAYS_INLINE Lane4& operator*=(const Lane4& o) {
        v *= o.v;
        return *this;
    }
};
CV_ALWAYS_INLINE Lane4 operator+(const Lane4& a, const Lane4& b) { return {a.v + b.v}; }
CV_ALWAYS_INLINE Lane4 operator-(const Lane4& a, const Lane4& b) { return {a.v - b.v}; }
CV_ALWAYS_INLINE Lane4 operator*(const Lane4& a, const Lane4& b) { return {a.v * b.v}; }
CV_ALWAYS_INLINE Lane4 operator+(const Lane4& a, double s) { return {a.v + s}; }
CV_ALWAYS_INLINE Lane4 operator+(double s, const Lane4& a) { return {s + a.v}; }
CV_ALWAYS_INLINE Lane4 operator-(double s, const Lane4& a) { return {s - a.v}; }
CV_ALWAYS_INLINE Lane4 operator*(double s, const Lane4& a) { return {s * a.v}; }
CV_ALWAYS_INLINE Lane4 operator*(const Lane4& a, double s) { return {a.v * s}; }
CV_ALWAYS_INLINE Lane4 operator-(const Lane4& a) { return {-a.v}; }

/** Every lane: det != 0 and finite, r2 > 0 (false on NaN). */
CV_ALWAYS_INLINE bool lanesUsable(const Lane4& det, const Lane4& r2) {
    const double inf = std::numeric_limits<double>::infinity();
#if defined(FISHEYETRI_LANES_X86)
    // Two SSE2 halves, each compared as a packet (the 32-byte comparison is otherwise lowered
    // lane by lane on SSE2): |det| > 0, |det| < inf, r2 > 0, ordered (NaN fails).
    const auto half = [inf](double d0, double d1, double s0, double s1) {
        const __m128d d = _mm_set_pd(d1, d0), r = _mm_set_pd(s1, s0), zero = _mm_setzero_pd();
        const __m128d a = _mm_andnot_pd(_mm_set1_pd(-0.0), d);
        const __m128d m = _mm_and_pd(_mm_and_pd(_mm_cmpgt_pd(a, zero), _mm_cmplt_pd(a, _mm_set1_pd(inf))),
                                     _mm_cmpgt_pd(r, zero));
        return _mm_movemask_pd(m);
    };
    return (half(det.v[0], det.v[1], r2.v[0], r2.v[1]) & half(det.v[2], det.v[3], r2.v[2], r2.v[3])) == 3;
#else
    const M4 m = ((det.v > 0.0) | (det.v < 0.0)) & (det.v < inf) & (det.v > -inf) & (r2.v > 0.0);
    return (m[0] & m[1] & m[2] & m[3]) != 0;
#endif
}
#else
// Other compilers: a plain loop per operation (the same IEEE operations, one lane at a time).
struct Lane4 {
    double v[kLanes];
    static Lane4 load(const double* p) {
        Lane4 r;
        std::memcpy(r.v, p, sizeof r.v);
        return r;
    }
    void store(double* p) const { std::memcpy(p, v, sizeof v); }
    template <typename F>
    static Lane4 map(F f) {
        Lane4 r;
        for (int i = 0; i < kLanes; ++i) r.v[i] = f(i);
        return r;
    }
    Lane4 sqrt() const {
        return map([this](int i) { return std::sqrt(v[i]); });
    }
    Lane4 inverse() const {
        return map([this](int i) { return 1.0 / v[i]; });
    }
    Lane4& operator+=(const Lane4& o) {
        for (int i = 0; i < kLanes; ++i) v[i] += o.v[i];
        return *this;
    }
    Lane4& operator*=(const Lane4& o) {
        for (int i = 0; i < kLanes; ++i) v[i] *= o.v[i];
        return *this;
    }
};
inline Lane4 operator+(const Lane4& a, const Lane4& b) { return Lane4::map([&](int i) { return a.v[i] + b.v[i]; }); }
inline Lane4 operator-(const Lane4& a, const Lane4& b) { return Lane4::map([&](int i) { return a.v[i] - b.v[i]; }); }
inline Lane4 operator*(const Lane4& a, const Lane4& b) { return Lane4::map([&](int i) { return a.v[i] * b.v[i]; }); }
inline Lane4 operator+(const Lane4& a, double s) { return Lane4::map([&](int i) { return a.v[i] + s; }); }
inline Lane4 operator+(double s, const Lane4& a) { return Lane4::map([&](int i) { return s + a.v[i]; }); }
inline Lane4 operator-(double s, const Lane4& a) { return Lane4::map([&](int i) { return s - a.v[i]; }); }
inline Lane4 operator*(double s, const Lane4& a) { return Lane4::map([&](int i) { return s * a.v[i]; }); }
inline Lane4 operator*(const Lane4& a, double s) { return Lane4::map([&](int i) { return a.v[i] * s; }); }
inline Lane4 operator-(const Lane4& a) { return Lane4::map([&](int i) { return -a.v[i]; }); }
inline bool lanesUsable(const Lane4& det, const Lane4& r2) {
    for (int i = 0; i < kLanes; ++i)
        if (!(std::abs(det.v[i]) > 0.0 && std::abs(det.v[i]) < std::numeric_limits<double>::infinity() &&
              r2.v[i] > 0.0))
            return false;
    return true;
}
#endif

/** The portable kernel's lanes: Eigen's Array4d (two SSE2 packets per quantity on x86-64; the
 * lowering of Lane4's 32-byte vectors to SSE2 was slower: bench_uncertainty sweeps 0.25-0.43 us
 * added against 0.20-0.33 us with Eigen). */
struct EigenLane : Eigen::Array<double, kLanes, 1> {
    using Base = Eigen::Array<double, kLanes, 1>;
    EigenLane() = default;
    template <typename D>
    EigenLane(const Eigen::ArrayBase<D>& o) : Base(o) {}  // NOLINT: Eigen expressions convert
    static EigenLane load(const double* p) { return EigenLane(Eigen::Map<const Base>(p)); }
    void store(double* p) const { Eigen::Map<Base> out(p); out = *this; }
};
inline bool lanesUsable(const EigenLane& det, const EigenLane& r2) {
    return ((det.abs() > 0.0) && (det.abs() < std::numeric_limits<double>::infinity()) && (r2 > 0.0)).all();
}

/** 1 on lanes 0..count, 0 on the others. */
template <typename L>
CV_ALWAYS_INLINE L laneMask(int count) {
    alignas(32) double m[kLanes];
    for (int i = 0; i < kLanes; ++i) m[i] = i < count ? 1.0 : 0.0;
    return L::load(m);
}

/** addLanes()'s formula, for the instruction set of the function it is inlined in. */
template <typename L>
CV_ALWAYS_INLINE bool lanesKernel(LanesData* d, int count, const double* x, LanesJacobians jacobians) {
    const L wx = L::load(d->wx), wy = L::load(d->wy), wz = L::load(d->wz);
    const L r00 = L::load(d->r00), r01 = L::load(d->r01), r02 = L::load(d->r02), r10 = L::load(d->r10),
            r11 = L::load(d->r11), r12 = L::load(d->r12), r20 = L::load(d->r20), r21 = L::load(d->r21),
            r22 = L::load(d->r22);
    const L ww = wx * wx + wy * wy + wz * wz;
    L j0x, j0y, j0z, j1x, j1y, j1z;
    if (jacobians == kJacobiansGiven) {
        j0x = L::load(d->j0x), j0y = L::load(d->j0y), j0z = L::load(d->j0z);
        j1x = L::load(d->j1x), j1y = L::load(d->j1y), j1z = L::load(d->j1z);
    } else {
        // b = R w (cameraBearing()'s arithmetic), then the Jacobian at b, on every lane (|b|^2 =
        // ww: R is a rotation).
        const L bx = r00 * wx + r01 * wy + r02 * wz, by = r10 * wx + r11 * wy + r12 * wz,
                bz = r20 * wx + r21 * wy + r22 * wz;
        L J[6];
        if (jacobians == kJacobiansUnified)
            unified::projectionJacobianLanes(L::load(d->fx), L::load(d->fy), L::load(d->skew), L::load(d->xi),
                                             L::load(d->k1), L::load(d->k2), L::load(d->p1), L::load(d->p2), bx, by,
                                             bz, ww, J);
        else
            perspective::projectionJacobianLanes(L::load(d->fx), L::load(d->fy), L::load(d->k1), L::load(d->k2),
                                                 L::load(d->k3), L::load(d->p1), L::load(d->p2), bx, by, bz, J);
        j0x = J[0], j0y = J[1], j0z = J[2], j1x = J[3], j1y = J[4], j1z = J[5];
    }
    // The Gram matrix Jc Jc^T (its determinant is the division's other factor).
    const L ga = j0x * j0x + j0y * j0y + j0z * j0z, gb = j0x * j1x + j0y * j1y + j0z * j1z,
            gc = j1x * j1x + j1y * j1y + j1z * j1z;
    const L det = ga * gc - gb * gb;
    const L dx = x[0] - L::load(d->cx), dy = x[1] - L::load(d->cy), dz = x[2] - L::load(d->cz);
    const L r2 = dx * dx + dy * dy + dz * dz;
    // The padded lanes (copies of lane 0) pass or fail with it: the tests may read them all.
    const bool ok = lanesUsable(det, r2);
    // CovarianceSum::add(): t = 1 / (|d| |w|), 1 / r^2 = t^2 |w|^2, H_i's scale hs = t / r^2,
    // q = w - 1.5 (d.w) d / r^2; one square root and one division per lane (inv = t / det).
    // A padded lane's inv is zeroed (its t, hs and factor then are: it adds zeros).
    L inv = ((r2 * ww).sqrt() * det).inverse();
    if (count < kLanes) inv *= laneMask<L>(count);
    const L t = inv * det;
    const L invR2 = t * t * ww;
    const L hs = invR2 * t;
    const L dw = dx * wx + dy * wy + dz * wz;
    const L s = 1.5 * dw * invR2;
    {
        const L qx = wx - s * dx, qy = wy - s * dy, qz = wz - s * dz;
        const L terms[6] = {hs * (dw + 2.0 * dx * qx), hs * (dx * qy + qx * dy), hs * (dx * qz + qx * dz),
                            hs * (dw + 2.0 * dy * qy), hs * (dy * qz + qy * dz), hs * (dw + 2.0 * dz * qz)};
        for (int e = 0; e < 6; ++e) {
            L h = L::load(d->H[e]);
            h += terms[e];
            h.store(d->H[e]);
        }
    }
    // addLiftedJacobian()'s factor: (h0 h1) = Jc^T (Jc Jc^T)^-1 t / det scaled, rotated to the
    // world (R^T h), then p = P g.
    const L ma = inv * ga, mb = inv * gb, mc = inv * gc;
    L p0x, p0y, p0z, p1x, p1y, p1z;
    {
        const L h0x = mc * j0x - mb * j1x, h0y = mc * j0y - mb * j1y, h0z = mc * j0z - mb * j1z;
        const L g0x = r00 * h0x + r10 * h0y + r20 * h0z, g0y = r01 * h0x + r11 * h0y + r21 * h0z,
                g0z = r02 * h0x + r12 * h0y + r22 * h0z;
        const L e0 = invR2 * (dx * g0x + dy * g0y + dz * g0z);
        p0x = g0x - e0 * dx, p0y = g0y - e0 * dy, p0z = g0z - e0 * dz;
    }
    {
        const L h1x = ma * j1x - mb * j0x, h1y = ma * j1y - mb * j0y, h1z = ma * j1z - mb * j0z;
        const L g1x = r00 * h1x + r10 * h1y + r20 * h1z, g1y = r01 * h1x + r11 * h1y + r21 * h1z,
                g1z = r02 * h1x + r12 * h1y + r22 * h1z;
        const L e1 = invR2 * (dx * g1x + dy * g1y + dz * g1z);
        p1x = g1x - e1 * dx, p1y = g1y - e1 * dy, p1z = g1z - e1 * dz;
    }
    const L terms[6] = {p0x * p0x + p1x * p1x, p0x * p0y + p1x * p1y, p0x * p0z + p1x * p1z,
                        p0y * p0y + p1y * p1y, p0y * p0z + p1y * p1z, p0z * p0z + p1z * p1z};
    for (int e = 0; e < 6; ++e) {
        L m = L::load(d->M[e]);
        m += terms[e];
        m.store(d->M[e]);
    }
    return ok;
}

using Kernel = bool (*)(LanesData*, int, const double*, LanesJacobians);

bool addLanesSse2(LanesData* d, int count, const double* x, LanesJacobians jacobians) {
    return lanesKernel<EigenLane>(d, count, x, jacobians);
}

#if defined(FISHEYETRI_LANES_AVX)
__attribute__((target("avx"))) bool addLanesAvx(LanesData* d, int count, const double* x, LanesJacobians jacobians) {
    return lanesKernel<Lane4>(d, count, x, jacobians);
}
#endif

bool cpuHasAvx() {
#if defined(FISHEYETRI_LANES_AVX)
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx");  // the CPU's flag and the OS's saving of the YMM state
#else
    return false;
#endif
}

Kernel kernelOf(LanesKernel kernel) {
#if defined(FISHEYETRI_LANES_AVX)
    if (kernel == kLanesAvx) return cpuHasAvx() ? addLanesAvx : nullptr;
#else
    if (kernel == kLanesAvx) return nullptr;
#endif
    return addLanesSse2;
}

std::atomic<Kernel>& activeKernel() {
    static std::atomic<Kernel> active{kernelOf(cpuHasAvx() ? kLanesAvx : kLanesSse2)};
    return active;
}

}  // namespace

bool addLanes(LanesData* d, int count, const double* x, LanesJacobians jacobians) {
    return activeKernel().load(std::memory_order_relaxed)(d, count, x, jacobians);
}

LanesKernel lanesKernel() {
    return activeKernel().load(std::memory_order_relaxed) == addLanesSse2 ? kLanesSse2 : kLanesAvx;
}

bool setLanesKernel(LanesKernel kernel) {
    const Kernel k = kernelOf(kernel);
    if (!k) return false;
    activeKernel().store(k, std::memory_order_relaxed);
    return true;
}

bool addLanesWith(LanesKernel kernel, LanesData* d, int count, const double* x, LanesJacobians jacobians, bool* ok) {
    const Kernel k = kernelOf(kernel);
    if (!k) return false;
    *ok = k(d, count, x, jacobians);
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
