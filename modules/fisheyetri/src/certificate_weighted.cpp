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
    std::vector<double> l;                   // the multipliers (upper triangle, row-major n x n)
    std::vector<double> s0, s1;              // per column: the pair entries over |d_ij|^2 (n each)
    Eigen::MatrixXd N, H, Z, raw, rawT, invLen2;  // invLen2: 1 / |d_ij|^2 (0 on the diagonal and for d_ij = 0)
    Eigen::VectorXd b, y;
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    void reserve(int n) {
        if (static_cast<int>(u.size()) >= n) return;
        u.resize(n);
        e1.resize(n);
        e2.resize(n);
        l.resize(static_cast<size_t>(n) * n);
        s0.resize(n);
        s1.resize(n);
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
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(centreScatter(rays), Eigen::EigenvaluesOnly);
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
        orthonormalPair(u, &ws.e1[i], &ws.e2[i]);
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
    ws.rawT = ws.raw.transpose();    // row l, columns 2k, 2k+1: the same entries, a block's pairs contiguous
    // Pair (i, j)'s entry in block i is a_ij = raw(2i.., j) / |d_ij|, so the normal equations'
    // entries are raw products over |d_ij|^2: no square root, and each loop below runs over
    // contiguous columns. N(2i+a, 2i+b) = sum_j rawT(j, 2i+a) rawT(j, 2i+b) / |d_ij|^2 and, for
    // j > i, N(2j+a, 2i+b) = a_ji[a] a_ij[b] = raw(2j+a, i) rawT(j, 2i+b) / |d_ij|^2.
    ws.invLen2.resize(n, n);
    for (int i = 0; i < n; ++i) {
        double* col = ws.invLen2.col(i).data();
        const Eigen::Vector3d& ci = rays.centers[i];
        col[i] = 0.0;
        for (int j = i + 1; j < n; ++j) {
            const double q = (rays.centers[j] - ci).squaredNorm();
            col[j] = q > 0.0 ? 1.0 / q : 0.0;  // a zero baseline contributes nothing
        }
        for (int j = 0; j < i; ++j) col[j] = ws.invLen2(i, j);
    }
    Eigen::MatrixXd& N = ws.N;
    const auto assemble = [&]() {
        N.resize(m, m);  // no allocation when the size is unchanged; the upper triangle is not read
        ws.b.resize(m);
        double trace = 0.0;
        double* s0 = ws.s0.data();
        double* s1 = ws.s1.data();
        for (int i = 0; i < n; ++i) {
            const double* k = ws.invLen2.col(i).data();
            const double* t0 = ws.rawT.col(2 * i).data();
            const double* t1 = ws.rawT.col(2 * i + 1).data();
            double d00 = 0.0, d10 = 0.0, d11 = 0.0;
            for (int j = 0; j < n; ++j) {
                s0[j] = t0[j] * k[j];
                s1[j] = t1[j] * k[j];
                d00 += t0[j] * s0[j];
                d10 += t1[j] * s0[j];
                d11 += t1[j] * s1[j];
            }
            N(2 * i, 2 * i) = d00;
            N(2 * i + 1, 2 * i) = d10;
            N(2 * i + 1, 2 * i + 1) = d11;
            trace += d00 + d11;
            // The lower triangle below the diagonal block (LLT and LDLT read the lower triangle only).
            const double* r = ws.raw.col(i).data();
            double* c0 = N.col(2 * i).data();
            double* c1 = N.col(2 * i + 1).data();
            for (int j = i + 1; j < n; ++j) {
                c0[2 * j] = r[2 * j] * s0[j];
                c0[2 * j + 1] = r[2 * j + 1] * s0[j];
                c1[2 * j] = r[2 * j] * s1[j];
                c1[2 * j + 1] = r[2 * j + 1] * s1[j];
            }
            const Eigen::Vector3d& w = rays.bearings[i];
            ws.b.segment<2>(2 * i) = -Eigen::Vector2d(ws.e1[i].dot(w), ws.e2[i].dot(w));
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
    // l_ij = m_ij / |d_ij| = (a_ij.y_i + a_ji.y_j) / |d_ij| = (raw(2i.., j).y_i + raw(2j.., i).y_j) / |d_ij|^2.
    const double* y = ws.y.data();
    for (int i = 0; i < n; ++i) {
        const double* r = ws.raw.col(i).data();
        const double* t0 = ws.rawT.col(2 * i).data();
        const double* t1 = ws.rawT.col(2 * i + 1).data();
        const double* k = ws.invLen2.col(i).data();
        double* li = ws.l.data() + static_cast<size_t>(i) * n;
        for (int j = i + 1; j < n; ++j)
            li[j] = (t0[j] * y[2 * i] + t1[j] * y[2 * i + 1] + r[2 * j] * y[2 * j] + r[2 * j + 1] * y[2 * j + 1]) * k[j];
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

void symmetricFromUpper(const double* upper, int n, std::vector<double>* full) {
    full->assign(static_cast<size_t>(n) * n, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            (*full)[static_cast<size_t>(i) * n + j] = (*full)[static_cast<size_t>(j) * n + i] = upper[static_cast<size_t>(i) * n + j];
}

bool weightedMultipliersAt(const Rays& rays, const Eigen::Vector3d& x, std::vector<double>* multipliers) {
    const double* l = weightedMultipliers(rays, x);
    if (!l) return false;
    symmetricFromUpper(l, rays.size(), multipliers);
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
