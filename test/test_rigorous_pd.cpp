// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The rigorous positive-definiteness test (rigorous_pd.hpp): a Cholesky that succeeds proves
// lambda_min >= -delta, checked against eigenvalues computed in long double, on matrices shifted
// to the edge of definiteness where a double-precision Cholesky succeeds on indefinite matrices.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include "rigorous_pd.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

long double lambdaMinLong(const std::vector<double>& B, int m) {
    MatrixL M(m, m);
    for (int i = 0; i < m; ++i)
        for (int j = 0; j <= i; ++j) M(i, j) = M(j, i) = B[static_cast<size_t>(i) * m + j];
    Eigen::SelfAdjointEigenSolver<MatrixL> eig(M, Eigen::EigenvaluesOnly);
    return eig.eigenvalues()(0);
}

}  // namespace

TEST(RigorousPd, GammaBoundsAreUpperBounds) {
    const long double u = std::numeric_limits<double>::epsilon() / 2.0L;
    for (double k : {1.0, 2.0, 7.0, 48.0, 1000.0, 1e6}) {
        const long double exact = k * u / (1.0L - k * u);
        EXPECT_GE(static_cast<long double>(detail::gammaUpper(k)), exact) << k;
        EXPECT_LE(static_cast<long double>(detail::gammaUpper(k)), exact * (1.0L + 2.0L * k * u + 1e-14L)) << k;
        EXPECT_GE(static_cast<long double>(detail::inflated(1.0, k)), 1.0L + exact) << k;
        EXPECT_LE(static_cast<long double>(detail::deflated(1.0, k)), 1.0L - exact) << k;
    }
    EXPECT_TRUE(std::isinf(detail::gammaUpper(1e17)));
}

// Random symmetric matrices (sizes 3..60, entries spanning 8 orders of magnitude on the
// diagonal) shifted by their own double-precision lambda_min plus a tiny offset: many are
// indefinite by a few ulps and still factor. Whenever the factorization succeeds, the exact
// lambda_min (long double) must be >= -delta.
TEST(RigorousPd, ASuccessfulCholeskyProvesTheEigenvalueBound) {
    std::mt19937_64 rng(2301);
    std::normal_distribution<double> N(0.0, 1.0);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    int successes = 0, indefiniteButFactored = 0, trials = 0;
    double worstUse = 0.0;  // max of -lambda_min / delta over the indefinite ones that factored
    for (int t = 0; t < 600; ++t) {
        const int m = 3 + static_cast<int>(U(rng) * 58);
        std::vector<double> B(static_cast<size_t>(m) * m, 0.0);
        const double spread = std::pow(10.0, 8.0 * U(rng));
        std::vector<double> s(m);
        for (int i = 0; i < m; ++i) s[i] = std::pow(spread, U(rng));
        for (int i = 0; i < m; ++i)
            for (int j = 0; j <= i; ++j) B[static_cast<size_t>(i) * m + j] = N(rng) * std::sqrt(s[i] * s[j]) / m;
        for (int i = 0; i < m; ++i) B[static_cast<size_t>(i) * m + i] = std::abs(B[static_cast<size_t>(i) * m + i]) + s[i];
        const long double lmin = lambdaMinLong(B, m);
        // Shift to the edge: lambda_min + offset, offset of either sign around the round-off level.
        const double smax = *std::max_element(s.begin(), s.end());
        const double offset = (U(rng) - 0.75) * m * 1e-16 * smax * std::pow(10.0, 5.0 * U(rng) - 4.0);
        const double shift = static_cast<double>(lmin) + offset;
        for (int i = 0; i < m; ++i) B[static_cast<size_t>(i) * m + i] -= shift;
        const long double exact = lambdaMinLong(B, m);  // of the shifted B as stored
        std::vector<double> A = B;
        const double delta = detail::choleskyProvesShiftedPd(A.data(), m, 0.0, 0.0);
        ++trials;
        if (!std::isfinite(delta)) continue;
        ++successes;
        EXPECT_GE(exact, -static_cast<long double>(delta)) << "trial " << t << " m " << m;
        if (exact < 0) {
            ++indefiniteButFactored;
            worstUse = std::max(worstUse, static_cast<double>(-exact / delta));
        }
    }
    std::printf("[ rigorous pd ] %d trials, %d factored, %d of them indefinite (delta covered them; worst "
                "-lambda_min / delta = %.2e)\n", trials, successes, indefiniteButFactored, worstUse);
    // The case the bound exists for does occur: 3 of 600 here with the interleaved sums of
    // rigorous_pd.cpp, 5 with one running sum (before session 13).
    EXPECT_GE(indefiniteButFactored, 3);
}

// The entry errors: a stored B within relative error e of the exact M (off the diagonal) proves
// lambda_min(M) >= -delta for every such M; the worst M moves each entry by e |B_ij| against the
// smallest eigenvector's signs.
TEST(RigorousPd, EntryErrorsAreCoveredForTheWorstPerturbation) {
    std::mt19937_64 rng(2302);
    std::normal_distribution<double> N(0.0, 1.0);
    for (int t = 0; t < 100; ++t) {
        const int m = 6 + t % 40;
        std::vector<double> B(static_cast<size_t>(m) * m, 0.0);
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < i; ++j) B[static_cast<size_t>(i) * m + j] = N(rng);
        for (int i = 0; i < m; ++i) B[static_cast<size_t>(i) * m + i] = 0.0;
        const long double lmin = lambdaMinLong(B, m);
        for (int i = 0; i < m; ++i) B[static_cast<size_t>(i) * m + i] = -static_cast<double>(lmin) + 1e-9;
        const double e = 1e-10;
        MatrixL M(m, m);
        for (int i = 0; i < m; ++i)
            for (int j = 0; j <= i; ++j) M(i, j) = M(j, i) = B[static_cast<size_t>(i) * m + j];
        Eigen::SelfAdjointEigenSolver<MatrixL> eig(M);
        const auto v = eig.eigenvectors().col(0);
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < i; ++j) {
                const long double d = -e * std::abs(M(i, j)) * ((v(i) * v(j) > 0) ? 1 : -1) * ((M(i, j) != 0) ? 1 : 0);
                M(i, j) += d;
                M(j, i) += d;
            }
        Eigen::SelfAdjointEigenSolver<MatrixL> worst(M, Eigen::EigenvaluesOnly);
        std::vector<double> A = B;
        const double delta = detail::choleskyProvesShiftedPd(A.data(), m, e, 0.0);
        if (!std::isfinite(delta)) continue;
        EXPECT_GE(worst.eigenvalues()(0), -static_cast<long double>(delta)) << "trial " << t;
    }
}

TEST(RigorousPd, ANonPositivePivotOrANonFiniteEntryProvesNothing) {
    std::vector<double> A = {1.0, 2.0, 2.0, 1.0};  // [[1, 2], [2, 1]] row-major: indefinite
    EXPECT_TRUE(std::isinf(detail::choleskyProvesShiftedPd(A.data(), 2, 0.0, 0.0)));
    A = {1.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 1.0};
    EXPECT_TRUE(std::isinf(detail::choleskyProvesShiftedPd(A.data(), 2, 0.0, 0.0)));
    A = {0.0, 0.0, 0.0, 1.0};
    EXPECT_TRUE(std::isinf(detail::choleskyProvesShiftedPd(A.data(), 2, 0.0, 0.0)));
}

// The factorization itself (its inner products summed in interleaved partial sums since session
// 13): strongly coupled matrices Q diag(lambda) Q^T (Q a random rotation, m = 4..120) that are
// clearly indefinite (lambda_min = -0.02..-0.2, the rest in [0.5, 2]) must never be proven
// positive semi-definite beyond delta, and clearly definite ones (lambda in [0.05, 2]) must factor
// with a delta far below their lambda_min. A wrong sum (a partial sum dropped, a term counted
// twice) fails one side or the other; the near-diagonal matrices above barely notice it.
TEST(RigorousPd, CoupledMatricesAreFactoredRightIndefiniteOnesAreNeverProven) {
    std::mt19937_64 rng(1313);
    std::normal_distribution<double> N(0.0, 1.0);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    int indefinite = 0, definite = 0, provenIndefinite = 0, definiteFactored = 0;
    for (int t = 0; t < 200; ++t) {
        const int m = 4 + static_cast<int>(U(rng) * 117);
        Eigen::MatrixXd X(m, m);
        for (int i = 0; i < m; ++i)
            for (int j = 0; j < m; ++j) X(i, j) = N(rng);
        const Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
        const Eigen::MatrixXd Q = qr.householderQ();
        Eigen::VectorXd lambda(m);
        const bool makeIndefinite = t % 2 == 0;
        for (int i = 0; i < m; ++i) lambda(i) = makeIndefinite ? 0.5 + 1.5 * U(rng) : 0.05 + 1.95 * U(rng);
        if (makeIndefinite) lambda(static_cast<int>(U(rng) * m)) = -(0.02 + 0.18 * U(rng));
        const Eigen::MatrixXd M = Q * lambda.asDiagonal() * Q.transpose();
        std::vector<double> B(static_cast<size_t>(m) * m, 0.0);
        for (int i = 0; i < m; ++i)
            for (int j = 0; j <= i; ++j) B[static_cast<size_t>(i) * m + j] = M(i, j);
        const long double exact = lambdaMinLong(B, m);
        std::vector<double> A = B;
        const double delta = detail::choleskyProvesShiftedPd(A.data(), m, 0.0, 0.0);
        if (makeIndefinite) {
            ++indefinite;
            ASSERT_LT(exact, -0.01L) << "trial " << t;
            if (std::isfinite(delta)) {
                ++provenIndefinite;
                EXPECT_GE(exact, -static_cast<long double>(delta)) << "trial " << t << " m " << m << ": an indefinite matrix proven";
            }
        } else {
            ++definite;
            ASSERT_GT(exact, 0.04L) << "trial " << t;
            EXPECT_TRUE(std::isfinite(delta)) << "trial " << t << " m " << m << ": a definite matrix did not factor";
            if (std::isfinite(delta)) {
                ++definiteFactored;
                EXPECT_LT(delta, 1e-10) << "trial " << t << " m " << m;
                // The factor is a factor: R R^T reproduces B to round-off.
                Eigen::MatrixXd R = Eigen::MatrixXd::Zero(m, m);
                for (int i = 0; i < m; ++i)
                    for (int j = 0; j <= i; ++j) R(i, j) = A[static_cast<size_t>(i) * m + j];
                EXPECT_LT((R * R.transpose() - M).cwiseAbs().maxCoeff(), 1e-12 * m) << "trial " << t << " m " << m;
            }
        }
    }
    std::printf("[ rigorous pd ] coupled: %d indefinite (%d factored, each of which delta must cover), %d definite (%d factored)\n",
                indefinite, provenIndefinite, definite, definiteFactored);
    EXPECT_EQ(definiteFactored, definite);
}

namespace {

// A symmetric Z-matrix with diagonal d and off-diagonal -o (o >= 0) as zMatrixLowerBound() reads
// it (the lower triangle of B) and its smallest eigenvalue in long double.
struct ZMatrix {
    int m = 0;
    std::vector<double> B, d;
};

long double zLambdaMin(const ZMatrix& z) {
    MatrixL M(z.m, z.m);
    for (int i = 0; i < z.m; ++i) {
        M(i, i) = z.d[i];
        for (int j = 0; j < i; ++j) M(i, j) = M(j, i) = z.B[static_cast<size_t>(i) * z.m + j];
    }
    Eigen::SelfAdjointEigenSolver<MatrixL> eig(M, Eigen::EigenvaluesOnly);
    return eig.eigenvalues()(0);
}

}  // namespace

// The Collatz-Wielandt bound (zMatrixLowerBound()) never claims more than lambda_min: random
// Z-matrices (m = 3..60, sparse or dense couplings spanning 6 orders of magnitude, diagonals in
// [0.5, 1.5]), half of them shifted to lambda_min within a few ulps of 0 (where the rounding
// terms decide), every step count from 0 (Gershgorin's row sums) to 500. Also, the bound is not
// vacuous: with 500 steps it comes within 1e-6 of lambda_min on most of them.
TEST(RigorousPd, TheCollatzWielandtBoundNeverClaimsMoreThanTheSmallestEigenvalue) {
    std::mt19937_64 rng(1401);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    int trials = 0, tight = 0, edge = 0, edgeTight = 0;
    std::vector<double> work;
    for (int t = 0; t < 400; ++t) {
        ZMatrix z;
        z.m = 3 + static_cast<int>(U(rng) * 58);
        const int m = z.m;
        z.B.assign(static_cast<size_t>(m) * m, 0.0);
        z.d.resize(m);
        const double density = U(rng) < 0.5 ? 1.0 : 0.2;
        const double scale = 2.0 / m * std::pow(10.0, 3.0 * U(rng) - 2.0);
        for (int i = 0; i < m; ++i) {
            z.d[i] = 0.5 + U(rng);
            for (int j = 0; j < i; ++j)
                if (U(rng) < density) z.B[static_cast<size_t>(i) * m + j] = -scale * std::pow(10.0, -3.0 * U(rng));
        }
        const bool atEdge = t % 2 == 1;
        if (atEdge) {  // d - lambda_min (+ a few ulps either way): lambda_min of the stored matrix near 0
            const double lmin = static_cast<double>(zLambdaMin(z));
            const double offset = (U(rng) - 0.5) * 8.0 * std::numeric_limits<double>::epsilon();
            for (int i = 0; i < m; ++i) z.d[i] -= lmin + offset;
        }
        const long double exact = zLambdaMin(z);
        work.assign(static_cast<size_t>(3) * m, 0.0);
        for (int steps : {0, 1, 2, 8, 40, 500}) {
            const double mu = detail::zMatrixLowerBound(z.B.data(), z.d.data(), m, std::numeric_limits<double>::infinity(), steps,
                                                        work.data());
            ++trials;
            EXPECT_LE(static_cast<long double>(mu), exact) << "trial " << t << " m " << m << " steps " << steps;
            if (steps == 500) {
                tight += mu > exact - 1e-6L;
                edge += atEdge;
                edgeTight += atEdge && mu > exact - 1e-12L;
            }
        }
    }
    std::printf("[ rigorous pd ] Collatz-Wielandt: %d bounds, %d of 400 within 1e-6 of lambda_min after 500 steps, "
                "%d of the %d edge matrices within 1e-12\n", trials, tight, edgeTight, edge);
    EXPECT_GE(tight, 300);
    EXPECT_GE(edgeTight, 20);
}

// It reads only a Z-matrix: a positive off-diagonal entry or a NaN proves nothing; and the
// power steps stop at the target.
TEST(RigorousPd, TheCollatzWielandtBoundRefusesANonZMatrix) {
    std::vector<double> work(9);
    std::vector<double> B = {0.0, 0.0, 0.0, 0.1, 0.0, 0.0, -0.2, -0.3, 0.0}, d = {1.0, 1.0, 1.0};
    EXPECT_TRUE(std::isinf(detail::zMatrixLowerBound(B.data(), d.data(), 3, 1.0, 8, work.data())));
    B[3] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(std::isinf(detail::zMatrixLowerBound(B.data(), d.data(), 3, 1.0, 8, work.data())));
    B[3] = -0.1;
    const double mu = detail::zMatrixLowerBound(B.data(), d.data(), 3, 1.0, 8, work.data());
    EXPECT_GT(mu, 0.4);  // lambda_min of [[1, -.1, -.2], [-.1, 1, -.3], [-.2, -.3, 1]] is about 0.57
    EXPECT_LT(mu, 0.58);
}
