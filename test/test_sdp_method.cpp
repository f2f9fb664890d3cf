// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_SDP: exactness (Theorem 2), agreement with a multi-start of LOCAL, no false certificate.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "algebraic.hpp"
#include "local_refine.hpp"
#include "opencv2/fisheyetri.hpp"
#include "lift_pixels.hpp"
#include "rays.hpp"
#include "sdp_method.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

ft::TriangulationResult runSdp(const ft::SyntheticInstance& inst, bool sparse = false) {
    ft::TriangulationParams params;
    params.method = ft::METHOD_SDP;
    params.sdpSparse = sparse;
    return ft::triangulate(inst.cameras, inst.imagePoints, params);
}

detail::Rays raysOf(const ft::SyntheticInstance& inst) {
    detail::Rays rays;
    detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
    return rays;
}

// The best feasible local optimum over `starts` starts (world frame): along every ray at random
// depths and uniformly in a ball around the rig, each refined by METHOD_LOCAL's solver.
struct MultiStart {
    Eigen::Vector3d point;
    double residual = std::numeric_limits<double>::infinity();
};

MultiStart multiStart(const ft::SyntheticInstance& inst, int starts, uint32_t seed) {
    detail::PointProblem problem;
    MultiStart best;
    if (!detail::makeProblem(raysOf(inst), 1e-6, 1e6, &problem)) return best;
    Eigen::Vector3d xn;
    best.residual = detail::multiStartLocal(problem, starts, seed, detail::LocalOptions(), &xn);
    if (std::isfinite(best.residual)) best.point = problem.toWorld(xn);
    return best;
}

double depthScale(const ft::SyntheticInstance& inst) {
    double d = 0.0;
    for (const auto& c : inst.cameras) d += cv::norm(inst.point - c.center());
    return d / inst.cameras.size();
}

}  // namespace

TEST(SdpMethod, NoiseFreeIsExactAndRecoversThePoint) {
    for (int n : {2, 3, 4}) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        for (uint64_t k = 0; k < 40; ++k) {
            const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
            const ft::TriangulationResult r = runSdp(inst);
            EXPECT_TRUE(r.exact) << "n " << n << " instance " << k << " solver " << r.solver.statusName;
            EXPECT_EQ(ft::STATUS_OK, r.status);
            EXPECT_LT(cv::norm(r.point - inst.point), 1e-7 * depthScale(inst)) << "n " << n << " instance " << k;
            EXPECT_LE(std::abs(r.gap), 1e-14) << "n " << n << " instance " << k;
            EXPECT_NEAR(r.bound, 1.0 - r.residualLowerBound, 1e-16);
        }
    }
}

// The papers' protocol: image noise, calibration error, outliers; n = 2, 3, 4. Every certified
// point must match a 20-start LOCAL to 1e-6 relative, no multi-start point may beat a certified
// one (zero false certificates), and the bound must lie below every feasible f found.
namespace {

struct ProtocolCell {
    int n;
    double eta, ce;
    bool outlier;
    double minExact;
    /** With `listed`: the exact list of the instances that miss (each asserted to miss, at the best
     * point the multi-start knows, its gap printed; a listed instance that certifies fails, so the
     * list is kept true; any other miss fails). */
    std::vector<uint64_t> knownMisses = {};
    bool listed = false;
};

void runProtocol(const std::vector<ProtocolCell>& cells, bool sparse) {
    int total = 0, exact = 0, falseCertificates = 0, boundViolations = 0;
    for (const ProtocolCell& cell : cells) {
        ft::SyntheticSettings s;
        s.numCameras = cell.n;
        s.imageNoise = cell.eta;
        s.calibrationError = cell.ce;
        s.outlier = cell.outlier;
        s.seed = 77;
        int cellExact = 0;
        const int count = 250;
        for (uint64_t k = 0; k < count; ++k) {
            const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
            const ft::TriangulationResult r = runSdp(inst, sparse);
            const MultiStart ms = multiStart(inst, 20, static_cast<uint32_t>(k));
            ++total;
            // Stated tolerance of the bound: it is below every feasible f found.
            if (std::isfinite(r.residualLowerBound) && r.residualLowerBound > ms.residual * (1.0 + 1e-9) + 1e-15)
                ++boundViolations;
            const bool listedMiss =
                cell.listed && std::find(cell.knownMisses.begin(), cell.knownMisses.end(), k) != cell.knownMisses.end();
            if (listedMiss) {
                // Kept true: a listed miss that certifies fails (remove it from the list), and each
                // is a loose bound at the optimum, not a wrong local point.
                EXPECT_FALSE(r.exact) << "n " << cell.n << " eta " << cell.eta << " instance " << k
                                      << " is a listed miss and now certifies: remove it from the list";
                EXPECT_GE(ms.residual, r.residual * (1.0 - 1e-9) - 1e-15)
                    << "listed miss " << k << " is not at the optimum: f " << r.residual << ", multi-start " << ms.residual;
                std::printf("[ known miss ] %s n %d eta %g ce %g instance %d: f %.6g, bound %.6g, gap %.3g f (multi-start %.6g)\n",
                            sparse ? "sparse" : "dense", cell.n, cell.eta, cell.ce, static_cast<int>(k), r.residual,
                            r.residualLowerBound, (r.residual - r.residualLowerBound) / r.residual, ms.residual);
            }
            if (!r.exact) {
                if (cell.listed)
                    EXPECT_TRUE(listedMiss) << "n " << cell.n << " eta " << cell.eta << " ce " << cell.ce << " instance " << k
                                            << " is not certified and not a known miss: f " << r.residual << " bound "
                                            << r.residualLowerBound;
                continue;
            }
            ++exact;
            ++cellExact;
            if (ms.residual < r.residual * (1.0 - 1e-9) - 1e-15) ++falseCertificates;
            const double scale = depthScale(inst);
            EXPECT_LT(cv::norm(r.point - cv::Vec3d(ms.point.x(), ms.point.y(), ms.point.z())), 1e-6 * scale)
                << "n " << cell.n << " eta " << cell.eta << " ce " << cell.ce << " instance " << k;
            // Contract check (holds by construction, not a proof of optimality): METHOD_SDP starts
            // from METHOD_LOCAL's optimum and keeps it unless a polished candidate is lower. The
            // optimality check is the multi-start comparison above.
            ft::TriangulationParams local;
            local.method = ft::METHOD_LOCAL;
            const ft::TriangulationResult l = ft::triangulate(inst.cameras, inst.imagePoints, local);
            EXPECT_LT(cv::norm(r.point - l.point), 1e-6 * scale);
        }
        EXPECT_GE(cellExact, cell.minExact * count) << "n " << cell.n << " eta " << cell.eta << " ce " << cell.ce
                                            << " outlier " << cell.outlier << " sparse " << sparse;
    }
    EXPECT_GE(total, 3000);
    EXPECT_EQ(0, falseCertificates);
    EXPECT_EQ(0, boundViolations);
    ::testing::Test::RecordProperty(sparse ? "sparseExact" : "exact", exact);
    ::testing::Test::RecordProperty(sparse ? "sparseTotal" : "total", total);
}

}  // namespace

TEST(SdpMethod, ProtocolIsExactAndNeverFalselyCertified) {
    // minExact: the target, 99.5% in every cell. The lowest-degree relaxation alone
    // reaches 98% at n = 3, eta_CE = 2% and 96% with an outlier; the tightened stages (box
    // localizers on the sublevel set, then cheirality localizers; sdp_method.hpp) bring every
    // cell to >= 99.6% (measured: 3500/3500, every cell 250/250).
    std::vector<ProtocolCell> cells;
    for (int n : {2, 3, 4}) {
        for (double eta : {0.5, 2.0}) cells.push_back({n, eta, 0.0, false, 0.995});
        cells.push_back({n, 0.0, 0.5, false, 0.995});
        cells.push_back({n, 0.0, 2.0, false, 0.995});
    }
    // The outlier cells: 250/250. With the bound a proof (safe_bound.hpp) they had fallen to 242/250:
    // the eight misses (11, 66, 107, 134, 167, 188, 210, 217) had valid bounds far below f, e.g.
    // instance 11, f = 3.687e-3, bound 0 (stage 2: eigenvalue term 2.03 in units of f / tau^2),
    // because one view's centre lies close to the point (r0 = 0.07-0.4 rig radii) inside the other
    // views' cones, where the pair bounds gave its distance no lower bound (eps): eta_i up to
    // r0 / (eps tau), moments up to 1e16. distanceBounds() now bounds that distance through the
    // other views' budget (dLow 0.009-0.11), the moments stay below 2e7, and all eight certify
    // with gaps of 1e-10 f. The list is exact: any miss fails.
    cells.push_back({4, 1.0, 1.0, true, 1.0, {}, true});
    cells.push_back({4, 2.0, 1.0, true, 1.0, {}, true});
    runProtocol(cells, false);
}

// The same protocol with the sparse variant (box localizers, sdp_method.hpp): no false
// certificate, valid bounds; measured exact rates 99.6-100% without outliers (n = 2, eta_IN =
// 0.5 px and eta_CE = 2%: 249/250 each, instance 196); 3488/3500 in all.
// In the two outlier cells the sparse relaxation misses 4 of 250 (246/250), below the 99.5% target:
// the same four instances in both, each a loose relaxation at the optimum (asserted: a 20-start
// multi-start finds no better point; the gaps are printed). Gaps (f - f_lower) / f, IN = 1 px |
// 2 px: k 125 0.785 | 0.800; k 179 0.0325 | 0.0306; k 187 0.0132 | 0.0124; k 218 0.194 | 0.194.
// Before the distance bounds of a centre close to the point (distanceBounds()) it was 237/250:
// these four, instance 118 (gap 6.5e-4) and the dense relaxation's eight misses.
// The four are the relaxation's own value, not the proof-grade bound's price: solved to the
// solver's tolerance (SOLVED or SOLVED_INACCURATE in 18-44 iterations, primal and dual objectives
// equal to 6 digits), <C, X> is 0.785 | 0.800, 0.0325 | 0.0306, 0.0132 | 0.0124, 0.194 | 0.194 in
// units of f / tau^2 = 1 (the gap), while the safe bound's residual and eigenvalue terms add
// 1e-13..1e-11 and 0..1.9e-6 (probe of 2026-12-24, branch invar). No repair of the bound wins
// them; a tighter relaxation does (the dense one certifies all four).
TEST(SdpMethod, SparseProtocolIsNeverFalselyCertified) {
    std::vector<ProtocolCell> cells;
    for (int n : {2, 3, 4}) {
        for (double eta : {0.5, 2.0}) cells.push_back({n, eta, 0.0, false, 0.995});
        cells.push_back({n, 0.0, 0.5, false, 0.995});
        cells.push_back({n, 0.0, 2.0, false, 0.995});
    }
    const std::vector<uint64_t> knownMisses{125, 179, 187, 218};
    cells.push_back({4, 1.0, 1.0, true, 0.984, knownMisses, true});
    cells.push_back({4, 2.0, 1.0, true, 0.984, knownMisses, true});
    runProtocol(cells, true);
}

// The correlatively sparse relaxation (cliques {x, y_i}) relaxes the dense one with the same
// constraints: each clique's moment matrix is a principal submatrix of the dense one, so its bound
// may only be lower. Checked on the pair with box localizers (stage 2 alone, same frame), to 1e-7 f:
// far inside certRelTol (1e-5 f), so it does not follow from the bounds' validity when both certify.
// A pair is compared only when both relaxations SOLVED (a stalled one keeps the starting bound 0,
// which passes any comparison), and the box-localizer pair must be compared on >= 95% of the
// instances, so the guard cannot pass by comparing nothing.
// The pair without them (the papers' lowest degree) is compared wherever both SOLVED, which is
// nowhere today: the embedded solver stalls on the plain sparse relaxation (n = 3, 4,
// k < 20: 37 MAX_ITERATIONS, 3 NUMERICAL_ERROR, with NT or other step settings too). Its steps
// collapse to 0.01-0.1 after ~5 iterations, at relative gap 1e-4..2e-3 and primal residual
// 1e-6..7e-6 (above inaccurateTolerance), and a stage that is not SOLVED(_INACCURATE) gives no
// bound; more iterations return the same best iterate. Clarabel on the same SDPs (k < 3): 5 of 6
// are loose, bound 0.66-0.72 f, with optimal moments L(delta_k^2 eta_i^2) of 1.5e9-5.8e9, solved
// in 30-66 iterations (the dense ones: tight, moments <= 4e5, 10-12 iterations); the one tight
// sparse instance (moments 6e5) takes Clarabel 8. METHOD_SDP's sparse variant must give a bound
// below the dense certified optimum, and whatever it certifies must be the dense one's point.
TEST(SdpMethod, SparseRelaxationBoundIsNeverAboveTheDenseOne) {
    detail::SdpTriangulator triangulator;
    detail::SdpOptions plainDense, plainSparse, boxDense, boxSparse;
    plainDense.tighten = plainDense.tightenFurther = false;
    plainSparse.sparse = true;
    plainSparse.sparseTightenedOnly = false;
    plainSparse.tighten = plainSparse.tightenFurther = false;
    boxDense.relaxation = detail::SdpOptions::withBox(detail::CheiralityMultiplier::CONSTANT);
    boxDense.tighten = boxDense.tightenFurther = false;
    boxSparse = boxDense;
    boxSparse.sparse = true;
    boxSparse.sparseTightenedOnly = false;
    const double slack = 1e-7;  // relative to f; the solver's tolerance is 1e-9 on f / tau^2 ~ 1
    int sparseExact = 0, denseExact = 0, plainCompared = 0, boxCompared = 0, boxStrictlyLower = 0, instances = 0;
    int boxNotConverged = 0;
    double worstExcess = -std::numeric_limits<double>::infinity();  // max (sparse - dense) / f
    // A pair counts only when both relaxations converged (SOLVED): every bound starts at 0 (f >= 0,
    // SdpTriangulator::solve), so a stalled relaxation keeps its 0 and would pass 0 <= dense.
    struct Solved {
        detail::Estimate e;
        bool converged = false;
    };
    const auto solve = [&](const detail::PointProblem& unit, const Eigen::Vector3d& x0, const detail::SdpOptions& o) {
        detail::SdpStats st;
        Solved s;
        s.e = triangulator.solve(unit, x0, o, &st);
        s.converged = st.stages == 1 && st.info.status == cv::fisheyetri::sdp::SOLVED &&
                      std::isfinite(s.e.residualLowerBound);
        return s;
    };
    const auto compare = [&](const Solved& dense, const Solved& sparse, int* counter, const char* pair, int n,
                             uint64_t k) {
        if (!dense.converged || !sparse.converged) return false;
        ++*counter;
        const double f = dense.e.residual;
        EXPECT_LE(sparse.e.residualLowerBound, dense.e.residualLowerBound + slack * f)
            << pair << " n " << n << " instance " << k << ": sparse " << sparse.e.residualLowerBound << " dense "
            << dense.e.residualLowerBound << " f " << f;
        return true;
    };
    for (int n : {3, 4}) {
        for (bool outlier : {false, true}) {
            ft::SyntheticSettings s;
            s.numCameras = n;
            s.imageNoise = 1.0;
            s.calibrationError = 0.5;
            s.outlier = outlier;
            for (uint64_t k = 0; k < 60; ++k) {
                const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
                ++instances;
                // The relaxations on the same normalized rays and local estimate.
                detail::PointProblem unit;
                ASSERT_TRUE(detail::makeProblem(raysOf(inst), 1e-6, 1e6, &unit));
                const detail::Estimate alg = detail::solveAlgebraic(unit, 1e-12);
                const detail::Estimate local = detail::refineLocal(unit, alg.point, detail::LocalOptions());
                compare(solve(unit, local.point, plainDense), solve(unit, local.point, plainSparse), &plainCompared,
                        "lowest degree", n, k);
                const Solved bd = solve(unit, local.point, boxDense);
                const Solved bs = solve(unit, local.point, boxSparse);
                if (compare(bd, bs, &boxCompared, "box localizers", n, k)) {
                    const double f = bd.e.residual;
                    worstExcess = std::max(worstExcess, (bs.e.residualLowerBound - bd.e.residualLowerBound) / f);
                    boxStrictlyLower += bs.e.residualLowerBound < bd.e.residualLowerBound - slack * f;
                } else {
                    ++boxNotConverged;
                }
                if (outlier) continue;  // METHOD_SDP's own variants: the cells without an outlier
                const ft::TriangulationResult d = runSdp(inst, false), sp = runSdp(inst, true);
                if (!d.exact) continue;
                ++denseExact;
                if (std::isfinite(sp.residualLowerBound))
                    EXPECT_LE(sp.residualLowerBound, d.residual * (1.0 + 1e-9) + 1e-15) << "n " << n << " instance " << k;
                if (sp.exact) {
                    ++sparseExact;
                    EXPECT_LT(cv::norm(d.point - sp.point), 1e-6 * depthScale(inst));
                }
            }
        }
    }
    std::printf("[sparse vs dense] %d instances: box-localizer pair compared on %d, both SOLVED (not on %d; sparse "
                "strictly lower on %d, worst (sparse - dense) / f %.2e), lowest-degree pair on %d\n",
                instances, boxCompared, boxNotConverged, boxStrictlyLower, worstExcess, plainCompared);
    // The check runs: both relaxations of the box-localizer pair SOLVED on nearly every instance.
    EXPECT_GE(boxCompared, 0.95 * instances);
    // Measured: the sparse variant certifies every instance the dense one does here.
    EXPECT_GE(sparseExact, 0.99 * denseExact);
}

TEST(SdpMethod, ResultCarriesBoundGapAndSolverInfo) {
    ft::SyntheticSettings s;
    s.numCameras = 3;
    s.imageNoise = 1.0;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 5);
    const ft::TriangulationResult r = runSdp(inst);
    ASSERT_TRUE(r.exact);
    EXPECT_EQ(ft::METHOD_SDP, r.method);
    // q* >= g(x): the bound is not above the returned point's own f (a bound raised by 0.1%
    // fails here and below).
    EXPECT_GE(r.bound, r.cost - 1e-15);
    // Contract checks (the fields' definitions: gap = residual - residualLowerBound, exact means
    // the gap within certRelTol); they hold by construction.
    EXPECT_NEAR(r.gap, r.residual - r.residualLowerBound, 1e-18);
    EXPECT_LE(r.gap, 1e-5 * r.residual);
    // Checks that can fail: the bound lies below, and the certified point is no higher than, the
    // best of 50 independent local solves (METHOD_LOCAL's solver from random starts).
    const MultiStart ms = multiStart(inst, 50, 281);
    ASSERT_TRUE(std::isfinite(ms.residual));
    EXPECT_LE(r.residualLowerBound, ms.residual * (1.0 + 1e-12) + 1e-15);
    EXPECT_LE(r.residual, ms.residual * (1.0 + 1e-9) + 1e-15);
    EXPECT_GT(r.residualLowerBound, 0.0);  // a noisy instance: f* > 0, and the bound says so
    EXPECT_EQ("SOLVED", r.solver.statusName);
    EXPECT_GT(r.solver.iterations, 0);
}

// Every view sees (about) the same pixel: rays that meet nowhere, whose relaxations stall (each of
// the three stages runs its 100 iterations: 8-13 s per point at n = 8). With stopAfterStall a
// stage that stalls ends the point, and an iteration budget bounds the stages together; both
// leave it NOT_CERTIFIED (both are off by default; the default bound is SdpOptions::workBudget,
// tested in TheWorkBudgetEndsAStalledPointNotCertifiedWithFiniteOutputs).
TEST(SdpMethod, AStallingStageEndsThePointAndABudgetBoundsAllStages) {
    ft::SyntheticSettings s;
    s.numCameras = 4, s.imageNoise = 0.0, s.calibrationError = 1.0, s.xi = 0.5, s.maxRayAngleDeg = 90, s.seed = 1515;
    ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 1);
    for (size_t i = 0; i < inst.imagePoints.size(); ++i) inst.imagePoints[i] = inst.imagePoints[0] + cv::Vec2d(1e-3 * i, 0);
    detail::PointProblem problem;
    ASSERT_TRUE(detail::makeProblem(raysOf(inst), 1e-6, 1e6, &problem));
    detail::AlgebraicStats alg;
    const detail::Estimate x0 = detail::solveAlgebraic(problem, 1e-12, &alg);
    const detail::Estimate local = detail::refineLocal(problem, x0.point, detail::LocalOptions());
    ASSERT_TRUE(local.feasible);
    detail::SdpTriangulator sdp;
    detail::SdpOptions everyStage;
    everyStage.settings.maxIterations = 40;
    everyStage.stopAfterStall = false;
    detail::SdpStats all;
    ASSERT_FALSE(sdp.solve(problem, local.point, everyStage, &all).exact) << "the scene must not be certified";
    ASSERT_EQ(all.stages, 3);

    detail::SdpOptions stopping = everyStage;
    stopping.stopAfterStall = true;
    detail::SdpStats first;
    EXPECT_FALSE(sdp.solve(problem, local.point, stopping, &first).exact);
    ASSERT_TRUE(first.stalled) << "the scene must stall for this test to mean anything";
    EXPECT_LT(first.stages, 3);

    detail::SdpOptions budgeted = everyStage;
    budgeted.iterationBudget = 50;
    detail::SdpStats bounded;
    EXPECT_FALSE(sdp.solve(problem, local.point, budgeted, &bounded).exact);
    EXPECT_LE(bounded.totalIterations, 50);
    EXPECT_GT(all.totalIterations, 50);
    EXPECT_TRUE(bounded.budgetSpent);

    ft::TriangulationParams p;
    p.method = ft::METHOD_SDP;
    EXPECT_EQ(ft::STATUS_NOT_CERTIFIED, ft::triangulate(inst.cameras, inst.imagePoints, p).status);
}

// The default work budget (SdpOptions::workBudget) on every view seeing the same pixel at n = 8:
// without it the three dense stages run their 100 iterations each (8.8 s per point); with it the
// stages stop when the work is spent, the point is NOT_CERTIFIED, and every output is finite. At
// n = 4 the same scene keeps every stage's full iterations (the budget weighs an iteration by its
// cost, so small relaxations are never cut).
TEST(SdpMethod, TheWorkBudgetEndsAStalledPointNotCertifiedWithFiniteOutputs) {
    const auto samePixel = [](int n) {
        ft::SyntheticSettings s;
        s.numCameras = n, s.imageNoise = 0.0, s.calibrationError = 1.0, s.xi = 0.5, s.maxRayAngleDeg = 90, s.seed = 1515;
        ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 1);  // instance 1: a feasible local optimum
        for (size_t i = 0; i < inst.imagePoints.size(); ++i)
            inst.imagePoints[i] = inst.imagePoints[0] + cv::Vec2d(1e-3 * i, 0);
        return inst;
    };
    const auto localOf = [](const detail::PointProblem& problem) {
        const detail::Estimate x0 = detail::solveAlgebraic(problem, 1e-12, nullptr);
        return detail::refineLocal(problem, x0.point, detail::LocalOptions());
    };
    detail::SdpTriangulator sdp;
    {
        const ft::SyntheticInstance inst = samePixel(8);
        detail::PointProblem problem;
        ASSERT_TRUE(detail::makeProblem(raysOf(inst), 1e-6, 1e6, &problem));
        const detail::Estimate local = localOf(problem);
        ASSERT_TRUE(local.feasible);
        detail::SdpOptions unbounded;
        unbounded.workBudget = 0.0;
        unbounded.settings.maxIterations = 60;  // enough to show what the budget cuts, in less time
        detail::SdpStats all;
        ASSERT_FALSE(sdp.solve(problem, local.point, unbounded, &all).exact);
        ASSERT_GT(all.work, detail::SdpOptions().workBudget) << "the scene must exceed the budget for this test to mean anything";
        EXPECT_FALSE(all.budgetSpent);

        const detail::SdpOptions defaults;
        detail::SdpStats bounded;
        const detail::Estimate e = sdp.solve(problem, local.point, defaults, &bounded);
        EXPECT_FALSE(e.exact);
        EXPECT_TRUE(bounded.budgetSpent);
        EXPECT_LE(bounded.work, defaults.workBudget);
        EXPECT_LT(bounded.totalIterations, all.totalIterations);
        EXPECT_TRUE(e.point.allFinite());
        EXPECT_TRUE(std::isfinite(e.residual));
        EXPECT_TRUE(std::isfinite(e.residualLowerBound));  // 0 at least: f >= 0
        EXPECT_LE(e.residualLowerBound, e.residual);

        for (int method : {ft::METHOD_SDP, ft::METHOD_AUTO}) {
            ft::TriangulationParams p;
            p.method = method;
            const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints, p);
            EXPECT_EQ(ft::STATUS_NOT_CERTIFIED, r.status) << ft::methodToString(method);
            EXPECT_FALSE(r.exact);
            EXPECT_TRUE(std::isfinite(r.point[0]) && std::isfinite(r.point[1]) && std::isfinite(r.point[2]));
            EXPECT_TRUE(std::isfinite(r.residual) && std::isfinite(r.residualLowerBound) && std::isfinite(r.gap));
        }
    }
    {
        const ft::SyntheticInstance inst = samePixel(4);
        detail::PointProblem problem;
        ASSERT_TRUE(detail::makeProblem(raysOf(inst), 1e-6, 1e6, &problem));
        const detail::Estimate local = localOf(problem);
        ASSERT_TRUE(local.feasible);
        detail::SdpOptions unbounded;
        unbounded.workBudget = 0.0;
        detail::SdpStats all, bounded;
        sdp.solve(problem, local.point, unbounded, &all);
        sdp.solve(problem, local.point, detail::SdpOptions(), &bounded);
        EXPECT_EQ(all.stages, bounded.stages);
        EXPECT_EQ(all.totalIterations, bounded.totalIterations);
        EXPECT_FALSE(bounded.budgetSpent);
    }
}

TEST(SdpMethod, BadSdpParamsThrow) {
    ft::SyntheticSettings s;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 0);
    ft::TriangulationParams p;
    p.method = ft::METHOD_SDP;
    p.sdpMaxIterations = 0;
    EXPECT_THROW(ft::triangulate(inst.cameras, inst.imagePoints, p), cv::Exception);
    p.sdpMaxIterations = 100;
    p.certRelTol = -1.0;
    EXPECT_THROW(ft::triangulate(inst.cameras, inst.imagePoints, p), cv::Exception);
}

// The box localizers' distance bounds hold on the sublevel set: every feasible point with
// f <= f0 found by sampling lies within [dLow_i, dHigh_i] of every centre, and the bounds are
// informative (finite dHigh) on the papers' protocol at the local optimum.
TEST(SdpMethod, DistanceBoundsHoldOnTheSublevelSet) {
    std::mt19937 rng(5);
    std::normal_distribution<double> N(0.0, 1.0);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    int checked = 0, finite = 0, cases = 0;
    for (int n : {2, 3, 4}) {
        for (bool outlier : {false, true}) {
            if (outlier && n != 4) continue;
            ft::SyntheticSettings s;
            s.numCameras = n;
            s.imageNoise = 2.0;
            s.calibrationError = 1.0;
            s.outlier = outlier;
            for (uint64_t k = 0; k < 40; ++k) {
                detail::PointProblem problem;
                ASSERT_TRUE(detail::makeProblem(raysOf(ft::makeSyntheticInstance(s, k)), 1e-6, 1e6, &problem));
                const detail::Rays& unit = problem.rays;
                const detail::Estimate alg = detail::solveAlgebraic(problem, 1e-12);
                const detail::Estimate local = detail::refineLocal(problem, alg.point, detail::LocalOptions());
                for (double factor : {1.0, 3.0, 30.0}) {
                    const double f0 = factor * local.residual;
                    std::vector<double> lo, hi;
                    detail::distanceBounds(unit, f0, 1e-6, 1e6, &lo, &hi);
                    ++cases;
                    if (factor == 1.0) finite += std::isfinite(hi[0]) && hi[0] < 1e3;
                    const double r = (local.point - unit.centers[0]).norm();
                    for (int t = 0; t < 4000; ++t) {
                        const Eigen::Vector3d d(N(rng), N(rng), N(rng));
                        const Eigen::Vector3d x = local.point + std::pow(U(rng), 3.0) * r * d.normalized();
                        if (!detail::isFeasible(unit, x, 1e-6, 1e6) || detail::residual(unit, x) > f0) continue;
                        ++checked;
                        for (int i = 0; i < n; ++i) {
                            const double di = (x - unit.centers[i]).norm();
                            EXPECT_GE(di, lo[i]) << "n " << n << " instance " << k << " view " << i;
                            EXPECT_LE(di, hi[i]) << "n " << n << " instance " << k << " view " << i;
                        }
                    }
                }
            }
        }
    }
    EXPECT_GT(checked, 10000);
    EXPECT_GT(finite, 0.9 * cases / 3);
    RecordProperty("checked", checked);
    RecordProperty("finiteAtTheOptimum", finite);
    RecordProperty("cases", cases);
}

// The SDP step's canonical frame (canonicalRotationOf) turns with the world: for rays rotated by Q
// it is Q times the frame of the rays, to round-off, and it is orthonormal, also where its rules
// fall back (bearings that cancel, centres on the mean bearing's line, a single direction).
TEST(SdpMethod, CanonicalFrameTurnsWithTheWorld) {
    std::mt19937_64 rng(2323);
    std::normal_distribution<double> N(0.0, 1.0);
    double worstTurn = 0.0, worstOrtho = 0.0;
    for (int k = 0; k < 400; ++k) {
        const int n = 2 + k % 7;
        detail::Rays rays;
        for (int i = 0; i < n; ++i) {
            rays.centers.emplace_back(N(rng), N(rng), N(rng));
            rays.bearings.push_back(Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized());
        }
        if (k % 4 == 1) rays.bearings[1] = -rays.bearings[0];                              // may cancel (n = 2)
        if (k % 4 == 2) for (auto& c : rays.centers) c = rays.bearings[0] * c.x();          // centres on one line
        if (k % 4 == 3) for (auto& w : rays.bearings) w = rays.bearings[0];                 // one direction
        const Eigen::Matrix3d Q = Eigen::Quaterniond(N(rng), N(rng), N(rng), N(rng)).normalized().toRotationMatrix();
        detail::Rays turned = rays;
        for (int i = 0; i < n; ++i) turned.centers[i] = Q * rays.centers[i], turned.bearings[i] = Q * rays.bearings[i];
        const Eigen::Matrix3d R = detail::canonicalRotationOf(rays), Rq = detail::canonicalRotationOf(turned);
        worstOrtho = std::max(worstOrtho, (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff());
        EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << "case " << k;
        const double turn = (Rq - Q * R).cwiseAbs().maxCoeff();
        worstTurn = std::max(worstTurn, turn);
        EXPECT_LE(turn, 1e-9) << "case " << k << " n " << n;
    }
    std::printf("[ canonical frame ] 400 cases: |R(Q rays) - Q R(rays)| <= %.3g, |R^T R - I| <= %.3g\n", worstTurn, worstOrtho);
    EXPECT_LE(worstOrtho, 1e-14);
}

// The solver's grid (sdp_method.hpp, snapToSolverGrid): rounding is exact and deterministic, each
// centre moves by at most sqrt(3) h / 2 and each bearing by at most sqrt(3) h (+ round-off), h =
// 2^kSolverGridExponent, which is what SdpTriangulator::Frames::givenBound() charges for; x0 moves by
// at most sqrt(3)/2 of its grid, 2^(kSolverCentreGridExponent + ilogb(sigma)).
TEST(SdpMethod, SnappedDataMoveByAtMostTheGridDistanceTheBoundCharges) {
    std::mt19937_64 rng(2324);
    std::normal_distribution<double> N(0.0, 1.0);
    const double h = std::ldexp(1.0, detail::kSolverGridExponent), eps = std::numeric_limits<double>::epsilon();
    double worstCentre = 0.0, worstBearing = 0.0;
    for (int k = 0; k < 300; ++k) {
        const int n = 2 + k % 7;
        detail::Rays rays;
        for (int i = 0; i < n; ++i) {
            rays.centers.push_back(Eigen::Vector3d(N(rng), N(rng), N(rng)) * 0.5);
            rays.bearings.push_back(Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized());
        }
        const Eigen::Vector3d x0(N(rng), N(rng), N(rng));
        const double sigma = std::exp(N(rng) * 5.0);
        detail::Rays a, b;
        Eigen::Vector3d xa, xb;
        detail::snapToSolverGrid(rays, x0, sigma, &a, &xa);
        detail::snapToSolverGrid(rays, x0, sigma, &b, &xb);
        const double xGrid = std::ldexp(1.0, detail::kSolverCentreGridExponent + std::ilogb(sigma));
        EXPECT_LE((xa - x0).norm(), 0.8660254037844387 * xGrid) << "case " << k;
        EXPECT_TRUE(xa == xb) << "case " << k;
        for (int i = 0; i < n; ++i) {
            EXPECT_TRUE(a.centers[i] == b.centers[i] && a.bearings[i] == b.bearings[i]) << "case " << k;
            for (int c = 0; c < 3; ++c)  // on the grid, exactly
                EXPECT_EQ(a.centers[i][c], detail::roundToGrid(a.centers[i][c], detail::kSolverGridExponent));
            worstCentre = std::max(worstCentre, (a.centers[i] - rays.centers[i]).norm() / h);
            worstBearing = std::max(worstBearing, (a.bearings[i] - rays.bearings[i]).norm() / h);
            EXPECT_LE((a.centers[i] - rays.centers[i]).norm(), 0.8660254037844387 * h) << "case " << k;
            EXPECT_LE((a.bearings[i] - rays.bearings[i]).norm(), 1.7320508075688772 * h + 8.0 * eps) << "case " << k;
            EXPECT_NEAR(a.bearings[i].norm(), 1.0, 4.0 * eps);
        }
    }
    std::printf("[ solver grid ] 300 cases: centres moved <= %.3g h, bearings <= %.3g h (h = 2^%d)\n", worstCentre,
                worstBearing, detail::kSolverGridExponent);
}

// Two frames of a similarity give the interior-point solver the identical problem (the same bits:
// SdpStats::solverInputHash) and so the identical path, bound and exact flag; and the bound carried
// back to the data as given stays below f at the certified point. Noisy views of a point, the
// second world rotated, scaled by 10^3 and shifted.
TEST(SdpMethod, TwoFramesOfASimilarityGiveTheSolverTheSameBitsAndTheSameFlag) {
    std::mt19937_64 rng(2325);
    std::normal_distribution<double> N(0.0, 1.0);
    detail::SdpTriangulator sdp;
    int same = 0, snapped = 0, cases = 0, exact = 0;
    for (int k = 0; k < 40; ++k) {
        const int n = 2 + k % 4;
        const Eigen::Vector3d X(N(rng), N(rng), 4.0 + N(rng));
        detail::Rays rays;
        for (int i = 0; i < n; ++i) {
            rays.centers.emplace_back(N(rng), N(rng), N(rng));
            const Eigen::Vector3d noise(N(rng), N(rng), N(rng));
            rays.bearings.push_back(((X - rays.centers.back()).normalized() + 2e-3 * noise).normalized());
        }
        const Eigen::Matrix3d Q = Eigen::Quaterniond(N(rng), N(rng), N(rng), N(rng)).normalized().toRotationMatrix();
        const Eigen::Vector3d shift(N(rng), N(rng), N(rng));
        detail::Rays moved = rays;
        for (int i = 0; i < n; ++i) moved.centers[i] = 1e3 * (Q * rays.centers[i]) + shift, moved.bearings[i] = Q * rays.bearings[i];
        detail::PointProblem pa, pb;
        ASSERT_TRUE(detail::makeProblem(rays, 1e-6, 1e6, &pa));
        ASSERT_TRUE(detail::makeProblem(moved, 1e-6, 1e6, &pb));
        const Eigen::Vector3d start = (X - pa.normalization.origin) / pa.normalization.scale;
        const detail::Estimate la = detail::refineLocal(pa, start, detail::LocalOptions());
        const detail::Estimate lb = detail::refineLocal(pb, Q * la.point, detail::LocalOptions());
        if (!la.feasible || !lb.feasible) continue;
        detail::SdpStats sa, sb;
        const detail::Estimate a = sdp.solve(pa, la.point, detail::SdpOptions(), &sa);
        const detail::Estimate b = sdp.solve(pb, lb.point, detail::SdpOptions(), &sb);
        ++cases;
        snapped += sa.snapped && sb.snapped;
        same += sa.solverInputHash == sb.solverInputHash;
        exact += a.exact;
        EXPECT_EQ(a.exact, b.exact) << "case " << k;
        EXPECT_EQ(sa.totalIterations, sb.totalIterations) << "case " << k;
        EXPECT_NEAR(a.residualLowerBound, b.residualLowerBound, 1e-12 * a.residual + 1e-18) << "case " << k;
        EXPECT_LE(a.residualLowerBound, a.residual) << "case " << k;
    }
    std::printf("[ solver grid ] %d similarity pairs: %d snapped, %d with bit-identical solver input, %d exact\n", cases, snapped,
                same, exact);
    EXPECT_GE(cases, 30);
    EXPECT_EQ(snapped, cases);
    EXPECT_EQ(same, cases);
    EXPECT_GT(exact, cases / 2);
}
