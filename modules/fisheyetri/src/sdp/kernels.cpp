// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Linear operators A, A^T, the Schur complement and exact step lengths.
#include "kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

void loadScaledData(const Problem& pb, bool scaling, Impl& w) {
    const Structure& s = w.s;
    std::fill(w.values.begin(), w.values.end(), 0.0);
    for (int k = 0; k < s.m; ++k)
        for (int u = s.userStart[k]; u < s.userStart[k + 1]; ++u)
            w.values[s.userSlot[u]] += pb.A[k][u - s.userStart[k]].value;

    // Row norms ||A_k||_F (an off-diagonal stored entry counts twice).
    w.rowScale.setZero();
    for (const PsdBlockPattern& bp : s.blocks) {
        for (size_t p = 0; p < bp.cons.size(); ++p) {
            double acc = 0.0;
            for (int e = bp.start[p]; e < bp.start[p + 1]; ++e) {
                const double v = w.values[bp.slotOffset + e];
                acc += (bp.row[e] == bp.col[e] ? 1.0 : 2.0) * v * v;
            }
            w.rowScale[bp.cons[p]] += acc;
        }
    }
    for (int k = 0; k < s.m; ++k)
        for (int e = s.lp.rowStart[k]; e < s.lp.rowStart[k + 1]; ++e) {
            const double v = w.values[s.lp.slotOffset + e];
            w.rowScale[k] += v * v;
        }
    for (int k = 0; k < s.m; ++k) {
        const double r = std::sqrt(w.rowScale[k]);
        w.rowScale[k] = (scaling && r > 0.0) ? r : 1.0;
    }
    for (const PsdBlockPattern& bp : s.blocks)
        for (size_t p = 0; p < bp.cons.size(); ++p) {
            const double inv = 1.0 / w.rowScale[bp.cons[p]];
            for (int e = bp.start[p]; e < bp.start[p + 1]; ++e) w.values[bp.slotOffset + e] *= inv;
        }
    for (int k = 0; k < s.m; ++k) {
        const double inv = 1.0 / w.rowScale[k];
        for (int e = s.lp.rowStart[k]; e < s.lp.rowStart[k + 1]; ++e)
            w.values[s.lp.slotOffset + e] *= inv;
    }

    w.normB = pb.b.norm();
    w.b = pb.b.cwiseQuotient(w.rowScale);
    w.scaleB = scaling ? std::max(1.0, w.b.norm()) : 1.0;
    w.b /= w.scaleB;

    const int nb = static_cast<int>(w.blocks.size());
    for (PsdBlockWork& bw : w.blocks) bw.C.setZero();
    w.lp.c.setZero();
    for (const Entry& e : pb.C) {
        if (e.block == nb) {
            w.lp.c[e.row] += e.value;
        } else {
            Mat& C = w.blocks[e.block].C;
            C(e.row, e.col) += e.value;
            if (e.row != e.col) C(e.col, e.row) += e.value;
        }
    }
    double c2 = w.lp.c.squaredNorm();
    for (const PsdBlockWork& bw : w.blocks) c2 += bw.C.squaredNorm();
    w.normC = std::sqrt(c2);
    w.scaleC = scaling ? std::max(1.0, w.normC) : 1.0;
    for (PsdBlockWork& bw : w.blocks) bw.C /= w.scaleC;
    w.lp.c /= w.scaleC;

    for (const PsdBlockPattern& bp : s.blocks)
        for (size_t e = 0; e < bp.row.size(); ++e)
            w.schurValues[bp.slotOffset + e] =
                (bp.row[e] == bp.col[e] ? 0.5 : 1.0) * w.values[bp.slotOffset + e];

    // Column-ordered copy of the LP values for the Schur step.
    for (size_t i = 0; i < s.lp.colSlot.size(); ++i)
        w.lp.colVal[i] = w.values[s.lp.slotOffset + s.lp.colSlot[i]];
}

void applyA(const Impl& w, BlockMember q, LpMember qlp, Vec& out) {
    const Structure& s = w.s;
    out.setZero();
    for (size_t j = 0; j < s.blocks.size(); ++j) {
        const PsdBlockPattern& bp = s.blocks[j];
        const Mat& Q = w.blocks[j].*q;
        const double* val = w.values.data() + bp.slotOffset;
        for (size_t p = 0; p < bp.cons.size(); ++p) {
            double acc = 0.0;
            for (int e = bp.start[p]; e < bp.start[p + 1]; ++e) {
                const int r = bp.row[e], c = bp.col[e];
                acc += val[e] * (r == c ? Q(r, r) : Q(r, c) + Q(c, r));
            }
            out[bp.cons[p]] += acc;
        }
    }
    const Vec& x = w.lp.*qlp;
    const double* val = w.values.data() + s.lp.slotOffset;
    for (int k = 0; k < s.m; ++k) {
        double acc = 0.0;
        for (int e = s.lp.rowStart[k]; e < s.lp.rowStart[k + 1]; ++e)
            acc += val[e] * x[s.lp.rowIndex[e]];
        out[k] += acc;
    }
}

void applyAT(Impl& w, const Vec& y, BlockMember sm, LpMember slp) {
    const Structure& s = w.s;
    for (size_t j = 0; j < s.blocks.size(); ++j) {
        const PsdBlockPattern& bp = s.blocks[j];
        Mat& S = w.blocks[j].*sm;
        S.setZero();
        const double* val = w.values.data() + bp.slotOffset;
        for (size_t p = 0; p < bp.cons.size(); ++p) {
            const double yk = y[bp.cons[p]];
            for (int e = bp.start[p]; e < bp.start[p + 1]; ++e) {
                const int r = bp.row[e], c = bp.col[e];
                S(r, c) += yk * val[e];
                if (r != c) S(c, r) += yk * val[e];
            }
        }
    }
    Vec& out = w.lp.*slp;
    out.setZero();
    const double* val = w.values.data() + s.lp.slotOffset;
    for (int k = 0; k < s.m; ++k)
        for (int e = s.lp.rowStart[k]; e < s.lp.rowStart[k + 1]; ++e)
            out[s.lp.rowIndex[e]] += y[k] * val[e];
}

namespace {

// Schur part of a small block (n <= kSmallSchurBlock, N = n(n+1)/2 packed upper positions u):
// with H_v = (P S_v Q) + (P S_v Q)^T for the unit symmetric matrix S_v of position v = (r, c),
// the position kernel K(u, v) = H_v(a, b) at u = (a, b) (the same for every constraint), then
// T = K A (T(:, k) = sum over the entries f of A_k of v_f K(:, u_f)) and
// M_lk = sum over the entries e of A_l of (v_e/2 on the diagonal) T(u_e, k): dense vector
// loops over positions and constraints instead of one product per constraint and scalar
// gathers.
void assembleSchurSmall(Impl& w, const PsdBlockPattern& bp, PsdBlockWork& bw) {
    const int n = bp.n;
    const int nc = static_cast<int>(bp.cons.size());
    const Mat& P = bw.P;
    const Mat& Q = bw.Q;
    Mat& K = bw.Kpos;
    // K(:, v) for v = (r, c), r <= c: column b holds, for a = 0..b,
    // H(a, b) = Q(c, b) P(a, r) + P(b, r) Q(a, c) + [r != c] (Q(r, b) P(a, c) + P(b, c) Q(a, r)).
    for (int c = 0; c < n; ++c)
        for (int r = 0; r <= c; ++r) {
            double* kv = K.data() + static_cast<Eigen::Index>(r + c * (c + 1) / 2) * K.rows();
            const double* Pr = P.data() + static_cast<Eigen::Index>(r) * n;
            const double* Pc = P.data() + static_cast<Eigen::Index>(c) * n;
            const double* Qr = Q.data() + static_cast<Eigen::Index>(r) * n;
            const double* Qc = Q.data() + static_cast<Eigen::Index>(c) * n;
            for (int b = 0; b < n; ++b) {
                double* kb = kv + b * (b + 1) / 2;
                const double s1 = Qc[b], s2 = Pr[b];
                if (r == c) {
                    for (int a = 0; a <= b; ++a) kb[a] = s1 * Pr[a] + s2 * Qc[a];
                } else {
                    const double s3 = Qr[b], s4 = Pc[b];
                    for (int a = 0; a <= b; ++a) kb[a] = s1 * Pr[a] + s2 * Qc[a] + s3 * Pc[a] + s4 * Qr[a];
                }
            }
        }
    const double* val = w.values.data() + bp.slotOffset;
    const double* sv = w.schurValues.data() + bp.slotOffset;
    const int N = static_cast<int>(K.rows());
    for (int p = 0; p < nc; ++p) {
        double* t = bw.Tpos.data() + static_cast<Eigen::Index>(p) * N;
        for (int i = 0; i < N; ++i) t[i] = 0.0;
        for (int f = bp.start[p]; f < bp.start[p + 1]; ++f) {
            const double* kf = K.data() + static_cast<Eigen::Index>(bp.upos[f]) * N;
            const double v = val[f];
            for (int i = 0; i < N; ++i) t[i] += v * kf[i];
        }
    }
    bw.TposT = bw.Tpos.transpose();
    // Row l of the block's part, k <= l, into column l of the scratch S (contiguous stores);
    // then S^T is added to M column by column (M is large: its columns are the cache-friendly
    // direction).
    double* S = w.schurSmall.data();
    for (int p2 = 0; p2 < nc; ++p2) {
        double* row = S + static_cast<Eigen::Index>(p2) * nc;
        const int len = p2 + 1;  // k <= l only
        for (int i = 0; i < len; ++i) row[i] = 0.0;
        for (int e = bp.start[p2]; e < bp.start[p2 + 1]; ++e) {
            const double* te = bw.TposT.data() + static_cast<Eigen::Index>(bp.upos[e]) * nc;
            const double v = sv[e];
            for (int i = 0; i < len; ++i) row[i] += v * te[i];
        }
    }
    for (int p = 0; p < nc; ++p) {
        double* mk = w.M.data() + static_cast<Eigen::Index>(bp.cons[p]) * w.s.m;
        for (int p2 = p; p2 < nc; ++p2) mk[bp.cons[p2]] += S[p + static_cast<Eigen::Index>(p2) * nc];
    }
}

}  // namespace

void assembleSchur(Impl& w) {
    const Structure& s = w.s;
    constexpr int B = kSchurBatch;
    w.M.setZero();
    for (size_t j = 0; j < s.blocks.size(); ++j) {
        const PsdBlockPattern& bp = s.blocks[j];
        PsdBlockWork& bw = w.blocks[j];
        if (bp.small) {
            assembleSchurSmall(w, bp, bw);
            continue;
        }
        const Mat& P = bw.P;
        const Mat& Q = bw.Q;
        Mat& G = bw.G;
        const int n = bp.n;
        const double* val = w.values.data() + bp.slotOffset;
        const double* sv = w.schurValues.data() + bp.slotOffset;
        const int* pos = bp.pos.data();
        const int* posT = bp.posT.data();
        const int* row = bp.row.data();
        const int* col = bp.col.data();
        const int* start = bp.start.data();
        const double* pd = P.data();
        const double* qd = Q.data();
        double* gd = G.data();
        double* H = w.schurH.data();
        const int nc = static_cast<int>(bp.cons.size());
        const int eEnd = start[nc];
        // Constraints in batches of B: for each k of the batch, G = P A_k Q and the gathered
        // values H(e, k) = (G + G^T)(r_e, c_e) for the entries e of the constraints from the
        // batch on (stored by k, contiguous in e); then M_lk = sum_{e in A_l} (v_e/2 on the diagonal) H(e, k) for the B
        // columns at once (a short vector loop per entry instead of a scalar one per pair).
        for (int p0 = 0; p0 < nc; p0 += B) {
            const int nb = std::min(B, nc - p0);
            // G is needed on rows and columns >= lo (the entries of the constraints >= p0).
            const int lo = bp.lo[p0];
            const int len = n - lo;
            const int eStart = start[p0];
            for (int kk = 0; kk < nb; ++kk) {
                const int p = p0 + kk;
                if (bp.dense[p]) {
                    bw.Ak.setZero();
                    for (int e = start[p]; e < start[p + 1]; ++e) {
                        bw.Ak(row[e], col[e]) += val[e];
                        if (row[e] != col[e]) bw.Ak(col[e], row[e]) += val[e];
                    }
                    bw.T1.noalias() = bw.Ak * Q;
                    G.noalias() = P * bw.T1;
                } else {
                    // Column q of G: sum over the entries (r, c, v) of A_k of
                    // v (Q(c, q) P(:, r) + Q(r, q) P(:, c)) (one term when r == c), rows lo..n-1
                    // (plain loops: the compiler vectorizes them).
                    const int e0 = start[p], e1 = start[p + 1];
                    for (int q = lo; q < n; ++q) {
                        double* g = gd + static_cast<Eigen::Index>(q) * n + lo;
                        const double* qc = qd + static_cast<Eigen::Index>(q) * n;  // Q(:, q) = Q(q, :)^T
                        for (int e = e0; e < e1; ++e) {
                            const int r = row[e], c = col[e];
                            const double* pr = pd + static_cast<Eigen::Index>(r) * n + lo;
                            const double s1 = val[e] * qc[c];
                            if (r == c) {
                                if (e == e0)
                                    for (int i = 0; i < len; ++i) g[i] = s1 * pr[i];
                                else
                                    for (int i = 0; i < len; ++i) g[i] += s1 * pr[i];
                            } else {
                                const double* pc = pd + static_cast<Eigen::Index>(c) * n + lo;
                                const double s2 = val[e] * qc[r];
                                if (e == e0)
                                    for (int i = 0; i < len; ++i) g[i] = s1 * pr[i] + s2 * pc[i];
                                else
                                    for (int i = 0; i < len; ++i) g[i] += s1 * pr[i] + s2 * pc[i];
                            }
                        }
                    }
                }
                double* hk = H + static_cast<Eigen::Index>(kk) * (eEnd - eStart) - eStart;
                for (int e = eStart; e < eEnd; ++e) hk[e] = gd[pos[e]] + gd[posT[e]];
            }
            for (int kk = nb; kk < B; ++kk) {
                double* hk = H + static_cast<Eigen::Index>(kk) * (eEnd - eStart) - eStart;
                for (int e = eStart; e < eEnd; ++e) hk[e] = 0.0;
            }
            const Eigen::Index stride = eEnd - eStart;
            for (int p2 = p0; p2 < nc; ++p2) {
                double acc[B] = {};
                for (int e = start[p2]; e < start[p2 + 1]; ++e) {
                    const double v = sv[e];
                    const double* h = H + (e - eStart);
                    for (int kk = 0; kk < B; ++kk) acc[kk] += v * h[kk * stride];
                }
                // M(l, k) for k = cons[p0 + kk]; where l < k (inside the batch) this writes the
                // strict upper triangle, which the factorization does not read.
                double* ml = w.M.data() + bp.cons[p2];
                for (int kk = 0; kk < nb; ++kk)
                    ml[static_cast<Eigen::Index>(bp.cons[p0 + kk]) * s.m] += acc[kk];
            }
        }
    }
    const LpPattern& lp = s.lp;
    for (int i = 0; i < lp.n; ++i) {
        const double di = w.lp.d[i];
        for (int a = lp.colStart[i]; a < lp.colStart[i + 1]; ++a) {
            const double va = di * w.lp.colVal[a];
            for (int c = lp.colStart[i]; c <= a; ++c)
                w.M(lp.colCon[a], lp.colCon[c]) += va * w.lp.colVal[c];
        }
    }
}

namespace {

// Number of eigenvalues below x of the symmetric tridiagonal matrix (diag a, off-diagonal e), by
// the Sturm sequence of its LDL^T pivots (Golub-Van Loan 8.4.1; LAPACK dstebz).
int eigenvaluesBelow(const Vec& a, const Vec& e, double x) {
    int count = 0;
    double q = a[0] - x;
    for (Eigen::Index i = 0;;) {
        if (q < 0.0) ++count;
        if (++i == a.size()) break;
        if (q == 0.0) q = 1e-300;
        q = a[i] - x - e[i - 1] * e[i - 1] / q;
    }
    return count;
}

}  // namespace

double maxStepPsd(PsdBlockWork& bw, const Mat& base, const Mat& D, const Eigen::LLT<Mat>& chol,
                  double cap) {
    // Cheap exit first: if base + cap D is positive definite, so is base + alpha D for every
    // alpha in [0, cap] (convexity): the step reaches the cap. One n^3/3 Cholesky instead of
    // the n^3-scale solves and tridiagonalization below, for the blocks that do not limit it.
    bw.T3 = base + cap * D;
    bw.cholStep.compute(bw.T3);
    if (bw.cholStep.info() == Eigen::Success) return cap;
    bw.T3 = D;
    chol.matrixL().solveInPlace(bw.T3);
    bw.T3.transposeInPlace();
    chol.matrixL().solveInPlace(bw.T3);
    double lo, hi;
    if (bw.n == 1) {
        lo = hi = bw.T3(0, 0);
    } else {
        bw.tri.compute(bw.T3);
        bw.triDiag = bw.tri.diagonal();
        bw.triSub = bw.tri.subDiagonal();
        // alpha_max = -1 / lambda_min; it reaches the cap iff no eigenvalue lies below -1/cap.
        if (eigenvaluesBelow(bw.triDiag, bw.triSub, -1.0 / cap) == 0) return cap;
        // Gershgorin lower bound, then bisection on the Sturm count to relative accuracy 1e-12.
        lo = 0.0;
        for (int i = 0; i < bw.n; ++i) {
            const double r = (i > 0 ? std::abs(bw.triSub[i - 1]) : 0.0) +
                             (i + 1 < bw.n ? std::abs(bw.triSub[i]) : 0.0);
            lo = std::min(lo, bw.triDiag[i] - r);
        }
        hi = -1.0 / cap;
        for (int it = 0; it < 200 && hi - lo > 1e-12 * std::abs(lo); ++it) {
            const double mid = 0.5 * (lo + hi);
            if (eigenvaluesBelow(bw.triDiag, bw.triSub, mid) > 0) hi = mid;
            else lo = mid;
        }
    }
    const double lmin = 0.5 * (lo + hi);
    return lmin < 0.0 ? std::min(cap, -1.0 / lmin) : cap;
}

double maxStepLp(const Vec& x, const Vec& dx) {
    double a = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < x.size(); ++i)
        if (dx[i] < 0.0) a = std::min(a, -x[i] / dx[i]);
    return a;
}

}  // namespace detail
}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv
