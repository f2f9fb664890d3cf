// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Canonical sparse structure of an SDP: index maps built once per problem shape.
#ifndef FISHEYETRI_SDP_PROBLEM_HPP
#define FISHEYETRI_SDP_PROBLEM_HPP

#include "sdp/sdp.hpp"

#include <vector>

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

/// Blocks up to this size take the small-block path of the Schur complement assembly.
constexpr int kSmallSchurBlock = 12;

/// Constraint entries falling in one PSD block, grouped by constraint (CSR over the constraints
/// that touch the block). Entries are upper-triangle (row <= col), duplicates merged.
struct PsdBlockPattern {
    int n = 0;                 ///< block size
    std::vector<int> cons;     ///< constraints touching the block, increasing
    std::vector<int> start;    ///< cons.size() + 1 offsets into row/col/slot
    std::vector<int> row, col; ///< entry positions, row <= col
    std::vector<int> pos;      ///< row + col * n (column-major index of the entry)
    std::vector<int> posT;     ///< col + row * n (index of the transposed entry)
    /// Per constraint p in cons: the smallest row or column index of the entries of the
    /// constraints p..end (the Schur step needs P A_k Q only on rows and columns >= lo[p]).
    std::vector<int> lo;
    /// Packed upper index row + col (col + 1) / 2 of each entry (small-block Schur path).
    std::vector<int> upos;
    /// Small block (n <= kSmallSchurBlock): the Schur step uses the position kernel (see
    /// assembleSchur) instead of P A_k Q per constraint.
    bool small = false;
    int slotOffset = 0;        ///< value of entry e is values[slotOffset + e]
    std::vector<char> dense;   ///< per constraint in cons: use the dense product in the Schur step
};

/// Constraint entries of the LP block, stored by constraint (rows) and by LP variable (columns).
struct LpPattern {
    int n = 0;                      ///< LP block size
    std::vector<int> rowStart;      ///< m + 1 offsets: entries of constraint k
    std::vector<int> rowIndex;      ///< LP variable of each entry
    int slotOffset = 0;             ///< value of row entry e is values[slotOffset + e]
    std::vector<int> colStart;      ///< n + 1 offsets: entries of LP variable i
    std::vector<int> colCon;        ///< constraint of each column entry
    std::vector<int> colSlot;       ///< row-entry index of each column entry
};

/// The structure of a Problem: sizes, patterns, and the map from the user's entries to slots.
struct Structure {
    int m = 0;
    std::vector<int> psdSizes;
    int lpSize = 0;
    std::vector<PsdBlockPattern> blocks;
    LpPattern lp;
    int numSlots = 0;              ///< total canonical entries (PSD blocks then LP)
    std::vector<int> userStart;    ///< m + 1 offsets into the user's entries (in A[k] order)
    std::vector<int> userBlock, userRow, userCol;  ///< user positions, canonical (row <= col)
    std::vector<int> userSlot;     ///< slot each user entry adds its value to

    /// Build the structure of @p pb (validates it first; throws std::invalid_argument).
    void build(const Problem& pb);
    /// True if @p pb has exactly this structure (no allocation).
    bool matches(const Problem& pb) const;
};

/// Check sizes, indices and finiteness of @p pb; throws std::invalid_argument with a message.
void validateProblem(const Problem& pb);

}  // namespace detail
}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv

#endif  // FISHEYETRI_SDP_PROBLEM_HPP
