// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Sparse coplanarity-multiplier patterns (multiplier_pattern.hpp).
#include "multiplier_pattern.hpp"

#include <algorithm>
#include <cstdlib>
#include <numeric>

#include <Eigen/Eigenvalues>

namespace cv {
namespace fisheyetri {
namespace detail {

bool MultiplierPattern::has(int i, int j) const {
    if (i == j || i < 0 || j < 0 || i >= n || j >= n) return false;
    if (i > j) std::swap(i, j);
    const auto first = cols.begin() + rowStart[i], last = cols.begin() + rowStart[i + 1];
    return std::binary_search(first, last, j);
}

MultiplierPattern bandPlusHubsPattern(const Rays& rays, int band, int hubsPerEnd) {
    MultiplierPattern p;
    assignBandPlusHubsPattern(rays, band, hubsPerEnd, &p);
    return p;
}

void assignBandPlusHubsPattern(const Rays& rays, int band, int hubsPerEnd, MultiplierPattern* out) {
    MultiplierPattern& p = *out;
    const int n = rays.size();
    p.n = n;
    band = std::max(band, 0);
    hubsPerEnd = std::max(hubsPerEnd, 0);
    // The track order: projections on the centres' principal direction.
    thread_local std::vector<int> track, trackPos;
    thread_local std::vector<double> s;
    track.resize(n);
    std::iota(track.begin(), track.end(), 0);
    if (n >= 2) {
        Eigen::Vector3d mean;
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
        eig.computeDirect(centreScatter(rays, &mean));
        const Eigen::Vector3d axis = eig.eigenvectors().col(2);
        s.resize(n);
        for (int i = 0; i < n; ++i) s[i] = axis.dot(rays.centers[i] - mean);
        // A stable insertion sort (n <= a few tens; std::stable_sort may allocate its buffer).
        for (int t = 1; t < n; ++t) {
            const int v = track[t];
            int q = t;
            for (; q > 0 && s[v] < s[track[q - 1]]; --q) track[q] = track[q - 1];
            track[q] = v;
        }
    }
    // Positions in the track order: hubs are the first and last k.
    const int k = std::min(hubsPerEnd, n / 2);
    trackPos.resize(n);
    for (int t = 0; t < n; ++t) trackPos[track[t]] = t;
    const auto isHub = [&](int view) { return trackPos[view] < k || trackPos[view] >= n - k; };
    // Elimination order: the non-hubs in track order, then the hubs (first end, then last end).
    p.order.clear();
    for (int t = k; t < n - k; ++t) p.order.push_back(track[t]);
    for (int t = 0; t < k; ++t) p.order.push_back(track[t]);
    for (int t = n - k; t < n; ++t) p.order.push_back(track[t]);
    p.rank.assign(n, 0);
    for (int r = 0; r < n; ++r) p.rank[p.order[r]] = r;
    p.band = band;
    p.hubs = n - std::max(n - 2 * k, 0);
    // Pairs: a hub with everyone; two non-hubs when their track positions differ by <= b (the
    // non-hubs' ranks differ by the same amount, as they keep the track order).
    p.rowStart.assign(n + 1, 0);
    p.cols.clear();
    for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j)
            if (isHub(i) || isHub(j) || std::abs(trackPos[i] - trackPos[j]) <= band) p.cols.push_back(j);
        p.rowStart[i + 1] = static_cast<int>(p.cols.size());
    }
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
