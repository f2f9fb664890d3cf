// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1 with baseline-weighted multipliers (certificate_weighted.hpp) on forward motion:
// it proves points that the minimum-Frobenius multipliers do not, and none of its certificates or
// bounds is contradicted by a test-owned multi-start (a depth scan along every ray, then NLopt).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>
#include <nlopt.h>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate.hpp"
#include "certificate_weighted.hpp"
#include "forward_tracks.hpp"
#include "independent_multistart.hpp"
#include "rays.hpp"
#include "rigorous_pd.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

using fisheyetri_test::independentMultiStart;

struct Case {
    detail::PointProblem unit;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();  // METHOD_AUTO's local optimum
    bool cert1 = false, weighted = false;
    double bound = -std::numeric_limits<double>::infinity(), f = 0;
};

// Forward-motion tracks whose centres stray from a line by 0.2% of the baseline (the regime
// where the weighted multipliers matter), both lenses.
std::vector<Case> forwardCases(int count) {
    forward_tracks::Settings s;
    s.jitter = 0.002;
    std::vector<Case> out;
    for (int k = 0; k < count; ++k) {
        const forward_tracks::Track t = forward_tracks::makeTrack(s, k % 2, 28, k);
        detail::Rays rays = forward_tracks::raysOf(t);
        Case c;
        if (!detail::makeProblem(rays, 1e-6, 1e6, &c.unit)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(c.unit, 1e-12);
        detail::AutoOptions o;
        o.useSdp = false;
        const detail::Estimate e = detail::solveAuto(c.unit, x0.point, o, nullptr);
        c.x = e.point;
        c.f = e.residual;
        c.cert1 = detail::lagrangianBoundAt(c.unit.rays, c.x, detail::CertificateOptions()).certified;
        const detail::CertificateBound w = detail::weightedLagrangianBoundAt(c.unit.rays, c.x, detail::CertificateOptions());
        c.weighted = w.certified;
        c.bound = w.residualLowerBound;
        out.push_back(c);
    }
    return out;
}

}  // namespace

TEST(WeightedCertificate, ProvesForwardMotionPointsThatTheMinimumFrobeniusMultipliersDoNot) {
    const std::vector<Case> cases = forwardCases(120);
    int failed1 = 0, rescued = 0, lost = 0;
    for (const Case& c : cases) {
        failed1 += !c.cert1;
        rescued += !c.cert1 && c.weighted;
        lost += c.cert1 && !c.weighted;
    }
    std::printf("[ weighted ] %zu forward tracks: certificate 1 fails on %d, the weighted multipliers prove %d of them "
                "(and miss %d that certificate 1 proves)\n",
                cases.size(), failed1, rescued, lost);
    // Measured 2026-12-24: 120 tracks, certificate 1 fails on about half, the weighted multipliers
    // prove about 90% of those.
    ASSERT_GE(failed1, 20) << "the regime no longer defeats certificate 1: the test proves nothing";
    EXPECT_GE(rescued, failed1 * 3 / 4);
}

TEST(WeightedCertificate, NoCertifiedPointOrBoundIsBeatenByAnIndependentMultiStart) {
    const std::vector<Case> cases = forwardCases(40);
    int checked = 0, displaced = 0;
    for (size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        if (!c.weighted || c.cert1) continue;
        ++checked;
        const double best = independentMultiStart(c.unit.rays);
        // Certified: f - f_lower <= 1e-9 f + 1e-15 (CertificateOptions), plus round-off.
        EXPECT_GE(best, c.f * (1.0 - 2e-9) - 1e-15) << "track " << k << ": certified f = " << c.f << ", multi-start " << best;
        EXPECT_LE(c.bound, best * (1.0 + 1e-12)) << "track " << k;
        // The inequality holds whatever point it is evaluated at: moved 1% in depth and sideways
        // (not stationary, so r != 0), the bound must stay below the optimum.
        const Eigen::Vector3d side = c.x.cross(Eigen::Vector3d(0.3, 0.5, 0.8)).normalized() * 1e-3 * c.x.norm();
        for (const Eigen::Vector3d& y : {Eigen::Vector3d(1.01 * c.x), Eigen::Vector3d(c.x + side)}) {
            const detail::CertificateBound b = detail::weightedLagrangianBoundAt(c.unit.rays, y, detail::CertificateOptions());
            if (!std::isfinite(b.residualLowerBound)) continue;
            ++displaced;
            EXPECT_FALSE(b.certified) << "track " << k << ": a displaced point was certified";
            EXPECT_LE(b.residualLowerBound, best * (1.0 + 1e-12)) << "track " << k << ": bound at a displaced point above the optimum";
        }
    }
    std::printf("[ weighted ] %d points proven by the weighted multipliers alone checked against the multi-start, "
                "%d bounds at displaced points\n",
                checked, displaced);
    EXPECT_GE(checked, 8);
    EXPECT_GE(displaced, checked);
}

// Certificate 1's Choleskys (of the n x n comparison matrix when Gershgorin proves too little, then
// of the 3n x 3n L) try, for METHOD_AUTO's calls (no multipliers asked back), the smallest shift
// that certifies first and stop when it fails; the exported certificates (multipliers asked back) keep the
// comfortable 1/4 of min cos first and then that shift. Both orders must certify the same points,
// with the weighted multipliers and with the minimum-Frobenius ones (the latter's export path skips
// the factored path, which only adds points: the AUTO order certifies a superset there), and a
// certified bound stays below f at the certified point.
TEST(WeightedCertificate, TheCholeskyShiftOrderOfMethodAutoCertifiesTheSamePointsAsTheExportOrder) {
    const std::vector<Case> cases = forwardCases(120);
    int weightedSame = 0, weightedCholesky = 0, frobSame = 0, frobCholesky = 0, frobExtra = 0;
    const detail::CertificateOptions co;
    for (size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        std::vector<double> l, cosine, lOut;
        ASSERT_TRUE(detail::weightedMultipliersAt(c.unit.rays, c.x, &l));
        detail::CertificateStats autoStats, exportStats;
        const detail::CertificateBound a = detail::lagrangianBoundWithMultipliers(c.unit.rays, c.x, l.data(), co, &autoStats);
        const detail::CertificateBound e =
            detail::lagrangianBoundWithTerms(c.unit.rays, c.x, l.data(), co, &exportStats, &cosine, &lOut);
        EXPECT_EQ(a.certified, e.certified) << "track " << k << ": the weighted multipliers, AUTO's shift order vs the export's";
        weightedSame += a.certified == e.certified;
        // Different proven lambda_min bounds: the Cholesky ran with the other shift (the Gershgorin
        // and comparison-matrix bounds do not depend on the order).
        weightedCholesky += a.certified && autoStats.lambdaLowerBound != exportStats.lambdaLowerBound;
        if (a.certified) EXPECT_LE(a.residualLowerBound, c.f) << "track " << k;
        const detail::CertificateBound fa = detail::lagrangianBoundAt(c.unit.rays, c.x, co);
        detail::CertificateStats fs;
        const detail::CertificateBound fe = detail::lagrangianBoundWithTerms(c.unit.rays, c.x, nullptr, co, &fs, &cosine, &lOut);
        EXPECT_TRUE(fa.certified || !fe.certified) << "track " << k << ": the export order certifies a point AUTO's order does not";
        frobSame += fa.certified == fe.certified;
        frobExtra += fa.certified && !fe.certified;
        detail::CertificateOptions pairOnly;
        pairOnly.factored = false;
        detail::CertificateStats ps;
        const detail::CertificateBound pa = detail::lagrangianBoundWithMultipliers(c.unit.rays, c.x, nullptr, pairOnly, &ps);
        EXPECT_EQ(pa.certified, fe.certified) << "track " << k << ": the pair loop alone, AUTO's order vs the export's";
        frobCholesky += pa.certified && ps.lambdaLowerBound != fs.lambdaLowerBound;
    }
    std::printf("[ weighted ] shift order on %zu forward tracks: weighted multipliers the same decision on %d (%d decided by "
                "the Cholesky with the certifying shift), minimum-Frobenius %d (%d by that Cholesky; %d more from the factored path)\n",
                cases.size(), weightedSame, weightedCholesky, frobSame, frobCholesky, frobExtra);
    // The test means something only if the reordered Cholesky decided some points.
    EXPECT_GE(weightedCholesky + frobCholesky, 5);
}

// The Collatz-Wielandt bound (rigorous_pd.hpp, zMatrixLowerBound()) on the real comparison
// matrices of certificate 1 (M_ii = cos_i, M_ij = -|l_ij| |d_ij|, the weighted multipliers at
// METHOD_AUTO's point) of 160 forward tracks: never above lambda_min(M) (long double) nor above
// lambda_min(L) (the 3n x 3n Lagrangian Hessian, Eigen's eigensolver), and positive where M is
// comfortably definite, so that it does prove shifts.
TEST(WeightedCertificate, TheCollatzWielandtBoundStaysBelowLambdaMinOfTheComparisonMatrixAndOfL) {
    using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    const std::vector<Case> cases = forwardCases(160);
    int checked = 0, positive = 0, definite = 0;
    for (size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        const detail::Rays& rays = c.unit.rays;
        const int n = rays.size();
        std::vector<double> l;
        if (!detail::weightedMultipliersAt(rays, c.x, &l)) continue;
        std::vector<double> B(static_cast<size_t>(n) * n, 0.0), d(n), work(3 * n);
        MatrixL M = MatrixL::Zero(n, n);
        Eigen::MatrixXd L = Eigen::MatrixXd::Zero(3 * n, 3 * n);
        for (int i = 0; i < n; ++i) {
            d[i] = (c.x - rays.centers[i]).normalized().dot(rays.bearings[i]);
            M(i, i) = d[i];
            L.block<3, 3>(3 * i, 3 * i) = d[i] * Eigen::Matrix3d::Identity();
            for (int j = 0; j < i; ++j) {
                const Eigen::Vector3d dij = rays.centers[i] - rays.centers[j];
                const double lij = l[static_cast<size_t>(i) * n + j];
                B[static_cast<size_t>(i) * n + j] = -std::abs(lij) * dij.norm();
                M(i, j) = M(j, i) = B[static_cast<size_t>(i) * n + j];
                // L_ij = -l_ij [d_ij]_x, d_ij = c_j - c_i (certificate.hpp).
                Eigen::Matrix3d X;
                X << 0, -dij.z(), dij.y(), dij.z(), 0, -dij.x(), -dij.y(), dij.x(), 0;
                L.block<3, 3>(3 * i, 3 * j) = lij * X;  // -l_ij [c_j - c_i]_x = l_ij [c_i - c_j]_x
                L.block<3, 3>(3 * j, 3 * i) = (lij * X).transpose();
            }
        }
        const long double lminM = Eigen::SelfAdjointEigenSolver<MatrixL>(M, Eigen::EigenvaluesOnly).eigenvalues()(0);
        const double lminL = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(L, Eigen::EigenvaluesOnly).eigenvalues()(0);
        for (int steps : {0, 2, 8, 100}) {
            const double mu = detail::zMatrixLowerBound(B.data(), d.data(), n, std::numeric_limits<double>::infinity(), steps, work.data());
            EXPECT_LE(static_cast<long double>(mu), lminM) << "track " << k << " steps " << steps;
            EXPECT_LE(mu, lminL + 1e-12) << "track " << k << " steps " << steps;
            if (steps == 100) positive += mu > 0.0;
        }
        definite += lminM > 1e-3L;
        ++checked;
    }
    std::printf("[ weighted ] Collatz-Wielandt on %d real comparison matrices: %d with lambda_min(M) > 1e-3, %d proven > 0\n",
                checked, definite, positive);
    EXPECT_GE(checked, 150);
    EXPECT_GE(positive, definite * 9 / 10);
    EXPECT_GE(definite, 20);
}

// The cheap shift proofs of certificate 1 (CertificateOptions::cheapShiftProofs: the
// Collatz-Wielandt bound before the comparison matrix's Cholesky, and that matrix's proof at the
// floor shift taken) certify every point the Choleskys alone certified, with the weighted and
// with the minimum-Frobenius multipliers, on 160 forward tracks; where both certify, the bound is
// not lower (the comparison matrix's tau - delta_n is above the 3n x 3n Cholesky's tau - delta_3n).
TEST(WeightedCertificate, TheCheapShiftProofsCertifyEveryPointTheCholeskysAloneDid) {
    const std::vector<Case> cases = forwardCases(160);
    detail::CertificateOptions cheap, before;
    before.cheapShiftProofs = false;
    int certifiedNow = 0, certifiedBefore = 0, higherLambda = 0, calls = 0;
    for (size_t k = 0; k < cases.size(); ++k) {
        const Case& c = cases[k];
        std::vector<double> l;
        ASSERT_TRUE(detail::weightedMultipliersAt(c.unit.rays, c.x, &l));
        for (const double* multipliers : {static_cast<const double*>(l.data()), static_cast<const double*>(nullptr)}) {
            detail::CertificateStats sNow, sBefore;
            const detail::CertificateBound now = detail::lagrangianBoundWithMultipliers(c.unit.rays, c.x, multipliers, cheap, &sNow);
            const detail::CertificateBound old = detail::lagrangianBoundWithMultipliers(c.unit.rays, c.x, multipliers, before, &sBefore);
            ++calls;
            certifiedNow += now.certified;
            certifiedBefore += old.certified;
            EXPECT_TRUE(now.certified || !old.certified) << "track " << k << (multipliers ? " (weighted)" : " (minimum Frobenius)");
            if (now.certified && old.certified) {
                EXPECT_GE(now.residualLowerBound, old.residualLowerBound) << "track " << k;
                EXPECT_GE(sNow.lambdaLowerBound, sBefore.lambdaLowerBound) << "track " << k;
                higherLambda += sNow.lambdaLowerBound > sBefore.lambdaLowerBound;
            }
            if (now.certified) EXPECT_LE(now.residualLowerBound, c.f) << "track " << k;
        }
    }
    std::printf("[ weighted ] cheap shift proofs on %d calls: %d certified (the Choleskys alone: %d), %d with the comparison "
                "matrix's proof at the floor shift taken\n",
                calls, certifiedNow, certifiedBefore, higherLambda);
    EXPECT_GE(certifiedBefore, 150);
    // The floor-shift case occurs on these tracks (it is what saves the 3n x 3n Cholesky).
    EXPECT_GE(higherLambda, 10);
}
