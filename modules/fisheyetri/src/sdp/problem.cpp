// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Validation of the problem data and construction of the canonical index maps.
#include "problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

namespace {

[[noreturn]] void fail(const std::string& what) {
    throw std::invalid_argument("sdp::solve: " + what);
}

// Checks one entry of C (k < 0) or of A_k against the block layout.
void checkEntry(const Problem& pb, const Entry& e, int k, size_t idx) {
    const int nb = pb.lpBlock();
    auto where = [&]() {
        std::ostringstream os;
        if (k < 0) os << "C entry " << idx;
        else os << "A[" << k << "] entry " << idx;
        return os.str();
    };
    if (e.block < 0 || e.block > nb || (e.block == nb && pb.lpSize == 0)) {
        std::ostringstream os;
        os << where() << " has block " << e.block << "; valid blocks are 0.." << nb - 1
           << " (PSD)" << (pb.lpSize > 0 ? " and " + std::to_string(nb) + " (LP)" : std::string());
        fail(os.str());
    }
    const int n = e.block == nb ? pb.lpSize : pb.psdBlockSizes[e.block];
    if (e.row < 0 || e.col < 0 || e.row >= n || e.col >= n) {
        std::ostringstream os;
        os << where() << " at (" << e.row << ", " << e.col << ") is outside block " << e.block
           << " of size " << n;
        fail(os.str());
    }
    if (e.block == nb && e.row != e.col) {
        std::ostringstream os;
        os << where() << " at (" << e.row << ", " << e.col
           << ") is off the diagonal of the LP block; LP entries need row == col";
        fail(os.str());
    }
    if (!std::isfinite(e.value)) fail(where() + " has a non-finite value");
}

}  // namespace

void validateProblem(const Problem& pb) {
    const int m = pb.numConstraints();
    if (m == 0) fail("the problem has no constraints (A is empty); m must be >= 1");
    if (pb.lpSize < 0) fail("lpSize = " + std::to_string(pb.lpSize) + "; it must be >= 0");
    if (pb.psdBlockSizes.empty() && pb.lpSize == 0)
        fail("the problem has no variables: give psdBlockSizes and/or lpSize > 0");
    for (size_t j = 0; j < pb.psdBlockSizes.size(); ++j)
        if (pb.psdBlockSizes[j] < 1)
            fail("psdBlockSizes[" + std::to_string(j) + "] = " +
                 std::to_string(pb.psdBlockSizes[j]) + "; block sizes must be >= 1");
    if (pb.b.size() != m)
        fail("b has size " + std::to_string(pb.b.size()) + " but A has " + std::to_string(m) +
             " constraints");
    for (int k = 0; k < m; ++k)
        if (!std::isfinite(pb.b[k])) fail("b[" + std::to_string(k) + "] is not finite");
    for (size_t i = 0; i < pb.C.size(); ++i) checkEntry(pb, pb.C[i], -1, i);
    for (int k = 0; k < m; ++k)
        for (size_t i = 0; i < pb.A[k].size(); ++i) checkEntry(pb, pb.A[k][i], k, i);
}

void Structure::build(const Problem& pb) {
    validateProblem(pb);
    m = pb.numConstraints();
    psdSizes = pb.psdBlockSizes;
    lpSize = pb.lpSize;
    const int nb = static_cast<int>(psdSizes.size());

    // Canonical key of every user entry: (block, constraint, row <= col).
    struct Key { int block, k, r, c, user; };
    std::vector<Key> keys;
    userStart.assign(m + 1, 0);
    for (int k = 0; k < m; ++k) userStart[k + 1] = userStart[k] + static_cast<int>(pb.A[k].size());
    const int nUser = userStart[m];
    userBlock.resize(nUser);
    userRow.resize(nUser);
    userCol.resize(nUser);
    userSlot.resize(nUser);
    keys.reserve(nUser);
    for (int k = 0; k < m; ++k) {
        for (size_t i = 0; i < pb.A[k].size(); ++i) {
            const Entry& e = pb.A[k][i];
            const int u = userStart[k] + static_cast<int>(i);
            userBlock[u] = e.block;
            userRow[u] = std::min(e.row, e.col);
            userCol[u] = std::max(e.row, e.col);
            keys.push_back({e.block, k, userRow[u], userCol[u], u});
        }
    }
    std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
        return std::tie(a.block, a.k, a.r, a.c) < std::tie(b.block, b.k, b.r, b.c);
    });

    blocks.assign(nb, PsdBlockPattern());
    for (int j = 0; j < nb; ++j) blocks[j].n = psdSizes[j];
    lp = LpPattern();
    lp.n = lpSize;
    lp.rowStart.assign(m + 1, 0);

    int slot = -1;
    for (size_t i = 0; i < keys.size(); ++i) {
        const Key& q = keys[i];
        const bool same = i > 0 && keys[i - 1].block == q.block && keys[i - 1].k == q.k &&
                          keys[i - 1].r == q.r && keys[i - 1].c == q.c;
        if (!same) {
            ++slot;
            if (q.block < nb) {
                PsdBlockPattern& bp = blocks[q.block];
                if (bp.cons.empty() || bp.cons.back() != q.k) {
                    bp.cons.push_back(q.k);
                    bp.start.push_back(static_cast<int>(bp.row.size()));
                }
                bp.row.push_back(q.r);
                bp.col.push_back(q.c);
            } else {
                lp.rowIndex.push_back(q.r);
                ++lp.rowStart[q.k + 1];
            }
        }
        userSlot[q.user] = slot;
    }
    numSlots = slot + 1;

    int offset = 0;
    for (PsdBlockPattern& bp : blocks) {
        bp.start.push_back(static_cast<int>(bp.row.size()));
        bp.slotOffset = offset;
        offset += static_cast<int>(bp.row.size());
        bp.pos.resize(bp.row.size());
        bp.posT.resize(bp.row.size());
        for (size_t e = 0; e < bp.row.size(); ++e) {
            bp.pos[e] = bp.row[e] + bp.col[e] * bp.n;
            bp.posT[e] = bp.col[e] + bp.row[e] * bp.n;
        }
        bp.upos.resize(bp.row.size());
        for (size_t e = 0; e < bp.row.size(); ++e) bp.upos[e] = bp.row[e] + bp.col[e] * (bp.col[e] + 1) / 2;
        bp.small = bp.n <= kSmallSchurBlock;
        bp.lo.assign(bp.cons.size(), bp.n);
        for (int p = static_cast<int>(bp.cons.size()) - 1; p >= 0; --p) {
            int lo = p + 1 < static_cast<int>(bp.cons.size()) ? bp.lo[p + 1] : bp.n;
            for (int e = bp.start[p]; e < bp.start[p + 1]; ++e) lo = std::min(lo, bp.row[e]);  // row <= col
            bp.lo[p] = lo;
        }
        bp.dense.resize(bp.cons.size());
        for (size_t p = 0; p < bp.cons.size(); ++p)
            bp.dense[p] = (bp.start[p + 1] - bp.start[p]) > bp.n ? 1 : 0;
    }
    lp.slotOffset = offset;
    // Keys are sorted by block first, so block j's local entry e is global slot slotOffset + e and
    // LP row entry e is slot lp.slotOffset + e.
    for (int k = 0; k < m; ++k) lp.rowStart[k + 1] += lp.rowStart[k];

    // Column view of the LP block.
    lp.colStart.assign(lp.n + 1, 0);
    for (int idx : lp.rowIndex) ++lp.colStart[idx + 1];
    for (int i = 0; i < lp.n; ++i) lp.colStart[i + 1] += lp.colStart[i];
    lp.colCon.resize(lp.rowIndex.size());
    lp.colSlot.resize(lp.rowIndex.size());
    std::vector<int> fill(lp.colStart.begin(), lp.colStart.end() - 1);
    for (int k = 0; k < m; ++k) {
        for (int e = lp.rowStart[k]; e < lp.rowStart[k + 1]; ++e) {
            const int pos = fill[lp.rowIndex[e]]++;
            lp.colCon[pos] = k;
            lp.colSlot[pos] = e;
        }
    }
}

bool Structure::matches(const Problem& pb) const {
    if (pb.numConstraints() != m || pb.lpSize != lpSize || pb.psdBlockSizes != psdSizes)
        return false;
    for (int k = 0; k < m; ++k) {
        if (static_cast<int>(pb.A[k].size()) != userStart[k + 1] - userStart[k]) return false;
        for (size_t i = 0; i < pb.A[k].size(); ++i) {
            const Entry& e = pb.A[k][i];
            const int u = userStart[k] + static_cast<int>(i);
            if (e.block != userBlock[u] || std::min(e.row, e.col) != userRow[u] ||
                std::max(e.row, e.col) != userCol[u])
                return false;
        }
    }
    return true;
}

}  // namespace detail
}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv
