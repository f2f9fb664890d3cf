// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The synthetic protocol's helpers: the seeded stream SyntheticRandom and perturbCalibration.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

// A camera with every calibrated quantity non-zero, so that each factor shows in the result.
ft::Camera skewedCamera() {
    const cv::Matx33d K(410.0, 0.6, 630.0, 0, 405.0, 430.0, 0, 0, 1);
    return ft::Camera(K, cv::Vec4d(-0.01, 0.012, 0.002, -0.004), 1.05, cv::Vec3d(0.3, -0.2, 0.1),
                      cv::Vec3d(5.0, -2.0, 7.0), cv::Size(1280, 960));
}

std::vector<ft::Camera> rig() {
    return {skewedCamera(),
            ft::Camera(cv::Matx33d(300, 0, 600, 0, 200, 400, 0, 0, 1), cv::noArray(), 0.5, cv::Vec3d(-0.4, 0.9, 2.0),
                       cv::Vec3d(-30.0, 12.0, 40.0)),
            ft::Camera(cv::Matx33d(500, 0, 320, 0, 510, 240, 0, 0, 1), cv::noArray(), 0.0, cv::Vec3d(1.2, 0.1, -0.3),
                       cv::Vec3d(3.0, 4.0, -9.0))};
}

bool sameCamera(const ft::Camera& a, const ft::Camera& b) {
    return a.K() == b.K() && a.D() == b.D() && a.xi() == b.xi() && a.R_cam_from_world == b.R_cam_from_world &&
           a.t_cam_from_world == b.t_cam_from_world && a.imageSize == b.imageSize;
}

}  // namespace

TEST(SyntheticRandom, SameSeedAndIndexGiveTheSameStreamOthersDiffer) {
    ft::SyntheticRandom a(2014, 3), b(2014, 3), otherIndex(2014, 4), otherSeed(2015, 3);
    int differIndex = 0, differSeed = 0;
    for (int k = 0; k < 100; ++k) {
        const double x = a.uniform();
        ASSERT_EQ(x, b.uniform());
        ASSERT_GE(x, 0.0);
        ASSERT_LT(x, 1.0);
        differIndex += x != otherIndex.uniform();
        differSeed += x != otherSeed.uniform();
    }
    EXPECT_EQ(differIndex, 100);
    EXPECT_EQ(differSeed, 100);
}

TEST(SyntheticRandom, FactorsCoverTheirRangeAndStayInside) {
    ft::SyntheticRandom u(7, 0);
    double lo = 2.0, hi = 0.0;
    for (int k = 0; k < 2000; ++k) {
        const double f = u.factor(0.5);
        ASSERT_GE(f, 0.995);
        ASSERT_LE(f, 1.005);
        lo = std::min(lo, f), hi = std::max(hi, f);
    }
    // 2000 uniform draws leave an end gap above 1% of the range with probability 2e-9.
    EXPECT_LT(lo, 0.995 + 1e-4);
    EXPECT_GT(hi, 1.005 - 1e-4);
}

TEST(PerturbCalibration, DrawsTheDocumentedFactorsInOrderForRotationEntries) {
    const ft::Camera cam = skewedCamera();
    const double e = 2.0;
    ft::SyntheticRandom rng(11, 5), ref(11, 5);
    const ft::Camera out = ft::perturbCalibration(cam, e, ft::ROTATION_ENTRIES_REORTHONORMALIZED, rng, true);
    EXPECT_EQ(out.K()(0, 0), cam.K()(0, 0) * ref.factor(e));
    EXPECT_EQ(out.K()(1, 1), cam.K()(1, 1) * ref.factor(e));
    EXPECT_EQ(out.K()(0, 2), cam.K()(0, 2) * ref.factor(e));
    EXPECT_EQ(out.K()(1, 2), cam.K()(1, 2) * ref.factor(e));
    EXPECT_EQ(out.K()(0, 1), cam.K()(0, 1) * ref.factor(e));
    EXPECT_EQ(out.xi(), cam.xi() * ref.factor(e));
    const cv::Vec3d c = cam.center(), cHat = out.center();
    for (int k = 2; k >= 0; --k) EXPECT_NEAR(cHat[k], c[k] * ref.factor(e), 1e-12 * cv::norm(c)) << k;
    // The orientation: the nearest rotation to O with every entry scaled.
    const cv::Matx33d O = cam.R_world_from_cam();
    cv::Matx33d scaled;
    for (int k = 0; k < 9; ++k) scaled.val[k] = O.val[k] * ref.factor(e);
    const cv::Matx33d OHat = out.R_world_from_cam();
    const cv::Matx33d S = OHat.t() * scaled;  // symmetric positive definite for the polar factor
    EXPECT_LT(cv::norm(S - S.t(), cv::NORM_INF), 1e-12);
    EXPECT_GT(cv::determinant(S), 0.0);
    EXPECT_GT(cv::norm(OHat - O, cv::NORM_INF), 1e-4);  // 2% factors do move it
    // D and the image size are kept, and the stream advanced by exactly 4 + 1 + 1 + 3 + 9 draws.
    EXPECT_EQ(out.D(), cam.D());
    EXPECT_EQ(out.imageSize, cam.imageSize);
    EXPECT_EQ(rng.uniform(), ref.uniform());
}

TEST(PerturbCalibration, RotationAnglesScaleTheRotationVectorAndKeepTheSkew) {
    const ft::Camera cam = skewedCamera();
    const double e = 5.0;
    ft::SyntheticRandom rng(3, 1), ref(3, 1);
    const ft::Camera out = ft::perturbCalibration(cam, e, ft::ROTATION_ANGLES, rng);
    for (int k = 0; k < 4 + 1 + 3; ++k) ref.uniform();  // fx, fy, cx, cy, xi, centre: no skew draw
    EXPECT_EQ(out.K()(0, 1), cam.K()(0, 1));
    cv::Vec3d r, rHat;
    cv::Rodrigues(cam.R_world_from_cam(), r);
    cv::Rodrigues(out.R_world_from_cam(), rHat);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(rHat[k], r[k] * ref.factor(e), 1e-12) << k;
    EXPECT_EQ(rng.uniform(), ref.uniform());
}

TEST(PerturbCalibration, ZeroErrorKeepsTheCamera) {
    const ft::Camera cam = skewedCamera();
    for (int rot : {ft::ROTATION_ENTRIES_REORTHONORMALIZED, ft::ROTATION_ANGLES}) {
        ft::SyntheticRandom rng(1, 0);
        const ft::Camera out = ft::perturbCalibration(cam, 0.0, rot, rng, true);
        EXPECT_EQ(out.K(), cam.K());
        EXPECT_EQ(out.xi(), cam.xi());
        // The pose goes through centre and orientation: round-off only.
        EXPECT_LT(cv::norm(out.R_cam_from_world - cam.R_cam_from_world, cv::NORM_INF), 1e-14);
        EXPECT_LT(cv::norm(out.t_cam_from_world - cam.t_cam_from_world, cv::NORM_INF), 1e-12);
    }
}

TEST(PerturbCalibration, SeededRigEqualsTheStreamOverloadAndDependsOnTheIndex) {
    const std::vector<ft::Camera> cams = rig();
    const std::vector<ft::Camera> a = ft::perturbCalibration(cams, 1.0, ft::ROTATION_ANGLES, 2014, 9, true);
    const std::vector<ft::Camera> b = ft::perturbCalibration(cams, 1.0, ft::ROTATION_ANGLES, 2014, 9, true);
    const std::vector<ft::Camera> other = ft::perturbCalibration(cams, 1.0, ft::ROTATION_ANGLES, 2014, 10, true);
    ASSERT_EQ(a.size(), cams.size());
    ft::SyntheticRandom rng(2014, 9);
    for (size_t i = 0; i < cams.size(); ++i) {
        EXPECT_TRUE(sameCamera(a[i], b[i])) << i;
        EXPECT_TRUE(sameCamera(a[i], ft::perturbCalibration(cams[i], 1.0, ft::ROTATION_ANGLES, rng, true))) << i;
        EXPECT_NE(a[i].K()(0, 0), other[i].K()(0, 0)) << i;
    }
}

TEST(PerturbCalibration, EveryFactorStaysWithinTheCalibrationError) {
    const std::vector<ft::Camera> cams = rig();
    const double e = 0.5, bound = e / 100.0 + 1e-12;
    for (uint64_t index = 0; index < 50; ++index) {
        const std::vector<ft::Camera> out = ft::perturbCalibration(cams, e, ft::ROTATION_ENTRIES_REORTHONORMALIZED, 5, index);
        for (size_t i = 0; i < cams.size(); ++i) {
            for (const auto& rc : {std::make_pair(0, 0), std::make_pair(1, 1), std::make_pair(0, 2), std::make_pair(1, 2)})
                EXPECT_LE(std::abs(out[i].K()(rc.first, rc.second) / cams[i].K()(rc.first, rc.second) - 1.0), bound);
            if (cams[i].xi() > 0) EXPECT_LE(std::abs(out[i].xi() / cams[i].xi() - 1.0), bound);
            for (int k = 0; k < 3; ++k)
                EXPECT_LE(std::abs(out[i].center()[k] / cams[i].center()[k] - 1.0), bound + 1e-10);
        }
    }
}

TEST(PerturbCalibration, BadArgumentsThrowNamingTheArgument) {
    const ft::Camera cam = skewedCamera();
    ft::SyntheticRandom rng(1, 0);
    auto message = [](const std::function<void()>& f) {
        try {
            f();
        } catch (const cv::Exception& ex) {
            return ex.err;
        }
        return std::string("no exception");
    };
    for (double e : {-0.1, 100.0, std::nan(""), HUGE_VAL})
        EXPECT_NE(message([&] { ft::perturbCalibration(cam, e, ft::ROTATION_ANGLES, rng); }).find("calibrationError"),
                  std::string::npos) << e;
    EXPECT_NE(message([&] { ft::perturbCalibration(cam, 1.0, 7, rng); }).find("rotationPerturbation"), std::string::npos);
    EXPECT_NE(message([&] { ft::perturbCalibration(std::vector<ft::Camera>{}, 1.0); }).find("empty"), std::string::npos);
    std::vector<ft::Camera> cams = rig();
    cams[1].t_cam_from_world[2] = std::nan("");  // public field: the camera no longer validates
    EXPECT_NE(message([&] { ft::perturbCalibration(cams, 1.0); }).find("camera 1: the pose"), std::string::npos);
}
