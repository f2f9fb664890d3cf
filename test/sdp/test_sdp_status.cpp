// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Infeasible, unbounded and stalled problems must say so in the status.
#include "sdp_test_problems.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace sdptest;

// tr X = 1 and X_11 = 2 force X_22 = -1: (P) is strongly infeasible; y = (-1, 1) with
// Z = -A^T y = diag(0, 1) and b^T y = 1 is a certificate.
sdp::Problem primalInfeasible() {
    sdp::Problem pb;
    pb.psdBlockSizes = {2};
    pb.C = {{0, 0, 0, 1.0}, {0, 0, 1, 0.3}, {0, 1, 1, 2.0}};
    pb.A = {{{0, 0, 0, 1.0}, {0, 1, 1, 1.0}}, {{0, 0, 0, 1.0}}};
    pb.b = Eigen::Vector2d(1.0, 2.0);
    return pb;
}

// min -X_11 s.t. X_22 = 1: X = t E_11 is an improving ray, so (D) is infeasible.
sdp::Problem dualInfeasible() {
    sdp::Problem pb;
    pb.psdBlockSizes = {3};
    pb.C = {{0, 0, 0, -1.0}, {0, 2, 2, 1.0}};
    pb.A = {{{0, 1, 1, 1.0}}, {{0, 1, 2, 1.0}, {0, 2, 2, 1.0}}};
    pb.b = Eigen::Vector2d(1.0, 0.5);
    return pb;
}

TEST(SdpSolver, PrimalInfeasibleProblemReportsPrimalInfeasible) {
    for (sdp::Direction dir : {sdp::Direction::HKM, sdp::Direction::NT}) {
        sdp::Settings st;
        st.direction = dir;
        sdp::Solution sol;
        const sdp::Problem pb = primalInfeasible();
        const sdp::Info info = sdp::solve(pb, st, &sol);
        ASSERT_EQ(info.status, sdp::PRIMAL_INFEASIBLE) << info.report();
        // Certificate: b^T y = 1, Z psd, A^T y + Z ~ 0.
        EXPECT_NEAR(pb.b.dot(sol.y), 1.0, 1e-9);
        Eigen::Matrix2d aty = Eigen::Matrix2d::Zero();
        aty(0, 0) = sol.y[0] + sol.y[1];
        aty(1, 1) = sol.y[0];
        EXPECT_LT((aty + sol.Z[0]).norm(), 1e-6);
        EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(sol.Z[0]).eigenvalues()[0], -1e-9);
    }
}

TEST(SdpSolver, DualInfeasibleProblemReportsDualInfeasible) {
    for (sdp::Direction dir : {sdp::Direction::HKM, sdp::Direction::NT}) {
        sdp::Settings st;
        st.direction = dir;
        sdp::Solution sol;
        const sdp::Info info = sdp::solve(dualInfeasible(), st, &sol);
        ASSERT_EQ(info.status, sdp::DUAL_INFEASIBLE) << info.report();
        // Certificate: <C, X> = -1, A(X) ~ 0, X psd.
        const Eigen::MatrixXd& X = sol.X[0];
        EXPECT_NEAR(-X(0, 0) + X(2, 2), -1.0, 1e-9);
        EXPECT_LT(std::abs(X(1, 1)), 1e-6);
        EXPECT_LT(std::abs(2 * X(1, 2) + X(2, 2)), 1e-6);
    }
}

TEST(SdpSolver, LpInfeasibleAndUnboundedAreDetected) {
    sdp::Problem infeasible;  // x0 + x1 = -1, x >= 0
    infeasible.lpSize = 2;
    infeasible.C = {{0, 0, 0, 1.0}};
    infeasible.A = {{{0, 0, 0, 1.0}, {0, 1, 1, 1.0}}};
    infeasible.b = Eigen::VectorXd::Constant(1, -1.0);
    EXPECT_EQ(sdp::solve(infeasible, sdp::Settings(), nullptr).status, sdp::PRIMAL_INFEASIBLE);

    sdp::Problem unbounded;  // min -x0 s.t. x0 - x1 = 1
    unbounded.lpSize = 2;
    unbounded.C = {{0, 0, 0, -1.0}};
    unbounded.A = {{{0, 0, 0, 1.0}, {0, 1, 1, -1.0}}};
    unbounded.b = Eigen::VectorXd::Constant(1, 1.0);
    EXPECT_EQ(sdp::solve(unbounded, sdp::Settings(), nullptr).status, sdp::DUAL_INFEASIBLE);
}

TEST(SdpSolver, IterationCapIsRespectedAndReported) {
    const Planted p = planted(strictSpec({10, 10}, 40, 5));
    sdp::Settings st;
    st.maxIterations = 3;
    const sdp::Info info = sdp::solve(p.problem, st, nullptr);
    EXPECT_EQ(info.status, sdp::MAX_ITERATIONS) << info.report();
    EXPECT_EQ(info.iterations, 3);
}

// Linearly dependent constraints (A_2 = A_0 + A_1 with consistent b): the Schur complement is
// singular; the ridge must keep the solve going.
TEST(SdpSolver, DependentConstraintsAreHandledByTheSchurRidge) {
    sdp::Problem pb = maxCut(5, cycleEdges(5));
    pb.A.push_back({{0, 0, 0, 1.0}, {0, 1, 1, 1.0}});
    pb.b.conservativeResize(6);
    pb.b[5] = 2.0;
    const sdp::Info info = sdp::solve(pb, sdp::Settings(), nullptr);
    ASSERT_TRUE(info.status == sdp::SOLVED || info.status == sdp::SOLVED_INACCURATE)
        << info.report();
    const double value = (25.0 + 5.0 * std::sqrt(5.0)) / 8.0;
    EXPECT_NEAR(info.primalObjective, -value, 1e-5);
}

TEST(SdpSolver, ResultsAreNeverNaN) {
    const sdp::Problem problems[] = {primalInfeasible(), dualInfeasible(),
                                     planted(strictSpec({5}, 8, 2)).problem};
    for (const sdp::Problem& pb : problems) {
        sdp::Settings st;
        st.maxIterations = 200;
        sdp::Solution sol;
        const sdp::Info info = sdp::solve(pb, st, &sol);
        EXPECT_TRUE(std::isfinite(info.primalObjective) && std::isfinite(info.dualObjective));
        EXPECT_TRUE(sol.y.allFinite());
        for (const auto& X : sol.X) EXPECT_TRUE(X.allFinite());
        for (const auto& Z : sol.Z) EXPECT_TRUE(Z.allFinite());
    }
}

}  // namespace
