// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Generators of SDPs with known optima for the solver tests (seeded, deterministic).
#ifndef FISHEYETRI_TEST_SDP_TEST_PROBLEMS_HPP
#define FISHEYETRI_TEST_SDP_TEST_PROBLEMS_HPP

#include "sdp/sdp.hpp"

#include <Eigen/Dense>

#include <random>
#include <utility>
#include <vector>

namespace sdptest {

namespace sdp = cv::fisheyetri::sdp;
using Edges = std::vector<std::pair<int, int>>;

/// Edges of the cycle C_n.
inline Edges cycleEdges(int n) {
    Edges e;
    for (int i = 0; i < n; ++i) e.emplace_back(i, (i + 1) % n);
    return e;
}

/// Edges of the Petersen graph: outer 5-cycle, inner pentagram, spokes.
inline Edges petersenEdges() {
    Edges e;
    for (int i = 0; i < 5; ++i) {
        e.emplace_back(i, (i + 1) % 5);
        e.emplace_back(5 + i, 5 + (i + 2) % 5);
        e.emplace_back(i, 5 + i);
    }
    return e;
}

/// Lovasz theta as (P): min <-J, X> s.t. tr X = 1, X_ij = 0 on edges, X psd; optimum -theta.
inline sdp::Problem lovaszTheta(int n, const Edges& edges) {
    sdp::Problem pb;
    pb.psdBlockSizes = {n};
    for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j) pb.C.push_back({0, i, j, -1.0});
    std::vector<sdp::Entry> trace;
    for (int i = 0; i < n; ++i) trace.push_back({0, i, i, 1.0});
    pb.A.push_back(trace);
    for (const auto& e : edges) pb.A.push_back({{0, e.first, e.second, 1.0}});
    pb.b = Eigen::VectorXd::Zero(pb.numConstraints());
    pb.b[0] = 1.0;
    return pb;
}

/// Goemans-Williamson max-cut relaxation as (P): min <-L/4, X> s.t. diag X = 1; optimum -value.
inline sdp::Problem maxCut(int n, const Edges& edges) {
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
    for (const auto& e : edges) {
        L(e.first, e.first) += 1;
        L(e.second, e.second) += 1;
        L(e.first, e.second) -= 1;
        L(e.second, e.first) -= 1;
    }
    sdp::Problem pb;
    pb.psdBlockSizes = {n};
    for (int i = 0; i < n; ++i)
        for (int j = i; j < n; ++j)
            if (L(i, j) != 0.0) pb.C.push_back({0, i, j, -0.25 * L(i, j)});
    for (int i = 0; i < n; ++i) pb.A.push_back({{0, i, i, 1.0}});
    pb.b = Eigen::VectorXd::Ones(n);
    return pb;
}

/// What a planted problem is built from.
struct PlantedSpec {
    std::vector<int> sizes;        ///< PSD block sizes
    std::vector<int> rankX;        ///< rank of X*_j
    std::vector<int> rankZ;        ///< rank of Z*_j (rankX + rankZ = n: strictly complementary)
    int lpSize = 0;
    int lpPositiveX = 0;           ///< x*_i > 0 for i < lpPositiveX
    int lpPositiveZ = 0;           ///< z*_i > 0 for the last lpPositiveZ entries
    int m = 10;                    ///< constraints
    int entriesPerConstraint = 6;  ///< random entries per A_k
    unsigned seed = 1;
};

/// A problem with a planted optimal pair: X* = U D U^T and Z* = V E V^T on complementary
/// eigenspaces, y* random, C = sum y*_k A_k + Z*, b = A(X*). Optimum <C, X*> = b^T y*.
struct Planted {
    sdp::Problem problem;
    double optimum = 0.0;
};

/// With @p fixedA the constraint matrices are taken from there (same structure and values for a
/// family of problems that differ in b and C only).
inline Planted planted(const PlantedSpec& spec,
                       const std::vector<std::vector<sdp::Entry>>* fixedA = nullptr) {
    std::mt19937 rng(spec.seed);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> unif(0.5, 2.0);
    const int nb = static_cast<int>(spec.sizes.size());
    std::vector<Eigen::MatrixXd> Xs(nb), Zs(nb);
    for (int j = 0; j < nb; ++j) {
        const int n = spec.sizes[j];
        Eigen::MatrixXd R(n, n);
        for (int c = 0; c < n; ++c)
            for (int r = 0; r < n; ++r) R(r, c) = normal(rng);
        Eigen::HouseholderQR<Eigen::MatrixXd> qr(R);
        Eigen::MatrixXd Q = qr.householderQ();
        Xs[j] = Eigen::MatrixXd::Zero(n, n);
        Zs[j] = Eigen::MatrixXd::Zero(n, n);
        for (int i = 0; i < spec.rankX[j]; ++i) Xs[j] += unif(rng) * Q.col(i) * Q.col(i).transpose();
        for (int i = 0; i < spec.rankZ[j]; ++i)
            Zs[j] += unif(rng) * Q.col(n - 1 - i) * Q.col(n - 1 - i).transpose();
    }
    Eigen::VectorXd xlp = Eigen::VectorXd::Zero(spec.lpSize), zlp = xlp;
    for (int i = 0; i < spec.lpPositiveX; ++i) xlp[i] = unif(rng);
    for (int i = 0; i < spec.lpPositiveZ; ++i) zlp[spec.lpSize - 1 - i] = unif(rng);

    Planted out;
    sdp::Problem& pb = out.problem;
    pb.psdBlockSizes = spec.sizes;
    pb.lpSize = spec.lpSize;
    const int nbTotal = nb + (spec.lpSize > 0 ? 1 : 0);
    std::uniform_int_distribution<int> pickBlock(0, nbTotal - 1);
    if (fixedA) {
        pb.A = *fixedA;
    } else {
        for (int k = 0; k < spec.m; ++k) {
            std::vector<sdp::Entry> Ak;
            for (int t = 0; t < spec.entriesPerConstraint; ++t) {
                const int blk = pickBlock(rng);
                const int n = blk == nb ? spec.lpSize : spec.sizes[blk];
                std::uniform_int_distribution<int> pick(0, n - 1);
                const int r = pick(rng), c = blk == nb ? r : pick(rng);
                Ak.push_back({blk, r, c, normal(rng)});
            }
            pb.A.push_back(Ak);
        }
    }
    const int m = pb.numConstraints();
    Eigen::VectorXd y(m);
    pb.b.resize(m);
    std::vector<Eigen::MatrixXd> Cs = Zs;
    Eigen::VectorXd clp = zlp;
    for (int k = 0; k < m; ++k) {
        y[k] = normal(rng);
        double bk = 0.0;
        for (const sdp::Entry& e : pb.A[k]) {
            const int r = e.row, c = e.col;
            const double v = e.value;
            if (e.block == nb) {
                bk += v * xlp[r];
                clp[r] += y[k] * v;
            } else {
                bk += (r == c ? 1.0 : 2.0) * v * Xs[e.block](r, c);
                Cs[e.block](r, c) += y[k] * v;
                if (r != c) Cs[e.block](c, r) += y[k] * v;
            }
        }
        pb.b[k] = bk;
    }
    for (int j = 0; j < nb; ++j)
        for (int r = 0; r < spec.sizes[j]; ++r)
            for (int c = r; c < spec.sizes[j]; ++c)
                if (Cs[j](r, c) != 0.0) pb.C.push_back({j, r, c, Cs[j](r, c)});
    for (int i = 0; i < spec.lpSize; ++i)
        if (clp[i] != 0.0) pb.C.push_back({nb, i, i, clp[i]});
    out.optimum = pb.b.dot(y);
    return out;
}

/// Same-shaped planted spec with all blocks strictly complementary of the given rank split.
inline PlantedSpec strictSpec(std::vector<int> sizes, int m, unsigned seed) {
    PlantedSpec s;
    s.sizes = sizes;
    for (int n : sizes) {
        s.rankX.push_back(n / 2);
        s.rankZ.push_back(n - n / 2);
    }
    s.m = m;
    s.seed = seed;
    return s;
}

}  // namespace sdptest

#endif  // FISHEYETRI_TEST_SDP_TEST_PROBLEMS_HPP
