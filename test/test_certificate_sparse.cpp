// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The weighted multipliers restricted to a band + hubs pattern (certificate_sparse.hpp): the
// structured (arrowhead) solve is the restricted least-norm problem's solution, METHOD_AUTO's
// sparse-first cascade loses no point the full weighted multipliers prove, and no sparse
// certificate or bound is contradicted by a test-owned multi-start.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlopt.h>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate.hpp"
#include "certificate_sparse.hpp"
#include "certificate_weighted.hpp"
#include "forward_tracks.hpp"
#include "independent_multistart.hpp"
#include "multiplier_pattern.hpp"
#include "rays.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

using fisheyetri_test::independentMultiStart;

// The restricted least-norm multipliers by a dense solve, written here from the header's
// definition: the 2n x |P| matrix A (pair (i, j)'s column: E_i^T (d^_ij x u_j) in block i,
// E_j^T (d^_ji x u_i) in block j, E_i any orthonormal basis of the plane normal to u_i), b_i =
// -E_i^T w_i, (A A^T + 1e-12 trace(A A^T) / (2n) I) y = b by a dense LDLT, m = A^T y, l = m / |d|.
// Returned as a row-major n x n symmetric matrix, zero outside P.
std::vector<double> denseRestrictedMultipliers(const detail::Rays& rays, const Eigen::Vector3d& x,
                                               const detail::MultiplierPattern& P) {
    const int n = rays.size();
    std::vector<Eigen::Matrix<double, 3, 2>> E(n);
    std::vector<Eigen::Vector3d> u(n);
    for (int i = 0; i < n; ++i) {
        u[i] = (x - rays.centers[i]).normalized();
        // A basis unrelated to the library's choice (the least-norm l does not depend on it).
        Eigen::Vector3d t = u[i].cross(Eigen::Vector3d(0.36, -0.48, 0.8));
        t.normalize();
        E[i].col(0) = t;
        E[i].col(1) = u[i].cross(t);
    }
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (P.has(i, j)) pairs.emplace_back(i, j);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, static_cast<int>(pairs.size()));
    Eigen::VectorXd b(2 * n);
    for (int i = 0; i < n; ++i) b.segment<2>(2 * i) = -E[i].transpose() * rays.bearings[i];
    for (size_t p = 0; p < pairs.size(); ++p) {
        const int i = pairs[p].first, j = pairs[p].second;
        const Eigen::Vector3d dhat = (rays.centers[j] - rays.centers[i]).normalized();
        A.block<2, 1>(2 * i, p) = E[i].transpose() * dhat.cross(u[j]);
        A.block<2, 1>(2 * j, p) = E[j].transpose() * (-dhat).cross(u[i]);
    }
    Eigen::MatrixXd N = A * A.transpose();
    N.diagonal().array() += 1e-12 * N.trace() / (2 * n);
    const Eigen::VectorXd y = N.ldlt().solve(b);
    const Eigen::VectorXd m = A.transpose() * y;
    std::vector<double> l(static_cast<size_t>(n) * n, 0.0);
    for (size_t p = 0; p < pairs.size(); ++p) {
        const int i = pairs[p].first, j = pairs[p].second;
        l[static_cast<size_t>(i) * n + j] = l[static_cast<size_t>(j) * n + i] = m(p) / (rays.centers[j] - rays.centers[i]).norm();
    }
    return l;
}

struct Track {
    detail::PointProblem unit;
    Eigen::Vector3d x = Eigen::Vector3d::Zero();  // METHOD_AUTO's local optimum (without the SDP)
    double f = 0;
    bool exact = false;  // METHOD_AUTO proved it (a stationary point: b is in the range of A)
};

std::vector<Track> forwardTracks(int count, uint64_t seed) {
    forward_tracks::Settings s;
    std::vector<Track> out;
    for (int k = 0; k < count; ++k) {
        const forward_tracks::Track t = forward_tracks::makeTrack(s, k % 2, seed, k);
        detail::Rays rays = forward_tracks::raysOf(t);
        Track c;
        if (!detail::makeProblem(rays, 1e-6, 1e6, &c.unit)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(c.unit, 1e-12);
        detail::AutoOptions o;
        o.useSdp = false;
        const detail::Estimate e = detail::solveAuto(c.unit, x0.point, o, nullptr);
        if (!e.feasible) continue;
        c.x = e.point;
        c.f = e.residual;
        c.exact = e.exact;
        out.push_back(c);
    }
    return out;
}

}  // namespace

TEST(SparseWeightedCertificate, TheArrowheadSolveEqualsADenseSolveOfTheRestrictedLeastNormProblem) {
    const std::vector<Track> tracks = forwardTracks(60, 5);
    int compared = 0;
    double worst = 0.0;
    for (size_t k = 0; k < tracks.size(); ++k) {
        // Away from a stationary point b has a part in the three near-null directions of N, which
        // the Tikhonov term turns into a y of ~1e12 times that part: any two solves then agree
        // only to ~1e-5 (measured), so the comparison is made at the proven optima.
        if (!tracks[k].exact) continue;
        const detail::Rays& rays = tracks[k].unit.rays;
        const int n = rays.size();
        for (const auto& bk : {std::pair<int, int>(2, 1), {4, 2}, {3, 2}, {4, 4}, {2, 2}}) {
            const detail::MultiplierPattern P = detail::bandPlusHubsPattern(rays, bk.first, bk.second);
            std::vector<double> l;
            ASSERT_TRUE(detail::sparseWeightedMultipliersAt(rays, tracks[k].x, P, &l)) << "track " << k;
            const std::vector<double> ref = denseRestrictedMultipliers(rays, tracks[k].x, P);
            double scale = 0.0, diff = 0.0;
            for (size_t q = 0; q < ref.size(); ++q) scale = std::max(scale, std::abs(ref[q]));
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const double v = l[static_cast<size_t>(i) * n + j];
                    if (i == j || !P.has(i, j)) {
                        EXPECT_EQ(v, 0.0) << "track " << k << ": l_" << i << j << " outside the pattern";
                        continue;
                    }
                    diff = std::max(diff, std::abs(v - ref[static_cast<size_t>(i) * n + j]));
                }
            ASSERT_GT(scale, 0.0);
            worst = std::max(worst, diff / scale);
            EXPECT_LE(diff, 1e-9 * scale) << "track " << k << " (n = " << n << ", band " << bk.first << " + " << bk.second
                                          << " hubs): max |l - l_dense| " << diff << " of max |l| " << scale;
            ++compared;
        }
        // The pattern of every pair: the full weighted multipliers' problem.
        const detail::MultiplierPattern full = detail::bandPlusHubsPattern(rays, n, 0);
        ASSERT_EQ(full.pairCount(), n * (n - 1) / 2);
        std::vector<double> l, w;
        ASSERT_TRUE(detail::sparseWeightedMultipliersAt(rays, tracks[k].x, full, &l));
        ASSERT_TRUE(detail::weightedMultipliersAt(rays, tracks[k].x, &w));
        double scale = 0.0, diff = 0.0;
        for (size_t q = 0; q < w.size(); ++q) scale = std::max(scale, std::abs(w[q])), diff = std::max(diff, std::abs(l[q] - w[q]));
        EXPECT_LE(diff, 1e-9 * scale) << "track " << k << ": the full pattern's solve differs from weightedMultipliersAt()";
    }
    std::printf("[ sparse ] %d pattern solves on %zu forward tracks: worst max |l - l_dense| / max |l| = %.2e\n", compared,
                tracks.size(), worst);
    EXPECT_GE(compared, 200);
}

TEST(SparseWeightedCertificate, AssignReusesAPatternAndEqualsBandPlusHubsPattern) {
    const std::vector<Track> tracks = forwardTracks(12, 6);
    detail::MultiplierPattern reused;
    for (const Track& t : tracks) {
        for (const auto& bk : {std::pair<int, int>(4, 2), {2, 1}}) {
            detail::assignBandPlusHubsPattern(t.unit.rays, bk.first, bk.second, &reused);
            const detail::MultiplierPattern fresh = detail::bandPlusHubsPattern(t.unit.rays, bk.first, bk.second);
            EXPECT_EQ(reused.n, fresh.n);
            EXPECT_EQ(reused.rowStart, fresh.rowStart);
            EXPECT_EQ(reused.cols, fresh.cols);
            EXPECT_EQ(reused.order, fresh.order);
            EXPECT_EQ(reused.rank, fresh.rank);
            EXPECT_EQ(reused.band, fresh.band);
            EXPECT_EQ(reused.hubs, fresh.hubs);
        }
    }
}

// METHOD_AUTO with the sparse-first attempt (the default) and without it: every point the full
// weighted multipliers prove stays proven (each attempt is decided on its own), on 240 forward
// tracks of both lenses, and the points returned are the same bits wherever both prove them.
TEST(SparseWeightedCertificate, TheCascadeCertifiesEveryPointTheFullWeightedMultipliersCertify) {
    forward_tracks::Settings s;
    int tracks = 0, weightedOff = 0, sparseProved = 0, lost = 0, added = 0, lens[2] = {0, 0};
    for (int k = 0; k < 240; ++k) {
        const forward_tracks::Track t = forward_tracks::makeTrack(s, k % 2, 7, k);
        detail::Rays rays = forward_tracks::raysOf(t);
        detail::PointProblem p;
        if (!detail::makeProblem(rays, 1e-6, 1e6, &p)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(p, 1e-12);
        detail::AutoOptions on, off;
        on.useSdp = off.useSdp = false;
        off.sparseWeightedFirst = false;
        ASSERT_TRUE(on.sparseWeightedFirst) << "the sparse-first attempt is no longer the default";
        detail::AutoStats son, soff;
        const detail::Estimate eon = detail::solveAuto(p, x0.point, on, nullptr, &son);
        const detail::Estimate eoff = detail::solveAuto(p, x0.point, off, nullptr, &soff);
        ++tracks;
        ++lens[k % 2];
        EXPECT_FALSE(soff.sparseMultipliers);
        if (soff.weightedMultipliers) {
            ++weightedOff;
            // Proven, and by the weighted multipliers (not by a later certificate in their place).
            lost += !eon.exact || !son.weightedMultipliers;
            EXPECT_TRUE(eon.exact) << "track " << k << ": the full weighted multipliers prove it, the cascade does not";
            EXPECT_TRUE(son.weightedMultipliers) << "track " << k << ": the cascade's weighted multipliers do not prove it";
            EXPECT_EQ(eon.point, eoff.point) << "track " << k;
        }
        sparseProved += son.sparseMultipliers;
        added += eon.exact && !eoff.exact;
        if (son.sparseMultipliers) {
            EXPECT_TRUE(eon.exact);
            EXPECT_EQ(son.certifiedBy, detail::CERTIFIED_LAGRANGIAN);
        }
    }
    std::printf("[ sparse ] %d forward tracks (%d wide, %d fisheye): the full weighted multipliers prove %d, the cascade's weighted multipliers lose %d "
                "and add %d; the sparse attempt proves %d\n",
                tracks, lens[0], lens[1], weightedOff, lost, added, sparseProved);
    ASSERT_GE(tracks, 200);
    ASSERT_GE(weightedOff, 50) << "too few weighted points: the test proves nothing";
    // The sparse attempt must carry most of them, or the cascade only adds cost.
    EXPECT_GE(sparseProved, weightedOff / 2);
}

TEST(SparseWeightedCertificate, NoSparseCertificateOrBoundIsBeatenByAnIndependentMultiStart) {
    const std::vector<Track> tracks = forwardTracks(40, 8);
    const detail::AutoOptions defaults;
    int checked = 0, displaced = 0;
    for (size_t k = 0; k < tracks.size(); ++k) {
        const Track& c = tracks[k];
        const int n = c.unit.size();
        const detail::MultiplierPattern P = detail::bandPlusHubsPattern(c.unit.rays, defaults.sparseBand, defaults.sparseHubs);
        if (P.pairCount() == n * (n - 1) / 2) continue;
        const detail::CertificateBound b = detail::sparseWeightedLagrangianBoundAt(c.unit.rays, c.x, P, detail::CertificateOptions());
        if (!b.certified) continue;
        ++checked;
        const double best = independentMultiStart(c.unit.rays);
        // Certified: f - f_lower <= 1e-9 f + 1e-15 (CertificateOptions), plus round-off.
        EXPECT_GE(best, c.f * (1.0 - 2e-9) - 1e-15) << "track " << k << ": certified f = " << c.f << ", multi-start " << best;
        EXPECT_LE(b.residualLowerBound, best * (1.0 + 1e-12)) << "track " << k;
        // Away from the optimum (1% in depth, sideways; r != 0) the bound must stay below it.
        const Eigen::Vector3d side = c.x.cross(Eigen::Vector3d(0.3, 0.5, 0.8)).normalized() * 1e-3 * c.x.norm();
        for (const Eigen::Vector3d& y : {Eigen::Vector3d(1.01 * c.x), Eigen::Vector3d(c.x + side)}) {
            const detail::CertificateBound d = detail::sparseWeightedLagrangianBoundAt(c.unit.rays, y, P, detail::CertificateOptions());
            if (!std::isfinite(d.residualLowerBound)) continue;
            ++displaced;
            EXPECT_FALSE(d.certified) << "track " << k << ": a displaced point was certified";
            EXPECT_LE(d.residualLowerBound, best * (1.0 + 1e-12)) << "track " << k << ": bound at a displaced point above the optimum";
        }
    }
    std::printf("[ sparse ] %d points proven by the sparse multipliers checked against the multi-start, %d bounds at displaced points\n",
                checked, displaced);
    EXPECT_GE(checked, 10);
    EXPECT_GE(displaced, checked);
}
