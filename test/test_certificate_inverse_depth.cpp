// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The inverse-depth certificate (certificate_inverse_depth.hpp) on forward motion: it proves the
// points of an exactly straight camera path, where no Lagrangian multipliers can, and none of its
// certificates or bounds is contradicted by the independent reference (independent_reference.hpp).
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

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
