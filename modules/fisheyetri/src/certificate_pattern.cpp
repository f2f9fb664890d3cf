// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1's decision on a sparse multiplier pattern (certificate.hpp,
// lagrangianBoundWithPattern()): the dense pair loop's bits in O(|P|) per pass.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "certificate.hpp"
#include "certificate_internal.hpp"
#include "multiplier_pattern.hpp"
#include "rigorous_pd.hpp"
#include "skyline_cholesky.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

using cert1::Workspace;

/** Per-thread buffers of the pattern path (grown to the largest pattern seen, then reused). */
struct PatternWorkspace {
    std::vector<double> lr;         //!< per pair (the pattern's order): |l_ij| ||fl(d_ij)||
    std::vector<double> offDiag;    //!< per pair: the comparison matrix's -m_ij = -inflated(lr, 8)
    std::vector<Eigen::Vector3d> d; //!< per pair: fl(fl(c_j - c_i) l_ij), L's block as fillL() forms it
    /** The pairs by their larger view: view i's partners j < i are lowerPartner[lowerStart[i] ..
     * lowerStart[i + 1]) in ascending j, their pair indices lowerPair[..]. */
    std::vector<int> lowerStart, lowerPartner, lowerPair, fill;
    std::vector<int> firstRank, first3;  //!< the envelopes, in the elimination order
    std::vector<double> rowSum, zWork;
    SkylineMatrix comparison, lagrangian;
};

PatternWorkspace& patternWorkspace() {
    thread_local PatternWorkspace pw;
    return pw;
}

/** choleskyShiftedPdDelta() of a symmetric m x m B given by its diagonal (diagonal(i)) and its
 * lower triangle's structurally nonzero entries (lowerRow(i, add) calls add(j, B_ij) for j < i in
 * ascending j; the entries left out are zeros): the dense function's bits, because its row sums
 * and trace take the same terms in the same order (the traversal row by row, columns ascending,
 * restricted to the entries that may be nonzero; a zero term leaves a sum of nonnegative terms as
 * it is) and the final steps are shared (shiftedPdDeltaFromSums()). */
template <class Diagonal, class LowerRow>
double deltaInIndexOrder(int m, Diagonal&& diagonal, LowerRow&& lowerRow, double entryError, double diagonalError,
                         double* rowSum) {
    const double inf = std::numeric_limits<double>::infinity();
    if (m <= 0) return inf;
    std::fill(rowSum, rowSum + m, 0.0);
    double trace = 0.0;
    for (int i = 0; i < m; ++i) {
        lowerRow(i, [rowSum, i](int j, double b) {
            const double a = std::abs(b);
            rowSum[i] += a;
            rowSum[j] += a;
        });
        const double bii = diagonal(i);
        if (!(bii > 0.0)) return inf;  // a non-positive pivot at the start: Cholesky fails
        trace += bii;
    }
    double eMax = 0.0;
    for (int i = 0; i < m; ++i) {
        if (!std::isfinite(rowSum[i])) return inf;
        eMax = std::max(eMax, diagonalError * diagonal(i) + entryError * rowSum[i]);
    }
    return shiftedPdDeltaFromSums(trace, eMax, m);
}

/** Row k of L's block at (row view b, column view a), a < b, in the dense layout (fillL():
 * l_ab [d_ab]_x with d = fl(fl(c_b - c_a) l_ab) = [[0, -d3, d2], [d3, 0, -d1], [-d2, d1, 0]]). */
inline void blockRow(const Eigen::Vector3d& d, int k, double row[3]) {
    if (k == 0) row[0] = 0.0, row[1] = -d.z(), row[2] = d.y();
    else if (k == 1) row[0] = d.z(), row[1] = 0.0, row[2] = -d.x();
    else row[0] = -d.y(), row[1] = d.x(), row[2] = 0.0;
}

/** The shift proofs' matrices on a pattern: the comparison matrix and L - tau I by their pairs,
 * their deltas summed in the views' own order (the dense path's bits), their factorizations in
 * the pattern's elimination order on the envelope (SkylineMatrix). */
class PatternShiftMatrices : public cert1::ShiftMatrices {
public:
    PatternShiftMatrices(const Rays& rays, const Workspace& ws, PatternWorkspace& pw, const MultiplierPattern& p,
                         const double* multipliers)
        : rays_(rays), ws_(ws), pw_(pw), p_(p), l_(multipliers), n_(p.n) {}

    void comparisonAt(double tau) override {
        tau_ = tau;
        if (offDiagReady_) return;
        const int pairs = p_.pairCount();
        pw_.offDiag.resize(pairs);
        for (int t = 0; t < pairs; ++t) pw_.offDiag[t] = -inflated(pw_.lr[t], 8.0);
        offDiagReady_ = true;
    }

    double collatzWielandt(double target) override {
        pw_.zWork.resize(static_cast<size_t>(3) * n_);
        const PatternWorkspace& pw = pw_;
        const int n = n_;
        // y = O z by the pairs, the dense product's order: row i's lower partners j ascending
        // (into a running yi, and y_j), then y_i += yi.
        return zMatrixLowerBoundOf(ws_.cosine.data(), n, target, cert1::kCollatzWielandtSteps, pw_.zWork.data(),
                                   [&pw, n](const double* z, double* y) {
                                       std::fill(y, y + n, 0.0);
                                       for (int i = 1; i < n; ++i) {
                                           const double zi = z[i];
                                           double yi = 0.0;
                                           for (int s = pw.lowerStart[i]; s < pw.lowerStart[i + 1]; ++s) {
                                               const double o = -pw.offDiag[pw.lowerPair[s]];
                                               if (!(o >= 0.0)) return false;  // not a Z-matrix (or NaN)
                                               const int j = pw.lowerPartner[s];
                                               yi += o * z[j];
                                               y[j] += o * zi;
                                           }
                                           y[i] += yi;
                                       }
                                       return true;
                                   });
    }

    double comparisonDelta() override {
        pw_.rowSum.resize(n_);
        const PatternWorkspace& pw = pw_;
        const double* cosine = ws_.cosine.data();
        const double tau = tau_;
        return deltaInIndexOrder(
            n_, [cosine, tau](int i) { return cosine[i] - tau; },
            [&pw](int i, auto&& add) {
                for (int s = pw.lowerStart[i]; s < pw.lowerStart[i + 1]; ++s) add(pw.lowerPartner[s], pw.offDiag[pw.lowerPair[s]]);
            },
            0.0, gammaUpper(1.0), pw_.rowSum.data());
    }

    double comparisonCholesky() override {
        const double delta = comparisonDelta();
        if (!std::isfinite(delta)) return delta;
        shapeEnvelopes();
        SkylineMatrix& M = pw_.comparison;
        M.setZero();
        for (int p = 0; p < n_; ++p) M.at(p, p) = ws_.cosine[p_.order[p]] - tau_;
        forPairs([&](int a, int b, int t) {
            const int ra = p_.rank[a], rb = p_.rank[b];
            M.at(std::max(ra, rb), std::min(ra, rb)) = pw_.offDiag[t];
        });
        return M.factor() ? delta : std::numeric_limits<double>::infinity();
    }

    double lagrangianCholesky(double tau) override {
        const int pairs = p_.pairCount();
        pw_.d.resize(pairs);
        forPairs([&](int a, int b, int t) { pw_.d[t] = (rays_.centers[b] - rays_.centers[a]) * l_[static_cast<size_t>(a) * n_ + b]; });
        const int m = 3 * n_;
        pw_.rowSum.resize(m);
        const PatternWorkspace& pw = pw_;
        const double* cosine = ws_.cosine.data();
        // Row 3b + k of the dense L - tau I: the blocks of b's partners a < b (ascending), then
        // zeros up to the diagonal.
        const double delta = deltaInIndexOrder(
            m, [cosine, tau](int r) { return cosine[r / 3] - tau; },
            [&pw](int r, auto&& add) {
                const int b = r / 3, k = r % 3;
                for (int s = pw.lowerStart[b]; s < pw.lowerStart[b + 1]; ++s) {
                    const int a = pw.lowerPartner[s];
                    double row[3];
                    blockRow(pw.d[pw.lowerPair[s]], k, row);
                    for (int c = 0; c < 3; ++c) add(3 * a + c, row[c]);
                }
            },
            gammaUpper(2.0), gammaUpper(1.0), pw_.rowSum.data());
        if (!std::isfinite(delta)) return delta;
        shapeEnvelopes();
        SkylineMatrix& A = pw_.lagrangian;
        A.setZero();
        for (int p = 0; p < n_; ++p)
            for (int k = 0; k < 3; ++k) A.at(3 * p + k, 3 * p + k) = cosine[p_.order[p]] - tau;
        // The block at (row view b, column view a) is X = l_ab [d_ab]_x; when a is eliminated
        // after b the lower triangle holds X^T there (entry (k, c) of X^T is X's (c, k)).
        forPairs([&](int a, int b, int t) {
            const int ra = p_.rank[a], rb = p_.rank[b];
            for (int k = 0; k < 3; ++k) {
                double row[3];
                blockRow(pw_.d[t], k, row);
                for (int c = 0; c < 3; ++c) {
                    if (rb > ra) A.at(3 * rb + k, 3 * ra + c) = row[c];
                    else A.at(3 * ra + c, 3 * rb + k) = row[c];
                }
            }
        });
        return A.factor() ? delta : std::numeric_limits<double>::infinity();
    }

private:
    template <class F>
    void forPairs(F&& f) const {
        for (int a = 0; a < n_; ++a)
            for (int t = p_.rowStart[a]; t < p_.rowStart[a + 1]; ++t) f(a, p_.cols[t], t);
    }

    /** The envelopes in the elimination order: row p (rank) starts at the lowest rank among its
     * partners (the pattern's structure: no fill outside it, SkylineMatrix); L's rows by blocks. */
    void shapeEnvelopes() {
        if (shaped_) return;
        pw_.firstRank.resize(n_);
        for (int p = 0; p < n_; ++p) pw_.firstRank[p] = p;
        forPairs([&](int a, int b, int) {
            const int ra = p_.rank[a], rb = p_.rank[b];
            int& f = pw_.firstRank[std::max(ra, rb)];
            f = std::min(f, std::min(ra, rb));
        });
        pw_.first3.resize(static_cast<size_t>(3) * n_);
        for (int p = 0; p < n_; ++p)
            for (int k = 0; k < 3; ++k) pw_.first3[3 * p + k] = 3 * pw_.firstRank[p];
        pw_.comparison.shape(pw_.firstRank.data(), n_);
        pw_.lagrangian.shape(pw_.first3.data(), 3 * n_);
        shaped_ = true;
    }

    const Rays& rays_;
    const Workspace& ws_;
    PatternWorkspace& pw_;
    const MultiplierPattern& p_;
    const double* l_;
    int n_;
    double tau_ = 0.0;
    bool offDiagReady_ = false, shaped_ = false;
};

/** Whether the pattern is one of n views: rowStart (n + 1, nondecreasing from 0), cols in (i, n)
 * ascending per row, order a permutation with rank its inverse. O(n + |P|). */
bool wellFormed(const MultiplierPattern& p, int n) {
    if (p.n != n || static_cast<int>(p.rowStart.size()) != n + 1 || p.rowStart[0] != 0) return false;
    if (static_cast<int>(p.order.size()) != n || static_cast<int>(p.rank.size()) != n) return false;
    if (p.rowStart[n] != static_cast<int>(p.cols.size())) return false;
    for (int i = 0; i < n; ++i) {
        if (p.rowStart[i + 1] < p.rowStart[i]) return false;
        for (int t = p.rowStart[i]; t < p.rowStart[i + 1]; ++t)
            if (p.cols[t] <= (t > p.rowStart[i] ? p.cols[t - 1] : i) || p.cols[t] >= n) return false;
        if (p.order[i] < 0 || p.order[i] >= n || p.rank[p.order[i]] != i) return false;
    }
    return true;
}

}  // namespace

CertificateBound lagrangianBoundWithPattern(const Rays& rays, const Eigen::Vector3d& x, const double* multipliers,
                                            const MultiplierPattern& pattern, const CertificateOptions& options,
                                            CertificateStats* stats) {
    cert1::Outcome out;
    const int n = rays.size();
    if (n < 2 || !x.allFinite() || !wellFormed(pattern, n)) return cert1::boundOf(out, stats);
    Workspace& ws = cert1::workspace(n);
    double F = 0.0, cmin = 1.0;
    if (!cert1::bearingsAt(rays, x, ws, &F, &cmin)) return cert1::boundOf(out, stats);
    out.residual = F;
    if (!(cmin > 0.0)) return cert1::boundOf(out, stats);  // a ray at 90 degrees or more: L_ii <= 0
    const int pairs = pattern.pairCount();
    for (int i = 0; i < n; ++i)
        for (int t = pattern.rowStart[i]; t < pattern.rowStart[i + 1]; ++t)
            if (!std::isfinite(multipliers[static_cast<size_t>(i) * n + pattern.cols[t]])) return cert1::boundOf(out, stats);
    PatternWorkspace& pw = patternWorkspace();
    pw.lr.resize(pairs);
    // The pairs by their larger view (for the products and row sums in the dense order).
    pw.lowerStart.assign(static_cast<size_t>(n) + 1, 0);
    for (int t = 0; t < pairs; ++t) ++pw.lowerStart[pattern.cols[t] + 1];
    for (int i = 0; i < n; ++i) pw.lowerStart[i + 1] += pw.lowerStart[i];
    pw.fill.assign(pw.lowerStart.begin(), pw.lowerStart.end() - 1);
    pw.lowerPartner.resize(pairs);
    pw.lowerPair.resize(pairs);
    for (int i = 0; i < n; ++i)
        for (int t = pattern.rowStart[i]; t < pattern.rowStart[i + 1]; ++t) {
            const int s = pw.fill[pattern.cols[t]]++;
            pw.lowerPartner[s] = i;  // ascending: the rows are visited in ascending i
            pw.lowerPair[s] = t;
        }
    // The pair loop over P alone (cert1::pairTerms(): the dense loop's bits).
    const cert1::PairSums sums = cert1::pairTerms(
        rays, ws, n,
        [&](int i, auto&& pair) {
            for (int t = pattern.rowStart[i]; t < pattern.rowStart[i + 1]; ++t) {
                const int j = pattern.cols[t];
                pw.lr[t] = pair(j, multipliers[static_cast<size_t>(i) * n + j]);
            }
        },
        ws.kkt.data(), ws.radius.data());
    PatternShiftMatrices matrices(rays, ws, pw, pattern, multipliers);
    cert1::shiftDecision(n, F, cmin, sums, options, true, matrices, &out);
    return cert1::boundOf(out, stats);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
