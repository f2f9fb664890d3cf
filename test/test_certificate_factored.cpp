// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1's O(n) factored path (certificate.hpp, "Factored path"): its KKT residual, its
// Gershgorin radii and its feasibility error against an extended-precision pair loop, within the
// error bounds it states; its lambda_min bound against the eigenvalues of the 3n x 3n L; tampered
// multipliers and a moved bearing are not certified; any factors give a bound below the minimum.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate.hpp"
#include "gauss_newton.hpp"
#include "forward_tracks.hpp"
#include "linalg.hpp"
#include "rays.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

using Vec3L = Eigen::Matrix<long double, 3, 1>;

struct Case {
    detail::PointProblem unit;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();  // METHOD_AUTO's local optimum (normalized frame)
    double f = 0.0;
};

// Forward-motion tracks (bench/forward_tracks.hpp) of minViews..maxViews views, both lenses, at
// METHOD_AUTO's local optimum (no certificate needed to find it).
std::vector<Case> forwardCases(int count, int minViews, int maxViews, uint64_t seed) {
    forward_tracks::Settings s;
    s.minViews = minViews;
    s.maxViews = maxViews;
    s.jitter = 0.02;
    std::vector<Case> out;
    for (int k = 0; k < count; ++k) {
        const forward_tracks::Track t = forward_tracks::makeTrack(s, k % 2, seed, k);
        detail::Rays rays = forward_tracks::raysOf(t);
        Case c;
        if (!detail::makeProblem(rays, 1e-6, 1e6, &c.unit)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(c.unit, 1e-12);
        detail::AutoOptions o;
        o.useSdp = o.useConvexity = o.useInverseDepth = o.useWeightedLagrangian = false;
        const detail::Estimate e = detail::solveAuto(c.unit, x0.point, o, nullptr);
        if (!e.feasible) continue;
        c.x = e.point;
        c.f = e.residual;
        out.push_back(c);
    }
    return out;
}

Vec3L ld(const Eigen::Vector3d& a) { return a.cast<long double>(); }

// The exact quantities the factored path bounds, by the pair loop in long double (64-bit
// significand: 2^11 times finer than double, far below the bounds tested).
struct PairReference {
    std::vector<Vec3L> kkt;
    std::vector<long double> radius;
    long double e = 0;
};

PairReference pairReference(const detail::Rays& rays, const detail::FactoredTerms& t) {
    const int n = static_cast<int>(t.u.size());
    const Eigen::Matrix<long double, 3, 3> Ns = t.Ns.cast<long double>();
    PairReference ref;
    ref.kkt.resize(n);
    ref.radius.assign(n, 0);
    for (int i = 0; i < n; ++i) {
        ref.kkt[i] = static_cast<long double>(t.cosine[i]) * ld(t.u[i]) - ld(rays.bearings[i]);
        ref.e += 0.5L * (static_cast<long double>(t.cosine[i]) - 1.0L) * (ld(t.u[i]).squaredNorm() - 1.0L);
    }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            const long double l = ld(t.q[i]).dot(ld(t.v[j])) + ld(t.v[i]).dot(ld(t.q[j])) - ld(t.v[i]).dot(Ns * ld(t.v[j]));
            const Vec3L d = ld(rays.centers[j]) - ld(rays.centers[i]);
            ref.kkt[i] -= l * d.cross(ld(t.u[j]));
            ref.radius[i] += std::abs(l) * d.norm();
            if (i < j) ref.e += l * ld(t.u[i]).dot(ld(t.u[j]).cross(d));
        }
    return ref;
}

}  // namespace

TEST(FactoredCertificate, KktResidualRadiiAndFeasibilityErrorAreWithinTheirStatedBoundsOnLongForwardTracks) {
    std::vector<Case> cases = forwardCases(40, 40, 150, 3);
    const std::vector<Case> shorter = forwardCases(40, 6, 40, 4);
    cases.insert(cases.end(), shorter.begin(), shorter.end());
    ASSERT_GE(cases.size(), 70u);
    double worstKkt = 0, worstRadius = 0, worstE = 0;
    int certified = 0;
    for (const Case& c : cases) {
        detail::FactoredTerms t;
        const detail::CertificateBound b =
            detail::lagrangianBoundFactored(c.unit.rays, c.x, nullptr, nullptr, nullptr, detail::CertificateOptions(), nullptr, &t);
        certified += b.certified;
        ASSERT_EQ(t.u.size(), c.unit.rays.size());
        const PairReference ref = pairReference(c.unit.rays, t);
        long double diff2 = 0;
        for (size_t i = 0; i < t.u.size(); ++i) {
            diff2 += (ld(t.kkt[i]) - ref.kkt[i]).squaredNorm();
            EXPECT_LE(ref.radius[i], static_cast<long double>(t.radius[i])) << "view " << i << " of " << t.u.size();
            worstRadius = std::max(worstRadius, static_cast<double>(ref.radius[i] / t.radius[i]));
        }
        const double diff = static_cast<double>(std::sqrt(diff2));
        EXPECT_LE(diff, t.kktError) << t.u.size() << " views";
        EXPECT_LE(static_cast<double>(std::abs(ref.e)), t.feasibilityError) << t.u.size() << " views";
        worstKkt = std::max(worstKkt, diff / t.kktError);
        worstE = std::max(worstE, static_cast<double>(std::abs(ref.e)) / t.feasibilityError);
    }
    std::printf("[ factored ] %zu tracks: ||fl(r) - r|| at most %.2g of its bound, R_i at most %.2g of its bound, "
                "|e| at most %.2g of its bound; %d certified by the factored path alone\n",
                cases.size(), worstKkt, worstRadius, worstE, certified);
    // It carries a share of these synthetic tracks (measured 2026-12-24: 34 of 80; its radii are
    // 1.5-3x the exact ones, the pair loop takes the rest) and every track of the real models.
    EXPECT_GE(certified, static_cast<int>(cases.size()) / 4);
}

TEST(FactoredCertificate, GershgorinBoundNeverClaimsATauTheEigenvaluesOfLRefute) {
    // Minimum-Frobenius factors, and the same with q and Ns scaled up until the radii nearly reach
    // cos_i (tau small: the test's edge), on tracks of 6 to 60 views.
    const std::vector<Case> cases = forwardCases(24, 6, 60, 5);
    ASSERT_GE(cases.size(), 20u);
    int tested = 0, edge = 0;
    for (const Case& c : cases) {
        const int n = c.unit.size();
        detail::FactoredTerms t0;
        detail::lagrangianBoundFactored(c.unit.rays, c.x, nullptr, nullptr, nullptr, detail::CertificateOptions(), nullptr, &t0);
        ASSERT_EQ(static_cast<int>(t0.u.size()), n);
        double cmin = 1.0;
        for (int i = 0; i < n; ++i) cmin = std::min(cmin, t0.cosine[i]);
        // The radii are (nearly) linear in the scale of q and Ns: two steps bring the largest to
        // 0.9 cmin.
        const auto scaledRmax = [&](double scale) {
            std::vector<Eigen::Vector3d> q = t0.q;
            for (Eigen::Vector3d& a : q) a *= scale;
            const Eigen::Matrix3d Ns = t0.Ns * scale;
            detail::FactoredTerms t;
            detail::lagrangianBoundFactored(c.unit.rays, c.x, &q, nullptr, &Ns, detail::CertificateOptions(), nullptr, &t);
            return *std::max_element(t.radius.begin(), t.radius.end());
        };
        const double s1 = 0.9 * cmin / scaledRmax(1.0), s2 = s1 * 0.9 * cmin / scaledRmax(s1);
        for (double scale : {1.0, s1, s2}) {
            std::vector<Eigen::Vector3d> q = t0.q;
            for (Eigen::Vector3d& a : q) a *= scale;
            const Eigen::Matrix3d Ns = t0.Ns * scale;
            detail::FactoredTerms t;
            detail::lagrangianBoundFactored(c.unit.rays, c.x, &q, nullptr, &Ns, detail::CertificateOptions(), nullptr, &t);
            if (!(t.tau > 0.0)) continue;
            // L from the multipliers (long double, then rounded: within ~1e-16 of the exact L).
            Eigen::MatrixXd L = Eigen::MatrixXd::Zero(3 * n, 3 * n);
            for (int i = 0; i < n; ++i) {
                L.block<3, 3>(3 * i, 3 * i) = t.cosine[i] * Eigen::Matrix3d::Identity();
                for (int j = 0; j < n; ++j) {
                    if (j == i) continue;
                    const long double l = ld(t.q[i]).dot(ld(t.v[j])) + ld(t.v[i]).dot(ld(t.q[j])) -
                                          ld(t.v[i]).dot(t.Ns.cast<long double>() * ld(t.v[j]));
                    const Eigen::Vector3d d = c.unit.rays.centers[j] - c.unit.rays.centers[i];
                    Eigen::Matrix3d cross;
                    cross << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
                    L.block<3, 3>(3 * i, 3 * j) = -static_cast<double>(l) * cross;
                }
            }
            Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(L, Eigen::EigenvaluesOnly);
            const double lmin = eig.eigenvalues()(0);
            EXPECT_GE(lmin, t.tau - 1e-12) << n << " views, scale " << scale;
            // And the Cholesky of L - 0.999 tau I runs to completion.
            Eigen::MatrixXd B = L - 0.999 * t.tau * Eigen::MatrixXd::Identity(3 * n, 3 * n);
            Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Br = B;
            EXPECT_TRUE(detail::choleskyInPlace(Br.data(), 3 * n)) << n << " views, scale " << scale;
            ++tested;
            edge += scale != 1.0 && t.tau < 0.2 * cmin;
        }
    }
    std::printf("[ factored ] %d lambda_min bounds checked against L's eigenvalues, %d of them near the edge\n", tested, edge);
    EXPECT_GE(tested, 60);
    EXPECT_GE(edge, 15);
}

TEST(FactoredCertificate, TamperedMultipliersOrAMovedBearingAreNotCertified) {
    const std::vector<Case> cases = forwardCases(40, 20, 80, 6);
    ASSERT_GE(cases.size(), 30u);
    int proved = 0;
    for (const Case& c : cases) {
        const detail::CertificateOptions co;
        detail::FactoredTerms t;
        if (!detail::lagrangianBoundFactored(c.unit.rays, c.x, nullptr, nullptr, nullptr, co, nullptr, &t).certified) continue;
        ++proved;
        // One multiplier factor doubled: the multipliers (n - 1 of them change) no longer solve the
        // stationarity equations, the KKT residual grows and the slack rejects the point. (A
        // relative 1e-3 still certifies some of these points, rightly: the multipliers scale with
        // the residual angles, and the KKT residual enters the slack squared.)
        std::vector<Eigen::Vector3d> v = t.v;
        v[v.size() / 2] *= 2.0;
        detail::CertificateStats st;
        EXPECT_FALSE(detail::lagrangianBoundFactored(c.unit.rays, c.x, nullptr, &v, nullptr, co, &st).certified)
            << c.unit.size() << " views";
        EXPECT_GT(st.kktResidual, 100.0 * t.kktNorm);
        // Ns moved off the minimum-Frobenius one by half its norm.
        const Eigen::Matrix3d Ns = t.Ns + 0.5 * t.Ns.norm() * Eigen::Matrix3d::Identity();
        detail::CertificateStats sn;
        EXPECT_FALSE(detail::lagrangianBoundFactored(c.unit.rays, c.x, nullptr, nullptr, &Ns, co, &sn).certified);
        EXPECT_GT(sn.kktResidual, 100.0 * t.kktNorm);
        // A bearing moved by 1e-3 rad: x is no longer stationary, no multipliers solve the
        // equations, and neither path (nor both in turn) certifies it.
        for (double angle : {1e-3, 1e-6}) {
            detail::PointProblem moved = c.unit;
            Eigen::Vector3d& w = moved.rays.bearings[moved.size() / 3];
            w = (w + angle * w.unitOrthogonal()).normalized();
            const bool factored = detail::lagrangianBoundFactored(moved.rays, c.x, nullptr, nullptr, nullptr, co).certified;
            const bool combined = detail::lagrangianBoundAt(moved.rays, c.x, co).certified;
            if (angle > 1e-4) {
                EXPECT_FALSE(factored) << c.unit.size() << " views";
                EXPECT_FALSE(combined) << c.unit.size() << " views";
            } else if (factored || combined) {
                // Moved by little, x may still be within the tolerance of the new minimum: then the
                // claim must be true (the local solve from x finds nothing below it).
                detail::GaussNewtonOptions go;
                const detail::Estimate e = detail::solveGaussNewton(moved, c.x, go);
                const double fx = detail::residual(moved.rays, c.x);
                EXPECT_LE(fx - std::min(fx, e.residual), 2e-9 * fx + 1e-15) << c.unit.size() << " views";
            }
        }
    }
    EXPECT_GE(proved, 10);
}

TEST(FactoredCertificate, AnyFactorsGiveABoundBelowTheCertifiedMinimum) {
    // Random factors at the optimum and at points near it: l_ij = q_i.v_j + v_i.q_j - v_i^T Ns v_j
    // is symmetric for any choice, so every finite bound is a lower bound of f everywhere, in
    // particular of the certified minimum f(x*).
    const std::vector<Case> cases = forwardCases(20, 6, 60, 7);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> G(0.0, 1.0);
    int bounds = 0;
    for (const Case& c : cases) {
        const detail::CertificateOptions co;
        detail::FactoredTerms t;
        if (!detail::lagrangianBoundFactored(c.unit.rays, c.x, nullptr, nullptr, nullptr, co, nullptr, &t).certified) continue;
        const double fStar = c.f;
        for (int k = 0; k < 20; ++k) {
            const double s = std::pow(10.0, -3.0 - 0.25 * k);
            std::vector<Eigen::Vector3d> q = t.q, v = t.v;
            for (size_t i = 0; i < q.size(); ++i) {
                q[i] += s * q[i].norm() * Eigen::Vector3d(G(rng), G(rng), G(rng));
                v[i] += s * v[i].norm() * Eigen::Vector3d(G(rng), G(rng), G(rng));
            }
            Eigen::Matrix3d Ns = t.Ns;
            for (int a = 0; a < 9; ++a) Ns(a) += s * t.Ns.norm() * G(rng);
            const Eigen::Vector3d y = c.x + s * 1e-2 * Eigen::Vector3d(G(rng), G(rng), G(rng));
            for (const Eigen::Vector3d& at : {c.x, y}) {
                const detail::CertificateBound b = detail::lagrangianBoundFactored(c.unit.rays, at, &q, &v, &Ns, co);
                if (!std::isfinite(b.residualLowerBound)) continue;
                ++bounds;
                EXPECT_LE(b.residualLowerBound, fStar * (1.0 + 1e-12)) << c.unit.size() << " views, perturbation " << s;
            }
        }
    }
    std::printf("[ factored ] %d finite bounds from perturbed factors, none above the minimum\n", bounds);
    EXPECT_GE(bounds, 100);
}

TEST(FactoredCertificate, TheDefaultCertifiesEveryForwardTrackThePairLoopCertifies) {
    std::vector<Case> cases = forwardCases(40, 6, 40, 8);
    const std::vector<Case> longer = forwardCases(20, 40, 120, 9);
    cases.insert(cases.end(), longer.begin(), longer.end());
    detail::CertificateOptions pairs;
    pairs.factored = false;
    int pairCertified = 0, both = 0;
    for (const Case& c : cases) {
        const bool p = detail::lagrangianBoundAt(c.unit.rays, c.x, pairs).certified;
        const bool f = detail::lagrangianBoundFactored(c.unit.rays, c.x, nullptr, nullptr, nullptr, detail::CertificateOptions()).certified;
        pairCertified += p;
        both += p && f;
        // Combined (the default): the factored path, then the pair loop.
        EXPECT_EQ(p || f, detail::lagrangianBoundAt(c.unit.rays, c.x, detail::CertificateOptions()).certified);
    }
    std::printf("[ factored ] %zu tracks: the pair loop certifies %d, the factored path %d of those\n", cases.size(), pairCertified, both);
    EXPECT_GE(pairCertified, static_cast<int>(cases.size()) * 8 / 10);
    EXPECT_GE(both, 1);
}

