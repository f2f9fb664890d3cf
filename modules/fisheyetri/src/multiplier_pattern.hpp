// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Which view pairs may carry a coplanarity multiplier: a sparse pattern for certificate 1.
#ifndef FISHEYETRI_SRC_MULTIPLIER_PATTERN_HPP
#define FISHEYETRI_SRC_MULTIPLIER_PATTERN_HPP

#include <vector>

#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** A set P of view pairs (i < j, in the rays' own indices) whose coplanarity multipliers l_ij may
 * be nonzero (l_ij = 0 outside P), with the elimination order that makes its structured
 * factorizations cheap. Certificate 1's inequality holds for every symmetric l
 * (certificate.hpp), so a pattern changes what the certificate can prove, never its soundness.
 *
 * Band b + k hubs (bandPlusHubsPattern()): the views sorted along the centres' principal
 * direction; the first k and the last k of that order are hubs, paired with every view; the
 * other views are paired with the views at most b places from them in the order (hubs or not).
 * In `order` (the elimination order) the non-hub views come first, in their track order, and the
 * 2k hubs last, so that every matrix coupling the views through P (normal equations, comparison
 * matrix, L) is block-banded, half bandwidth b, plus a dense border of 2k block rows: an
 * arrowhead, whose Cholesky has no fill outside the band and the border. */
struct MultiplierPattern {
    int n = 0;
    /** The pairs: for view i, its partners j > i are cols[rowStart[i] .. rowStart[i + 1]),
     * ascending. rowStart has n + 1 entries. */
    std::vector<int> rowStart, cols;
    /** The elimination order: order[k] is the view eliminated k-th; rank[order[k]] = k. */
    std::vector<int> order, rank;
    int band = 0;  //!< b: non-hub views at ranks p, q are paired only when |p - q| <= b
    int hubs = 0;  //!< the last `hubs` ranks of order are the hub views (2k for band b + k hubs)
    int pairCount() const { return rowStart.empty() ? 0 : rowStart.back(); }
    /** Whether (i, j) (either order, i != j) is in P: a binary search of i's partners. */
    bool has(int i, int j) const;
};

/** Band b + k hubs at each end (header of MultiplierPattern) for these rays' centres. When 2k + b
 * + 1 >= n every pair is in P (the full pattern). The principal direction is the scatter matrix's
 * top eigenvector (the centres about their mean); ties in the projection keep index order. */
MultiplierPattern bandPlusHubsPattern(const Rays& rays, int band, int hubsPerEnd);

/** bandPlusHubsPattern() into *pattern (the same fields, the same values), reusing its vectors'
 * capacity and per-thread scratch: no allocation once warm (METHOD_AUTO's sparse-first weighted
 * certificate, certificate_sparse.hpp). */
void assignBandPlusHubsPattern(const Rays& rays, int band, int hubsPerEnd, MultiplierPattern* pattern);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
