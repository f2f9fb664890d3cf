// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Camera with a lens model: names, parameters, validation, and triangulation with a rig that
// mixes every wide model.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

// The message of the cv::Exception that f throws ("" when it throws none).
template <class F>
std::string errorOf(F f) {
    try {
        f();
    } catch (const cv::Exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(CameraModel, NamesRoundTripCaseInsensitively) {
    for (int i = ft::MODEL_UNIFIED; i <= ft::MODEL_EQUIRECTANGULAR; ++i) {
        const ft::CameraModel m = static_cast<ft::CameraModel>(i);
        const std::string name = ft::modelToString(m);
        EXPECT_EQ(ft::modelFromString(name), m);
        std::string lower = name;
        for (char& c : lower) c = static_cast<char>(std::tolower(c));
        EXPECT_EQ(ft::modelFromString(lower), m);
    }
    EXPECT_EQ(ft::modelToString(ft::MODEL_DOUBLE_SPHERE), "DOUBLE_SPHERE");
    EXPECT_EQ(ft::modelFromString("Opencv_Fisheye"), ft::MODEL_OPENCV_FISHEYE);
    const std::string msg = errorOf([] { ft::modelFromString("kb5"); });
    EXPECT_NE(msg.find("'kb5'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("EQUIRECTANGULAR"), std::string::npos) << msg;
}

TEST(CameraModel, ParamNamesFollowTheDocumentedOrder) {
    const std::vector<cv::String> ds = ft::modelParamNames(ft::MODEL_DOUBLE_SPHERE);
    EXPECT_EQ(ds, (std::vector<cv::String>{"fx", "fy", "cx", "cy", "xi", "alpha"}));
    EXPECT_EQ(ft::modelParamNames(ft::MODEL_UNIFIED).size(), 9u);
    EXPECT_EQ(ft::modelParamNames(ft::MODEL_FULL_OPENCV).size(), 12u);
    EXPECT_EQ(ft::modelParamNames(ft::MODEL_SIMPLE_RADIAL), (std::vector<cv::String>{"f", "cx", "cy", "k"}));
    EXPECT_EQ(ft::modelParamNames(ft::MODEL_EQUIRECTANGULAR), (std::vector<cv::String>{"w", "h"}));
}

TEST(CameraModel, ParamsAndModelAreKept) {
    const std::vector<double> p{200, 201, 320, 240, 0.3, 0.6};
    const ft::Camera cam(ft::MODEL_DOUBLE_SPHERE, p, cv::Vec3d(0.1, 0.2, 0.3), cv::Vec3d(1, 2, 3), cv::Size(640, 480));
    EXPECT_EQ(cam.model(), ft::MODEL_DOUBLE_SPHERE);
    EXPECT_EQ(cam.params(), p);
    EXPECT_EQ(cam.imageSize, cv::Size(640, 480));
    EXPECT_EQ(cam.K(), cv::Matx33d(200, 0, 320, 0, 201, 240, 0, 0, 1));
    EXPECT_EQ(cam.xi(), 0.0);
    const ft::Camera copy(cam.model(), cam.params(), cam.rvec(), cam.t_cam_from_world, cam.imageSize);
    cv::Vec2d a, b;
    ASSERT_EQ(cam.projectCam(cv::Vec3d(0.3, -0.2, -0.1), a), ft::LIFT_OK);
    ASSERT_EQ(copy.projectCam(cv::Vec3d(0.3, -0.2, -0.1), b), ft::LIFT_OK);
    EXPECT_EQ(a, b);
}

TEST(CameraModel, ClassicConstructorIsUnifiedWithSkew) {
    const cv::Matx33d K(410, 1.5, 640, 0, 395, 480, 0, 0, 1);
    const ft::Camera cam(K, cv::Vec4d(-0.04, 0.008, 6e-4, -4e-4), 0.7);
    EXPECT_EQ(cam.model(), ft::MODEL_UNIFIED);
    EXPECT_EQ(cam.params(), (std::vector<double>{410, 395, 640, 480, 0.7, -0.04, 0.008, 6e-4, -4e-4}));
    // Without skew the two constructors make the same camera.
    const ft::Camera noSkew(cv::Matx33d(410, 0, 640, 0, 395, 480, 0, 0, 1), cv::Vec4d(-0.04, 0.008, 6e-4, -4e-4), 0.7);
    const ft::Camera fromParams(ft::MODEL_UNIFIED, noSkew.params());
    EXPECT_EQ(fromParams.K(), noSkew.K());
    EXPECT_EQ(fromParams.D(), noSkew.D());
    EXPECT_EQ(fromParams.xi(), noSkew.xi());
}

TEST(CameraModel, WrongParameterCountNamesTheModelAndItsParameters) {
    const std::string msg = errorOf([] { ft::Camera(ft::MODEL_DOUBLE_SPHERE, std::vector<double>{200, 200, 320, 240, 0.3}); });
    EXPECT_NE(msg.find("DOUBLE_SPHERE"), std::string::npos) << msg;
    EXPECT_NE(msg.find("6 parameters (fx fy cx cy xi alpha); got 5"), std::string::npos) << msg;
    EXPECT_NE(errorOf([] { ft::Camera(ft::MODEL_PINHOLE, cv::noArray()); }).find("got 0"), std::string::npos);
    EXPECT_NE(errorOf([] { ft::Camera(static_cast<ft::CameraModel>(42), std::vector<double>{1}); }).find("unknown camera model 42"),
              std::string::npos);
}

TEST(CameraModel, ParameterOutsideItsRangeIsRejectedByName) {
    struct Bad {
        ft::CameraModel model;
        std::vector<double> params;
        const char* expected;
    };
    const double nan = std::nan("");
    const std::vector<Bad> cases{
        {ft::MODEL_DOUBLE_SPHERE, {200, 200, 320, 240, 1.3, 0.6}, "DOUBLE_SPHERE parameter xi = 1.3; it must be in [-1, 1]"},
        {ft::MODEL_DOUBLE_SPHERE, {200, 200, 320, 240, 0.3, -0.1}, "alpha = -0.1; it must be in [0, 1]"},
        {ft::MODEL_UCM, {200, 200, 320, 240, 1.5}, "UCM parameter alpha = 1.5; it must be in [0, 1]"},
        {ft::MODEL_EUCM, {200, 200, 320, 240, 0.5, 0.0}, "EUCM parameter beta = 0; it must be > 0"},
        {ft::MODEL_FOV, {200, 200, 320, 240, 3.2}, "FOV parameter omega = 3.2; it must be in (0, 3.14159)"},
        {ft::MODEL_OPENCV_FISHEYE, {200, -200, 320, 240, 0, 0, 0, 0}, "OPENCV_FISHEYE parameter fy = -200; it must be > 0"},
        {ft::MODEL_OPENCV, {200, 200, 320, 240, nan, 0, 0, 0}, "OPENCV parameter k1 = nan; it must be finite"},
        {ft::MODEL_SIMPLE_PINHOLE, {0, 320, 240}, "SIMPLE_PINHOLE parameter f = 0; it must be > 0"},
        {ft::MODEL_UNIFIED, {200, 200, 320, 240, -0.2, 0, 0, 0, 0}, "UNIFIED parameter xi = -0.2; it must be >= 0"},
        {ft::MODEL_EQUIRECTANGULAR, {2000, 0}, "EQUIRECTANGULAR parameter h = 0; it must be > 0"},
    };
    for (const Bad& b : cases) {
        const std::string msg = errorOf([&] { ft::Camera(b.model, b.params); });
        EXPECT_NE(msg.find(b.expected), std::string::npos) << msg;
    }
}

// The intrinsics are read-only (K(), D(), xi() return copies); what a caller can change is the
// pose and the image size, and validate() polices those.
TEST(CameraModel, ChangedPoseOfAModelCameraIsRejected) {
    ft::Camera cam(ft::MODEL_OPENCV_FISHEYE, std::vector<double>{380, 381, 640, 480, 0.02, -0.003, 0.0005, -0.00003});
    EXPECT_NO_THROW(cam.validate());
    cam.R_cam_from_world(0, 0) = 2.0;
    const std::string msg = errorOf([&] { cam.validate("triangulate: camera 1"); });
    EXPECT_NE(msg.find("triangulate: camera 1: R is not a rotation"), std::string::npos) << msg;
    cv::Mat uv;
    EXPECT_THROW(ft::projectPoints(std::vector<cv::Point3d>{{0, 0, 1}}, uv, cam), cv::Exception);
}

TEST(CameraModel, TriangulateNamesTheCameraWithAnInvalidPose) {
    ft::Camera good(ft::MODEL_PINHOLE, std::vector<double>{500, 500, 320, 240});
    ft::Camera changed = good;
    changed.t_cam_from_world[0] = std::numeric_limits<double>::quiet_NaN();
    const std::string msg = errorOf([&] {
        ft::triangulate({good, changed}, std::vector<cv::Point2d>{{320, 240}, {320, 240}});
    });
    EXPECT_NE(msg.find("camera 1"), std::string::npos) << msg;
    EXPECT_NE(msg.find("pose"), std::string::npos) << msg;
}

namespace {

// A camera at centre c looking along `forward` (world frame), the point seen at `rayAngle` off its axis.
cv::Matx33d lookRotation(const cv::Vec3d& forward, double rayAngle, std::mt19937& rng) {
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    // Tilt the axis away from `forward` by rayAngle about a random perpendicular direction.
    cv::Vec3d f = forward / cv::norm(forward);
    cv::Vec3d perp = f.cross(cv::Vec3d(U(rng), U(rng), U(rng)));
    perp /= cv::norm(perp);
    const cv::Vec3d z = std::cos(rayAngle) * f + std::sin(rayAngle) * perp;  // optical axis
    cv::Vec3d x = z.cross(cv::Vec3d(0, 1, 0.3));
    x /= cv::norm(x);
    const cv::Vec3d y = z.cross(x);
    return cv::Matx33d(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);  // rows: camera axes in world
}

}  // namespace

TEST(CameraModel, RigMixingEveryWideModelRecoversTheExactPointAndCertifiesIt) {
    struct Lens {
        ft::CameraModel model;
        std::vector<double> params;
    };
    const std::vector<Lens> lenses{
        {ft::MODEL_UNIFIED, {410, 395, 640, 480, 1.2, -0.04, 0.008, 6e-4, -4e-4}},
        {ft::MODEL_UCM, {300, 305, 640, 480, 0.6}},
        {ft::MODEL_EUCM, {350, 352, 640, 480, 0.6, 1.1}},
        {ft::MODEL_DOUBLE_SPHERE, {158.286, 158.2, 254.9, 256.9, -0.17213, 0.59312}},
        {ft::MODEL_OPENCV_FISHEYE, {380, 381, 640, 480, 0.02, -0.003, 0.0005, -0.00003}},
        {ft::MODEL_FOV, {300, 301, 640, 480, 0.9}},
        {ft::MODEL_EQUIRECTANGULAR, {2000, 1000}},
    };
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> U(-1.0, 1.0), A(0.0, 1.0);
    int certified = 0;
    double widestOverall = 0.0;
    const int trials = 20;
    for (int trial = 0; trial < trials; ++trial) {
        const cv::Vec3d X(U(rng), U(rng), U(rng));
        std::vector<ft::Camera> cams;
        std::vector<cv::Point2d> pixels;
        double widest = 0.0;
        for (size_t i = 0; i < lenses.size(); ++i) {
            const double azimuth = 2.0 * CV_PI * (i + 0.3 * A(rng)) / lenses.size();
            const cv::Vec3d c = 4.0 * cv::Vec3d(std::cos(azimuth), std::sin(azimuth), 0.4 * U(rng));
            ft::Camera probe(lenses[i].model, lenses[i].params);
            // The point at up to 95% of the lens's largest ray angle off its axis.
            const double angle = 0.95 * probe.maxRayAngle() * A(rng);
            const cv::Matx33d R = lookRotation(X - c, angle, rng);
            ft::Camera cam(lenses[i].model, lenses[i].params, R, -(R * c));
            cv::Vec2d px;
            ASSERT_EQ(cam.projectCam(R * (X - c), px), ft::LIFT_OK) << ft::modelToString(lenses[i].model);
            cams.push_back(cam);
            pixels.emplace_back(px[0], px[1]);
            widest = std::max(widest, angle);
        }
        const ft::TriangulationResult r = ft::triangulate(cams, pixels);
        ASSERT_EQ(r.status, ft::STATUS_OK) << "trial " << trial;
        EXPECT_LT(cv::norm(r.point - X), 1e-9 * cv::norm(X)) << "trial " << trial;
        for (int s : r.viewStatus) EXPECT_EQ(s, ft::LIFT_OK);
        for (double e : r.reprojectionErrors) EXPECT_LT(e, 1e-6);
        certified += r.exact;
        widestOverall = std::max(widestOverall, widest);
    }
    EXPECT_EQ(certified, trials);
    EXPECT_GT(widestOverall, 0.5 * CV_PI + 0.3);  // some views see the point far behind their image plane
}
