// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// triangulateObservations: observation rows in any order give triangulatePoints' results bit for
// bit, per point in ascending index order and per row in input order.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// P tracks over a 6-camera rig, each seen by a varying subset (some by one view only), with
// pixel noise: the dense (P, 2V) array and its observation rows (point p = index 3p + 7, so the
// indices have gaps), in camera order per point.
struct Scene {
    std::vector<ft::Camera> cameras;
    cv::Mat tracks;
    std::vector<int64_t> pointIndices;
    std::vector<int> cameraIndices;
    std::vector<cv::Vec2d> pixels;
};

Scene makeScene(int P) {
    ft::SyntheticSettings s;
    s.numCameras = 6;
    s.imageNoise = 1.0;
    s.calibrationError = 0.5;
    const ft::SyntheticInstance rig = ft::makeSyntheticInstance(s, 3);
    Scene sc;
    sc.cameras = rig.cameras;
    sc.tracks = cv::Mat(P, 12, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (int p = 0; p < P; ++p) {
        const cv::Vec3d X = rig.point + 4.0 * cv::Vec3d(U(rng), U(rng), U(rng));
        const int seen = 1 + static_cast<int>(rng() % 6);
        for (int v = 0, count = 0; v < 6 && count < seen; ++v) {
            const ft::Camera& c = rig.trueCameras[v];
            cv::Vec2d px;
            if (c.projectCam(c.R_cam_from_world * X + c.t_cam_from_world, px) != ft::LIFT_OK) continue;
            px += cv::Vec2d(U(rng), U(rng));
            sc.tracks.at<double>(p, 2 * v) = px[0];
            sc.tracks.at<double>(p, 2 * v + 1) = px[1];
            sc.pointIndices.push_back(3 * p + 7);
            sc.cameraIndices.push_back(v);
            sc.pixels.push_back(px);
            ++count;
        }
    }
    return sc;
}

// Every field of batch point q (its rows listed in rows) against the dense result r, bit for bit.
void expectSame(const ft::TriangulationResult& r, const ft::ObservationBatch& b, size_t q, const std::vector<size_t>& rows,
                const std::vector<int>& cameraOfRow) {
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(sameBits(r.point[i], b.points[q][i])) << q;
    EXPECT_EQ(r.status, b.status[q]);
    EXPECT_EQ(r.exact, b.exact[q] != 0);
    EXPECT_TRUE(sameBits(r.cost, b.cost[q]));
    EXPECT_TRUE(sameBits(r.residual, b.residual[q]));
    EXPECT_TRUE(sameBits(r.bound, b.bound[q]));
    EXPECT_TRUE(sameBits(r.residualLowerBound, b.residualLowerBound[q]));
    EXPECT_TRUE(sameBits(r.gap, b.gap[q]));
    EXPECT_EQ(r.certifiedBy, b.certifiedBy[q]);
    EXPECT_EQ(r.iterations, b.iterations[q]);
    EXPECT_EQ(static_cast<int>(rows.size()), b.numObservations[q]);
    int kept = 0;
    for (size_t row : rows) kept += r.inliers[cameraOfRow[row]] ? 1 : 0;
    EXPECT_EQ(kept, b.numInliers[q]);
    // Without outlier handling a point that gets a solve keeps every observation, one without keeps none.
    const bool solved = r.status != ft::STATUS_DEGENERATE && r.status != ft::STATUS_OUTSIDE_VALID_REGION;
    EXPECT_EQ(solved ? static_cast<int>(rows.size()) : 0, b.numInliers[q]) << q;
    for (size_t row : rows) {
        const int v = cameraOfRow[row];
        EXPECT_TRUE(sameBits(r.angularErrors[v], b.angularErrors[row])) << q << " view " << v;
        EXPECT_TRUE(sameBits(r.reprojectionErrors[v], b.reprojectionErrors[row])) << q << " view " << v;
        EXPECT_EQ(r.viewStatus[v], b.viewStatus[row]);
        EXPECT_EQ(r.inliers[v] ? 1 : 0, b.inliers[row]) << q << " view " << v;
    }
}

// The rows of each batch point, from the input's point indices.
std::vector<std::vector<size_t>> rowsOfPoints(const ft::ObservationBatch& b, const std::vector<int64_t>& pid) {
    std::vector<std::vector<size_t>> rows(b.numPoints());
    for (size_t r = 0; r < pid.size(); ++r) {
        const auto it = std::lower_bound(b.pointIndices.begin(), b.pointIndices.end(), pid[r]);
        rows[static_cast<size_t>(it - b.pointIndices.begin())].push_back(r);
    }
    return rows;
}

}  // namespace

TEST(TriangulateObservations, ShuffledRowsMatchTriangulatePointsBitForBit) {
    const Scene sc = makeScene(300);
    const std::vector<ft::TriangulationResult> dense = ft::triangulatePoints(sc.cameras, sc.tracks);
    // The rows in a random order.
    std::vector<size_t> perm(sc.pointIndices.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937_64(5));
    std::vector<int64_t> pid;
    std::vector<int> cid;
    std::vector<cv::Vec2d> uv;
    for (size_t r : perm) pid.push_back(sc.pointIndices[r]), cid.push_back(sc.cameraIndices[r]), uv.push_back(sc.pixels[r]);
    const ft::ObservationBatch b = ft::triangulateObservations(sc.cameras, pid, cid, uv);
    ASSERT_EQ(300u, b.numPoints());
    ASSERT_EQ(pid.size(), b.numRows());
    EXPECT_TRUE(std::is_sorted(b.pointIndices.begin(), b.pointIndices.end()));
    const auto rows = rowsOfPoints(b, pid);
    int ok = 0, degenerate = 0;
    for (size_t q = 0; q < b.numPoints(); ++q) {
        ASSERT_EQ(static_cast<int64_t>(3 * q + 7), b.pointIndices[q]);
        expectSame(dense[q], b, q, rows[q], cid);
        ok += b.status[q] == ft::STATUS_OK;
        degenerate += b.status[q] == ft::STATUS_DEGENERATE;
    }
    EXPECT_GT(ok, 200);       // the comparison covers solved points
    EXPECT_GT(degenerate, 0);  // and single-view ones
}

TEST(TriangulateObservations, SortedDenseAndSparseIndicesGiveTheSameResults) {
    // The three grouping paths (already sorted, counting sort, pair sort) on the same tracks.
    const Scene sc = makeScene(120);
    const ft::ObservationBatch sorted = ft::triangulateObservations(sc.cameras, sc.pointIndices, sc.cameraIndices, sc.pixels);
    std::vector<int64_t> pid = sc.pointIndices;
    std::vector<int> cid = sc.cameraIndices;
    std::vector<cv::Vec2d> uv = sc.pixels;
    std::reverse(pid.begin(), pid.end()), std::reverse(cid.begin(), cid.end()), std::reverse(uv.begin(), uv.end());
    const ft::ObservationBatch counted = ft::triangulateObservations(sc.cameras, pid, cid, uv);
    for (int64_t& p : pid) p = p * 1000000007LL;  // far beyond 2M: the pair sort
    const ft::ObservationBatch paired = ft::triangulateObservations(sc.cameras, pid, cid, uv);
    ASSERT_EQ(sorted.numPoints(), counted.numPoints());
    ASSERT_EQ(sorted.numPoints(), paired.numPoints());
    const size_t M = sc.pointIndices.size();
    for (size_t q = 0; q < sorted.numPoints(); ++q) {
        EXPECT_EQ(sorted.pointIndices[q], counted.pointIndices[q]);
        EXPECT_EQ(sorted.pointIndices[q] * 1000000007LL, paired.pointIndices[q]);
        for (int i = 0; i < 3; ++i) {
            EXPECT_TRUE(sameBits(sorted.points[q][i], counted.points[q][i]));
            EXPECT_TRUE(sameBits(sorted.points[q][i], paired.points[q][i]));
        }
    }
    for (size_t r = 0; r < M; ++r) {
        EXPECT_TRUE(sameBits(sorted.angularErrors[r], counted.angularErrors[M - 1 - r]));
        EXPECT_TRUE(sameBits(sorted.reprojectionErrors[r], paired.reprojectionErrors[M - 1 - r]));
    }
}

TEST(TriangulateObservations, OneAndTwoThreadsGiveIdenticalResults) {
    const Scene sc = makeScene(500);
    ft::setNumThreads(1);
    const ft::ObservationBatch one = ft::triangulateObservations(sc.cameras, sc.pointIndices, sc.cameraIndices, sc.pixels);
    ft::setNumThreads(2);
    const ft::ObservationBatch two = ft::triangulateObservations(sc.cameras, sc.pointIndices, sc.cameraIndices, sc.pixels);
    ft::setNumThreads(1);
    ASSERT_EQ(one.numPoints(), two.numPoints());
    for (size_t q = 0; q < one.numPoints(); ++q) {
        EXPECT_EQ(0, std::memcmp(one.points[q].val, two.points[q].val, sizeof(one.points[q].val)));
        EXPECT_EQ(one.status[q], two.status[q]);
        EXPECT_TRUE(sameBits(one.bound[q], two.bound[q]));
    }
    for (size_t r = 0; r < one.numRows(); ++r) EXPECT_TRUE(sameBits(one.reprojectionErrors[r], two.reprojectionErrors[r]));
}

TEST(TriangulateObservations, ProgressChunksGiveTheSameResultsAndCanStop) {
    const Scene sc = makeScene(400);
    std::vector<double> uv;
    for (const cv::Vec2d& p : sc.pixels) uv.push_back(p[0]), uv.push_back(p[1]);
    const size_t M = sc.pointIndices.size();
    const ft::ObservationBatch whole = ft::triangulateObservations(sc.cameras, sc.pointIndices, sc.cameraIndices, sc.pixels);
    ft::ObservationBatch chunked;
    int64_t calls = 0, last = 0;
    const bool done = ft::triangulateObservations(
        sc.cameras, M, sc.pointIndices.data(), sc.cameraIndices.data(), uv.data(), ft::TriangulationParams(), &chunked,
        [&](int64_t d, int64_t total) {
            EXPECT_GT(d, last);
            EXPECT_EQ(400, total);
            last = d;
            return ++calls > 0;
        });
    EXPECT_TRUE(done);
    EXPECT_GT(calls, 1);
    EXPECT_EQ(400, last);
    for (size_t q = 0; q < whole.numPoints(); ++q)
        EXPECT_EQ(0, std::memcmp(whole.points[q].val, chunked.points[q].val, sizeof(whole.points[q].val)));
    ft::ObservationBatch stopped;
    int64_t stoppedAt = 0;
    EXPECT_FALSE(ft::triangulateObservations(sc.cameras, M, sc.pointIndices.data(), sc.cameraIndices.data(), uv.data(),
                                             ft::TriangulationParams(), &stopped, [&](int64_t d, int64_t) {
                                                 stoppedAt = d;
                                                 return false;
                                             }));
    ASSERT_LT(stoppedAt, 400);
    EXPECT_EQ(ft::STATUS_NOT_CONVERGED, stopped.status[399]);  // not done: the default
    EXPECT_TRUE(std::isnan(stopped.points[399][0]));
}

TEST(TriangulateObservations, EmptyListGivesAnEmptyBatch) {
    const Scene sc = makeScene(2);
    const ft::ObservationBatch b = ft::triangulateObservations(sc.cameras, {}, {}, cv::noArray());
    EXPECT_EQ(0u, b.numPoints());
    EXPECT_EQ(0u, b.numRows());
}
