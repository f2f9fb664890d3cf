// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Classic SDPs whose optimal values are known in closed form.
#include "sdp_test_problems.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace sdptest;

// The solver stops at relative gap and infeasibilities of 1e-9; the objective then lies within
// a few 1e-9 (relative) of the optimum, so 1e-7 leaves a margin of more than 10x.
constexpr double kObjTol = 1e-7;

void expectOptimum(const sdp::Problem& pb, double expected, sdp::Direction dir) {
    sdp::Settings st;
    st.direction = dir;
    sdp::Solution sol;
    const sdp::Info info = sdp::solve(pb, st, &sol);
    EXPECT_EQ(info.status, sdp::SOLVED) << info.report();
    EXPECT_NEAR(info.primalObjective, expected, kObjTol * (1 + std::abs(expected))) << info.report();
    EXPECT_NEAR(info.dualObjective, expected, kObjTol * (1 + std::abs(expected))) << info.report();
    EXPECT_LT(info.iterations, 40);
}

TEST(SdpSolver, LovaszThetaOfFiveCycleIsSqrtFive) {
    expectOptimum(lovaszTheta(5, cycleEdges(5)), -std::sqrt(5.0), sdp::Direction::HKM);
}

TEST(SdpSolver, LovaszThetaOfFiveCycleIsSqrtFiveWithNtDirection) {
    expectOptimum(lovaszTheta(5, cycleEdges(5)), -std::sqrt(5.0), sdp::Direction::NT);
}

TEST(SdpSolver, LovaszThetaOfPetersenGraphIsFour) {
    expectOptimum(lovaszTheta(10, petersenEdges()), -4.0, sdp::Direction::HKM);
}

TEST(SdpSolver, LovaszThetaOfPetersenGraphIsFourWithNtDirection) {
    expectOptimum(lovaszTheta(10, petersenEdges()), -4.0, sdp::Direction::NT);
}

// For a vertex-transitive graph the Goemans-Williamson value is n lambda_max(L) / 4 (a unit-
// diagonal X in the top eigenspace of L exists by symmetry). C5: lambda_max = 2 - 2 cos(4 pi / 5)
// = (5 + sqrt 5) / 2, value (25 + 5 sqrt 5) / 8 ~ 4.5225.
TEST(SdpSolver, MaxCutRelaxationOfFiveCycleIsGoemansWilliamsonValue) {
    const double lmax = 2.0 - 2.0 * std::cos(4.0 * M_PI / 5.0);
    const double value = (25.0 + 5.0 * std::sqrt(5.0)) / 8.0;
    ASSERT_NEAR(5.0 * lmax / 4.0, value, 1e-14);
    expectOptimum(maxCut(5, cycleEdges(5)), -value, sdp::Direction::HKM);
    expectOptimum(maxCut(5, cycleEdges(5)), -value, sdp::Direction::NT);
}

// Triangle: lambda_max(L(K3)) = 3, value 9/4.
TEST(SdpSolver, MaxCutRelaxationOfTriangleIsNineQuarters) {
    expectOptimum(maxCut(3, cycleEdges(3)), -2.25, sdp::Direction::HKM);
}

// Petersen: Laplacian spectrum {0, 2, 5}, value 10 * 5 / 4 = 12.5.
TEST(SdpSolver, MaxCutRelaxationOfPetersenGraphIsTwelveAndAHalf) {
    expectOptimum(maxCut(10, petersenEdges()), -12.5, sdp::Direction::HKM);
}

// min -x1 - 2 x2 s.t. x1 + x2 + s1 = 4, x1 + 3 x2 + s2 = 6, x, s >= 0: vertex (3, 1), value -5.
TEST(SdpSolver, LinearProgramAsDiagonalBlockHasVertexOptimum) {
    sdp::Problem pb;
    pb.lpSize = 4;
    pb.C = {{0, 0, 0, -1.0}, {0, 1, 1, -2.0}};
    pb.A = {{{0, 0, 0, 1.0}, {0, 1, 1, 1.0}, {0, 2, 2, 1.0}},
            {{0, 0, 0, 1.0}, {0, 1, 1, 3.0}, {0, 3, 3, 1.0}}};
    pb.b = Eigen::Vector2d(4.0, 6.0);
    sdp::Solution sol;
    const sdp::Info info = sdp::solve(pb, sdp::Settings(), &sol);
    ASSERT_EQ(info.status, sdp::SOLVED) << info.report();
    EXPECT_NEAR(info.primalObjective, -5.0, kObjTol * 6);
    EXPECT_NEAR(sol.xLp[0], 3.0, 1e-6);
    EXPECT_NEAR(sol.xLp[1], 1.0, 1e-6);
    EXPECT_NEAR(sol.y[0], -0.5, 1e-6);  // duals of the two rows: (-1/2, -1/2)
    EXPECT_NEAR(sol.y[1], -0.5, 1e-6);
}

// Mixed problem: max-cut of C5 plus a decoupled LP (the two optima add up).
TEST(SdpSolver, PsdAndLpBlocksTogetherAddTheirOptima) {
    sdp::Problem pb = maxCut(5, cycleEdges(5));
    pb.lpSize = 2;
    pb.C.push_back({1, 0, 0, 1.0});
    pb.C.push_back({1, 1, 1, 3.0});
    pb.A.push_back({{1, 0, 0, 1.0}, {1, 1, 1, 1.0}});  // x0 + x1 = 2 -> min x0 + 3 x1 = 2
    pb.b.conservativeResize(6);
    pb.b[5] = 2.0;
    expectOptimum(pb, -(25.0 + 5.0 * std::sqrt(5.0)) / 8.0 + 2.0, sdp::Direction::HKM);
}

}  // namespace
