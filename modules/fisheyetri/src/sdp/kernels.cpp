// This file is part of the fisheyetri module.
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

void assembleSchur(Impl& w) {
    const Structure& s = w.s;
    w.M.setZero();
    for (size_t j = 0; j < s.blocks.size(); ++j) {
        const PsdBlockPattern& bp = s.blocks[j];
        PsdBlockWork& bw = w.blocks[j];
        const Mat& P = bw.P;
        const Mat& Q = bw.Q;
        Mat& G = bw.G;
        const int n = bp.n;
        const double* val = w.values.data() + bp.slotOffset;
        const int nc = static_cast<int>(bp.cons.size());
        for (int p = 0; p < nc; ++p) {
            const int k = bp.cons[p];
            // G = P A_k Q.
            if (bp.dense[p]) {
                bw.Ak.setZero();
                for (int e = bp.start[p]; e < bp.start[p + 1]; ++e) {
                    bw.Ak(bp.row[e], bp.col[e]) += val[e];
                    if (bp.row[e] != bp.col[e]) bw.Ak(bp.col[e], bp.row[e]) += val[e];
                }
                bw.T1.noalias() = bw.Ak * Q;
                G.noalias() = P * bw.T1;
            } else {
                // Rank-one updates G += v P e_r e_c^T Q (+ the transposed pair), column by column
                // through maps (explicitly vectorized, no temporaries).
                // The first entry assigns (no separate zeroing pass).
                for (int e = bp.start[p]; e < bp.start[p + 1]; ++e) {
                    const int r = bp.row[e], c = bp.col[e];
                    const double v = val[e];
                    const auto pr = P.col(r), pc = P.col(c);
                    const bool first = e == bp.start[p];
                    for (int q = 0; q < n; ++q) {
                        const double s1 = v * Q(c, q), s2 = r == c ? 0.0 : v * Q(r, q);
                        if (first) G.col(q) = s1 * pr + s2 * pc;
                        else G.col(q) += s1 * pr + s2 * pc;
                    }
                }
            }
            // M_lk += <A_l, G> = sum over the upper entries of A_l of (v/2 on the diagonal) *
            // (G + G^T)_rc, for the constraints l >= k of this block: one gather per entry.
            bw.T2 = G + G.transpose();
            const double* h = bw.T2.data();
            const double* sv = w.schurValues.data() + bp.slotOffset;
            const int* pos = bp.pos.data();
            for (int p2 = p; p2 < nc; ++p2) {
                double acc = 0.0;
                for (int e = bp.start[p2]; e < bp.start[p2 + 1]; ++e) acc += sv[e] * h[pos[e]];
                w.M(bp.cons[p2], k) += acc;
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

double maxStepPsd(PsdBlockWork& bw, const Mat& D, const Eigen::LLT<Mat>& chol, double cap) {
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
