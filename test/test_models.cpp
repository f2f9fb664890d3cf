// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Lens models: parity with OpenCV, the identities between models, round trips up to each
// model's limit (past 90 degrees and past a 180-degree field of view where the model allows),
// and pixels or rays outside a model.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>

#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

cv::Vec3d rayAt(double theta, double phi) {
    return cv::Vec3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

double angleBetween(const cv::Vec3d& a, const cv::Vec3d& b) {
    return std::atan2(cv::norm(a.cross(b)), a.dot(b));
}

struct ModelCase {
    ft::CameraModel model;
    std::vector<double> params;
};

// One camera of every model, with parameters of the size calibration tools report.
std::vector<ModelCase> everyModel() {
    return {
        {ft::MODEL_UNIFIED, {410, 395, 640, 480, 1.2, -0.04, 0.008, 6e-4, -4e-4}},
        {ft::MODEL_UNIFIED, {410, 395, 640, 480, 1.6, 0, 0, 0, 0}},
        {ft::MODEL_UCM, {300, 305, 640, 480, 0.6}},
        {ft::MODEL_UCM, {300, 305, 640, 480, 0.4}},
        {ft::MODEL_EUCM, {350, 352, 640, 480, 0.6, 1.1}},
        {ft::MODEL_EUCM, {350, 352, 640, 480, 0.45, 0.9}},
        {ft::MODEL_DOUBLE_SPHERE, {158.286, 158.2, 254.9, 256.9, -0.17213, 0.59312}},  // TUM-VI cam0
        {ft::MODEL_DOUBLE_SPHERE, {200, 201, 320, 240, 0.3, 0.6}},
        {ft::MODEL_OPENCV_FISHEYE, {380, 381, 640, 480, 0.02, -0.003, 0.0005, -0.00003}},
        {ft::MODEL_OPENCV_FISHEYE, {280, 280, 320, 240, -0.05, 0.002, 0, 0}},
        {ft::MODEL_FOV, {300, 301, 640, 480, 0.9}},
        {ft::MODEL_PINHOLE, {500, 510, 320, 240}},
        {ft::MODEL_SIMPLE_PINHOLE, {500, 320, 240}},
        {ft::MODEL_SIMPLE_RADIAL, {500, 320, 240, -0.05}},
        {ft::MODEL_RADIAL, {500, 320, 240, -0.1, 0.01}},
        {ft::MODEL_OPENCV, {500, 510, 320, 240, -0.28, 0.07, 1e-4, -2e-4}},
        {ft::MODEL_FULL_OPENCV, {500, 510, 320, 240, 0.2, -0.1, 1e-4, -2e-4, 0.01, 0.3, -0.05, 0.02}},
        {ft::MODEL_EQUIRECTANGULAR, {2000, 1000}},
    };
}

std::string nameOf(const ModelCase& c) {
    std::string s = ft::modelToString(c.model) + "(";
    for (size_t i = 0; i < c.params.size(); ++i) s += (i ? ", " : "") + cv::format("%g", c.params[i]);
    return s + ")";
}

// The largest ray angle a round trip is asked to cover: 98% of the model's (the lift loses
// conditioning where the projection folds); 60 degrees where a perspective lens has no fold
// (beyond, pixels run to 1e5 and 1e-9 px is below their round-off).
double testAngle(const ft::Camera& cam) {
    const double limit = cam.maxRayAngle();
    return std::abs(limit - 0.5 * CV_PI) < 1e-12 ? 60.0 * CV_PI / 180.0 : 0.98 * limit;
}

}  // namespace

TEST(Models, OpenCvFisheyeMatchesCvFisheyeOnTheFrontHemisphere) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    const cv::Matx33d K(380, 0, 640, 0, 381, 480, 0, 0, 1);
    const cv::Vec4d D(0.02, -0.003, 0.0005, -0.00003);
    const cv::Vec3d rvec(0.2, -0.1, 0.3), tvec(0.4, -0.2, 1.5);
    const ft::Camera cam(ft::MODEL_OPENCV_FISHEYE, std::vector<double>{380, 381, 640, 480, D[0], D[1], D[2], D[3]}, rvec, tvec);
    std::vector<cv::Vec3d> X;
    for (int k = 0; k < 300; ++k) {
        const cv::Vec3d Xc = (0.5 + 4.0 * std::abs(U(rng))) * rayAt(85.0 * CV_PI / 180.0 * std::abs(U(rng)), CV_PI * U(rng));
        X.push_back(cam.R_world_from_cam() * (Xc - cam.t_cam_from_world));
    }
    cv::Mat ours, status, theirs;
    ft::projectPoints(X, ours, cam, status);
    cv::fisheye::projectPoints(X, theirs, rvec, tvec, K, D);
    ASSERT_EQ(theirs.total(), ours.total());
    for (int i = 0; i < ours.rows; ++i) {
        ASSERT_EQ(status.at<int>(i), ft::LIFT_OK);
        const cv::Vec2d a = ours.at<cv::Vec2d>(i), b = theirs.at<cv::Vec2d>(i);
        EXPECT_NEAR(a[0], b[0], 1e-9) << i;
        EXPECT_NEAR(a[1], b[1], 1e-9) << i;
    }
}

TEST(Models, OpenCvAndFullOpenCvMatchCvProjectPointsInTheirValidRegion) {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    const cv::Vec3d rvec(-0.1, 0.25, 0.05), tvec(0.1, 0.3, 2.0);
    for (const ModelCase& c : everyModel()) {
        if (c.model != ft::MODEL_OPENCV && c.model != ft::MODEL_FULL_OPENCV) continue;
        const ft::Camera cam(c.model, c.params, rvec, tvec);
        const cv::Matx33d K(c.params[0], 0, c.params[2], 0, c.params[1], c.params[3], 0, 0, 1);
        const std::vector<double> dist(c.params.begin() + 4, c.params.end());  // k1 k2 p1 p2 [k3 k4 k5 k6]
        std::vector<cv::Vec3d> X;
        const double theta = std::min(0.95 * cam.maxRayAngle(), 60.0 * CV_PI / 180.0);  // pixels below ~1e4
        for (int k = 0; k < 300; ++k) {
            const cv::Vec3d Xc = (0.5 + 4.0 * std::abs(U(rng))) * rayAt(theta * std::abs(U(rng)), CV_PI * U(rng));
            X.push_back(cam.R_world_from_cam() * (Xc - cam.t_cam_from_world));
        }
        cv::Mat ours, status;
        std::vector<cv::Point2d> theirs;
        ft::projectPoints(X, ours, cam, status);
        cv::projectPoints(X, rvec, tvec, K, dist, theirs);
        int compared = 0;
        for (int i = 0; i < ours.rows; ++i) {
            if (status.at<int>(i) != ft::LIFT_OK) continue;  // a fold of the tangential terms
            const cv::Vec2d a = ours.at<cv::Vec2d>(i);
            EXPECT_NEAR(a[0], theirs[i].x, 1e-9) << nameOf(c) << " point " << i;
            EXPECT_NEAR(a[1], theirs[i].y, 1e-9) << nameOf(c) << " point " << i;
            ++compared;
        }
        EXPECT_GE(compared, 290) << nameOf(c);
    }
}

TEST(Models, UnifiedFromParamsMatchesOmnidir) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    const cv::Vec3d rvec(0.3, -0.2, 0.1), tvec(0.5, -0.3, 2.0);
    const std::vector<double> p{410, 395, 640, 480, 1.2, -0.04, 0.008, 6e-4, -4e-4};
    const ft::Camera cam(ft::MODEL_UNIFIED, p, rvec, tvec);
    std::vector<cv::Vec3d> X;
    for (int k = 0; k < 200; ++k) {
        const cv::Vec3d Xc = (1.0 + 5.0 * std::abs(U(rng))) * rayAt(1.7 * std::abs(U(rng)), CV_PI * U(rng));
        X.push_back(cam.R_world_from_cam() * (Xc - cam.t_cam_from_world));
    }
    cv::Mat ours, theirs;
    ft::projectPoints(X, ours, cam);
    const cv::Matx33d K(p[0], 0, p[2], 0, p[1], p[3], 0, 0, 1);
    const cv::Vec4d D(p[5], p[6], p[7], p[8]);
    cv::omnidir::projectPoints(cv::Mat(X).reshape(3), theirs, cv::Mat(rvec), cv::Mat(tvec), cv::Mat(K), p[4], cv::Mat(D));
    for (int i = 0; i < ours.rows; ++i) {
        const cv::Vec2d a = ours.at<cv::Vec2d>(i), b = theirs.at<cv::Vec2d>(i);
        EXPECT_NEAR(a[0], b[0], 1e-9) << i;
        EXPECT_NEAR(a[1], b[1], 1e-9) << i;
    }
}

namespace {

// Both cameras image the same rays (also past 90 degrees) at the same pixels, lift the same pixels
// to the same bearings and agree on which rays and pixels are outside.
void expectSameCamera(const ft::Camera& a, const ft::Camera& b, const std::string& what) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (int k = 0; k < 400; ++k) {
        const cv::Vec3d ray = rayAt(CV_PI * U(rng), 2.0 * CV_PI * U(rng));
        cv::Vec2d pa, pb;
        const int sa = a.projectCam(ray, pa), sb = b.projectCam(ray, pb);
        ASSERT_EQ(sa, sb) << what << " ray " << k;
        if (sa != ft::LIFT_OK) continue;
        EXPECT_NEAR(pa[0], pb[0], 1e-9) << what << " ray " << k;
        EXPECT_NEAR(pa[1], pb[1], 1e-9) << what << " ray " << k;
        cv::Vec3d ba, bb;
        ASSERT_EQ(a.liftPixel(pa, ba), ft::LIFT_OK) << what;
        ASSERT_EQ(b.liftPixel(pa, bb), ft::LIFT_OK) << what;
        EXPECT_LT(angleBetween(ba, bb), 1e-12) << what << " ray " << k;
    }
    EXPECT_NEAR(a.maxRayAngle(), b.maxRayAngle(), 1e-12) << what;
}

}  // namespace

TEST(Models, UcmIsUnifiedWithMappedParameters) {
    for (double alpha : {0.0, 0.3, 0.5, 0.6, 0.8}) {
        const double f = 300, xi = alpha / (1 - alpha), fMei = f / (1 - alpha);
        expectSameCamera(ft::Camera(ft::MODEL_UCM, std::vector<double>{f, 1.02 * f, 640, 480, alpha}),
                         ft::Camera(ft::MODEL_UNIFIED, std::vector<double>{fMei, 1.02 * fMei, 640, 480, xi, 0, 0, 0, 0}),
                         cv::format("UCM alpha %g", alpha));
    }
}

TEST(Models, EucmWithBetaOneIsUcm) {
    for (double alpha : {0.0, 0.3, 0.5, 0.6, 0.8, 1.0})
        expectSameCamera(ft::Camera(ft::MODEL_EUCM, std::vector<double>{300, 306, 640, 480, alpha, 1.0}),
                         ft::Camera(ft::MODEL_UCM, std::vector<double>{300, 306, 640, 480, alpha}), cv::format("EUCM alpha %g", alpha));
}

TEST(Models, DoubleSphereWithXiZeroIsUcm) {
    for (double alpha : {0.0, 0.3, 0.5, 0.6, 0.8})
        expectSameCamera(ft::Camera(ft::MODEL_DOUBLE_SPHERE, std::vector<double>{300, 306, 640, 480, 0.0, alpha}),
                         ft::Camera(ft::MODEL_UCM, std::vector<double>{300, 306, 640, 480, alpha}), cv::format("DS alpha %g", alpha));
}

TEST(Models, DoubleSphereWithAlphaZeroIsUnifiedWithoutDistortion) {
    for (double xi : {0.0, 0.2, 0.6, 1.0})
        expectSameCamera(ft::Camera(ft::MODEL_DOUBLE_SPHERE, std::vector<double>{300, 306, 640, 480, xi, 0.0}),
                         ft::Camera(ft::MODEL_UNIFIED, std::vector<double>{300, 306, 640, 480, xi, 0, 0, 0, 0}), cv::format("DS xi %g", xi));
}

TEST(Models, LargestRayAnglesMatchThePublishedValues) {
    auto deg = [](const ft::Camera& c) { return c.maxRayAngle() * 180.0 / CV_PI; };
    // UCM alpha = 0.6 is Mei xi = 1.5: arccos(-1/1.5) = 131.81 degrees.
    EXPECT_NEAR(deg(ft::Camera(ft::MODEL_UCM, std::vector<double>{300, 300, 0, 0, 0.6})), 131.81, 0.01);
    EXPECT_NEAR(deg(ft::Camera(ft::MODEL_EUCM, std::vector<double>{300, 300, 0, 0, 0.6, 1.1})), 133.17, 0.01);
    // TUM-VI cam0: the exact boundary of the double sphere's image is at 126.12 degrees; the
    // paper's (conservative) z > -w2 d1 stops at 125.23.
    EXPECT_NEAR(deg(ft::Camera(ft::MODEL_DOUBLE_SPHERE, std::vector<double>{158.286, 158.2, 254.9, 256.9, -0.17213, 0.59312})),
                126.12, 0.01);
    EXPECT_NEAR(deg(ft::Camera(ft::MODEL_DOUBLE_SPHERE, std::vector<double>{300, 300, 0, 0, 1.0, 0.0})), 180.0, 1e-6);
    // d'(theta) = 1 - 0.3 theta^2 vanishes at sqrt(1/0.3).
    EXPECT_NEAR(ft::Camera(ft::MODEL_OPENCV_FISHEYE, std::vector<double>{300, 300, 0, 0, -0.1, 0, 0, 0}).maxRayAngle(),
                std::sqrt(1.0 / 0.3), 1e-12);
    // r (1 + k r^2) has d/dr = 1 + 3 k r^2 = 0 at r = 1/sqrt(-3k).
    EXPECT_NEAR(ft::Camera(ft::MODEL_SIMPLE_RADIAL, std::vector<double>{500, 0, 0, -0.05}).maxRayAngle(),
                std::atan(1.0 / std::sqrt(0.15)), 1e-12);
    EXPECT_DOUBLE_EQ(ft::Camera(ft::MODEL_PINHOLE, std::vector<double>{500, 500, 0, 0}).maxRayAngle(), 0.5 * CV_PI);
    EXPECT_DOUBLE_EQ(ft::Camera(ft::MODEL_FOV, std::vector<double>{300, 300, 0, 0, 0.9}).maxRayAngle(), CV_PI);
    EXPECT_DOUBLE_EQ(ft::Camera(ft::MODEL_EQUIRECTANGULAR, std::vector<double>{2000, 1000}).maxRayAngle(), CV_PI);
}

TEST(Models, DoubleSphereValidRegionContainsThePapersRegionForXiAtLeastZero) {
    std::mt19937 rng(12);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (double xi : {0.0, 0.3, 0.9})
        for (double alpha : {0.0, 0.3, 0.5, 0.59312, 0.8}) {
            const ft::Camera cam(ft::MODEL_DOUBLE_SPHERE, std::vector<double>{300, 300, 320, 240, xi, alpha});
            const double w1 = alpha <= 0.5 ? alpha / (1 - alpha) : (1 - alpha) / alpha;
            const double w2 = (w1 + xi) / std::sqrt(2 * w1 * xi + xi * xi + 1);
            EXPECT_GE(cam.maxRayAngle(), std::acos(-w2) - 1e-12) << xi << " " << alpha;
            for (int k = 0; k < 200; ++k) {
                const cv::Vec3d ray = rayAt(std::acos(-w2) * U(rng), 2 * CV_PI * U(rng));
                EXPECT_TRUE(cam.inValidRegion(ray)) << xi << " " << alpha;
            }
        }
}

TEST(Models, DoubleSphereRayInsideThePapersBoundForNegativeXiFoldsAndIsRejected) {
    // xi = -0.6, alpha = 0: the paper's z > -w2 d1 admits rays up to 59.0 degrees, but the
    // denominator xi d1 + z changes sign at 53.1 degrees. A ray at 56 degrees "projects" (by the
    // formula) to a pixel whose lift is another ray.
    const double xi = -0.6, f = 300, c = 320;
    const ft::Camera cam(ft::MODEL_DOUBLE_SPHERE, std::vector<double>{f, f, c, c, xi, 0.0});
    const cv::Vec3d ray = rayAt(56.0 * CV_PI / 180.0, 0.3);
    const double denom = xi + ray[2];  // alpha = 0: the second projection is a plain perspective one
    const cv::Vec2d formulaPixel(f * ray[0] / denom + c, f * ray[1] / denom + c);
    cv::Vec3d lifted;
    ASSERT_EQ(cam.liftPixel(formulaPixel, lifted), ft::LIFT_OK);
    EXPECT_GT(angleBetween(lifted, ray), 0.5);
    cv::Vec2d px;
    EXPECT_FALSE(cam.inValidRegion(ray));
    EXPECT_EQ(cam.projectCam(ray, px), ft::LIFT_OUTSIDE_MODEL);
    EXPECT_NEAR(cam.maxRayAngle(), std::acos(0.6), 1e-12);
}

TEST(Models, ValidRegionEndsAtTheLargestRayAngle) {
    for (const ModelCase& c : everyModel()) {
        const ft::Camera cam(c.model, c.params);
        const double limit = cam.maxRayAngle();
        // maxRayAngle of OPENCV / FULL_OPENCV is that of the radial part; near its fold the
        // tangential terms (1e-4 here) fold the map a little earlier at some azimuths.
        const bool tangential = c.model == ft::MODEL_OPENCV || c.model == ft::MODEL_FULL_OPENCV;
        const double inside = tangential ? 1e-2 : 1e-6;
        for (double phi : {0.0, 0.7, 2.0, -2.5}) {
            cv::Vec2d px;
            EXPECT_TRUE(cam.inValidRegion(rayAt(limit - inside, phi))) << nameOf(c);
            EXPECT_EQ(cam.projectCam(rayAt(limit - inside, phi), px), ft::LIFT_OK) << nameOf(c);
            if (limit < CV_PI - 1e-9) {
                EXPECT_FALSE(cam.inValidRegion(rayAt(limit + 1e-6, phi))) << nameOf(c);
                EXPECT_EQ(cam.projectCam(rayAt(limit + 1e-6, phi), px), ft::LIFT_OUTSIDE_MODEL) << nameOf(c);
            }
        }
    }
}

TEST(Models, ProjectThenLiftThenProjectRoundTripsUpToEachModelsLimit) {
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (const ModelCase& c : everyModel()) {
        const ft::Camera cam(c.model, c.params);
        const double thetaMax = testAngle(cam);
        double widest = 0.0;
        for (int k = 0; k <= 2000; ++k) {
            // Every 10th ray at the edge of the tested range, the others spread over it.
            const double theta = k % 10 == 0 ? thetaMax : thetaMax * std::sqrt(U(rng));
            const cv::Vec3d ray = rayAt(theta, 2.0 * CV_PI * U(rng) - CV_PI);
            cv::Vec2d px, px2;
            cv::Vec3d b;
            ASSERT_EQ(cam.projectCam(3.0 * ray, px), ft::LIFT_OK) << nameOf(c) << " theta " << theta;
            ASSERT_EQ(cam.liftPixel(px, b), ft::LIFT_OK) << nameOf(c) << " theta " << theta;
            EXPECT_NEAR(cv::norm(b), 1.0, 1e-14);
            EXPECT_LT(angleBetween(b, ray), 1e-9) << nameOf(c) << " theta " << theta;
            ASSERT_EQ(cam.projectCam(b, px2), ft::LIFT_OK) << nameOf(c);
            EXPECT_LT(cv::norm(px2 - px), 1e-9) << nameOf(c) << " theta " << theta;
            widest = std::max(widest, theta);
        }
        // Past 90 degrees wherever the model images it (past a 180-degree field of view).
        if (cam.maxRayAngle() > 0.5 * CV_PI + 0.05) {
            EXPECT_GT(widest, 0.5 * CV_PI) << nameOf(c);
        }
    }
}

TEST(Models, LiftThenProjectThenLiftRoundTripsOnPixels) {
    std::mt19937 rng(22);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (const ModelCase& c : everyModel()) {
        const ft::Camera cam(c.model, c.params);
        const double thetaMax = testAngle(cam);
        int lifted = 0;
        for (int k = 0; k < 1000; ++k) {
            // A pixel near the image of a ray inside the range: jittered by up to 3 px.
            cv::Vec2d px;
            ASSERT_EQ(cam.projectCam(rayAt(thetaMax * std::sqrt(U(rng)), 2.0 * CV_PI * U(rng)), px), ft::LIFT_OK);
            px += cv::Vec2d(6.0 * U(rng) - 3.0, 6.0 * U(rng) - 3.0);
            cv::Vec3d b, b2;
            if (cam.liftPixel(px, b) != ft::LIFT_OK) continue;  // jittered past the edge of the model
            ++lifted;
            cv::Vec2d px2;
            ASSERT_EQ(cam.projectCam(b, px2), ft::LIFT_OK) << nameOf(c);
            EXPECT_LT(cv::norm(px2 - px), 1e-9) << nameOf(c) << " pixel " << px;
            ASSERT_EQ(cam.liftPixel(px2, b2), ft::LIFT_OK) << nameOf(c);
            EXPECT_LT(angleBetween(b, b2), 1e-9) << nameOf(c) << " pixel " << px;
        }
        EXPECT_GE(lifted, 950) << nameOf(c);
    }
}

TEST(Models, PixelsOutsideEachModelsImageGetAStatusAndNaN) {
    // Pixels beyond the boundary of each bounded model's image, along the x axis from the centre.
    struct Outside {
        ModelCase c;
        double normalizedRadius;  // beyond the model's image
    };
    const std::vector<Outside> cases{
        {{ft::MODEL_UNIFIED, {300, 300, 640, 480, 1.5, 0, 0, 0, 0}}, 1.0 / std::sqrt(1.5 * 1.5 - 1) + 0.01},
        {{ft::MODEL_UCM, {300, 300, 640, 480, 0.6}}, 1.0 / std::sqrt(0.2) + 0.01},
        {{ft::MODEL_EUCM, {300, 300, 640, 480, 0.6, 1.1}}, 1.0 / std::sqrt(0.2 * 1.1) + 0.01},
        {{ft::MODEL_DOUBLE_SPHERE, {300, 300, 640, 480, 0.3, 0.6}}, 1.0 / std::sqrt(0.2) + 0.01},
        {{ft::MODEL_OPENCV_FISHEYE, {300, 300, 640, 480, -0.1, 0, 0, 0}}, 1.2172 + 0.01},  // d(sqrt(1/0.3)) = 1.21716
        {{ft::MODEL_FOV, {300, 300, 640, 480, 0.9}}, CV_PI / 0.9 + 0.01},
        {{ft::MODEL_SIMPLE_RADIAL, {300, 640, 480, -0.05}}, 1.7213 + 0.01},  // (2/3) / sqrt(0.15) = 1.72133
    };
    for (const Outside& o : cases) {
        const ft::Camera cam(o.c.model, o.c.params);
        const std::vector<cv::Point2d> px{{640 + 300 * o.normalizedRadius, 480}, {640, 480 - 300 * o.normalizedRadius},
                                          {640 + 300 * (o.normalizedRadius - 0.02), 480}};
        cv::Mat bearings, status;
        ft::liftPoints(px, cam, bearings, status);
        for (int i = 0; i < 2; ++i) {
            EXPECT_EQ(status.at<int>(i), ft::LIFT_OUTSIDE_MODEL) << nameOf(o.c);
            EXPECT_TRUE(std::isnan(bearings.at<cv::Vec3d>(i)[0])) << nameOf(o.c);
        }
        EXPECT_EQ(status.at<int>(2), ft::LIFT_OK) << nameOf(o.c) << ": just inside the boundary";
    }
    const ft::Camera pano(ft::MODEL_EQUIRECTANGULAR, std::vector<double>{2000, 1000});
    cv::Mat bearings, status;
    ft::liftPoints(std::vector<cv::Point2d>{{-0.6, 10}, {2000, 10}, {10, 999.6}, {1999.4, 999.4}}, pano, bearings, status);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(status.at<int>(i), ft::LIFT_OUTSIDE_MODEL) << i;
        EXPECT_TRUE(std::isnan(bearings.at<cv::Vec3d>(i)[2])) << i;
    }
    EXPECT_EQ(status.at<int>(3), ft::LIFT_OK);
}

TEST(Models, RaysOutsideEachModelProjectToNaNWithAStatus) {
    for (const ModelCase& c : everyModel()) {
        const ft::Camera cam(c.model, c.params);
        std::vector<cv::Vec3d> X{cv::Vec3d(0, 0, 0)};
        if (cam.maxRayAngle() < CV_PI - 1e-9) X.push_back(rayAt(cam.maxRayAngle() + 0.01, 0.4));
        if (cam.maxRayAngle() < CV_PI) X.push_back(cv::Vec3d(0, 0, -1));
        cv::Mat uv, status;
        ft::projectPoints(X, uv, cam, status);
        for (int i = 0; i < uv.rows; ++i) {
            EXPECT_EQ(status.at<int>(i), ft::LIFT_OUTSIDE_MODEL) << nameOf(c) << " point " << i;
            EXPECT_TRUE(std::isnan(uv.at<cv::Vec2d>(i)[0])) << nameOf(c) << " point " << i;
        }
    }
}

TEST(Models, EquirectangularFollowsTheIssueFormula) {
    const double w = 2000, h = 1000;
    const ft::Camera pano(ft::MODEL_EQUIRECTANGULAR, std::vector<double>{w, h});
    cv::Vec2d px;
    // Straight ahead: lon = 0, lat = 0 -> the image centre (w/2 - 0.5, h/2 - 0.5).
    ASSERT_EQ(pano.projectCam(cv::Vec3d(0, 0, 1), px), ft::LIFT_OK);
    EXPECT_NEAR(px[0], w / 2 - 0.5, 1e-12);
    EXPECT_NEAR(px[1], h / 2 - 0.5, 1e-12);
    // Right (x): lon = pi/2 -> u = 3w/4 - 0.5; up (-y): lat = pi/2 -> v = -0.5.
    ASSERT_EQ(pano.projectCam(cv::Vec3d(1, 0, 0), px), ft::LIFT_OK);
    EXPECT_NEAR(px[0], 0.75 * w - 0.5, 1e-12);
    ASSERT_EQ(pano.projectCam(cv::Vec3d(0, -1, 0), px), ft::LIFT_OK);
    EXPECT_NEAR(px[1], -0.5, 1e-12);
    // Behind and 30 degrees down: lon = pi, lat = -pi/6.
    ASSERT_EQ(pano.projectCam(cv::Vec3d(0, std::sin(CV_PI / 6), -std::cos(CV_PI / 6)), px), ft::LIFT_OK);
    EXPECT_NEAR(px[0], w - 0.5, 1e-9);
    EXPECT_NEAR(px[1], (0.5 + 1.0 / 6.0) * h - 0.5, 1e-9);
}
