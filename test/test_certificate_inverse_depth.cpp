// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The inverse-depth certificate (certificate_inverse_depth.hpp) on forward motion: it proves the
// points of an exactly straight camera path, where no Lagrangian multipliers can, and none of its
// certificates or bounds is contradicted by the independent reference (independent_reference.hpp).
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include <gtest/gtest.h>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate.hpp"
#include "certificate_inverse_depth.hpp"
#include "certificate_weighted.hpp"
#include "forward_tracks.hpp"
#include "independent_reference.hpp"
#include "rays.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

struct Case {
    forward_tracks::Track track;
    detail::PointProblem unit;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();  // METHOD_AUTO's local optimum (normalized frame)
    double f = 0.0;
    bool lagrangian = false;  // certificate 1 with either multipliers
    detail::CertificateBound inverseDepth;
    detail::InverseDepthStats stats;
};

// Forward-motion tracks (bench/forward_tracks.hpp), both lenses, with the given lateral wobble.
std::vector<Case> forwardCases(int count, double jitter, uint64_t seed) {
    forward_tracks::Settings s;
    s.jitter = jitter;
    std::vector<Case> out;
    for (int k = 0; k < count; ++k) {
        Case c;
        c.track = forward_tracks::makeTrack(s, k % 2, seed, k);
        detail::Rays rays;
        rays.centers = c.track.centers;
        rays.bearings = c.track.bearings;
        if (!detail::makeProblem(rays, 1e-6, 1e6, &c.unit)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(c.unit, 1e-12);
        detail::AutoOptions o;
        o.useSdp = o.useConvexity = o.useInverseDepth = false;
        const detail::Estimate e = detail::solveAuto(c.unit, x0.point, o, nullptr);
        if (!e.feasible) continue;
        c.x = e.point;
        c.f = e.residual;
        const detail::CertificateOptions co;
        c.lagrangian = detail::lagrangianBoundAt(c.unit.rays, c.x, co).certified ||
                       detail::weightedLagrangianBoundAt(c.unit.rays, c.x, co).certified;
        c.inverseDepth = detail::inverseDepthBoundAt(c.unit.rays, c.x, co, &c.stats);
        out.push_back(c);
    }
    return out;
}

}  // namespace

TEST(InverseDepthCertificate, ProvesForwardMotionOnAnExactlyStraightPathWhereNoMultipliersDo) {
    const std::vector<Case> cases = forwardCases(60, 0.0, 9);
    int lagrangian = 0, inverseDepth = 0;
    for (const Case& c : cases) {
        lagrangian += c.lagrangian;
        inverseDepth += c.inverseDepth.certified;
        // Certified means a bound within the tolerance of f.
        if (c.inverseDepth.certified) EXPECT_GE(c.inverseDepth.residualLowerBound, c.f * (1.0 - 2e-9) - 1e-15);
    }
    std::printf("[ inverse depth ] %zu tracks on a straight path: certificate 1 (either multipliers) proves %d, "
                "the inverse-depth certificate %d\n",
                cases.size(), lagrangian, inverseDepth);
    ASSERT_GE(cases.size(), 50u);
    // Measured 2026-12-24: none by certificate 1, 59 of 60 by this one.
    EXPECT_LE(lagrangian, static_cast<int>(cases.size()) / 3) << "the regime no longer defeats certificate 1";
    EXPECT_GE(inverseDepth, static_cast<int>(cases.size()) * 9 / 10);
}

TEST(InverseDepthCertificate, MethodAutoReportsItAsAConvexityRegion) {
    const std::vector<Case> cases = forwardCases(12, 0.0, 10);
    int proved = 0;
    for (const Case& c : cases) {
        if (c.lagrangian || !c.inverseDepth.certified) continue;
        detail::AutoOptions o;
        o.useSdp = false;
        detail::AutoStats st;
        const detail::Estimate e = detail::solveAuto(c.unit, detail::solveAlgebraic(c.unit, 1e-12).point, o, nullptr, &st);
        EXPECT_TRUE(e.exact);
        EXPECT_EQ(st.certifiedBy, detail::CERTIFIED_CONVEXITY);
        EXPECT_TRUE(st.inverseDepth);
        ++proved;
    }
    EXPECT_GE(proved, 6);
}

TEST(InverseDepthCertificate, NoCertifiedPointOrBoundIsBeatenByTheIndependentReference) {
    std::vector<Case> cases = forwardCases(16, 0.0, 11);
    const std::vector<Case> wobbly = forwardCases(16, 0.002, 12);
    cases.insert(cases.end(), wobbly.begin(), wobbly.end());
    int checked = 0, displaced = 0;
    for (size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        if (!std::isfinite(c.inverseDepth.residualLowerBound)) continue;
        ++checked;
        const fisheyetri_test::ReferenceCriterion crit(c.track.centers, c.track.bearings);
        const fisheyetri_test::ReferenceMinimum ref = fisheyetri_test::referenceMinimum(crit);
        const double best = std::min(ref.value, crit.value(c.x * c.unit.normalization.scale + c.unit.normalization.origin));
        if (c.inverseDepth.certified)
            EXPECT_GE(ref.value, c.f * (1.0 - 2e-9) - 1e-15) << "track " << k << ": certified f = " << c.f << ", reference " << ref.value;
        EXPECT_LE(c.inverseDepth.residualLowerBound, best * (1.0 + 1e-12) + 1e-18) << "track " << k;
        // The inequality holds at whatever point it is expanded: moved 1% in depth or 1e-3
        // sideways (not stationary), the point is not certified and its bound stays below.
        const Eigen::Vector3d side = c.x.cross(Eigen::Vector3d(0.3, 0.5, 0.8)).normalized() * 1e-3 * c.x.norm();
        for (const Eigen::Vector3d& y : {Eigen::Vector3d(1.01 * c.x), Eigen::Vector3d(c.x + side)}) {
            const detail::CertificateBound b = detail::inverseDepthBoundAt(c.unit.rays, y, detail::CertificateOptions());
            if (!std::isfinite(b.residualLowerBound)) continue;
            ++displaced;
            EXPECT_FALSE(b.certified) << "track " << k << ": a displaced point was certified";
            EXPECT_LE(b.residualLowerBound, best * (1.0 + 1e-12) + 1e-18) << "track " << k << ": bound at a displaced point above the optimum";
        }
    }
    std::printf("[ inverse depth ] %d bounds checked against the independent reference, %d at displaced points\n", checked, displaced);
    EXPECT_GE(checked, 24);
    EXPECT_GE(displaced, checked / 2);
}

// Step (3) against an independent evaluation in long double (certificate_inverse_depth.hpp,
// (3a)-(3f)): on every recorded ellipsoid step of forward tracks (10 to 40 views, both lenses,
// straight and wobbly paths), the data in M's frame (within e |.| of Q's, inside the enclosures):
//  - (3a)-(3b) omega_i |v_i(z)|^2 <= 1 at the box's 8 corners and at 24 random points of it;
//  - (3c) the coefficients sum_i omega_i c_i (c_i from the vectors A0, A1, A2, b_i as general dot
//    products, not the library's written-out entries) lie in the recorded midpoint +- radius, and
//    z^T H z / 2 + h.z + cc / 2 = (1/2) sum_i omega_i |w_i x v_i(z)|^2 at a random z;
//  - (3d)-(3f) lambda <= lambda_min(K H K^T) and the next box contains the step's box intersected
//    with the slabs of the long-double ellipsoid {Q <= n T}.
TEST(InverseDepthCertificate, ShrinkingStepsHoldAgainstALongDoubleEvaluation) {
    using L = long double;
    using V3 = Eigen::Matrix<L, 3, 1>;
    using M3 = Eigen::Matrix<L, 3, 3>;
    std::vector<Case> cases = forwardCases(12, 0.0, 21);
    const std::vector<Case> wobbly = forwardCases(12, 0.002, 22);
    cases.insert(cases.end(), wobbly.begin(), wobbly.end());
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int steps = 0, points = 0;
    double worstWeight = 0.0, worstCoef = 0.0;  // max omega |v|^2; max |C - mid| / radius
    for (size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        detail::InverseDepthProof proof;
        const detail::CertificateBound b = detail::inverseDepthBoundAt(c.unit.rays, c.x, detail::CertificateOptions(), nullptr, &proof);
        if (!std::isfinite(b.residualLowerBound)) continue;
        const int n = c.unit.rays.size();
        const M3 M = proof.M.cast<L>();
        std::vector<V3> d(n), w(n);
        for (int i = 0; i < n; ++i) {
            d[i] = M.transpose() * (c.unit.rays.centers[i].cast<L>() - c.unit.rays.centers[proof.reference].cast<L>());
            w[i] = M.transpose() * c.unit.rays.bearings[i].cast<L>();
        }
        const auto v = [&](int i, const V3& z) { return V3(z(0) - z(2) * d[i](0), z(1) - z(2) * d[i](1), 1 - z(2) * d[i](2)); };
        const L nT = static_cast<L>(n) * static_cast<L>(proof.threshold);
        for (size_t j = 0; j < proof.steps.size(); ++j) {
            const detail::InverseDepthProof::Step& s = proof.steps[j];
            ASSERT_EQ(s.omega.size(), static_cast<size_t>(n));
            ++steps;
            std::vector<V3> zs;
            for (int corner = 0; corner < 8; ++corner)
                zs.push_back(V3((corner & 1) ? s.hi[0] : s.lo[0], (corner & 2) ? s.hi[1] : s.lo[1], (corner & 4) ? s.hi[2] : s.lo[2]));
            for (int r = 0; r < 24; ++r) {
                V3 z;
                for (int t = 0; t < 3; ++t) z(t) = s.lo[t] + (s.hi[t] - s.lo[t]) * static_cast<L>(unit(rng));
                zs.push_back(z);
            }
            for (int i = 0; i < n; ++i) {
                ASSERT_GT(s.omega[i], 0.0);
                for (const V3& z : zs) {
                    const L q = static_cast<L>(s.omega[i]) * v(i, z).squaredNorm();
                    worstWeight = std::max(worstWeight, static_cast<double>(q));
                    ++points;
                    EXPECT_LE(q, 1.0L) << "track " << k << ", step " << j << ", ray " << i << ": omega_i > 1 / |v_i(z)|^2 in the box";
                }
            }
            // (3c) the ten coefficients.
            L C[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
            for (int i = 0; i < n; ++i) {
                const V3 A0 = w[i].cross(V3(1, 0, 0)), A1 = w[i].cross(V3(0, 1, 0)), bi = w[i].cross(V3(0, 0, 1));
                const V3 A2 = -w[i].cross(d[i]);
                const V3* A[3] = {&A0, &A1, &A2};
                const L om = static_cast<L>(s.omega[i]);
                const int sym[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
                for (int p = 0; p < 3; ++p) {
                    for (int q = p; q < 3; ++q) C[sym[p][q]] += om * A[p]->dot(*A[q]);
                    C[6 + p] += om * A[p]->dot(bi);
                }
                C[9] += om * bi.dot(bi);
            }
            for (int e = 0; e < 10; ++e) {
                const L gap = std::abs(C[e] - static_cast<L>(s.coefMid[e]));
                worstCoef = std::max(worstCoef, static_cast<double>(gap / static_cast<L>(s.coefRadius[e])));
                EXPECT_LE(gap, static_cast<L>(s.coefRadius[e])) << "track " << k << ", step " << j << ", coefficient " << e;
            }
            M3 H;
            V3 h;
            const int sym[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
            for (int p = 0; p < 3; ++p) {
                h(p) = C[6 + p];
                for (int q = 0; q < 3; ++q) H(p, q) = C[sym[p][q]];
            }
            const V3 zr = zs.back();
            L direct = 0;
            for (int i = 0; i < n; ++i) direct += static_cast<L>(s.omega[i]) * w[i].cross(v(i, zr)).squaredNorm() / 2;
            const L quadratic = zr.dot(H * zr) / 2 + h.dot(zr) + C[9] / 2;
            EXPECT_NEAR(static_cast<double>(quadratic), static_cast<double>(direct), 1e-13 * static_cast<double>(direct) + 1e-18)
                << "track " << k << ", step " << j << ": Q's coefficients are not sum_i omega_i |w_i x v_i|^2 / 2";
            // (3d)-(3f) the ellipsoid in long double.
            const M3 K = s.K.cast<L>();
            const V3 zc = s.zc.cast<L>();
            Eigen::SelfAdjointEigenSolver<M3> eig(K * H * K.transpose());
            EXPECT_LE(static_cast<L>(s.lambda), eig.eigenvalues()(0)) << "track " << k << ", step " << j;
            const L G = (K * (H * zc + h)).norm();
            const L Qc = zc.dot(H * zc) / 2 + h.dot(zc) + C[9] / 2;
            const L lam = static_cast<L>(s.lambda);
            const L R = (G + std::sqrt(G * G + 2 * lam * (nT - Qc))) / lam;
            const double* nlo = j + 1 < proof.steps.size() ? proof.steps[j + 1].lo : proof.lo;
            const double* nhi = j + 1 < proof.steps.size() ? proof.steps[j + 1].hi : proof.hi;
            for (int t = 0; t < 3; ++t) {
                const L half = R * K.col(t).norm();
                EXPECT_LE(static_cast<L>(nlo[t]), std::max(static_cast<L>(s.lo[t]), zc(t) - half)) << "track " << k << ", step " << j << ", side " << t;
                EXPECT_GE(static_cast<L>(nhi[t]), std::min(static_cast<L>(s.hi[t]), zc(t) + half)) << "track " << k << ", step " << j << ", side " << t;
            }
        }
    }
    std::printf("[ inverse depth ] step (3) in long double: %d ellipsoid steps, %d weight checks (largest omega |v|^2 = "
                "1 - %.3g), coefficients within %.3g of their radii\n", steps, points, 1.0 - worstWeight, worstCoef);
    EXPECT_GE(steps, 150);
}

// Step (1)'s data in the frame against an independent evaluation in long double
// (certificate_inverse_depth.hpp, "Coordinates"): Q, the orthogonal polar factor of the proof's M,
// from a long-double SVD (Q = U V^T), and Q^T (c_i - c0), Q^T w_i from the rays as given must lie
// in the recorded midpoint +- radius, entry by entry, on forward tracks and on the same tracks
// moved far from the origin (large |c_i|, so that the rounded differences c_i - c0 matter).
TEST(InverseDepthCertificate, FrameDataEnclosuresHoldAgainstALongDoublePolarFactor) {
    using L = long double;
    using V3 = Eigen::Matrix<L, 3, 1>;
    using M3 = Eigen::Matrix<L, 3, 3>;
    const std::vector<Case> cases = forwardCases(12, 0.002, 23);
    int checked = 0;
    double worst = 0.0;  // max |Q^T x - mid| / radius
    for (size_t k = 0; k < cases.size(); ++k) {
        for (const double shift : {0.0, 1e4}) {
            detail::Rays rays = cases[k].unit.rays;
            for (Eigen::Vector3d& c : rays.centers) c += Eigen::Vector3d(shift, -0.7 * shift, 0.3 * shift);
            const Eigen::Vector3d x = cases[k].x + Eigen::Vector3d(shift, -0.7 * shift, 0.3 * shift);
            detail::InverseDepthProof proof;
            detail::inverseDepthBoundAt(rays, x, detail::CertificateOptions(), nullptr, &proof);
            if (proof.dMid.empty()) continue;
            const int n = rays.size();
            ASSERT_EQ(proof.dMid.size(), static_cast<size_t>(n));
            Eigen::JacobiSVD<M3> svd(proof.M.cast<L>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
            const M3 Q = svd.matrixU() * svd.matrixV().transpose();
            const V3 c0 = rays.centers[proof.reference].cast<L>();
            for (int i = 0; i < n; ++i) {
                const V3 d = Q.transpose() * (rays.centers[i].cast<L>() - c0), w = Q.transpose() * rays.bearings[i].cast<L>();
                for (int t = 0; t < 3; ++t) {
                    const L gd = std::abs(d(t) - static_cast<L>(proof.dMid[i](t))), gw = std::abs(w(t) - static_cast<L>(proof.wMid[i](t)));
                    EXPECT_LE(gd, static_cast<L>(proof.dRad[i](t))) << "track " << k << ", shift " << shift << ", d_" << i << "," << t;
                    EXPECT_LE(gw, static_cast<L>(proof.wRad[i](t))) << "track " << k << ", shift " << shift << ", w_" << i << "," << t;
                    worst = std::max({worst, static_cast<double>(gd / static_cast<L>(proof.dRad[i](t))),
                                      static_cast<double>(gw / static_cast<L>(proof.wRad[i](t)))});
                }
            }
            ++checked;
        }
    }
    std::printf("[ inverse depth ] frame data of %d proofs in long double: within %.3g of their radii\n", checked, worst);
    EXPECT_GE(checked, 16);
}
