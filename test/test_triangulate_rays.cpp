// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// triangulateRays: the ray-level entry point, and triangulate() as "lift, then triangulateRays".
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"
#include "test_util.hpp"

namespace ft = cv::fisheyetri;
using fisheyetri_test::expectThrowMentioning;

namespace {

// The world-frame rays of an instance's pixels, through the public API only:
// w_i = R_i^T b_i (b_i = liftPixel), c_i = the camera centre.
bool worldRays(const ft::SyntheticInstance& inst, cv::Mat* centers, cv::Mat* bearings) {
    const int n = static_cast<int>(inst.cameras.size());
    *centers = cv::Mat(n, 3, CV_64F);
    *bearings = cv::Mat(n, 3, CV_64F);
    for (int i = 0; i < n; ++i) {
        cv::Vec3d b;
        if (inst.cameras[i].liftPixel(inst.imagePoints[i], b) != ft::LIFT_OK) return false;
        const cv::Vec3d w = inst.cameras[i].R_world_from_cam() * b;
        const cv::Vec3d c = inst.cameras[i].center();
        for (int k = 0; k < 3; ++k) {
            centers->at<double>(i, k) = c[k];
            bearings->at<double>(i, k) = w[k];
        }
    }
    return true;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Every field that triangulateRays shares with triangulate, compared bit for bit.
void expectSameBits(const ft::TriangulationResult& a, const ft::TriangulationResult& b, const std::string& what) {
    EXPECT_EQ(a.status, b.status) << what;
    EXPECT_EQ(a.exact, b.exact) << what;
    EXPECT_EQ(a.certifiedBy, b.certifiedBy) << what;
    EXPECT_EQ(a.iterations, b.iterations) << what;
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(sameBits(a.point[k], b.point[k])) << what << " point[" << k << "]";
    EXPECT_TRUE(sameBits(a.cost, b.cost)) << what;
    EXPECT_TRUE(sameBits(a.residual, b.residual)) << what;
    EXPECT_TRUE(sameBits(a.bound, b.bound) || (std::isnan(a.bound) && std::isnan(b.bound))) << what;
    EXPECT_TRUE(sameBits(a.gap, b.gap) || (std::isnan(a.gap) && std::isnan(b.gap))) << what;
    ASSERT_EQ(a.angularErrors.size(), b.angularErrors.size()) << what;
    for (size_t i = 0; i < a.angularErrors.size(); ++i)
        EXPECT_TRUE(sameBits(a.angularErrors[i], b.angularErrors[i])) << what << " angularErrors[" << i << "]";
    EXPECT_EQ(a.solver.status, b.solver.status) << what;
}

}  // namespace

TEST(TriangulateRays, GivesTriangulatesResultBitForBitOnTheProtocol) {
    int compared = 0;
    for (int method : {ft::METHOD_ALGEBRAIC, ft::METHOD_LOCAL, ft::METHOD_AUTO, ft::METHOD_SDP}) {
        ft::TriangulationParams p;
        p.method = method;
        for (int n : {2, 3, 5}) {
            ft::SyntheticSettings s;
            s.numCameras = n;
            s.imageNoise = 1.0;
            s.calibrationError = 0.5;
            s.outlier = n == 5;
            const int count = method == ft::METHOD_SDP ? 4 : 40;
            for (int k = 0; k < count; ++k) {
                const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, static_cast<uint64_t>(k));
                cv::Mat centers, bearings;
                if (!worldRays(inst, &centers, &bearings)) continue;
                const ft::TriangulationResult a = ft::triangulate(inst.cameras, inst.imagePoints, p);
                const ft::TriangulationResult b = ft::triangulateRays(centers, bearings, p);
                expectSameBits(a, b, std::string(ft::methodToString(method)) + " n " + std::to_string(n) + " k " +
                                         std::to_string(k));
                ASSERT_EQ(b.reprojectionErrors.size(), static_cast<size_t>(n));
                for (double e : b.reprojectionErrors) EXPECT_TRUE(std::isnan(e));
                for (int v : b.viewStatus) EXPECT_EQ(ft::LIFT_OK, v);
                ++compared;
            }
        }
    }
    EXPECT_GE(compared, 3 * 3 * 40 + 3 * 4 - 10);  // a few instances may have a pixel outside the model
}

TEST(TriangulateRays, NonUnitBearingsGiveTheUnitBearingsResult) {
    ft::SyntheticSettings s;
    s.numCameras = 4;
    s.imageNoise = 1.0;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 3);
    cv::Mat centers, bearings;
    ASSERT_TRUE(worldRays(inst, &centers, &bearings));
    const ft::TriangulationResult unit = ft::triangulateRays(centers, bearings);
    cv::Mat scaled = bearings.clone();
    for (int i = 0; i < scaled.rows; ++i) scaled.row(i) *= std::pow(10.0, 3 * i - 4);
    const ft::TriangulationResult r = ft::triangulateRays(centers, scaled);
    ASSERT_EQ(ft::STATUS_OK, r.status);
    EXPECT_TRUE(r.exact);
    EXPECT_LT(cv::norm(r.point - unit.point), 1e-9 * cv::norm(unit.point));
    EXPECT_NEAR(r.residual, unit.residual, 1e-9 * unit.residual);
}

TEST(TriangulateRays, AcceptsFloatAndThreeChannelInput) {
    const std::vector<cv::Vec3d> c{{0, 0, 0}, {1, 0, 0}};
    const std::vector<cv::Vec3d> w{{0.1, 0, 1}, {-0.1, 0, 1}};
    const ft::TriangulationResult a = ft::triangulateRays(c, w);
    ASSERT_EQ(ft::STATUS_OK, a.status);
    EXPECT_NEAR(a.point[0], 0.5, 1e-9);
    EXPECT_NEAR(a.point[2], 5.0, 1e-9);
    cv::Mat cf, wf;
    cv::Mat(c).reshape(1).convertTo(cf, CV_32F);
    cv::Mat(w).reshape(1).convertTo(wf, CV_32F);
    const ft::TriangulationResult b = ft::triangulateRays(cf, wf);
    EXPECT_EQ(ft::STATUS_OK, b.status);
    EXPECT_NEAR(b.point[2], 5.0, 1e-5);
}

TEST(TriangulateRays, StatusesOfDegenerateAndDivergingRays) {
    // Parallel rays: DEGENERATE. The same centre: DEGENERATE. Rays meeting behind but diverging in
    // front: AT_INFINITY (BEHIND_CAMERA before issue 27), except for ALGEBRAIC, whose point is the lines'
    // meeting point behind the cameras. Rays leaving a triangle outwards (mean
    // bearing zero, no point in front of all three even at infinity): BEHIND_CAMERA.
    const std::vector<cv::Vec3d> c{{0, 0, 0}, {1, 0, 0}};
    EXPECT_EQ(ft::STATUS_DEGENERATE, ft::triangulateRays(c, std::vector<cv::Vec3d>{{0, 0, 1}, {0, 0, 1}}).status);
    EXPECT_EQ(ft::STATUS_DEGENERATE,
              ft::triangulateRays(std::vector<cv::Vec3d>{{1, 2, 3}, {1, 2, 3}}, std::vector<cv::Vec3d>{{0.1, 0, 1}, {-0.1, 0, 1}}).status);
    for (int method : {ft::METHOD_ALGEBRAIC, ft::METHOD_LOCAL, ft::METHOD_AUTO}) {
        ft::TriangulationParams p;
        p.method = method;
        const ft::TriangulationResult r = ft::triangulateRays(c, std::vector<cv::Vec3d>{{-0.1, 0, 1}, {0.1, 0, 1}}, p);
        // ALGEBRAIC returns the lines' meeting point, behind the cameras.
        EXPECT_EQ(method == ft::METHOD_ALGEBRAIC ? ft::STATUS_BEHIND_CAMERA : ft::STATUS_AT_INFINITY, r.status) << ft::methodToString(method) << " " << ft::statusToString(r.status);
        EXPECT_FALSE(r.exact);
        const std::vector<cv::Vec3d> t{{1, 0, 0}, {-0.5, 0.8660254037844386, 0}, {-0.5, -0.8660254037844386, 0}};
        const ft::TriangulationResult b = ft::triangulateRays(t, t, p);
        EXPECT_EQ(ft::STATUS_BEHIND_CAMERA, b.status) << ft::methodToString(method) << " " << ft::statusToString(b.status);
    }
}


TEST(TriangulateRays, MisuseThrowsNamingTheArgument) {
    const std::vector<cv::Vec3d> c{{0, 0, 0}, {1, 0, 0}};
    const std::vector<cv::Vec3d> w{{0.1, 0, 1}, {-0.1, 0, 1}};
    expectThrowMentioning([&] { ft::triangulateRays(std::vector<cv::Vec3d>{c[0]}, std::vector<cv::Vec3d>{w[0]}); }, "two rays");
    expectThrowMentioning([&] { ft::triangulateRays(c, std::vector<cv::Vec3d>{w[0]}); }, "one bearing per centre");
    expectThrowMentioning([&] { ft::triangulateRays(cv::Mat(2, 2, CV_64F, cv::Scalar(0)), w); }, "centers");
    expectThrowMentioning([&] { ft::triangulateRays(c, cv::Mat(2, 4, CV_64F, cv::Scalar(1))); }, "bearings");
    expectThrowMentioning([&] { ft::triangulateRays(c, cv::Mat(2, 3, CV_32S, cv::Scalar(1))); }, "bearings");
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    expectThrowMentioning([&] { ft::triangulateRays(std::vector<cv::Vec3d>{{0, nan, 0}, c[1]}, w); }, "centers[0] is not finite");
    expectThrowMentioning([&] { ft::triangulateRays(c, std::vector<cv::Vec3d>{w[0], {inf, 0, 1}}); }, "bearings[1] is not finite");
    expectThrowMentioning([&] { ft::triangulateRays(c, std::vector<cv::Vec3d>{w[0], {0, 0, 0}}); }, "bearings[1] has no direction");
    expectThrowMentioning([&] { ft::triangulateRays(c, std::vector<cv::Vec3d>{w[0], {1e-170, 0, 0}}); }, "bearings[1] has no direction");
}
