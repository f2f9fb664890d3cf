// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1 with baseline-weighted least-norm multipliers.
#include "certificate_weighted.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

/** Per-thread buffers, grown to the largest n seen. */
struct WeightedWorkspace {
    std::vector<Eigen::Vector3d> u, a;  // a: the column entries of each pair, two per pair
    std::vector<double> l;
    Eigen::MatrixXd N;
    Eigen::VectorXd b, y;
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    void reserve(int n) {
        if (static_cast<int>(u.size()) >= n) return;
        u.resize(n);
        a.resize(static_cast<size_t>(n) * n);
        l.resize(static_cast<size_t>(n) * n);
    }
};

}  // namespace

bool nearlyCollinearCentres(const Rays& rays, double ratio) {
    const int n = rays.size();
    if (n < 3) return false;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& c : rays.centers) mean += c;
    mean /= n;
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& c : rays.centers) S.noalias() += (c - mean) * (c - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(S, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d e = eig.eigenvalues();  // ascending
    return e(2) > 0.0 && e(1) < ratio * ratio * e(2);
}

CertificateBound weightedLagrangianBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options,
                                           CertificateStats* stats) {
    const int n = rays.size();
    if (n < 3 || !x.allFinite()) return CertificateBound();
    thread_local WeightedWorkspace ws;
    ws.reserve(n);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r = d.norm();
        if (!(r > 0.0)) return CertificateBound();
        ws.u[i] = d / r;
    }
    // Unknowns m_ij = l_ij |d_ij|. Pair (i, j)'s column: P_i (d^_ij x u_j) in block i and
    // -P_j (d^_ij x u_i) in block j (d_ji x u_i = -(d_ij x u_i)); right-hand side -P_i w_i.
    const int m = 3 * n;
    const auto project = [](const Eigen::Vector3d& u, const Eigen::Vector3d& v) -> Eigen::Vector3d { return v - u * u.dot(v); };
    Eigen::MatrixXd& N = ws.N;
    N.resize(m, m);  // no allocation when the size is unchanged
    N.setZero();
    ws.b.resize(m);
    for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
            const Eigen::Vector3d dij = rays.centers[j] - rays.centers[i];
            const double len = dij.norm();
            if (!(len > 0.0)) {
                ws.a[static_cast<size_t>(i) * n + j].setZero();
                ws.a[static_cast<size_t>(j) * n + i].setZero();
                continue;
            }
            const Eigen::Vector3d dh = dij / len;
            const Eigen::Vector3d ai = project(ws.u[i], dh.cross(ws.u[j])), aj = -project(ws.u[j], dh.cross(ws.u[i]));
            ws.a[static_cast<size_t>(i) * n + j] = ai;  // entry in block i
            ws.a[static_cast<size_t>(j) * n + i] = aj;  // entry in block j
            N.block<3, 3>(3 * i, 3 * i).noalias() += ai * ai.transpose();
            N.block<3, 3>(3 * j, 3 * j).noalias() += aj * aj.transpose();
            N.block<3, 3>(3 * i, 3 * j).noalias() += ai * aj.transpose();
        }
    }
    double trace = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) N.block<3, 3>(3 * j, 3 * i) = N.block<3, 3>(3 * i, 3 * j).transpose();
        const Eigen::Vector3d& u = ws.u[i];
        // The u_i directions are in the null space of N (every entry of block i is normal to
        // u_i) and the right-hand side has no component there: u_i u_i^T makes N definite
        // without changing the solution.
        N.block<3, 3>(3 * i, 3 * i).noalias() += u * u.transpose();
        ws.b.segment<3>(3 * i) = -project(u, rays.bearings[i]);
        trace += N.block<3, 3>(3 * i, 3 * i).trace();
    }
    // The three remaining null directions (rank 2n - 3): a light Tikhonov term.
    N.diagonal().array() += 1e-12 * trace / m;
    ws.ldlt.compute(N);
    if (ws.ldlt.info() != Eigen::Success) return CertificateBound();
    ws.y = ws.ldlt.solve(ws.b);
    if (!ws.y.allFinite()) return CertificateBound();
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const Eigen::Vector3d dij = rays.centers[j] - rays.centers[i];
            const double len = dij.norm();
            const double mij = ws.a[static_cast<size_t>(i) * n + j].dot(ws.y.segment<3>(3 * i)) +
                               ws.a[static_cast<size_t>(j) * n + i].dot(ws.y.segment<3>(3 * j));
            ws.l[static_cast<size_t>(i) * n + j] = len > 0.0 ? mij / len : 0.0;
        }
    return lagrangianBoundWithMultipliers(rays, x, ws.l.data(), options, stats);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
