// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Misuse throws cv::Exception with a message naming the argument; numerical outcomes are statuses.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"
#include "test_util.hpp"

namespace ft = cv::fisheyetri;
using fisheyetri_test::expectThrowMentioning;

namespace {

const cv::Matx33d kK(300, 0, 600, 0, 200, 400, 0, 0, 1);

std::vector<ft::Camera> twoCameras() {
    return {ft::Camera(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0)),
            ft::Camera(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(-1, 0, 0))};
}

const std::vector<cv::Vec2d> kPixels{{610, 400}, {580, 400}};


}  // namespace

TEST(BadInput, FewerThanTwoViewsThrows) {
    auto cams = twoCameras();
    cams.resize(1);
    expectThrowMentioning([&] { ft::triangulate(cams, std::vector<cv::Vec2d>{kPixels[0]}); }, "two views");
}

TEST(BadInput, MismatchedCountsThrow) {
    std::vector<cv::Vec2d> three{kPixels[0], kPixels[1], kPixels[1]};
    expectThrowMentioning([&] { ft::triangulate(twoCameras(), three); }, "imagePoints");
}

TEST(BadInput, WrongShapeThrows) {
    cv::Mat wrong(2, 3, CV_64F, cv::Scalar(1.0));
    expectThrowMentioning([&] { ft::triangulate(twoCameras(), wrong); }, "imagePoints");
    cv::Mat ints(2, 2, CV_32S, cv::Scalar(1));
    expectThrowMentioning([&] { ft::triangulate(twoCameras(), ints); }, "imagePoints");
}

TEST(BadInput, NanPixelThrows) {
    std::vector<cv::Vec2d> uv = kPixels;
    uv[1][0] = std::numeric_limits<double>::quiet_NaN();
    expectThrowMentioning([&] { ft::triangulate(twoCameras(), uv); }, "imagePoints[1]");
}

TEST(BadInput, NegativeXiThrows) {
    expectThrowMentioning([] { ft::Camera(kK, cv::noArray(), -0.2); }, "xi = -0.2");
    auto cams = twoCameras();
    cams[1].t_cam_from_world[0] = std::nan("");  // the intrinsics are read-only: an invalid pose instead
    expectThrowMentioning([&] { ft::triangulate(cams, kPixels); }, "camera 1");
}

TEST(BadInput, NonFiniteXiOrKThrows) {
    expectThrowMentioning([] { ft::Camera(kK, cv::noArray(), std::nan("")); }, "xi");
    cv::Matx33d K = kK;
    K(0, 2) = std::numeric_limits<double>::infinity();
    expectThrowMentioning([&] { ft::Camera(K, cv::noArray(), 0.5); }, "K");
    K = kK;
    K(0, 0) = 0.0;
    expectThrowMentioning([&] { ft::Camera(K, cv::noArray(), 0.5); }, "fx");
}

TEST(BadInput, NonRotationThrows) {
    cv::Matx33d R = cv::Matx33d::eye() * 2.0;
    expectThrowMentioning([&] { ft::Camera(kK, cv::noArray(), 0.5, R, cv::Vec3d(0, 0, 0)); }, "rotation");
    expectThrowMentioning([&] { ft::Camera(kK, cv::Mat::zeros(1, 3, CV_64F), 0.5); }, "D");
}

TEST(BadInput, UnknownMethodOrBadParamsThrow) {
    ft::TriangulationParams p;
    p.method = 42;
    expectThrowMentioning([&] { ft::triangulate(twoCameras(), kPixels, p); }, "method");
    p = ft::TriangulationParams();
    p.maxDistanceRel = -1.0;
    expectThrowMentioning([&] { ft::triangulate(twoCameras(), kPixels, p); }, "maxDistanceRel");
}

TEST(BadInput, PointsBehindCamerasAreAStatusNotAnError) {
    // Both rays point away from each other in front of the cameras: no finite point fits, the
    // best is at infinity in front of both (STATUS_AT_INFINITY since issue 27).
    auto cams = twoCameras();
    std::vector<cv::Vec2d> uv(2);
    cams[0].projectCam(cv::Vec3d(-0.5, 0, 1), uv[0]);
    cams[1].projectCam(cv::Vec3d(0.5, 0, 1), uv[1]);
    const ft::TriangulationResult r = ft::triangulate(cams, uv);
    EXPECT_EQ(ft::STATUS_AT_INFINITY, r.status);
    // Three rays leaving a triangle outwards: they meet only behind every camera and their mean
    // bearing is zero, so no point in front of every camera fits, also not at infinity.
    const std::vector<cv::Vec3d> c{{1, 0, 0}, {-0.5, 0.8660254037844386, 0}, {-0.5, -0.8660254037844386, 0}};
    const ft::TriangulationResult b = ft::triangulateRays(c, c);
    EXPECT_EQ(ft::STATUS_BEHIND_CAMERA, b.status) << ft::statusToString(b.status);
}

TEST(BadInput, BatchWithBadShapeThrowsButNanTracksGetStatus) {
    cv::Mat wrong(3, 5, CV_64F, cv::Scalar(0.0));
    expectThrowMentioning([&] { ft::triangulatePoints(twoCameras(), wrong); }, "imagePoints");
    cv::Mat tracks(2, 4, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
    tracks.at<double>(0, 0) = 610;
    tracks.at<double>(0, 1) = 400;
    tracks.at<double>(0, 2) = 580;
    tracks.at<double>(0, 3) = 400;
    const auto results = ft::triangulatePoints(twoCameras(), tracks);
    ASSERT_EQ(2u, results.size());
    EXPECT_EQ(ft::STATUS_OK, results[0].status);
    EXPECT_EQ(ft::STATUS_DEGENERATE, results[1].status);
}

TEST(BadInput, BadSyntheticSettingsThrow) {
    ft::SyntheticSettings s;
    s.numCameras = 1;
    expectThrowMentioning([&] { ft::makeSyntheticInstance(s, 0); }, "numCameras");
}

TEST(BadInput, SyntheticFieldOfViewBeyondTheModelThrows) {
    ft::SyntheticSettings s;
    s.xi = 0.0;  // a perspective camera images rays below 90 degrees only
    s.maxRayAngleDeg = 150.0;
    expectThrowMentioning([&] { ft::makeSyntheticInstance(s, 0); }, "maxRayAngleDeg");
    s.maxRayAngleDeg = 1e-4;  // would make the rejection sampling of orientations hang
    expectThrowMentioning([&] { ft::makeSyntheticInstance(s, 0); }, "maxRayAngleDeg");
}

TEST(BadInput, TrackSeenOnceReportsTheLiftStatusOfItsView) {
    auto cams = twoCameras();
    cams[0].imageSize = cv::Size(1200, 800);
    cv::Mat tracks(1, 4, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
    tracks.at<double>(0, 0) = -50.0;  // outside the image of camera 0
    tracks.at<double>(0, 1) = 400.0;
    const auto results = ft::triangulatePoints(cams, tracks);
    EXPECT_EQ(ft::STATUS_DEGENERATE, results[0].status);
    EXPECT_EQ(ft::LIFT_OUTSIDE_IMAGE, results[0].viewStatus[0]);
    EXPECT_EQ(ft::LIFT_NOT_OBSERVED, results[0].viewStatus[1]);
}

TEST(BadInput, ObservationIndexOutOfRangeThrowsNamingTheRow) {
    const std::vector<cv::Vec2d> px{kPixels[0], kPixels[1]};
    expectThrowMentioning([&] { ft::triangulateObservations(twoCameras(), {0, -3}, {0, 1}, px); }, "row 1 has point index -3");
    expectThrowMentioning([&] { ft::triangulateObservations(twoCameras(), {0, 0}, {0, 2}, px); }, "row 1 has camera index 2");
    expectThrowMentioning([&] { ft::triangulateObservations(twoCameras(), {0, 0}, {-1, 1}, px); }, "row 0 has camera index -1");
}

TEST(BadInput, ObservationDuplicatePointCameraPairThrows) {
    const std::vector<cv::Vec2d> px{kPixels[0], kPixels[1], kPixels[1]};
    expectThrowMentioning([&] { ft::triangulateObservations(twoCameras(), {4, 2, 4}, {1, 0, 1}, px); },
                          "rows 0 and 2 both observe point 4 from camera 1");
}

TEST(BadInput, ObservationCountOrShapeMismatchThrows) {
    const std::vector<cv::Vec2d> px{kPixels[0], kPixels[1]};
    expectThrowMentioning([&] { ft::triangulateObservations(twoCameras(), {0, 0}, {0}, px); }, "camera indices");
    expectThrowMentioning([&] { ft::triangulateObservations(twoCameras(), {0, 0, 0}, {0, 1, 1}, px); }, "imagePoints has 2 points for 3 rows");
    cv::Mat wrong(2, 3, CV_64F, cv::Scalar(1.0));
    expectThrowMentioning([&] { ft::triangulateObservations(twoCameras(), {0, 0}, {0, 1}, wrong); }, "imagePoints");
}

TEST(BadInput, NonFiniteObservationPixelIsAStatusNotAnError) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<cv::Vec2d> px{kPixels[0], {nan, 400}, kPixels[0], kPixels[1]};
    const ft::ObservationBatch b = ft::triangulateObservations(twoCameras(), {0, 0, 1, 1}, {0, 1, 0, 1}, px);
    ASSERT_EQ(2u, b.numPoints());
    EXPECT_EQ(ft::STATUS_OUTSIDE_VALID_REGION, b.status[0]);
    EXPECT_EQ(ft::LIFT_NOT_FINITE, b.viewStatus[1]);
    EXPECT_EQ(ft::LIFT_OK, b.viewStatus[0]);
    EXPECT_TRUE(std::isnan(b.points[0][0]));
    EXPECT_EQ(ft::STATUS_OK, b.status[1]);
}

// The batches validate every camera per call: each defect, one at a time on camera 1 of a batch,
// throws the failing check's message with the camera's index, and the rotation test keeps
// its threshold (R^T R = I to 1e-6: an error of 8e-7 passes, 1.2e-6 does not).
TEST(BadInput, EachDefectOfAUnifiedCameraInABatchIsNamed) {
    const std::vector<int64_t> pid{0, 0};
    const std::vector<int> cid{0, 1};
    const auto observe = [&](const std::vector<ft::Camera>& cams) {
        ft::triangulateObservations(cams, pid, cid, kPixels);
    };
    ASSERT_NO_THROW(observe(twoCameras()));
    struct Defect {
        const char* message;
        void (*apply)(ft::Camera*);
    };
    // K, D and xi are read-only (checked once, when the camera is built): what a caller can
    // change after construction is the pose and the image size.
    const Defect defects[] = {
        {"pose has non-finite entries", [](ft::Camera* c) { c->R_cam_from_world(1, 2) = std::numeric_limits<double>::infinity(); }},
        {"pose has non-finite entries", [](ft::Camera* c) { c->t_cam_from_world[0] = std::numeric_limits<double>::quiet_NaN(); }},
        {"R is not a rotation", [](ft::Camera* c) { c->R_cam_from_world = cv::Matx33d::eye() * (1.0 + 6e-7); }},
        {"R is not a rotation", [](ft::Camera* c) { c->R_cam_from_world = cv::Matx33d(1, 0, 0, 0, 1, 0, 0, 0, -1); }},
        {"imageSize must be non-negative", [](ft::Camera* c) { c->imageSize = cv::Size(-1, 10); }},
    };
    for (const Defect& d : defects) {
        auto cams = twoCameras();
        d.apply(&cams[1]);
        fisheyetri_test::expectThrowMentioningAll([&] { observe(cams); }, {"camera 1", d.message});
        expectThrowMentioning([&] { cams[1].validate("validate"); }, d.message);
    }
    auto nearRotation = twoCameras();
    nearRotation[1].R_cam_from_world = cv::Matx33d::eye() * (1.0 + 4e-7);  // R^T R - I = 8e-7
    EXPECT_NO_THROW(observe(nearRotation));
}
