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
    std::vector<Eigen::Vector3d> u, e1, e2;  // u_i and a basis of the plane normal to it
    std::vector<Eigen::Vector2d> a;          // the column entries of each pair in those bases
    std::vector<double> l, invLen;  // the multipliers; 1 / |d_ij| (both triangles; 0 for d_ij = 0)
    Eigen::MatrixXd N, H, Z, raw;
    Eigen::VectorXd b, y;
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    void reserve(int n) {
        if (static_cast<int>(u.size()) >= n) return;
        u.resize(n);
        e1.resize(n);
        e2.resize(n);
        a.resize(static_cast<size_t>(n) * n);
        l.resize(static_cast<size_t>(n) * n);
        invLen.resize(static_cast<size_t>(n) * n);
    }
};

/** Cholesky N = R R^T in place on N's lower triangle (unblocked, column by column: column j minus
 * one matrix-vector product with the columns before it; the upper triangle is neither read nor
 * written). At 2n = 40..80 it is 1.6-1.7x faster than Eigen's blocked LLT (whose small blocks cost
 * more than they save, and which copies N first), on random SPD matrices. False when a pivot is
 * not positive. For the weighted multipliers only: their rounding enters the KKT residual that
 * the decision computes, and no proof rests on this factorization. */
bool choleskyInPlaceUnblocked(Eigen::MatrixXd& N) {
    const Eigen::Index m = N.rows();
    for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Index rest = m - j;
        if (j > 0) N.col(j).tail(rest).noalias() -= N.block(j, 0, rest, j) * N.row(j).head(j).transpose();
        const double p = N(j, j);
        if (!(p > 0.0) || !std::isfinite(p)) return false;
        const double d = std::sqrt(p);
        N(j, j) = d;
        N.col(j).tail(rest - 1) *= 1.0 / d;
    }
    return true;
}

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

namespace {

/** The weighted least-norm multipliers at x in the upper triangle (i < j) of the returned
 * row-major n x n array (per-thread, valid until the next call; the rest is not set), or null
 * when there are none (n < 3, x on a centre, the normal equations not solved). */
const double* weightedMultipliers(const Rays& rays, const Eigen::Vector3d& x) {
    const int n = rays.size();
    if (n < 3 || !x.allFinite()) return nullptr;
    thread_local WeightedWorkspace ws;
    ws.reserve(n);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r = d.norm();
        if (!(r > 0.0)) return nullptr;
        ws.u[i] = d / r;
    }
    // Unknowns m_ij = l_ij |d_ij|. Pair (i, j)'s column: P_i (d^_ij x u_j) in block i and
    // -P_j (d^_ij x u_i) = P_j (d^_ji x u_i) in block j; right-hand side -P_i w_i. Each block in a
    // basis (e1_i, e2_i) of the plane normal to u_i: 2n equations.
    // The entries E_k^T (d_kl x u_l) (k != l, E_k = [e1_k, e2_k]) of every ordered pair come from one
    // (2n x 6)(6 x n) product: with centres taken about their mean cbar (c~ = c - cbar, d_kl =
    // c~_l - c~_k), e.(d_kl x u_l) = e.(c~_l x u_l) + u_l.(c~_k x e), i.e. H_k^T z_l with H_k =
    // [E_k; c~_k x E_k] (6 x 2) and z_l = (c~_l x u_l, u_l). Any rounding here only moves the
    // multipliers, whose KKT residual the decision computes from scratch (header).
    const int m = 2 * n;
    Eigen::Vector3d cbar = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) cbar += rays.centers[i];
    cbar /= n;
    ws.H.resize(m, 6);
    ws.Z.resize(6, n);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& u = ws.u[i];
        const Eigen::Vector3d t = std::abs(u.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
        ws.e1[i] = u.cross(t).normalized();
        ws.e2[i] = u.cross(ws.e1[i]);
        const Eigen::Vector3d c = rays.centers[i] - cbar;
        ws.H.block<1, 3>(2 * i, 0) = ws.e1[i].transpose();
        ws.H.block<1, 3>(2 * i + 1, 0) = ws.e2[i].transpose();
        ws.H.block<1, 3>(2 * i, 3) = c.cross(ws.e1[i]).transpose();
        ws.H.block<1, 3>(2 * i + 1, 3) = c.cross(ws.e2[i]).transpose();
        ws.Z.block<3, 1>(0, i) = c.cross(u);
        ws.Z.block<3, 1>(3, i) = u;
    }
    ws.raw.resize(m, n);
    ws.raw.noalias() = ws.H * ws.Z;  // column l, rows 2k, 2k+1: E_k^T (d_kl x u_l)
    Eigen::MatrixXd& N = ws.N;
    const auto assemble = [&]() {
        N.resize(m, m);  // no allocation when the size is unchanged; the upper triangle is not read
        ws.b.resize(m);
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) {
                const double len = (rays.centers[j] - rays.centers[i]).norm();
                ws.invLen[static_cast<size_t>(i) * n + j] = ws.invLen[static_cast<size_t>(j) * n + i] = len > 0.0 ? 1.0 / len : 0.0;
            }
        for (int i = 0; i < n; ++i) {
            Eigen::Matrix2d Nii = Eigen::Matrix2d::Zero();
            for (int j = 0; j < n; ++j) {
                if (j == i) continue;
                // A zero baseline contributes nothing (1/|d_ij| stored as 0).
                const Eigen::Vector2d a = ws.raw.block<2, 1>(2 * i, j) * ws.invLen[static_cast<size_t>(i) * n + j];
                ws.a[static_cast<size_t>(i) * n + j] = a;  // pair (i, j)'s entry in block i
                Nii.noalias() += a * a.transpose();
            }
            N.block<2, 2>(2 * i, 2 * i) = Nii;
        }
        // The lower triangle off the diagonal blocks (LLT and LDLT read the lower triangle only).
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                N.block<2, 2>(2 * j, 2 * i).noalias() = ws.a[static_cast<size_t>(j) * n + i] * ws.a[static_cast<size_t>(i) * n + j].transpose();
        double trace = 0.0;
        for (int i = 0; i < n; ++i) {
            const Eigen::Vector3d& w = rays.bearings[i];
            ws.b.segment<2>(2 * i) = -Eigen::Vector2d(ws.e1[i].dot(w), ws.e2[i].dot(w));
            trace += N.block<2, 2>(2 * i, 2 * i).trace();
        }
        // Rank 2n - 3 at a stationary point: a light Tikhonov term for the three null directions.
        N.diagonal().array() += 1e-12 * trace / m;
    };
    assemble();
    // Cholesky first, in place on N's lower triangle (choleskyInPlaceUnblocked()), solved in place
    // in y; when a pivot is lost, N is rebuilt and the pivoted LDLT (about twice as slow) takes it.
    ws.y = ws.b;
    if (choleskyInPlaceUnblocked(N)) {
        N.triangularView<Eigen::Lower>().solveInPlace(ws.y);
        N.triangularView<Eigen::Lower>().transpose().solveInPlace(ws.y);
    } else {
        assemble();
        ws.ldlt.compute(N);
        if (ws.ldlt.info() != Eigen::Success) return nullptr;
        ws.y = ws.ldlt.solve(ws.b);
    }
    if (!ws.y.allFinite()) return nullptr;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const double mij = ws.a[static_cast<size_t>(i) * n + j].dot(ws.y.segment<2>(2 * i)) +
                               ws.a[static_cast<size_t>(j) * n + i].dot(ws.y.segment<2>(2 * j));
            ws.l[static_cast<size_t>(i) * n + j] = mij * ws.invLen[static_cast<size_t>(i) * n + j];
        }
    return ws.l.data();
}

}  // namespace

CertificateBound weightedLagrangianBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options,
                                           CertificateStats* stats) {
    const double* l = weightedMultipliers(rays, x);
    if (!l) return CertificateBound();
    return lagrangianBoundWithMultipliers(rays, x, l, options, stats);
}

bool weightedMultipliersAt(const Rays& rays, const Eigen::Vector3d& x, std::vector<double>* multipliers) {
    const double* l = weightedMultipliers(rays, x);
    if (!l) return false;
    const int n = rays.size();
    multipliers->assign(static_cast<size_t>(n) * n, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            (*multipliers)[static_cast<size_t>(i) * n + j] = (*multipliers)[static_cast<size_t>(j) * n + i] =
                l[static_cast<size_t>(i) * n + j];
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
