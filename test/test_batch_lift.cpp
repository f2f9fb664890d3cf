// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// liftPoints and projectPoints resolve the camera's model once per batch: every pixel's bearing and
// status (and every point's pixel and status) are Camera::liftPixel's (projectCam's), bit for bit,
// for every model, with an image size, pixels outside it, non-finite ones and rays behind or
// beyond the model.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "model_samples.hpp"

namespace ft = cv::fisheyetri;

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(BatchLift, LiftPointsAndProjectPointsAreThePerPointCallsBitForBitForEveryModel) {
    std::mt19937 rng(2803);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    int compared = 0, refused = 0;
    for (int m = 0; m <= ft::MODEL_EQUIRECTANGULAR; ++m) {
        const ft::CameraModel model = static_cast<ft::CameraModel>(m);
        for (int c = 0; c < 8; ++c) {
            const cv::Vec3d rvec(0.3 * U(rng), -0.2 * U(rng), 0.1);
            const ft::Camera cam(model, model_samples::drawParams(model, rng), rvec, cv::Vec3d(0.1, 0.2, -0.3), cv::Size(1280, 960));
            std::vector<cv::Vec2d> px;
            std::vector<cv::Vec3d> X;
            for (int i = 0; i < 400; ++i) {
                px.emplace_back(-200.0 + 1700.0 * U(rng), -200.0 + 1400.0 * U(rng));  // some outside the image
                X.push_back(5.0 * model_samples::uniformRay(rng));                     // some behind the camera
            }
            px.emplace_back(nan, 3.0), px.emplace_back(2.0, inf);
            X.emplace_back(nan, 1.0, 1.0), X.emplace_back(0.0, 0.0, 0.0);
            cv::Mat bearings, lstatus, pixels, pstatus;
            ft::liftPoints(px, cam, bearings, lstatus);
            ft::projectPoints(X, pixels, cam, pstatus);
            for (size_t i = 0; i < px.size(); ++i) {
                cv::Vec3d b(nan, nan, nan);
                const int s = cam.liftPixel(px[i], b);
                ASSERT_EQ(lstatus.at<int>(static_cast<int>(i)), s) << ft::modelToString(model) << " pixel " << i;
                if (s != ft::LIFT_OK) b = cv::Vec3d(nan, nan, nan), ++refused;
                for (int k = 0; k < 3; ++k) EXPECT_TRUE(sameBits(bearings.at<cv::Vec3d>(static_cast<int>(i))[k], b[k]));
                ++compared;
            }
            for (size_t i = 0; i < X.size(); ++i) {
                cv::Vec2d p(nan, nan);
                int s = ft::LIFT_NOT_FINITE;
                if (std::isfinite(X[i][0]) && std::isfinite(X[i][1]) && std::isfinite(X[i][2]))
                    s = cam.projectCam(cam.R_cam_from_world * X[i] + cam.t_cam_from_world, p);
                ASSERT_EQ(pstatus.at<int>(static_cast<int>(i)), s) << ft::modelToString(model) << " point " << i;
                if (s != ft::LIFT_OK) p = cv::Vec2d(nan, nan);
                for (int k = 0; k < 2; ++k) EXPECT_TRUE(sameBits(pixels.at<cv::Vec2d>(static_cast<int>(i))[k], p[k]));
            }
        }
    }
    EXPECT_GT(refused, 1000);
    EXPECT_GT(compared, 40000);
}
