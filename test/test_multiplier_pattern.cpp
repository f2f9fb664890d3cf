// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Sparse multiplier patterns (multiplier_pattern.hpp): band b + k hubs holds exactly the pairs its
// header names, and its elimination order makes the coupling an arrowhead.
#include <algorithm>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "forward_tracks.hpp"
#include "multiplier_pattern.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

// The views' positions along the centres' principal direction, by brute force: the order of the
// projections on the line through the two centres farthest apart (the tracks here are nearly
// straight, so this is the principal direction's order).
std::vector<int> trackPositions(const detail::Rays& rays) {
    const int n = rays.size();
    int a = 0, b = 1;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if ((rays.centers[i] - rays.centers[j]).norm() > (rays.centers[a] - rays.centers[b]).norm()) a = i, b = j;
    const Eigen::Vector3d axis = (rays.centers[b] - rays.centers[a]).normalized();
    std::vector<int> idx(n);
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](int p, int q) { return axis.dot(rays.centers[p]) < axis.dot(rays.centers[q]); });
    std::vector<int> pos(n);
    for (int t = 0; t < n; ++t) pos[idx[t]] = t;
    // The principal direction's sign is arbitrary: report positions from the end nearest view a.
    if (pos[a] != 0)
        for (int& p : pos) p = n - 1 - p;
    return pos;
}

}  // namespace

TEST(MultiplierPattern, BandPlusHubsHoldsExactlyTheBandAndTheHubPairs) {
    forward_tracks::Settings settings;
    for (int index = 0; index < 40; ++index) {
        const forward_tracks::Track t = forward_tracks::makeTrack(settings, index % 2, 7, index);
        const detail::Rays rays = forward_tracks::raysOf(t);
        const int n = rays.size();
        for (int band : {1, 2, 4}) {
            for (int k : {1, 2}) {
                const detail::MultiplierPattern p = detail::bandPlusHubsPattern(rays, band, k);
                ASSERT_EQ(p.n, n);
                const std::vector<int> pos = trackPositions(rays);
                // Reversing the axis swaps the two ends, which are both hubs: the set is the same.
                int expected = 0;
                for (int i = 0; i < n; ++i)
                    for (int j = i + 1; j < n; ++j) {
                        const bool hub = pos[i] < k || pos[i] >= n - k || pos[j] < k || pos[j] >= n - k;
                        const bool in = hub || std::abs(pos[i] - pos[j]) <= band;
                        EXPECT_EQ(p.has(i, j), in) << "n " << n << " b " << band << " k " << k << " pair " << i << "," << j;
                        EXPECT_EQ(p.has(j, i), in);
                        expected += in;
                    }
                EXPECT_EQ(p.pairCount(), expected);
            }
        }
    }
}

TEST(MultiplierPattern, EliminationOrderPutsHubsLastAndKeepsNonHubPairsInTheBand) {
    forward_tracks::Settings settings;
    for (int index = 0; index < 40; ++index) {
        const forward_tracks::Track t = forward_tracks::makeTrack(settings, index % 2, 11, index);
        const detail::Rays rays = forward_tracks::raysOf(t);
        const int n = rays.size();
        const detail::MultiplierPattern p = detail::bandPlusHubsPattern(rays, 3, 2);
        std::vector<int> sorted = p.order;
        std::sort(sorted.begin(), sorted.end());
        for (int i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i);
        for (int r = 0; r < n; ++r) EXPECT_EQ(p.rank[p.order[r]], r);
        EXPECT_EQ(p.hubs, std::min(4, n));
        for (int i = 0; i < n; ++i)
            for (int q = p.rowStart[i]; q < p.rowStart[i + 1]; ++q) {
                const int j = p.cols[q];
                EXPECT_GT(j, i);
                if (q > p.rowStart[i]) EXPECT_GT(j, p.cols[q - 1]);
                const bool hubPair = p.rank[i] >= n - p.hubs || p.rank[j] >= n - p.hubs;
                if (!hubPair) EXPECT_LE(std::abs(p.rank[i] - p.rank[j]), p.band);
            }
    }
}

TEST(MultiplierPattern, WideBandOrManyHubsGiveEveryPair) {
    forward_tracks::Settings settings;
    const detail::Rays rays = forward_tracks::raysOf(forward_tracks::makeTrack(settings, 0, 3, 0));
    const int n = rays.size();
    EXPECT_EQ(detail::bandPlusHubsPattern(rays, n, 0).pairCount(), n * (n - 1) / 2);
    EXPECT_EQ(detail::bandPlusHubsPattern(rays, 0, n).pairCount(), n * (n - 1) / 2);
    EXPECT_EQ(detail::bandPlusHubsPattern(rays, 0, 0).pairCount(), 0);
}
