// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The valid region of every lens model is the lift's domain: on random calibrations of the size
// calibration tools report, and rays over the whole sphere, a ray that projects (LIFT_OK) lifts
// back to itself, and a ray the model refuses is refused by projectCam and inValidRegion alike.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"
#include "model_samples.hpp"

namespace ft = cv::fisheyetri;

namespace {

using model_samples::drawParams;
using model_samples::uniformRay;

double angleBetween(const cv::Vec3d& a, const cv::Vec3d& b) { return std::atan2(cv::norm(a.cross(b)), a.dot(b)); }

}  // namespace

// For every model: 60 random calibrations x 1000 rays uniform on the sphere. Projection OK
// implies the lift returns LIFT_OK and the same ray to 1e-8 rad; projectCam and inValidRegion
// agree on every ray. Prints, per model, how many rays the model refuses.
TEST(LiftDomain, ProjectionOkImpliesTheLiftReturnsTheRayForEveryModel) {
    std::mt19937 rng(2505);
    for (int m = 0; m <= ft::MODEL_EQUIRECTANGULAR; ++m) {
        const auto model = static_cast<ft::CameraModel>(m);
        int projected = 0, refused = 0, notBack = 0;
        double worst = 0.0;
        for (int cal = 0; cal < 60; ++cal) {
            const std::vector<double> p = drawParams(model, rng);
            const ft::Camera cam(model, p);
            for (int k = 0; k < 1000; ++k) {
                const cv::Vec3d ray = uniformRay(rng);
                cv::Vec2d px;
                const int s = cam.projectCam(ray, px);
                ASSERT_EQ(s == ft::LIFT_OK, cam.inValidRegion(ray)) << ft::modelToString(model) << " ray " << ray;
                if (s != ft::LIFT_OK) {
                    ASSERT_EQ(s, ft::LIFT_OUTSIDE_MODEL);
                    ++refused;
                    continue;
                }
                ++projected;
                cv::Vec3d b;
                const int ls = cam.liftPixel(px, b);
                const double err = ls == ft::LIFT_OK ? angleBetween(b, ray) : CV_PI;
                worst = std::max(worst, err);
                if (err > 1e-8 && ++notBack <= 3) {
                    ADD_FAILURE() << ft::modelToString(model) << " " << cv::Mat(p).t() << " ray " << ray << " (angle "
                                  << std::acos(std::max(-1.0, std::min(1.0, ray[2]))) * 180 / CV_PI << " deg): lift status "
                                  << ls << ", error " << err;
                }
            }
        }
        std::printf("[ lift domain ] %-16s projected %6d refused %6d not back %d, worst %.2e rad\n",
                    ft::modelToString(model).c_str(), projected, refused, notBack, worst);
        EXPECT_EQ(notBack, 0) << ft::modelToString(model);
        EXPECT_GT(projected, 0) << ft::modelToString(model);
    }
}

// Strong tangential terms (p ~ 1e-2, decentred lenses) on wide-angle models: near the edge of the
// field the tangential part rivals the radial one and folds the map while det J > 0; the valid
// region asks the lift there, so a projected ray still comes back.
TEST(LiftDomain, StrongTangentialTermsDoNotProjectRaysTheLiftCannotReturn) {
    const std::vector<std::pair<ft::CameraModel, std::vector<double>>> cameras{
        {ft::MODEL_UNIFIED, {400, 400, 640, 480, 0.3, 0.0, 0.0, 0.012, -0.008}},
        {ft::MODEL_UNIFIED, {400, 400, 640, 480, 0.9, -0.05, 0.01, -0.01, 0.01}},
        {ft::MODEL_OPENCV, {500, 500, 640, 480, 0.0, 0.0, 0.01, 0.01}},
    };
    std::mt19937 rng(27);
    for (const auto& c : cameras) {
        const ft::Camera cam(c.first, c.second);
        int projected = 0, notBack = 0;
        for (int k = 0; k < 20000; ++k) {
            const cv::Vec3d ray = uniformRay(rng);
            cv::Vec2d px;
            if (cam.projectCam(ray, px) != ft::LIFT_OK) continue;
            ++projected;
            cv::Vec3d b;
            if (cam.liftPixel(px, b) != ft::LIFT_OK || angleBetween(b, ray) > 1e-8) ++notBack;
        }
        EXPECT_EQ(notBack, 0) << ft::modelToString(c.first) << " " << cv::Mat(c.second).t();
        EXPECT_GT(projected, 5000) << ft::modelToString(c.first);
    }
}
