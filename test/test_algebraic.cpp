// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The algebraic estimate (algebraic.hpp): its trig-free conditioning bound and its unrolled Cholesky solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "algebraic.hpp"
#include "linalg.hpp"

namespace detail = cv::fisheyetri::detail;

// Rays from random centres whose bearings spread by up to `spread` rad around one direction,
// from 1e-9 rad (parallel to round-off) to 0.3 rad: the conditioning of the normal matrix spans
// about 1e-18 to 1e-2. Against the iterative eigen-solver's conditioning (accurate to ~eps):
// no ray set is called well conditioned below the tolerance, none far above it is called
// degenerate, and the reported conditioning never exceeds the exact one (it is the exact one
// or its lower bound det / trace^3).
TEST(Algebraic, DegenerateDecisionAgreesWithTheExactConditioningFromParallelToWideRays) {
    std::mt19937 rng(5);
    std::normal_distribution<double> N;
    std::uniform_real_distribution<double> U(-9.0, std::log10(0.3));
    int degenerate = 0, conditioned = 0;
    for (double tol : {1e-12, 1e-8, 1e-4}) {
        for (int trial = 0; trial < 3000; ++trial) {
            const int n = 2 + trial % 4;
            const double spread = std::pow(10.0, U(rng));
            const Eigen::Vector3d axis = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized();
            detail::PointProblem problem;
            for (int i = 0; i < n; ++i) {
                const Eigen::Vector3d tilt = Eigen::Vector3d(N(rng), N(rng), N(rng)) * spread;
                problem.rays.centers.emplace_back(N(rng), N(rng), N(rng));
                problem.rays.bearings.push_back((axis + tilt).normalized());
            }
            Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
            for (const Eigen::Vector3d& w : problem.rays.bearings) A += Eigen::Matrix3d::Identity() - w * w.transpose();
            const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A, Eigen::EigenvaluesOnly);
            const double exact = std::max(eig.eigenvalues()(0), 0.0) / eig.eigenvalues()(2);
            detail::AlgebraicStats stats;
            detail::solveAlgebraic(problem, tol, &stats);
            const double slack = 1e-13;  // the eigenvalues' round-off relative to lambda_max
            if (!stats.degenerate) {
                ++conditioned;
                EXPECT_GT(exact, tol - slack) << "n " << n << " spread " << spread << " tol " << tol;
            } else {
                ++degenerate;
            }
            if (exact > 10.0 * tol + slack) EXPECT_FALSE(stats.degenerate) << "n " << n << " spread " << spread;
            EXPECT_LE(stats.conditioning, exact * (1.0 + 1e-9) + slack) << "n " << n << " spread " << spread;
        }
    }
    EXPECT_GT(degenerate, 1000);
    EXPECT_GT(conditioned, 1000);
}

// The algebraic start's unrolled Cholesky solve is Eigen's LLT<Matrix3d>::solve bit for bit (the
// start of every local solver is unchanged by it), on normal matrices from parallel to wide rays
// and on random positive definite matrices; both refuse the same matrices.
TEST(Algebraic, UnrolledCholeskySolveIsEigensLltBitForBit) {
    std::mt19937 rng(9);
    std::normal_distribution<double> N;
    std::uniform_real_distribution<double> U(-9.0, 0.0);
    int solved = 0, refused = 0;
    for (int trial = 0; trial < 200000; ++trial) {
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
        if (trial % 4 == 3) {
            Eigen::Matrix3d B;
            for (int i = 0; i < 9; ++i) B(i) = N(rng);
            A = B * B.transpose();
            A = (0.5 * (A + A.transpose())).eval();
            if (trial % 8 == 7) A(2, 2) = -A(2, 2);  // indefinite: both must refuse
            rhs = Eigen::Vector3d(N(rng), N(rng), N(rng));
        } else {
            const double spread = std::pow(10.0, U(rng));
            const Eigen::Vector3d axis = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized();
            for (int i = 0; i < 2 + trial % 5; ++i) {
                const Eigen::Vector3d w = (axis + spread * Eigen::Vector3d(N(rng), N(rng), N(rng))).normalized();
                const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - w * w.transpose();
                A += P;
                rhs += P * Eigen::Vector3d(N(rng), N(rng), N(rng));
            }
        }
        const Eigen::LLT<Eigen::Matrix3d> llt(A);
        Eigen::Vector3d x;
        const bool ok = detail::lltSolve3(A, rhs, &x);
        ASSERT_EQ(ok, llt.info() == Eigen::Success) << "trial " << trial;
        if (!ok) {
            ++refused;
            continue;
        }
        ++solved;
        const Eigen::Vector3d e = llt.solve(rhs);
        ASSERT_TRUE(x(0) == e(0) && x(1) == e(1) && x(2) == e(2)) << "trial " << trial;
    }
    EXPECT_GT(solved, 150000);
    EXPECT_GT(refused, 1000);
}
