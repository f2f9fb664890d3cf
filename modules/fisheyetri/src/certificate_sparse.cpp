// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1 with weighted least-norm multipliers restricted to a pattern (certificate_sparse.hpp).
#include "certificate_sparse.hpp"

#include "certificate_weighted.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

using Blocks = std::vector<Eigen::Matrix2d, Eigen::aligned_allocator<Eigen::Matrix2d>>;
using Vec2s = std::vector<Eigen::Vector2d, Eigen::aligned_allocator<Eigen::Vector2d>>;

/** Per-thread buffers, grown to the largest n (and pattern) seen. */
struct SparseWorkspace {
    std::vector<Eigen::Vector3d> u, e1, e2;  // u_i and a basis of the plane normal to it (view index)
    Blocks R;         // N, then its factor, by rank: block (p, q) at p n + q, q in [first[p], p]
    Blocks diagInv;   // R_pp^{-1} (lower triangular), by rank
    Vec2s y;          // right-hand side, then the solution, by rank
    Vec2s rij, rji;   // per pair of the pattern (its cols index): r_ij = E_i^T (d_ij x u_j), r_ji
    std::vector<double> k;    // per pair: 1 / |d_ij|^2 (0 for a zero baseline)
    std::vector<int> first;   // per rank: the envelope's first block column
    std::vector<double> l;    // the multipliers (row-major n x n, upper triangle; zeros outside P)
    void reserve(int n, int pairs) {
        if (static_cast<int>(u.size()) < n) {
            u.resize(n);
            e1.resize(n);
            e2.resize(n);
            R.resize(static_cast<size_t>(n) * n);
            diagInv.resize(n);
            y.resize(n);
            first.resize(n);
            l.resize(static_cast<size_t>(n) * n);
        }
        if (static_cast<int>(k.size()) < pairs) {
            rij.resize(pairs);
            rji.resize(pairs);
            k.resize(pairs);
        }
    }
};

/** The restricted weighted least-norm multipliers at x (header) in the upper triangle of the
 * returned row-major n x n array (per-thread, valid until the next call; zero outside P), or null
 * when there are none. */
const double* sparseWeightedMultipliers(const Rays& rays, const Eigen::Vector3d& x, const MultiplierPattern& P) {
    const int n = rays.size();
    if (n < 3 || P.n != n || !x.allFinite() || static_cast<int>(P.rowStart.size()) != n + 1 ||
        static_cast<int>(P.rank.size()) != n)
        return nullptr;
    const int pairs = P.pairCount();
    thread_local SparseWorkspace ws;
    ws.reserve(n, pairs);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r = d.norm();
        if (!(r > 0.0)) return nullptr;
        const Eigen::Vector3d u = d / r;
        ws.u[i] = u;
        orthonormalPair(u, &ws.e1[i], &ws.e2[i]);
    }
    // The envelope by rank: non-hubs (ranks < n - hubs) from p - band, hubs from 0.
    const int nonHubs = n - std::max(0, std::min(P.hubs, n));
    const int band = std::max(P.band, 0);
    for (int p = 0; p < n; ++p) {
        ws.first[p] = p < nonHubs ? std::max(0, p - band) : 0;
        Eigen::Matrix2d* row = ws.R.data() + static_cast<size_t>(p) * n;
        for (int q = ws.first[p]; q <= p; ++q) row[q].setZero();
    }
    // Assembly, pair by pair (header): N_ii += k r_ij r_ij^T, N_jj += k r_ji r_ji^T and the
    // coupling block in the lower triangle of the ranks.
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& ci = rays.centers[i];
        const int ri = P.rank[i];
        for (int idx = P.rowStart[i]; idx < P.rowStart[i + 1]; ++idx) {
            const int j = P.cols[idx];
            const int rj = P.rank[j];
            const int hi = std::max(ri, rj), lo = std::min(ri, rj);
            if (lo < ws.first[hi]) return nullptr;  // outside the envelope: not a band + hubs pattern
            const Eigen::Vector3d d = rays.centers[j] - ci;
            const double q = d.squaredNorm();
            const double kk = q > 0.0 ? 1.0 / q : 0.0;  // a zero baseline contributes nothing
            const Eigen::Vector3d vi = d.cross(ws.u[j]);   // d_ij x u_j
            const Eigen::Vector3d vj = ws.u[i].cross(d);   // d_ji x u_i = u_i x d_ij
            const Eigen::Vector2d a(ws.e1[i].dot(vi), ws.e2[i].dot(vi));
            const Eigen::Vector2d c(ws.e1[j].dot(vj), ws.e2[j].dot(vj));
            ws.rij[idx] = a;
            ws.rji[idx] = c;
            ws.k[idx] = kk;
            const Eigen::Vector2d ka = kk * a, kc = kk * c;
            Eigen::Matrix2d* R = ws.R.data();
            R[static_cast<size_t>(ri) * n + ri].noalias() += ka * a.transpose();
            R[static_cast<size_t>(rj) * n + rj].noalias() += kc * c.transpose();
            if (ri > rj) R[static_cast<size_t>(ri) * n + rj].noalias() += ka * c.transpose();
            else R[static_cast<size_t>(rj) * n + ri].noalias() += kc * a.transpose();
        }
    }
    double trace = 0.0;
    for (int p = 0; p < n; ++p) trace += ws.R[static_cast<size_t>(p) * n + p].trace();
    const double eps = 1e-12 * trace / (2 * n);
    for (int p = 0; p < n; ++p) {
        Eigen::Matrix2d& D = ws.R[static_cast<size_t>(p) * n + p];
        D(0, 0) += eps;
        D(1, 1) += eps;
        const Eigen::Vector3d& w = rays.bearings[P.order[p]];
        ws.y[p] = -Eigen::Vector2d(ws.e1[P.order[p]].dot(w), ws.e2[P.order[p]].dot(w));
    }
    // Envelope Cholesky N = R R^T in place, row by row (header), with the forward solve R z = b
    // folded in (z_p needs row p of R and the z_q before it).
    for (int p = 0; p < n; ++p) {
        Eigen::Matrix2d* Rp = ws.R.data() + static_cast<size_t>(p) * n;
        const int fp = ws.first[p];
        Eigen::Vector2d z = ws.y[p];
        for (int q = fp; q < p; ++q) {
            const Eigen::Matrix2d* Rq = ws.R.data() + static_cast<size_t>(q) * n;
            Eigen::Matrix2d S = Rp[q];
            for (int s = std::max(fp, ws.first[q]); s < q; ++s) S.noalias() -= Rp[s] * Rq[s].transpose();
            Rp[q].noalias() = S * ws.diagInv[q].transpose();
            z.noalias() -= Rp[q] * ws.y[q];
        }
        Eigen::Matrix2d D = Rp[p];
        for (int s = fp; s < p; ++s) D.noalias() -= Rp[s] * Rp[s].transpose();
        // 2 x 2 Cholesky of D (its lower triangle) and the inverse of the factor.
        const double a = D(0, 0);
        if (!(a > 0.0) || !std::isfinite(a)) return nullptr;
        const double l00 = std::sqrt(a), l10 = D(1, 0) / l00;
        const double b = D(1, 1) - l10 * l10;
        if (!(b > 0.0) || !std::isfinite(b)) return nullptr;
        const double l11 = std::sqrt(b);
        Rp[p] << l00, 0.0, l10, l11;
        Eigen::Matrix2d& inv = ws.diagInv[p];
        inv << 1.0 / l00, 0.0, -l10 / (l00 * l11), 1.0 / l11;
        ws.y[p] = inv * z;
    }
    // Backward solve R^T y = z: y_p = R_pp^{-T} y_p, then subtracted from the rows before p through
    // row p's blocks (a column sweep of R^T).
    for (int p = n - 1; p >= 0; --p) {
        const Eigen::Matrix2d* Rp = ws.R.data() + static_cast<size_t>(p) * n;
        const Eigen::Vector2d yp = ws.diagInv[p].transpose() * ws.y[p];
        ws.y[p] = yp;
        for (int q = ws.first[p]; q < p; ++q) ws.y[q].noalias() -= Rp[q].transpose() * yp;
    }
    for (int p = 0; p < n; ++p)
        if (!ws.y[p].allFinite()) return nullptr;
    // l_ij = k_ij (r_ij.y_i + r_ji.y_j), zero outside P.
    std::fill(ws.l.begin(), ws.l.begin() + static_cast<size_t>(n) * n, 0.0);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector2d& yi = ws.y[P.rank[i]];
        double* li = ws.l.data() + static_cast<size_t>(i) * n;
        for (int idx = P.rowStart[i]; idx < P.rowStart[i + 1]; ++idx) {
            const int j = P.cols[idx];
            li[j] = (ws.rij[idx].dot(yi) + ws.rji[idx].dot(ws.y[P.rank[j]])) * ws.k[idx];
        }
    }
    return ws.l.data();
}

}  // namespace

CertificateBound sparseWeightedLagrangianBoundAt(const Rays& rays, const Eigen::Vector3d& x, const MultiplierPattern& pattern,
                                                 const CertificateOptions& options, CertificateStats* stats) {
    const double* l = sparseWeightedMultipliers(rays, x, pattern);
    if (!l) return CertificateBound();
    // The two decisions give the same bits (certificate.hpp); the dense one is faster on a nearly
    // full pattern (header).
    const long n = rays.size(), all = n * (n - 1) / 2;
    if (3L * pattern.pairCount() > 2L * all) return lagrangianBoundWithMultipliers(rays, x, l, options, stats);
    return lagrangianBoundWithPattern(rays, x, l, pattern, options, stats);
}

bool sparseWeightedMultipliersAt(const Rays& rays, const Eigen::Vector3d& x, const MultiplierPattern& pattern,
                                 std::vector<double>* multipliers) {
    const double* l = sparseWeightedMultipliers(rays, x, pattern);
    if (!l) return false;
    symmetricFromUpper(l, rays.size(), multipliers);
    return true;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
