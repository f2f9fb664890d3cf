// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1's decision on a sparse multiplier pattern (lagrangianBoundWithPattern()) against
// the dense pair loop (lagrangianBoundWithMultipliers()) on the same multipliers, zero outside
// the pattern: the same bound, decision and stats, bit for bit, on every branch of the decision;
// and the envelope Cholesky (skyline_cholesky.hpp) against the dense one on the permuted matrix.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate.hpp"
#include "certificate_weighted.hpp"
#include "forward_tracks.hpp"
#include "multiplier_pattern.hpp"
#include "rays.hpp"
#include "rigorous_pd.hpp"
#include "skyline_cholesky.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

uint64_t bitsOf(double x) {
    uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

/** METHOD_AUTO's local optimum on a forward track (the point the certificates are asked about). */
struct Case {
    detail::Rays rays;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
};

std::vector<Case> forwardCases(int count, double jitter, uint64_t seed) {
    forward_tracks::Settings s;
    s.jitter = jitter;
    std::vector<Case> out;
    for (int k = 0; k < count; ++k) {
        const forward_tracks::Track t = forward_tracks::makeTrack(s, k % 2, seed, k);
        detail::PointProblem unit;
        if (!detail::makeProblem(forward_tracks::raysOf(t), 1e-6, 1e6, &unit)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(unit, 1e-12);
        detail::AutoOptions o;
        o.useSdp = false;
        Case c;
        c.rays = unit.rays;
        c.x = detail::solveAuto(unit, x0.point, o, nullptr).point;
        out.push_back(c);
    }
    return out;
}

/** l with the entries outside P set to zero (both triangles, as a caller would pass it). */
std::vector<double> masked(const std::vector<double>& l, const detail::MultiplierPattern& p) {
    const int n = p.n;
    std::vector<double> m(l.size(), 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (p.has(i, j)) m[static_cast<size_t>(i) * n + j] = l[static_cast<size_t>(i) * n + j];
    return m;
}

/** The multiplier variants that drive the decision down its branches: the weighted and the
 * minimum-Frobenius multipliers masked to P, scaled (small: Gershgorin; large: an indefinite L,
 * no shift) and perturbed. */
std::vector<std::vector<double>> variants(const Case& c, const detail::MultiplierPattern& p, std::mt19937_64& rng) {
    std::vector<std::vector<double>> out;
    std::vector<double> weighted, frobenius, cosine;
    detail::CertificateStats st;
    if (detail::weightedMultipliersAt(c.rays, c.x, &weighted)) out.push_back(masked(weighted, p));
    detail::lagrangianBoundWithTerms(c.rays, c.x, nullptr, detail::CertificateOptions(), &st, &cosine, &frobenius);
    if (!frobenius.empty()) out.push_back(masked(frobenius, p));
    const size_t base = out.size();
    std::normal_distribution<double> noise(0.0, 1.0);
    for (size_t v = 0; v < base; ++v) {
        for (double scale : {1e-3, 0.5, 2.0, 30.0}) {
            std::vector<double> s = out[v];
            for (double& l : s) l *= scale;
            out.push_back(s);
        }
        std::vector<double> q = out[v];
        for (double& l : q) l *= 1.0 + 0.05 * noise(rng);
        out.push_back(masked(q, p));
    }
    return out;
}

const char* kProofName[] = {"none", "factored Gershgorin", "Gershgorin", "Collatz-Wielandt", "comparison Cholesky",
                            "3n x 3n Cholesky"};

}  // namespace

// On forward tracks (jitter 0.002, the hard tail, and 0.02), for band b in {1, 2, 4} plus k in
// {1, 2} hubs at each end (and the full pattern), the pattern decision returns the dense one's
// bound, decision, lambda bound, KKT bound and proof step, every double bit for bit; every
// branch of the decision is reached (asserted), on both settings of the cheap shift proofs and a
// loose tolerance (where Gershgorin certifies).
TEST(CertificatePattern, DecidesAsTheDensePairLoopBitForBitOnEveryBranch) {
    std::mt19937_64 rng(5);
    std::vector<Case> cases = forwardCases(24, 0.002, 28);
    const std::vector<Case> easy = forwardCases(12, 0.02, 29);
    cases.insert(cases.end(), easy.begin(), easy.end());
    detail::CertificateOptions strict, noCheap, loose;
    noCheap.cheapShiftProofs = false;
    loose.relTol = 1e-3;
    int reached[6][2] = {}, decisions = 0, mismatches = 0;
    for (const Case& c : cases) {
        const int n = c.rays.size();
        std::vector<detail::MultiplierPattern> patterns;
        for (int b : {1, 2, 4})
            for (int k : {1, 2}) patterns.push_back(detail::bandPlusHubsPattern(c.rays, b, k));
        patterns.push_back(detail::bandPlusHubsPattern(c.rays, n, 0));
        for (const detail::MultiplierPattern& p : patterns)
            for (const std::vector<double>& l : variants(c, p, rng))
                for (const detail::CertificateOptions* o : {&strict, &noCheap, &loose}) {
                    detail::CertificateStats ds, ps;
                    const detail::CertificateBound d = detail::lagrangianBoundWithMultipliers(c.rays, c.x, l.data(), *o, &ds);
                    const detail::CertificateBound q = detail::lagrangianBoundWithPattern(c.rays, c.x, l.data(), p, *o, &ps);
                    ++decisions;
                    ++reached[ds.shiftProof][d.certified];
                    const bool same = d.certified == q.certified && bitsOf(d.residualLowerBound) == bitsOf(q.residualLowerBound) &&
                                      bitsOf(ds.lambdaLowerBound) == bitsOf(ps.lambdaLowerBound) &&
                                      bitsOf(ds.kktResidual) == bitsOf(ps.kktResidual) && ds.shiftProof == ps.shiftProof;
                    mismatches += !same;
                    EXPECT_TRUE(same) << "n " << n << " b " << p.band << " hubs " << p.hubs << ": dense " << d.certified << " "
                                      << d.residualLowerBound << " tau " << ds.lambdaLowerBound << " r " << ds.kktResidual
                                      << " proof " << ds.shiftProof << "; pattern " << q.certified << " "
                                      << q.residualLowerBound << " tau " << ps.lambdaLowerBound << " r " << ps.kktResidual
                                      << " proof " << ps.shiftProof;
                }
    }
    std::printf("[ pattern ] %d decisions on %zu tracks, %d differ from the dense pair loop's bits\n", decisions, cases.size(),
                mismatches);
    for (int s = 0; s < 6; ++s)
        std::printf("[ pattern ]   %-20s certified %5d, not %5d\n", kProofName[s], reached[s][1], reached[s][0]);
    // Every branch of the decision, and certified points on each proof step that can certify.
    EXPECT_GT(reached[detail::CertificateStats::NONE][0], 0) << "no decision without a proved shift";
    for (int s : {detail::CertificateStats::GERSHGORIN, detail::CertificateStats::COLLATZ_WIELANDT,
                  detail::CertificateStats::COMPARISON_CHOLESKY, detail::CertificateStats::FULL_CHOLESKY}) {
        EXPECT_GT(reached[s][0] + reached[s][1], 0) << kProofName[s] << " never reached";
        EXPECT_GT(reached[s][1], 0) << kProofName[s] << " never certified";
    }
}

// The envelope Cholesky computes every entry of the dense factorization of choleskyProvesShiftedPd()
// on the same matrix (band b plus a dense border of h rows: the pattern's arrowhead), bit for bit,
// and zeros elsewhere; on matrices shifted to within a few ulps of singular, or past it, the two
// succeed or fail together.
TEST(SkylineCholesky, FactorsAnArrowheadWithTheDenseFactorizationsBits) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    int compared = 0, failedTogether = 0, succeeded = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const int m = 6 + trial % 37, band = 1 + trial % 5, border = trial % 4;
        std::vector<int> first(m);
        for (int i = 0; i < m; ++i) first[i] = i >= m - border ? 0 : std::max(0, i - band);
        std::vector<double> dense(static_cast<size_t>(m) * m, 0.0);
        for (int i = 0; i < m; ++i)
            for (int j = first[i]; j < i; ++j) dense[static_cast<size_t>(i) * m + j] = unit(rng);
        // The diagonal: 1 plus the off-diagonal row sums (positive definite); one trial in three
        // 0.2 plus 0.3 of them (mostly indefinite), one in three shifted down to lambda_min within
        // 1e-13 lambda_min of 0, either side (the edge, where the rounding decides).
        std::vector<double> rowSum(m, 0.0);
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < i; ++j) {
                rowSum[i] += std::abs(dense[static_cast<size_t>(i) * m + j]);
                rowSum[j] += std::abs(dense[static_cast<size_t>(i) * m + j]);
            }
        for (int i = 0; i < m; ++i) dense[static_cast<size_t>(i) * m + i] = (trial % 3 == 0 ? 0.2 : 1.0) + rowSum[i] * (trial % 3 == 0 ? 0.3 : 1.0);
        if (trial % 3 == 1) {
            Eigen::MatrixXd full(m, m);
            for (int i = 0; i < m; ++i)
                for (int j = 0; j <= i; ++j) full(i, j) = full(j, i) = dense[static_cast<size_t>(i) * m + j];
            const double lambdaMin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(full, Eigen::EigenvaluesOnly).eigenvalues()(0);
            const double shift = lambdaMin * (1.0 + (trial % 2 ? 1e-13 : -1e-13));
            for (int i = 0; i < m; ++i) dense[static_cast<size_t>(i) * m + i] -= shift;
        }
        detail::SkylineMatrix sky;
        sky.shape(first.data(), m);
        for (int i = 0; i < m; ++i)
            for (int j = first[i]; j <= i; ++j) sky.at(i, j) = dense[static_cast<size_t>(i) * m + j];
        std::vector<double> factor = dense;
        const bool denseOk = std::isfinite(detail::choleskyProvesShiftedPd(factor.data(), m, 0.0, 0.0));
        const bool skyOk = sky.factor();
        EXPECT_EQ(denseOk, skyOk) << "trial " << trial;
        if (!denseOk) {
            failedTogether += !skyOk;
            continue;
        }
        ++succeeded;
        for (int i = 0; i < m; ++i)
            for (int j = 0; j <= i; ++j) {
                const double f = factor[static_cast<size_t>(i) * m + j];
                if (j < first[i]) {
                    EXPECT_EQ(f, 0.0) << "fill outside the envelope at " << i << "," << j;
                } else {
                    EXPECT_EQ(bitsOf(sky.at(i, j)), bitsOf(f)) << "trial " << trial << " entry " << i << "," << j;
                    ++compared;
                }
            }
    }
    std::printf("[ skyline ] %d factors compared entry by entry (%d entries), %d failed in both\n", succeeded, compared,
                failedTogether);
    EXPECT_GT(succeeded, 20);
    EXPECT_GT(failedTogether, 3);
}

// A pattern of another track, one whose pairs are out of order, or a non-finite multiplier in P
// gives no bound (a non-finite one outside P is not read).
TEST(CertificatePattern, AForeignOrMalformedPatternOrANonFiniteMultiplierGivesNoBound) {
    const std::vector<Case> cases = forwardCases(2, 0.02, 29);
    ASSERT_EQ(cases.size(), 2u);
    const Case& c = cases[0];
    const int n = c.rays.size();
    const detail::MultiplierPattern p = detail::bandPlusHubsPattern(c.rays, 2, 1);
    std::vector<double> frobenius, cosine;
    detail::CertificateStats st;
    detail::lagrangianBoundWithTerms(c.rays, c.x, nullptr, detail::CertificateOptions(), &st, &cosine, &frobenius);
    ASSERT_FALSE(frobenius.empty());
    const std::vector<double> l = masked(frobenius, p);
    const detail::CertificateOptions o;
    ASSERT_TRUE(std::isfinite(detail::lagrangianBoundWithPattern(c.rays, c.x, l.data(), p, o).residualLowerBound));
    // Another track's pattern (another n), and the pairs of one row swapped.
    detail::MultiplierPattern other = detail::bandPlusHubsPattern(cases[1].rays, 2, 1);
    other.n = cases[1].rays.size();
    if (other.n != n) EXPECT_FALSE(std::isfinite(detail::lagrangianBoundWithPattern(c.rays, c.x, l.data(), other, o).residualLowerBound));
    detail::MultiplierPattern swapped = p;
    ASSERT_GE(swapped.rowStart[1] - swapped.rowStart[0], 2);
    std::swap(swapped.cols[0], swapped.cols[1]);
    EXPECT_FALSE(std::isfinite(detail::lagrangianBoundWithPattern(c.rays, c.x, l.data(), swapped, o).residualLowerBound));
    // NaN in P: no bound; NaN outside P: not read.
    std::vector<double> bad = l;
    bad[static_cast<size_t>(0) * n + p.cols[0]] = std::nan("");
    EXPECT_FALSE(std::isfinite(detail::lagrangianBoundWithPattern(c.rays, c.x, bad.data(), p, o).residualLowerBound));
    bad = l;
    int outside = -1;
    for (int i = 0; i < n && outside < 0; ++i)
        for (int j = i + 1; j < n && outside < 0; ++j)
            if (!p.has(i, j)) outside = i * n + j;
    ASSERT_GE(outside, 0);
    bad[outside] = std::nan("");
    const detail::CertificateBound a = detail::lagrangianBoundWithPattern(c.rays, c.x, bad.data(), p, o);
    const detail::CertificateBound b = detail::lagrangianBoundWithPattern(c.rays, c.x, l.data(), p, o);
    EXPECT_EQ(bitsOf(a.residualLowerBound), bitsOf(b.residualLowerBound));
}
