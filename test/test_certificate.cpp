// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_AUTO: the local solver, certificates 1 (Lagrangian) and 2 (convexity region), the pipeline.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate.hpp"
#include "gauss_newton.hpp"
#include "local_refine.hpp"
#include "opencv2/fisheyetri.hpp"
#include "lift_pixels.hpp"
#include "rays.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

detail::Rays raysOf(const ft::SyntheticInstance& inst) {
    detail::Rays rays;
    detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
    return rays;
}

// A unit vector uniform on the sphere.
Eigen::Vector3d randomUnit(std::mt19937_64& rng) {
    std::normal_distribution<double> N(0.0, 1.0);
    for (;;) {
        const Eigen::Vector3d v(N(rng), N(rng), N(rng));
        if (v.norm() > 1e-6) return v.normalized();
    }
}

// v rotated about a random axis orthogonal to it by `angle`.
Eigen::Vector3d tilt(const Eigen::Vector3d& v, double angle, std::mt19937_64& rng) {
    const Eigen::Vector3d axis = v.cross(randomUnit(rng)).normalized();
    return (std::cos(angle) * v + std::sin(angle) * axis.cross(v)).normalized();
}

/** Stress instances on raw rays. kind 0: narrow baseline (centres in a ball of radius 10^-U(1,3)
 * about the origin, point at distance U(1, 20)), angular noise up to 0.3 rad. kind 1: wide
 * baseline with angular noise up to 0.3 rad. kind 2: several local minima: the cameras split in
 * two groups looking at two different points, plus noise. */
detail::Rays stressRays(int kind, int n, uint64_t seed) {
    std::mt19937_64 rng(seed * 7919 + static_cast<uint64_t>(kind) * 104729 + n);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    detail::Rays rays;
    const double baseline = kind == 0 ? std::pow(10.0, -1.0 - 2.0 * U(rng)) : 1.0;
    const Eigen::Vector3d X = randomUnit(rng) * (kind == 0 ? 1.0 + 19.0 * U(rng) : 0.5 + 2.0 * U(rng));
    const Eigen::Vector3d X2 = X + randomUnit(rng) * (0.3 + U(rng));
    const double noise = 0.3 * U(rng);
    for (int i = 0; i < n; ++i) {
        Eigen::Vector3d c;
        do c = Eigen::Vector3d(2 * U(rng) - 1, 2 * U(rng) - 1, 2 * U(rng) - 1);
        while (c.norm() > 1.0);
        c *= baseline;
        const Eigen::Vector3d target = (kind == 2 && i % 2 == 1) ? X2 : X;
        const Eigen::Vector3d w = tilt((target - c).normalized(), noise * U(rng), rng);
        rays.centers.push_back(c);
        rays.bearings.push_back(w);
    }
    return rays;
}

// The multi-start reference (normalized frame).
double multiStart(const detail::PointProblem& unit, int starts, uint32_t seed, Eigen::Vector3d* point = nullptr) {
    return detail::multiStartLocal(unit, starts, seed, detail::LocalOptions(), point);
}

// The problem of world-frame rays with the default eps and rho, and its algebraic estimate.
bool prepare(const detail::Rays& rays, detail::PointProblem* unit, Eigen::Vector3d* x0) {
    if (!detail::makeProblem(rays, 1e-6, 1e6, unit)) return false;
    detail::AlgebraicStats alg;
    *x0 = detail::solveAlgebraic(*unit, 1e-12, &alg).point;
    return !alg.degenerate;
}

bool falselyCertified(double f, double fBest) { return f > fBest * (1.0 + 1e-9) + 1e-15; }

struct Tally {
    int total = 0, certified = 0, falseCert = 0, boundViolations = 0, byStep[4] = {0, 0, 0, 0};
    int localNotGlobal = 0;  // the local solver's optimum is beaten by the multi-start (must not certify)
    double seconds = 0.0;    // in solveAuto
};

// Runs AUTO's core on one instance and checks it against a multi-start.
void check(const detail::Rays& rays, int starts, uint32_t seed, detail::SdpTriangulator* sdp, Tally* t,
           const char* what) {
    detail::PointProblem unit;
    Eigen::Vector3d x0;
    if (!prepare(rays, &unit, &x0)) return;
    detail::AutoOptions o;
    detail::AutoStats st;
    const auto t0 = std::chrono::steady_clock::now();
    const detail::Estimate a = detail::solveAuto(unit, x0, o, sdp, &st);
    t->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (st.onBoundary || !st.local.feasible) return;  // BEHIND_CAMERA / DEGENERATE: not a certification case
    ++t->total;
    const double fBest = std::min(multiStart(unit, starts, seed), a.residual);
    if (falselyCertified(st.local.residual, fBest)) ++t->localNotGlobal;
    // Certificate 1's bound holds whether or not it certifies.
    const detail::Estimate c1 = detail::lagrangianCertificate(unit, st.local.point, o.certificate);
    if (std::isfinite(c1.residualLowerBound) && c1.residualLowerBound > fBest * (1.0 + 1e-12) + 1e-18) {
        ++t->boundViolations;
        ADD_FAILURE() << what << ": certificate-1 bound " << c1.residualLowerBound << " above f_best " << fBest;
    }
    if (!a.exact) return;
    ++t->certified;
    ++t->byStep[st.certifiedBy];
    if (falselyCertified(a.residual, fBest)) {
        ++t->falseCert;
        ADD_FAILURE() << what << ": false certificate by step " << st.certifiedBy << ": f " << a.residual << " f_best "
                      << fBest;
    }
}

}  // namespace

TEST(GaussNewton, ReachesTheSameOptimumAsRefineLocalOnTheProtocol) {
    int total = 0, same = 0, better = 0, nlopt = 0;
    for (int n = 2; n <= 8; ++n) {
        for (double eta : {0.5, 2.0}) {
            ft::SyntheticSettings s;
            s.numCameras = n;
            s.imageNoise = eta;
            s.calibrationError = 1.0;
            for (uint64_t k = 0; k < 100; ++k) {
                detail::PointProblem unit;
                Eigen::Vector3d x0;
                if (!prepare(raysOf(ft::makeSyntheticInstance(s, k)), &unit, &x0)) continue;
                detail::GaussNewtonStats gnStats;
                const detail::Estimate gn = detail::solveGaussNewton(unit, x0, detail::GaussNewtonOptions(), &gnStats);
                const detail::Estimate ref = detail::refineLocal(unit, x0, detail::LocalOptions());
                ++total;
                nlopt += gnStats.usedNlopt;
                ASSERT_TRUE(gn.feasible);
                const double scale = 1.0 + ref.point.norm();
                if ((gn.point - ref.point).norm() <= 1e-9 * scale &&
                    std::abs(gn.residual - ref.residual) <= 1e-9 * ref.residual + 1e-18)
                    ++same;
                else if (gn.residual < ref.residual)
                    ++better;  // another (better) local optimum from the same start
                else
                    ADD_FAILURE() << "n " << n << " eta " << eta << " k " << k << ": GN f " << gn.residual << " NLopt f "
                                  << ref.residual << " |dx| " << (gn.point - ref.point).norm() / scale;
            }
        }
    }
    EXPECT_GE(same, 0.99 * total) << "better " << better;
    std::printf("[gauss-newton] %d instances: %d same optimum as refineLocal (1e-9), %d better, NLopt fallback %d\n",
                total, same, better, nlopt);
}

TEST(GaussNewton, StartBehindACameraFallsBackAndStaysFeasible) {
    ft::SyntheticSettings s;
    s.numCameras = 3;
    s.imageNoise = 1.0;
    detail::PointProblem unit;
    Eigen::Vector3d x0;
    ASSERT_TRUE(prepare(raysOf(ft::makeSyntheticInstance(s, 3)), &unit, &x0));
    const Eigen::Vector3d behind = unit.rays.centers[0] - 2.0 * unit.rays.bearings[0];
    detail::GaussNewtonStats gnStats;
    const detail::Estimate gn = detail::solveGaussNewton(unit, behind, detail::GaussNewtonOptions(), &gnStats);
    EXPECT_TRUE(gnStats.usedNlopt);  // contract check: an infeasible start takes the fallback
    // Checks that can fail, recomputed from the rays: every cheirality constraint and the
    // distance bounds hold at the returned point, its residual is f there, and it is the
    // optimum that refineLocal reaches from the algebraic start.
    ASSERT_TRUE(gn.point.allFinite());
    double f = 0.0;
    for (int i = 0; i < unit.size(); ++i) {
        const Eigen::Vector3d d = gn.point - unit.rays.centers[i];
        EXPECT_GT(unit.rays.bearings[i].dot(d), 0.0) << "view " << i;
        EXPECT_GE(d.norm(), unit.minDistance) << "view " << i;
        f += 1.0 - unit.rays.bearings[i].dot(d.normalized());
    }
    EXPECT_LE(gn.point.norm(), unit.maxDistance);
    EXPECT_NEAR(gn.residual, f / unit.size(), 1e-15);
    const detail::Estimate local = detail::refineLocal(unit, x0, detail::LocalOptions());
    EXPECT_NEAR(gn.residual, local.residual, 1e-9 * local.residual);
    EXPECT_LE((gn.point - local.point).norm(), 1e-6 * (1.0 + local.point.norm()));
}

TEST(Certificate, NoiseFreeInstanceIsCertifiedWithZeroGap) {
    for (int n = 2; n <= 8; ++n) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        for (uint64_t k = 0; k < 20; ++k) {
            const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
            ft::TriangulationParams p;
            p.method = ft::METHOD_AUTO;
            const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints, p);
            ASSERT_EQ(ft::STATUS_OK, r.status) << "n " << n << " k " << k;
            EXPECT_TRUE(r.exact);
            EXPECT_EQ(1, r.certifiedBy) << "n " << n << " k " << k;
            EXPECT_LE(std::abs(r.gap), 1e-14);
            EXPECT_NEAR(r.bound, 1.0 - r.residualLowerBound, 1e-16);
            EXPECT_LT(cv::norm(r.point - inst.point), 1e-7 * 100.0);
        }
    }
}

// The multipliers (K0 for n >= 3, the explicit l_12 for n = 2) solve the stationarity equations of
// the Lagrangian at a stationary point: the KKT residual is at round-off, for every n.
TEST(Certificate, MultipliersSolveTheStationarityEquations) {
    for (int n = 2; n <= 12; ++n) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        s.imageNoise = 2.0;
        s.calibrationError = 1.0;
        for (uint64_t k = 0; k < 20; ++k) {
            detail::PointProblem unit;
            Eigen::Vector3d x0;
            if (!prepare(raysOf(ft::makeSyntheticInstance(s, k)), &unit, &x0)) continue;
            const detail::Estimate gn = detail::solveGaussNewton(unit, x0, detail::GaussNewtonOptions());
            detail::CertificateStats cs;
            const detail::Estimate c = detail::lagrangianCertificate(unit, gn.point, detail::CertificateOptions(), &cs);
            EXPECT_LT(cs.kktResidual, 1e-12) << "n " << n << " k " << k;
            EXPECT_GT(cs.lambdaLowerBound, 0.1) << "n " << n << " k " << k;
            EXPECT_TRUE(c.exact) << "n " << n << " k " << k;
            EXPECT_LE(c.residualLowerBound, gn.residual);
            EXPECT_GE(c.residualLowerBound, gn.residual * (1 - 1e-9) - 1e-15);
        }
    }
}

TEST(Certificate, NonStationaryPointsAreNotCertified) {
    int tried = 0;
    for (int n = 2; n <= 8; ++n) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        s.imageNoise = 1.0;
        for (uint64_t k = 0; k < 30; ++k) {
            detail::PointProblem unit;
            Eigen::Vector3d x0;
            if (!prepare(raysOf(ft::makeSyntheticInstance(s, k)), &unit, &x0)) continue;
            const detail::Estimate gn = detail::solveGaussNewton(unit, x0, detail::GaussNewtonOptions());
            const detail::CertificateOptions o;
            if (!detail::lagrangianCertificate(unit, gn.point, o).exact) continue;
            std::mt19937_64 rng(k);
            for (double h : {1e-3, 1e-5, 1e-6, 1e-7}) {
                const Eigen::Vector3d x = gn.point + h * (1.0 + gn.point.norm()) * randomUnit(rng);
                const double fx = detail::residual(unit.rays, x);
                const detail::Estimate c1 = detail::lagrangianCertificate(unit, x, o);
                // The bound stays a bound at any point: below the optimum.
                if (std::isfinite(c1.residualLowerBound)) EXPECT_LE(c1.residualLowerBound, gn.residual * (1 + 1e-12));
                // A point within the tolerance of the optimum may be certified (truthfully); a
                // suboptimal one must not be.
                if (!falselyCertified(fx, gn.residual)) continue;
                ++tried;
                EXPECT_FALSE(c1.exact) << "n " << n << " k " << k << " h " << h;
                EXPECT_FALSE(detail::convexityCertificate(unit, x, o).exact) << "n " << n << " k " << k << " h " << h;
            }
        }
    }
    EXPECT_GT(tried, 300);
}

// The protocol, n = 2..8 x eta_IN {0.5, 1, 2} px x eta_CE {0, 0.5, 1} %: no false certificate
// against a 6-start NLopt multi-start, certificate 1's bound below every feasible point found, and
// the AUTO rate per cell.
TEST(Certificate, ProtocolHasNoFalseCertificateAndAutoCertifiesEveryCell) {
    detail::SdpTriangulator sdp;
    Tally all;
    double worstRate = 1.0;
    int count = 160;
    for (int n = 2; n <= 8; ++n) {
        for (double eta : {0.5, 1.0, 2.0}) {
            for (double ce : {0.0, 0.5, 1.0}) {
                ft::SyntheticSettings s;
                s.numCameras = n;
                s.imageNoise = eta;
                s.calibrationError = ce;
                s.seed = 4242;
                Tally cell;
                for (int k = 0; k < count; ++k) {
                    char what[96];
                    std::snprintf(what, sizeof what, "n %d eta %g ce %g k %d", n, eta, ce, k);
                    check(raysOf(ft::makeSyntheticInstance(s, k)), 6, k, &sdp, &cell, what);
                }
                const double rate = cell.total ? double(cell.certified) / cell.total : 1.0;
                worstRate = std::min(worstRate, rate);
                EXPECT_GE(rate, 0.995) << "n " << n << " eta " << eta << " ce " << ce << ": " << cell.certified << "/"
                                       << cell.total;
                all.total += cell.total;
                all.certified += cell.certified;
                all.falseCert += cell.falseCert;
                all.boundViolations += cell.boundViolations;
                all.localNotGlobal += cell.localNotGlobal;
                all.seconds += cell.seconds;
                for (int b = 0; b < 4; ++b) all.byStep[b] += cell.byStep[b];
            }
        }
    }
    std::printf("[protocol] %d instances, certified %d (Lagrangian %d, convexity %d, SDP %d), worst cell %.4f, "
                "false %d, bound violations %d, local optimum not global %d, AUTO time %.2f s\n",
                all.total, all.certified, all.byStep[1], all.byStep[2], all.byStep[3], worstRate, all.falseCert,
                all.boundViolations, all.localNotGlobal, all.seconds);
    EXPECT_GE(all.total, 10000);
    EXPECT_EQ(0, all.falseCert);
    EXPECT_EQ(0, all.boundViolations);
}

// Narrow baselines, angular noise up to 0.3 rad, two-cluster configurations with several local
// minima: a 24-start multi-start; certificates only need to be right, not frequent.
// Expect it to take about 10 s on 2 cores.
TEST(Certificate, StressSetHasNoFalseCertificate) {
    detail::SdpTriangulator sdp;
    Tally all;
    Tally kinds[3];
    for (int kind = 0; kind < 3; ++kind) {
        for (int n = 2; n <= 8; ++n) {
            for (uint64_t k = 0; k < 60; ++k) {
                char what[96];
                std::snprintf(what, sizeof what, "stress kind %d n %d k %d", kind, n, static_cast<int>(k));
                // The dense SDP fallback costs ~0.06-0.4 s per point for n >= 6 on this machine; the
                // stress set runs it for n <= 5 only (certificates 1-2 must be right on their own).
                check(stressRays(kind, n, k), 24, static_cast<uint32_t>(k), n <= 5 ? &sdp : nullptr, &kinds[kind], what);
            }
        }
        all.total += kinds[kind].total;
        all.certified += kinds[kind].certified;
        all.falseCert += kinds[kind].falseCert;
        all.boundViolations += kinds[kind].boundViolations;
        all.localNotGlobal += kinds[kind].localNotGlobal;
        std::printf("[stress kind %d] %d instances, certified %d (Lagrangian %d, convexity %d, SDP %d), local optimum "
                    "not global %d, AUTO time %.2f s\n",
                    kind, kinds[kind].total, kinds[kind].certified, kinds[kind].byStep[1], kinds[kind].byStep[2],
                    kinds[kind].byStep[3], kinds[kind].localNotGlobal, kinds[kind].seconds);
    }
    EXPECT_GE(all.total, 1000);
    EXPECT_GT(all.localNotGlobal, 0);  // the set does exercise non-global local optima
    EXPECT_EQ(0, all.falseCert);
    EXPECT_EQ(0, all.boundViolations);
}

TEST(MethodAuto, PublicApiReportsTheCertifyingStepAndTheBound) {
    ft::SyntheticSettings s;
    s.numCameras = 4;
    s.imageNoise = 1.0;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 11);
    ft::TriangulationParams p;
    p.method = ft::METHOD_AUTO;
    const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints, p);
    ASSERT_EQ(ft::STATUS_OK, r.status);
    EXPECT_EQ(ft::METHOD_AUTO, r.method);
    EXPECT_TRUE(r.exact);
    EXPECT_GE(r.certifiedBy, 1);
    EXPECT_NEAR(r.gap, r.residual - r.residualLowerBound, 1e-18);
    EXPECT_LE(r.gap, 1e-9 * r.residual + 1e-15);
    EXPECT_STREQ("AUTO", ft::methodToString(ft::METHOD_AUTO));
    ft::TriangulationParams local;
    local.method = ft::METHOD_LOCAL;
    const ft::TriangulationResult l = ft::triangulate(inst.cameras, inst.imagePoints, local);
    EXPECT_LT(cv::norm(r.point - l.point), 1e-9 * 100.0);
    EXPECT_EQ(0, l.certifiedBy);
    EXPECT_EQ(ft::METHOD_AUTO, ft::TriangulationParams().method);  // AUTO is the default
}

// Every local optimum a multi-start finds (stress kinds and a noisy protocol), certified or not:
// those that are not global must never be certified by certificate 1 or 2.
TEST(Certificate, LocalOptimaThatAreNotGlobalAreNeverCertified) {
    int nonGlobal = 0, checked = 0, certifiedGlobal = 0;
    auto run = [&](const detail::Rays& rays, uint32_t seed, const char* what) {
        detail::PointProblem unit;
        Eigen::Vector3d x0;
        if (!prepare(rays, &unit, &x0)) return;
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> U(-1.0, 1.0);
        std::vector<Eigen::Vector3d> optima;
        std::vector<double> values;
        double best = std::numeric_limits<double>::infinity();
        for (int s = 0; s < 16; ++s) {
            const int i = s / 2 % unit.size();
            const Eigen::Vector3d start = s % 2 == 0 ? Eigen::Vector3d(unit.rays.centers[i] + std::pow(10.0, 1.5 * U(rng) + 0.5) * unit.rays.bearings[i])
                                                     : Eigen::Vector3d(3.0 * Eigen::Vector3d(U(rng), U(rng), U(rng)));
            const detail::Estimate sol = detail::refineLocal(unit, start, detail::LocalOptions());
            if (!sol.feasible) continue;
            best = std::min(best, sol.residual);
            if (detail::minCosine(unit.rays, sol.point) <= 1e-9 || sol.point.norm() > 1e5) continue;  // boundary
            optima.push_back(sol.point);
            values.push_back(sol.residual);
        }
        const detail::CertificateOptions o;
        for (size_t k = 0; k < optima.size(); ++k) {
            ++checked;
            const bool c1 = detail::lagrangianCertificate(unit, optima[k], o).exact;
            const bool c2 = detail::convexityCertificate(unit, optima[k], o).exact;
            if (falselyCertified(values[k], best)) {
                ++nonGlobal;
                EXPECT_FALSE(c1) << what << " f " << values[k] << " best " << best;
                EXPECT_FALSE(c2) << what << " f " << values[k] << " best " << best;
            } else if (c1 || c2) {
                ++certifiedGlobal;
            }
        }
    };
    for (int kind = 0; kind < 3; ++kind)
        for (int n = 2; n <= 5; ++n)
            for (uint64_t k = 0; k < 40; ++k) {
                char what[64];
                std::snprintf(what, sizeof what, "stress kind %d n %d k %d", kind, n, static_cast<int>(k));
                run(stressRays(kind, n, 1000 + k), static_cast<uint32_t>(k), what);
            }
    for (int n = 2; n <= 4; ++n) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        s.imageNoise = 2.0;
        s.outlier = true;  // one camera with 100 px noise: the classic source of extra local minima
        for (uint64_t k = 0; k < 60; ++k) {
            char what[64];
            std::snprintf(what, sizeof what, "outlier protocol n %d k %d", n, static_cast<int>(k));
            run(raysOf(ft::makeSyntheticInstance(s, k)), static_cast<uint32_t>(k), what);
        }
    }
    std::printf("[local optima] %d interior local optima checked, %d not global (none may be certified), %d global ones "
                "certified\n", checked, nonGlobal, certifiedGlobal);
    EXPECT_GT(nonGlobal, 50);
}

// AUTO's statuses follow METHOD_LOCAL's (BEHIND_CAMERA / DEGENERATE on the boundary or at rho),
// and where LOCAL succeeds AUTO reaches a point at least as good, certified or NOT_CERTIFIED. The
// one documented difference (TriangulationParams::minDistanceRel): an optimum within
// 10 minDistanceRel scale of a camera centre is STATUS_DEGENERATE under AUTO, and OK under LOCAL;
// rays that meet behind camera 0 mostly end there. Guard: every pair compared really is (AUTO,
// LOCAL), as each result reports, and LOCAL never certifies; the test was once vacuous (the LOCAL
// side took the default method, which became AUTO).
TEST(MethodAuto, StatusesAndPointsAgreeWithMethodLocal) {
    int agree = 0, total = 0, localNotOk = 0, autoCertified = 0, comparedPairs = 0, degenerateAtCentre = 0;
    // AUTO's DEGENERATE at a centre where LOCAL says OK: the same point, within 10 eps of a centre.
    const auto degenerateAtACentre = [](const ft::SyntheticInstance& inst, const ft::TriangulationResult& a,
                                        const ft::TriangulationResult& l) {
        cv::Vec3d mean(0, 0, 0);
        for (const ft::Camera& c : inst.cameras) mean += c.center() / static_cast<double>(inst.cameras.size());
        double scale = 0.0, nearest = std::numeric_limits<double>::infinity();
        for (const ft::Camera& c : inst.cameras) {
            scale = std::max(scale, cv::norm(c.center() - mean));
            nearest = std::min(nearest, cv::norm(a.point - c.center()));
        }
        const double eps = ft::TriangulationParams().minDistanceRel * scale;
        return a.status == ft::STATUS_DEGENERATE && !a.exact && nearest <= 10.0 * eps * (1.0 + 1e-6) &&
               cv::norm(a.point - l.point) <= 20.0 * eps;
    };
    const auto isAutoVsLocal = [](const ft::TriangulationResult& a, const ft::TriangulationResult& l) {
        return a.method == ft::METHOD_AUTO && l.method == ft::METHOD_LOCAL && !l.exact && l.certifiedBy == 0;
    };
    for (int n = 2; n <= 6; ++n) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        s.imageNoise = 2.0;
        s.calibrationError = 1.0;
        s.outlier = n >= 3;
        for (uint64_t k = 0; k < 40; ++k) {
            const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
            ft::TriangulationParams pa, pl;
            pa.method = ft::METHOD_AUTO;
            pl.method = ft::METHOD_LOCAL;
            const ft::TriangulationResult a = ft::triangulate(inst.cameras, inst.imagePoints, pa);
            const ft::TriangulationResult l = ft::triangulate(inst.cameras, inst.imagePoints, pl);
            ++total;
            comparedPairs += isAutoVsLocal(a, l);
            autoCertified += a.exact;
            if (l.status != ft::STATUS_OK) {
                ++localNotOk;
                agree += a.status == l.status;
                EXPECT_FALSE(a.exact);
                EXPECT_EQ(0, a.certifiedBy);
                continue;
            }
            EXPECT_TRUE(a.status == ft::STATUS_OK || a.status == ft::STATUS_NOT_CERTIFIED) << ft::statusToString(a.status);
            EXPECT_EQ(a.exact, a.status == ft::STATUS_OK);
            EXPECT_LE(a.residual, l.residual * (1 + 1e-9) + 1e-15) << "n " << n << " k " << k;
            ++agree;
        }
    }
    // Rays that meet behind camera 0: camera 1 images the reflection of the point through c_0.
    ft::SyntheticSettings s2;
    s2.numCameras = 2;
    for (uint64_t k = 0; k < 1500 && localNotOk < 10; ++k) {
        ft::SyntheticInstance inst = ft::makeSyntheticInstance(s2, k);
        const cv::Vec3d c0 = inst.cameras[0].center();
        const cv::Vec3d behind = c0 - 2.0 * (inst.point - c0);
        const ft::Camera& cam = inst.cameras[1];
        cv::Vec2d px;
        if (cam.projectCam(cam.R_cam_from_world * behind + cam.t_cam_from_world, px) != ft::LIFT_OK) continue;
        inst.imagePoints[1] = px;
        ft::TriangulationParams pa, pl;
        pa.method = ft::METHOD_AUTO;
        pl.method = ft::METHOD_LOCAL;
        const ft::TriangulationResult a = ft::triangulate(inst.cameras, inst.imagePoints, pa);
        const ft::TriangulationResult l = ft::triangulate(inst.cameras, inst.imagePoints, pl);
        ++total;
        comparedPairs += isAutoVsLocal(a, l);
        if (l.status == ft::STATUS_OK) {
            if (a.status == ft::STATUS_OK || a.status == ft::STATUS_NOT_CERTIFIED) {
                EXPECT_LE(a.residual, l.residual * (1 + 1e-9) + 1e-15) << "behind k " << k;
                ++agree;
            } else if (degenerateAtACentre(inst, a, l)) {
                ++degenerateAtCentre;
            } else {  // counted against the final margin of 2
                std::printf("[auto vs local] behind k %d: LOCAL OK (f %.3e), AUTO %s (f %.3e)\n", static_cast<int>(k),
                            l.residual, ft::statusToString(a.status), a.residual);
            }
            continue;
        }
        ++localNotOk;
        agree += a.status == l.status;
        EXPECT_EQ(l.status, a.status) << ft::statusToString(l.status) << " vs " << ft::statusToString(a.status);
        EXPECT_FALSE(a.exact);
    }
    EXPECT_GE(localNotOk, 5);
    std::printf("[auto vs local] %d instances (%d AUTO-vs-LOCAL pairs), %d not OK under LOCAL, AUTO certified %d, "
                "DEGENERATE at a centre under AUTO only %d\n",
                total, comparedPairs, localNotOk, autoCertified, degenerateAtCentre);
    EXPECT_EQ(total, comparedPairs) << "a pair did not compare METHOD_AUTO with METHOD_LOCAL";
    EXPECT_GT(autoCertified, 0);  // the two sides differ: only AUTO certifies
    EXPECT_GE(agree, total - degenerateAtCentre - 2);
}

// Beyond 8 views the SDP step is the correlatively sparse relaxation. With certificates 1 and 2
// switched off it alone must prove the protocol points, at the point certificate 1 proves.
TEST(MethodAuto, ManyViewsFallBackToTheSparseSdp) {
    detail::SdpTriangulator sdp;
    int certified = 0;
    for (uint64_t k = 0; k < 4; ++k) {
        ft::SyntheticSettings s;
        s.numCameras = 10;
        s.imageNoise = 1.0;
        s.calibrationError = 0.5;
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        detail::Rays rays;
        detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
        detail::PointProblem unit;
        Eigen::Vector3d x0;
        ASSERT_TRUE(prepare(rays, &unit, &x0));
        const detail::AutoOptions full;
        detail::AutoOptions sdpOnly;
        sdpOnly.useLagrangian = sdpOnly.useWeightedLagrangian = sdpOnly.useConvexity = sdpOnly.useInverseDepth = false;
        sdpOnly.sdpWorkBudget = 0.0;  // the SDP's own budget: the sparse relaxation at n = 10 is ~90 ms
        detail::AutoStats as, bs;
        const detail::Estimate a = detail::solveAuto(unit, x0, full, &sdp, &as);
        const detail::Estimate b = detail::solveAuto(unit, x0, sdpOnly, &sdp, &bs);
        ASSERT_TRUE(a.exact);
        EXPECT_EQ(detail::CERTIFIED_LAGRANGIAN, as.certifiedBy);
        EXPECT_TRUE(bs.sdpRan);
        EXPECT_LE(b.residualLowerBound, a.residual * (1.0 + 1e-9) + 1e-15);
        if (!b.exact) continue;
        ++certified;
        EXPECT_EQ(detail::CERTIFIED_SDP, bs.certifiedBy);
        EXPECT_LE(std::abs(b.residual - a.residual), 1e-9 * a.residual + 1e-15);
    }
    EXPECT_EQ(4, certified);
}

// Where METHOD_SDP and AUTO's certificates both run: their decisions agree, AUTO's bound and the
// SDP's are both below both points, and the certified points coincide.
TEST(MethodAuto, CertificatesAgreeWithTheSdpBound) {
    int both = 0;
    for (int n = 2; n <= 4; ++n) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        s.imageNoise = 1.0;
        s.calibrationError = 0.5;
        for (uint64_t k = 0; k < 25; ++k) {
            const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
            ft::TriangulationParams pa, ps;
            pa.method = ft::METHOD_AUTO;
            ps.method = ft::METHOD_SDP;
            const ft::TriangulationResult a = ft::triangulate(inst.cameras, inst.imagePoints, pa);
            const ft::TriangulationResult d = ft::triangulate(inst.cameras, inst.imagePoints, ps);
            if (std::isfinite(a.residualLowerBound)) EXPECT_LE(a.residualLowerBound, d.residual * (1 + 1e-9) + 1e-15);
            if (std::isfinite(d.residualLowerBound)) EXPECT_LE(d.residualLowerBound, a.residual * (1 + 1e-9) + 1e-15);
            if (!(a.exact && d.exact)) continue;
            ++both;
            EXPECT_LT(cv::norm(a.point - d.point), 1e-6 * 100.0) << "n " << n << " k " << k;
            EXPECT_LE(a.gap, d.gap + 1e-15);  // the Lagrangian bound is the tighter one here
        }
    }
    EXPECT_GE(both, 70);
}

// METHOD_AUTO takes certificate 1's bound alone (lagrangianBoundAt): the same bound, bit for bit,
// and the same decision as lagrangianCertificate (exact = certified && feasible), at local optima
// (certified), at perturbed points (not stationary) and on the stress set's hard cases.
TEST(Certificate, BoundAloneEqualsTheCertificateBitForBit) {
    detail::CertificateOptions co;
    detail::GaussNewtonOptions go;
    std::mt19937_64 rng(5);
    std::normal_distribution<double> N(0.0, 1.0);
    int certified = 0, compared = 0;
    for (int kind = 0; kind < 3; ++kind)
        for (int n : {2, 3, 4, 7}) {
            for (uint64_t seed = 0; seed < 25; ++seed) {
                detail::PointProblem pb;
                if (!detail::makeProblem(stressRays(kind, n, seed), 1e-6, 1e6, &pb)) continue;
                const detail::Estimate x0 = detail::solveAlgebraic(pb, 1e-12);
                const detail::Estimate local = detail::solveGaussNewton(pb, x0.point, go);
                for (int t = 0; t < 3; ++t) {
                    const Eigen::Vector3d x = t == 0 ? local.point : t == 1 ? x0.point
                        : Eigen::Vector3d(local.point + 1e-7 * Eigen::Vector3d(N(rng), N(rng), N(rng)));
                    const detail::Estimate full = detail::lagrangianCertificate(pb, x, co);
                    const detail::CertificateBound alone = detail::lagrangianBoundAt(pb.rays, x, co);
                    ++compared;
                    EXPECT_EQ(0, std::memcmp(&full.residualLowerBound, &alone.residualLowerBound, sizeof(double)))
                        << "kind " << kind << " n " << n << " seed " << seed << " t " << t;
                    EXPECT_EQ(full.exact, alone.certified && pb.isFeasible(x));
                    certified += full.exact ? 1 : 0;
                }
            }
        }
    EXPECT_GT(certified, compared / 6);  // the comparison covers certified points, not only failures
}
