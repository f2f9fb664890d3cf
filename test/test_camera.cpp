// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Camera model: parity with cv::omnidir, lift round trips, valid region.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/ccalib/omnidir.hpp>

#include "models/models.hpp"
#include "models/unified.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

const cv::Matx33d kK(410.0, 1.5, 640.0, 0.0, 395.0, 480.0, 0.0, 0.0, 1.0);
const cv::Vec4d kD(-0.04, 0.008, 6e-4, -4e-4);

// A unit ray at angle theta from the optical axis, azimuth phi.
cv::Vec3d rayAt(double theta, double phi) {
    return cv::Vec3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
}

// Largest ray angle whose undistorted normalized radius stays within mMax (monotone lens part).
double angleForRadius(double xi, double mMax) {
    double lo = 0.0, hi = 0.999 * (xi <= 1.0 ? std::acos(-xi) : std::acos(-1.0 / xi));
    for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double m = std::sin(mid) / (std::cos(mid) + xi);
        (m <= mMax ? lo : hi) = mid;
    }
    return lo;
}

}  // namespace

TEST(Camera, ProjectionMatchesOmnidirForXiZeroToTwo) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (double xi : {0.0, 0.3, 0.5, 1.0, 1.5, 2.0}) {
        const cv::Vec3d rvec(0.3, -0.2, 0.1), tvec(0.5, -0.3, 2.0);
        ft::Camera cam(kK, kD, xi, rvec, tvec);
        const double thetaMax = angleForRadius(xi, 1.2);
        std::vector<cv::Vec3d> X;
        for (int k = 0; k < 200; ++k) {
            const cv::Vec3d ray = rayAt(thetaMax * std::abs(U(rng)), CV_PI * U(rng));
            const cv::Vec3d Xc = (1.0 + 5.0 * std::abs(U(rng))) * ray;
            X.push_back(cam.R_world_from_cam() * (Xc - cam.t_cam_from_world));
        }
        cv::Mat ours, theirs;
        ft::projectPoints(X, ours, cam);
        cv::Mat Xmat(static_cast<int>(X.size()), 1, CV_64FC3, X.data());
        cv::omnidir::projectPoints(Xmat, theirs, cv::Mat(rvec), cv::Mat(tvec), cv::Mat(kK), xi, cv::Mat(kD));
        ASSERT_EQ(theirs.total(), ours.total());
        for (int i = 0; i < ours.rows; ++i) {
            const cv::Vec2d a = ours.at<cv::Vec2d>(i), b = theirs.at<cv::Vec2d>(i);
            EXPECT_NEAR(a[0], b[0], 1e-9) << "xi " << xi << " point " << i;
            EXPECT_NEAR(a[1], b[1], 1e-9) << "xi " << xi << " point " << i;
        }
    }
}

TEST(Lift, ProjectThenLiftRoundTripsWithDistortion) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    for (double xi : {0.0, 0.5, 1.0, 1.5, 2.0}) {
        ft::Camera cam(kK, kD, xi);
        const double thetaMax = angleForRadius(xi, 1.2);
        for (int k = 0; k < 500; ++k) {
            const cv::Vec3d ray = rayAt(thetaMax * U(rng), 2.0 * CV_PI * U(rng));
            cv::Vec2d px;
            ASSERT_EQ(ft::LIFT_OK, cam.projectCam(ray, px));
            cv::Vec3d b;
            ASSERT_EQ(ft::LIFT_OK, cam.liftPixel(px, b));
            EXPECT_LT(cv::norm(b - ray), 1e-9) << "xi " << xi;
        }
    }
}

TEST(Lift, ProjectThenLiftRoundTripsToTheEdgeWithoutDistortion) {
    for (double xi : {0.0, 0.5, 1.0, 1.5, 2.0}) {
        ft::Camera cam(kK, cv::noArray(), xi);
        const double thetaMax = 0.98 * cam.maxRayAngle();
        for (int k = 0; k <= 200; ++k) {
            const cv::Vec3d ray = rayAt(thetaMax * k / 200.0, 0.37 * k);
            cv::Vec2d px;
            ASSERT_EQ(ft::LIFT_OK, cam.projectCam(ray, px));
            cv::Vec3d b;
            ASSERT_EQ(ft::LIFT_OK, cam.liftPixel(px, b));
            EXPECT_LT(cv::norm(b - ray), 1e-9) << "xi " << xi << " theta " << thetaMax * k / 200.0;
        }
    }
}

TEST(Lift, BackHemisphereRoundTripsForXiAboveOne) {
    for (double xi : {1.2, 1.5, 2.0}) {
        ft::Camera cam(kK, kD, xi);
        ASSERT_GT(cam.maxRayAngle(), CV_PI / 2);
        // Rays behind the image plane (z < 0), as far as the distortion stays monotone.
        const double thetaEnd = angleForRadius(xi, 1.2);
        ASSERT_GT(thetaEnd, CV_PI / 2);
        for (int k = 1; k <= 50; ++k) {
            const double theta = CV_PI / 2 + (thetaEnd - CV_PI / 2) * k / 50.0;
            const cv::Vec3d ray = rayAt(theta, 0.9 * k);
            cv::Vec2d px;
            ASSERT_EQ(ft::LIFT_OK, cam.projectCam(ray, px));
            cv::Vec3d b;
            ASSERT_EQ(ft::LIFT_OK, cam.liftPixel(px, b));
            EXPECT_LT(b[2], 0.0);
            EXPECT_LT(cv::norm(b - ray), 1e-9);
        }
    }
}

TEST(Lift, LiftThenProjectRoundTripsOnPixels) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (double xi : {0.0, 0.5, 1.0, 1.5, 2.0}) {
        ft::Camera cam(kK, kD, xi);
        // Pixels within the model's image: normalized radius below 1/sqrt(xi^2 - 1) for xi > 1.
        const double rLim = xi > 1.0 ? 0.95 / std::sqrt(xi * xi - 1.0) : 1.0;
        int lifted = 0;
        for (int k = 0; k < 500; ++k) {
            double a = U(rng), c = U(rng);
            while (a * a + c * c > 1.0) a = U(rng), c = U(rng);
            const cv::Vec2d px(640.0 + 410.0 * rLim * a, 480.0 + 395.0 * rLim * c);
            cv::Vec3d b;
            if (cam.liftPixel(px, b) != ft::LIFT_OK) continue;
            ++lifted;
            EXPECT_NEAR(cv::norm(b), 1.0, 1e-14);
            cv::Vec2d back;
            ASSERT_EQ(ft::LIFT_OK, cam.projectCam(b, back));
            EXPECT_LT(cv::norm(back - px), 1e-9) << "xi " << xi;
        }
        EXPECT_GT(lifted, 450) << "xi " << xi;
    }
}

TEST(Lift, PixelBeyondModelRadiusIsReportedForXiAboveOne) {
    const double xi = 1.5;
    ft::Camera cam(kK, cv::noArray(), xi);
    const double rMax = 1.0 / std::sqrt(xi * xi - 1.0);
    cv::Vec3d b;
    const cv::Vec2d inside(640.0 + 0.99 * rMax * 410.0, 480.0), outside(640.0 + 1.01 * rMax * 410.0, 480.0);
    EXPECT_EQ(ft::LIFT_OK, cam.liftPixel(inside, b));
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, cam.liftPixel(outside, b));
    cv::Mat bearings, status;
    ft::liftPoints(std::vector<cv::Point2d>{{inside[0], inside[1]}, {outside[0], outside[1]}}, cam, bearings, status);
    EXPECT_EQ(ft::LIFT_OK, status.at<int>(0));
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, status.at<int>(1));
    EXPECT_TRUE(std::isnan(bearings.at<cv::Vec3d>(1)[0]));
}

TEST(Lift, PixelBeyondModelRadiusWithDistortionIsOutsideModelNotUnconverged) {
    // xi > 1 with distortion: Newton's undistortion has no solution beyond the image of the model
    // radius; the status says why (the model), as without distortion.
    const double xi = 1.5, rMax = 1.0 / std::sqrt(xi * xi - 1.0);
    // (k1, k2 of opposite signs, no fold before the radius: Newton gave LIFT_NOT_CONVERGED beyond it.)
    const cv::Vec4d D(0.02, -0.05, 0.002, -0.002);
    ft::Camera cam(cv::Matx33d(410.0, 0.0, 640.0, 0.0, 395.0, 480.0, 0.0, 0.0, 1.0), D, xi);
    const double R = rMax * (1.0 + D[0] * rMax * rMax + D[1] * std::pow(rMax, 4));  // the radius's image
    cv::Vec3d b;
    for (double phi : {0.0, 0.7, 2.0, 3.5, 5.0})
        for (double f : {1.05, 1.2, 3.0, 30.0}) {
            const cv::Vec2d px(640.0 + 410.0 * f * R * std::cos(phi), 480.0 + 395.0 * f * R * std::sin(phi));
            const int s = cam.liftPixel(px, b);
            EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, s) << "phi " << phi << " at " << f << " x the radius: status " << s;
        }
    EXPECT_EQ(ft::LIFT_OK, cam.liftPixel(cv::Vec2d(640.0 + 410.0 * 0.97 * R, 480.0), b));
    // A fold before the model radius ends the model there (the valid region is the lift's domain):
    // beyond the fold's image, LIFT_OUTSIDE_MODEL too (it was LIFT_NOT_CONVERGED before issue 25).
    ft::Camera folding(cv::Matx33d(410.0, 0.0, 640.0, 0.0, 395.0, 480.0, 0.0, 0.0, 1.0), cv::Vec4d(-0.9, 0, 0, 0), xi);
    const double rPeak = 1.0 / std::sqrt(2.7), mdPeak = rPeak * (1.0 - 0.9 * rPeak * rPeak);
    ASSERT_LT(rPeak, rMax);
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, folding.liftPixel(cv::Vec2d(640.0 + 1.2 * mdPeak * 410.0, 480.0), b));
}

TEST(Lift, FoldingDistortionIsReportedNotLifted) {
    // k1 < 0 large: r (1 + k1 r^2) peaks at r = 1/sqrt(-3 k1); pixels beyond the peak's image cannot be
    // undistorted: outside the model (its valid region ends at the fold; LIFT_NOT_CONVERGED before issue 25).
    ft::Camera cam(kK, cv::Vec4d(-0.3, 0.0, 0.0, 0.0), 0.0);
    const double rPeak = 1.0 / std::sqrt(0.9), mdPeak = rPeak * (1.0 - 0.3 * rPeak * rPeak);
    cv::Vec3d b;
    EXPECT_EQ(ft::LIFT_OK, cam.liftPixel(cv::Vec2d(640.0 + 0.9 * mdPeak * 410.0, 480.0), b));
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, cam.liftPixel(cv::Vec2d(640.0 + 1.2 * mdPeak * 410.0, 480.0), b));
}

TEST(Lift, PixelOutsideImageSizeIsReported) {
    ft::Camera cam(kK, kD, 0.8, cv::noArray(), cv::noArray(), cv::Size(1280, 960));
    cv::Vec3d b;
    EXPECT_EQ(ft::LIFT_OK, cam.liftPixel(cv::Vec2d(10.0, 10.0), b));
    EXPECT_EQ(ft::LIFT_OUTSIDE_IMAGE, cam.liftPixel(cv::Vec2d(-3.0, 10.0), b));
    EXPECT_EQ(ft::LIFT_OUTSIDE_IMAGE, cam.liftPixel(cv::Vec2d(100.0, 960.0), b));
}

TEST(Project, RayBeyondFieldOfViewIsReported) {
    ft::Camera cam(kK, cv::noArray(), 0.5);  // images rays up to arccos(-0.5) = 120 degrees
    cv::Vec2d px;
    EXPECT_EQ(ft::LIFT_OK, cam.projectCam(rayAt(CV_PI * 110.0 / 180.0, 0.0), px));
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, cam.projectCam(rayAt(CV_PI * 130.0 / 180.0, 0.0), px));
    ft::Camera wide(kK, cv::noArray(), 2.0);  // arccos(-1/2) = 120 degrees before the fold
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, wide.projectCam(rayAt(CV_PI * 125.0 / 180.0, 0.0), px));
    cv::Mat uv, status;
    ft::projectPoints(std::vector<cv::Point3d>{{0, 0, 1}, {0, 0, -1}}, uv, cam, status);
    EXPECT_EQ(ft::LIFT_OK, status.at<int>(0));
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, status.at<int>(1));
    EXPECT_TRUE(std::isnan(uv.at<cv::Vec2d>(1)[0]));
}

TEST(Camera, PoseAccessorsAreConsistent) {
    const cv::Vec3d rvec(0.2, 0.4, -0.1), tvec(1.0, 2.0, 3.0);
    ft::Camera cam(kK, kD, 0.7, rvec, tvec);
    const cv::Vec3d c = cam.center();
    EXPECT_LT(cv::norm(cam.R_cam_from_world * c + cam.t_cam_from_world), 1e-12);
    EXPECT_LT(cv::norm(cam.rvec() - rvec), 1e-12);
    EXPECT_LT(cv::norm(cam.R_world_from_cam() * cam.R_cam_from_world, cv::Matx33d::eye(), cv::NORM_INF), 1e-12);
}

TEST(Camera, RoundOffBelowTheDiagonalOfKIsCleanedButRealEntriesAreRejected) {
    cv::Matx33d K = kK;
    K(1, 0) = 1e-13;
    K(2, 2) = 1.0 + 1e-14;
    ft::Camera cam(K, kD, 0.5);
    EXPECT_EQ(0.0, cam.K()(1, 0));
    EXPECT_EQ(1.0, cam.K()(2, 2));
    K(1, 0) = 0.5;
    EXPECT_THROW(ft::Camera(K, kD, 0.5), cv::Exception);
}

// A Camera lifts and projects through the model registry on its stored parameters (the
// prepared form every batch reads): the same statuses and the same bits as the model's maths
// called directly, on pixels inside, on the border of and outside the image and non-finite ones.
TEST(Lift, CameraLiftAndProjectionAreTheRegistryModelsBitForBit) {
    namespace detail = cv::fisheyetri::detail;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const ft::Camera unified(kK, kD, 0.8, cv::noArray(), cv::noArray(), cv::Size(1280, 960));
    const ft::Camera fisheye(ft::MODEL_OPENCV_FISHEYE, std::vector<double>{380, 381, 640, 480, 0.02, -0.003, 0.0005, -0.00003},
                             cv::noArray(), cv::noArray(), cv::Size(1280, 960));
    const std::vector<cv::Vec2d> pixels{{640, 480}, {10, 20}, {-0.5, -0.5}, {-0.6, 10}, {1279.5, 959.5},
                                        {1279.6, 5}, {nan, 3}, {3, std::numeric_limits<double>::infinity()}};
    const std::vector<int> inside{1, 1, 1, 0, 1, 0, 0, 0};
    int lifted = 0;
    for (const ft::Camera* cam : {&unified, &fisheye}) {
        double v[ft::kMaxModelParams] = {};
        const std::vector<double> p = cam->params();
        std::copy(p.begin(), p.end(), v);
        if (cam->model() == ft::MODEL_UNIFIED) v[detail::unified::kSkewSlot] = cam->K()(0, 1);
        const double limit = detail::modelLimitOf(cam->model(), v);
        for (size_t i = 0; i < pixels.size(); ++i) {
            const cv::Vec2d& px = pixels[i];
            cv::Vec3d a(7, 7, 7);
            Eigen::Vector3d e(7, 7, 7);
            const int sa = cam->liftPixel(px, a);
            if (!inside[i]) {
                EXPECT_NE(sa, ft::LIFT_OK) << px;
                EXPECT_EQ(a, cv::Vec3d(7, 7, 7)) << px;
                continue;
            }
            ASSERT_EQ(sa, detail::liftWithModel(cam->model(), v, limit, Eigen::Vector2d(px[0], px[1]), &e)) << px;
            if (sa != ft::LIFT_OK) continue;
            ++lifted;
            EXPECT_EQ(e.x(), a[0]);
            EXPECT_EQ(e.y(), a[1]);
            EXPECT_EQ(e.z(), a[2]);
            cv::Vec2d q(7, 7);
            Eigen::Vector2d r;
            const cv::Vec3d X = 2.5 * a;
            ASSERT_EQ(cam->projectCam(X, q), detail::projectWithModel(cam->model(), v, limit, Eigen::Vector3d(X[0], X[1], X[2]), &r));
            EXPECT_EQ(q[0], r.x()) << px;
            EXPECT_EQ(q[1], r.y()) << px;
        }
        cv::Vec2d q(7, 7);  // behind the camera: outside the model, pixel untouched
        EXPECT_EQ(cam->projectCam(cv::Vec3d(0, 0, -1), q), ft::LIFT_OUTSIDE_MODEL);
        EXPECT_EQ(q, cv::Vec2d(7, 7));
    }
    EXPECT_EQ(8, lifted);  // 4 pixels inside each image
}
