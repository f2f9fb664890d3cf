// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Problems with a planted optimal primal-dual pair (known optimum by construction).
#include "sdp_test_problems.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace sdptest;

constexpr double kObjTol = 1e-7;  // see test_sdp_known_optima.cpp

sdp::Info solvePlanted(const Planted& p, sdp::Direction dir, sdp::Solution* sol) {
    sdp::Settings st;
    st.direction = dir;
    return sdp::solve(p.problem, st, sol);
}

TEST(SdpSolver, PlantedStrictlyComplementaryPairIsRecovered) {
    for (unsigned seed = 1; seed <= 20; ++seed) {
        const Planted p = planted(strictSpec({6, 9, 4}, 30, seed));
        for (sdp::Direction dir : {sdp::Direction::HKM, sdp::Direction::NT}) {
            sdp::Solution sol;
            const sdp::Info info = solvePlanted(p, dir, &sol);
            ASSERT_EQ(info.status, sdp::SOLVED) << "seed " << seed << ": " << info.report();
            EXPECT_NEAR(info.primalObjective, p.optimum, kObjTol * (1 + std::abs(p.optimum)));
            EXPECT_NEAR(info.dualObjective, p.optimum, kObjTol * (1 + std::abs(p.optimum)));
            EXPECT_LT(info.iterations, 40) << info.report();
        }
    }
}

TEST(SdpSolver, PlantedRankOneDualSlackIsRecovered) {
    PlantedSpec spec;
    spec.sizes = {12};
    spec.rankX = {11};
    spec.rankZ = {1};
    spec.m = 40;
    for (unsigned seed = 1; seed <= 10; ++seed) {
        spec.seed = seed;
        const Planted p = planted(spec);
        sdp::Solution sol;
        const sdp::Info info = solvePlanted(p, sdp::Direction::HKM, &sol);
        ASSERT_EQ(info.status, sdp::SOLVED) << info.report();
        EXPECT_NEAR(info.primalObjective, p.optimum, kObjTol * (1 + std::abs(p.optimum)));
        // Z* has rank one: its second largest eigenvalue is ~0 compared with the largest.
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sol.Z[0]);
        const Eigen::VectorXd ev = es.eigenvalues();
        EXPECT_LT(ev[10], 1e-6 * ev[11]);
    }
}

TEST(SdpSolver, PlantedProblemWithLpBlockIsRecovered) {
    PlantedSpec spec = strictSpec({7, 5}, 25, 3);
    spec.lpSize = 8;
    spec.lpPositiveX = 4;
    spec.lpPositiveZ = 4;
    for (unsigned seed = 1; seed <= 10; ++seed) {
        spec.seed = seed;
        const Planted p = planted(spec);
        sdp::Solution sol;
        const sdp::Info info = solvePlanted(p, sdp::Direction::HKM, &sol);
        ASSERT_EQ(info.status, sdp::SOLVED) << info.report();
        EXPECT_NEAR(info.primalObjective, p.optimum, kObjTol * (1 + std::abs(p.optimum)));
        EXPECT_GE(sol.xLp.minCoeff(), 0.0);
        EXPECT_GE(sol.zLp.minCoeff(), 0.0);
    }
}

TEST(SdpSolver, PlantedSolutionSatisfiesOptimalityConditions) {
    const Planted p = planted(strictSpec({8, 6}, 20, 7));
    sdp::Solution sol;
    const sdp::Info info = solvePlanted(p, sdp::Direction::HKM, &sol);
    ASSERT_EQ(info.status, sdp::SOLVED) << info.report();
    for (size_t j = 0; j < sol.X.size(); ++j) {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ex(sol.X[j]), ez(sol.Z[j]);
        EXPECT_GT(ex.eigenvalues().minCoeff(), -1e-9);
        EXPECT_GT(ez.eigenvalues().minCoeff(), -1e-9);
        EXPECT_LT(std::abs((sol.X[j] * sol.Z[j]).trace()), 1e-6);
    }
    EXPECT_LE(info.primalResidual, 1e-9);
    EXPECT_LE(info.dualResidual, 1e-9);
    EXPECT_LE(info.gap, 1e-9);
}

// No strict complementarity: rank X* + rank Z* < n, so the central path converges slowly and
// the optimal face has many points. The status must be SOLVED or SOLVED_INACCURATE with the
// right objective at the level the status claims.
TEST(SdpSolver, DegenerateWithoutStrictComplementarityEndsSolvedWithRightObjective) {
    PlantedSpec spec;
    spec.sizes = {10, 6};
    spec.rankX = {3, 2};
    spec.rankZ = {3, 2};
    spec.m = 30;
    for (unsigned seed = 1; seed <= 10; ++seed) {
        spec.seed = seed;
        const Planted p = planted(spec);
        for (sdp::Direction dir : {sdp::Direction::HKM, sdp::Direction::NT}) {
            sdp::Solution sol;
            const sdp::Info info = solvePlanted(p, dir, &sol);
            ASSERT_TRUE(info.status == sdp::SOLVED || info.status == sdp::SOLVED_INACCURATE)
                << "seed " << seed << ": " << info.report();
            const double tol = info.status == sdp::SOLVED ? kObjTol : 1e-4;
            EXPECT_NEAR(info.primalObjective, p.optimum, tol * (1 + std::abs(p.optimum)))
                << info.report();
        }
    }
}

// C = 0 on a block: every feasible X is optimal there (a whole face of primal optima).
TEST(SdpSolver, DegenerateWithManyPrimalOptimaEndsSolvedWithRightObjective) {
    PlantedSpec spec;
    spec.sizes = {8};
    spec.rankX = {8};
    spec.rankZ = {0};
    spec.m = 6;
    for (unsigned seed = 1; seed <= 10; ++seed) {
        spec.seed = seed;
        const Planted p = planted(spec);
        sdp::Solution sol;
        const sdp::Info info = solvePlanted(p, sdp::Direction::HKM, &sol);
        ASSERT_TRUE(info.status == sdp::SOLVED || info.status == sdp::SOLVED_INACCURATE)
            << info.report();
        const double tol = info.status == sdp::SOLVED ? kObjTol : 1e-4;
        EXPECT_NEAR(info.primalObjective, p.optimum, tol * (1 + std::abs(p.optimum)));
    }
}

}  // namespace
