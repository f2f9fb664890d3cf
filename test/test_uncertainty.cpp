// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Issue 27: TriangulationResult::covariance, distanceInterval, direction and STATUS_AT_INFINITY.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "opencv2/fisheyetri.hpp"
#include "model_samples.hpp"
#include "test_util.hpp"
#include "uncertainty/bearing_noise.hpp"
#include "uncertainty/distance_interval.hpp"
#include "models/perspective.hpp"
#include "uncertainty/lifted_lanes.hpp"

namespace ft = cv::fisheyetri;
using fisheyetri_test::expectThrowMentioning;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

cv::Mat rowsOf(const std::vector<cv::Vec3d>& v) {
    cv::Mat m(static_cast<int>(v.size()), 3, CV_64F);
    for (int i = 0; i < m.rows; ++i)
        for (int k = 0; k < 3; ++k) m.at<double>(i, k) = v[i][k];
    return m;
}

double relativeDifference(const cv::Matx33d& a, const cv::Matx33d& b) { return cv::norm(a - b) / cv::norm(b); }

bool allNaN(const cv::Matx33d& m) {
    for (int k = 0; k < 9; ++k)
        if (!std::isnan(m.val[k])) return false;
    return true;
}

// n noisy rays of a point about 8 units in front of a rig of radius ~1.
void noisyRays(std::mt19937_64& rng, int n, std::vector<cv::Vec3d>* c, std::vector<cv::Vec3d>* w) {
    std::normal_distribution<double> G(0.0, 1.0);
    const cv::Vec3d X(G(rng), G(rng), 8.0 + G(rng));
    c->clear(), w->clear();
    for (int i = 0; i < n; ++i) {
        const cv::Vec3d ci(G(rng), G(rng), 0.3 * G(rng));
        cv::Vec3d d = X - ci;
        d *= 1.0 / cv::norm(d);
        d += 2e-3 * cv::Vec3d(G(rng), G(rng), G(rng));
        c->push_back(ci);
        w->push_back(d * (1.0 / cv::norm(d)));
    }
}

ft::Camera fisheyeAt(const cv::Vec3d& centre, const cv::Vec3d& rvec) {
    const std::vector<double> kb{300, 300, 640, 640, 0.02, -0.005, 0.001, 0.0};
    const Eigen::Vector3d a(rvec[0], rvec[1], rvec[2]);
    const Eigen::Matrix3d E = Eigen::AngleAxisd(a.norm(), a.normalized()).toRotationMatrix();
    cv::Matx33d R;
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) R(r, k) = E(r, k);
    const cv::Vec3d t = -(R * centre);
    return ft::Camera(ft::MODEL_OPENCV_FISHEYE, kb, cv::Mat(R), cv::Mat(t), cv::Size(1280, 1280));
}

}  // namespace

TEST(Uncertainty, CovarianceMatchesTheEstimatorsJacobianThroughAFisheyeLensPast90Degrees) {
    // Four fisheyes looking up, the point below their horizon (rays at ~95-100 degrees): the
    // covariance must equal J (sigma^2 I) J^T, J the numeric Jacobian of the returned point in the
    // pixels (each pixel moved by +-h, the point re-solved), lens Jacobian included.
    const std::vector<ft::Camera> cams{fisheyeAt({-0.5, -0.5, 0}, {0.02, 0.01, 0.3}), fisheyeAt({0.5, -0.5, 0}, {-0.01, 0.03, 1.2}),
                                       fisheyeAt({0.5, 0.5, 0}, {0.03, -0.02, 2.0}), fisheyeAt({-0.5, 0.5, 0}, {-0.02, -0.01, -0.7})};
    const cv::Vec3d X(3.0, 0.8, -0.45);
    std::vector<cv::Vec2d> uv(cams.size());
    const cv::Vec2d jitter[4] = {{0.7, -0.3}, {-0.5, 0.4}, {0.2, 0.9}, {-0.8, -0.6}};
    for (size_t i = 0; i < cams.size(); ++i) {
        ASSERT_EQ(ft::LIFT_OK, cams[i].projectCam(cams[i].R_cam_from_world * X + cams[i].t_cam_from_world, uv[i]));
        uv[i] += jitter[i];
    }
    ft::TriangulationParams p;
    p.uncertainty = ft::UNCERTAINTY_COVARIANCE | ft::UNCERTAINTY_FAR_INTERVAL;
    p.pixelSigma = 0.7;
    const ft::TriangulationResult r = ft::triangulate(cams, uv, p);
    ASSERT_EQ(ft::STATUS_OK, r.status);
    cv::Matx33d numeric = cv::Matx33d::zeros();
    const double h = 1e-4;
    for (size_t i = 0; i < cams.size(); ++i)
        for (int k = 0; k < 2; ++k) {
            std::vector<cv::Vec2d> plus = uv, minus = uv;
            plus[i][k] += h;
            minus[i][k] -= h;
            const cv::Vec3d J = (ft::triangulate(cams, plus, p).point - ft::triangulate(cams, minus, p).point) * (0.5 / h);
            numeric += p.pixelSigma * p.pixelSigma * (J * J.t());
        }
    EXPECT_LT(relativeDifference(r.covariance, numeric), 1e-5);
    // Symmetric and positive definite.
    EXPECT_LT(cv::norm(r.covariance - r.covariance.t()), 1e-15 * cv::norm(r.covariance));
    EXPECT_GT(cv::determinant(r.covariance), 0.0);
}

TEST(Uncertainty, CovarianceTransformsAsASimilarityOfTheScene) {
    // x -> s Q x + t: C -> s^2 Q C Q^T (angular noise is invariant under a similarity).
    std::mt19937_64 rng(27);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<cv::Vec3d> c, w;
        noisyRays(rng, 2 + trial % 5, &c, &w);
        ft::TriangulationParams p;
        p.uncertainty = ft::UNCERTAINTY_ALL;
        const ft::TriangulationResult a = ft::triangulateRays(rowsOf(c), rowsOf(w), p);
        ASSERT_EQ(ft::STATUS_OK, a.status) << trial;
        const Eigen::Vector3d axis(U(rng), U(rng), U(rng));
        const Eigen::Matrix3d E = Eigen::AngleAxisd(3.0 * U(rng), axis.normalized()).toRotationMatrix();
        cv::Matx33d Q;
        for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) Q(r, k) = E(r, k);
        const double s = std::pow(10.0, 3.0 * U(rng));
        const cv::Vec3d t(100 * U(rng), 100 * U(rng), 100 * U(rng));
        std::vector<cv::Vec3d> c2, w2;
        for (size_t i = 0; i < c.size(); ++i) c2.push_back(s * (Q * c[i]) + t), w2.push_back(Q * w[i]);
        const ft::TriangulationResult b = ft::triangulateRays(rowsOf(c2), rowsOf(w2), p);
        ASSERT_EQ(ft::STATUS_OK, b.status) << trial;
        const cv::Matx33d expected = s * s * (Q * a.covariance * Q.t());
        EXPECT_LT(relativeDifference(b.covariance, expected), 1e-6) << trial << " scale " << s;
        EXPECT_NEAR(b.distanceInterval[0], s * a.distanceInterval[0], 1e-6 * s * a.distanceInterval[0]) << trial;
        EXPECT_NEAR(b.distanceInterval[1], s * a.distanceInterval[1], 1e-6 * s * a.distanceInterval[1]) << trial;
        EXPECT_LT(cv::norm(b.direction - Q * a.direction), 1e-8) << trial;
    }
}

TEST(Uncertainty, CovarianceAndIntervalDoNotDependOnViewOrder) {
    std::mt19937_64 rng(2727);
    for (int trial = 0; trial < 20; ++trial) {
        std::vector<cv::Vec3d> c, w;
        noisyRays(rng, 3 + trial % 6, &c, &w);
        ft::TriangulationParams p;
        p.uncertainty = ft::UNCERTAINTY_ALL;
        const ft::TriangulationResult a = ft::triangulateRays(rowsOf(c), rowsOf(w), p);
        std::vector<int> order(c.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
        std::shuffle(order.begin(), order.end(), rng);
        std::vector<cv::Vec3d> c2, w2;
        for (int i : order) c2.push_back(c[i]), w2.push_back(w[i]);
        const ft::TriangulationResult b = ft::triangulateRays(rowsOf(c2), rowsOf(w2), p);
        ASSERT_EQ(a.status, b.status) << trial;
        EXPECT_LT(relativeDifference(b.covariance, a.covariance), 1e-7) << trial;
        EXPECT_NEAR(b.distanceInterval[0], a.distanceInterval[0], 1e-6 * a.distanceInterval[0]) << trial;
        EXPECT_NEAR(b.distanceInterval[1], a.distanceInterval[1], 1e-6 * a.distanceInterval[1]) << trial;
    }
}

TEST(Uncertainty, CovarianceScalesWithTheSquareOfTheNoise) {
    std::mt19937_64 rng(7);
    std::vector<cv::Vec3d> c, w;
    noisyRays(rng, 4, &c, &w);
    ft::TriangulationParams p;
    p.uncertainty = ft::UNCERTAINTY_ALL;
    const ft::TriangulationResult a = ft::triangulateRays(rowsOf(c), rowsOf(w), p);
    p.angularSigma = 3e-3;
    const ft::TriangulationResult b = ft::triangulateRays(rowsOf(c), rowsOf(w), p);
    EXPECT_LT(relativeDifference(b.covariance, 9.0 * a.covariance), 1e-12);
    // The interval widens with the noise and holds the estimate's distance.
    EXPECT_LT(b.distanceInterval[0], a.distanceInterval[0]);
    EXPECT_GT(b.distanceInterval[1], a.distanceInterval[1]);
    cv::Vec3d cbar(0, 0, 0);
    for (const cv::Vec3d& ci : c) cbar += ci * (1.0 / c.size());
    const double d = cv::norm(a.point - cbar);
    EXPECT_LT(a.distanceInterval[0], d);
    EXPECT_GT(a.distanceInterval[1], d);
}

TEST(Uncertainty, UndefinedStatusesGiveNaNAndPointsAtInfinityADirectionAndAnOpenInterval) {
    const std::vector<cv::Vec3d> c{{0, 0, 0}, {1, 0, 0}};
    // Parallel rays: DEGENERATE.
    const ft::TriangulationResult deg = ft::triangulateRays(c, std::vector<cv::Vec3d>{{0, 0, 1}, {0, 0, 1}});
    ASSERT_EQ(ft::STATUS_DEGENERATE, deg.status);
    EXPECT_TRUE(allNaN(deg.covariance));
    EXPECT_TRUE(std::isnan(deg.distanceInterval[0]) && std::isnan(deg.distanceInterval[1]));
    // Rays leaving a triangle outwards: BEHIND_CAMERA.
    const std::vector<cv::Vec3d> t{{1, 0, 0}, {-0.5, 0.8660254037844386, 0}, {-0.5, -0.8660254037844386, 0}};
    const ft::TriangulationResult behind = ft::triangulateRays(t, t);
    ASSERT_EQ(ft::STATUS_BEHIND_CAMERA, behind.status);
    EXPECT_TRUE(allNaN(behind.covariance));
    EXPECT_TRUE(std::isnan(behind.distanceInterval[0]));
    // Outlier handling, every pair of rays far apart: NO_CONSENSUS.
    ft::TriangulationParams robust;
    robust.maxAngularError = 0.01;
    const ft::TriangulationResult none = ft::triangulateRays(t, t, robust);
    ASSERT_EQ(ft::STATUS_NO_CONSENSUS, none.status);
    EXPECT_TRUE(allNaN(none.covariance));
    EXPECT_TRUE(std::isnan(none.distanceInterval[0]));
    // Diverging in front: AT_INFINITY, no covariance, the mean bearing, (lo, inf).
    const ft::TriangulationResult far = ft::triangulateRays(c, std::vector<cv::Vec3d>{{-0.01, 0, 1}, {0.01, 0, 1}});
    ASSERT_EQ(ft::STATUS_AT_INFINITY, far.status);
    EXPECT_TRUE(allNaN(far.covariance));
    EXPECT_NEAR(far.direction[2], 1.0, 1e-9);
    EXPECT_TRUE(std::isinf(far.distanceInterval[1]));
    EXPECT_GT(far.distanceInterval[0], 0.0);
    EXPECT_TRUE(std::isfinite(far.distanceInterval[0]));
    EXPECT_STREQ("AT_INFINITY", ft::statusToString(ft::STATUS_AT_INFINITY));
}

TEST(Uncertainty, LowParallaxPointsKeepAFiniteCovariance) {
    // 0.5 degrees of parallax, flagged by minTriangulationAngle: the point and its covariance stay.
    const std::vector<cv::Vec3d> c{{-0.5, 0, 0}, {0.5, 0, 0}};
    const cv::Vec3d X(0.1, 0, 114.6);
    std::vector<cv::Vec3d> w{X - c[0], X - c[1]};
    w[0] += cv::Vec3d(0, 0.02, 0);  // off the plane: a residual
    ft::TriangulationParams p;
    p.uncertainty = ft::UNCERTAINTY_COVARIANCE | ft::UNCERTAINTY_FAR_INTERVAL;
    p.minTriangulationAngle = 1.0 * M_PI / 180.0;
    const ft::TriangulationResult r = ft::triangulateRays(c, w, p);
    ASSERT_EQ(ft::STATUS_LOW_PARALLAX, r.status);
    for (int k = 0; k < 9; ++k) EXPECT_TRUE(std::isfinite(r.covariance.val[k]));
    // Depth is the loose direction: sigma_z / sigma_x ~ 1 / tan(parallax / 2) ~ 230.
    EXPECT_GT(r.covariance(2, 2), 1e4 * r.covariance(0, 0));
    EXPECT_TRUE(std::isfinite(r.distanceInterval[0]));
}

TEST(Uncertainty, CovarianceComesFromTheInlierViewsOnly) {
    std::mt19937_64 rng(99);
    std::vector<cv::Vec3d> c, w;
    noisyRays(rng, 5, &c, &w);
    ft::TriangulationParams asked;
    asked.uncertainty = ft::UNCERTAINTY_COVARIANCE | ft::UNCERTAINTY_FAR_INTERVAL;
    const ft::TriangulationResult clean = ft::triangulateRays(rowsOf(c), rowsOf(w), asked);
    c.push_back({0.3, 0.2, 0.1});
    w.push_back(cv::Vec3d(0.6, 0, 0.8));  // an outlier, 30+ degrees off
    ft::TriangulationParams p = asked;
    p.maxAngularError = 0.02;
    const ft::TriangulationResult r = ft::triangulateRays(rowsOf(c), rowsOf(w), p);
    ASSERT_EQ(ft::STATUS_OK, r.status);
    ASSERT_FALSE(r.inliers.back());
    EXPECT_LT(relativeDifference(r.covariance, clean.covariance), 1e-6);
}

namespace {

// The covariance of issue 27 computed the textbook way, as doc/uncertainty.md states it: each
// view's lifted bearing b (camera frame), an orthonormal tangent basis Tc of it, the projection's
// Jacobian on the tangent plane J = (d pixel / d X_cam) Tc (2 x 2, Camera::projectCamJacobian),
// A = sigma^2 (J^T J)^-1, the world covariance S = R^T Tc A Tc^T R of the bearing w = R^T b; then
// H = sum_i (u v^T + v u^T + (u.w) P) / r^2 and M = sum_i P S P / r^2 at the returned point, and
// C = H^-1 M H^-1 with Eigen's general inverse. False when a view does not lift.
bool referenceCovariance(const std::vector<ft::Camera>& cams, const std::vector<cv::Vec2d>& uv, const cv::Vec3d& point,
                         double sigma, Eigen::Matrix3d* C) {
    const Eigen::Vector3d x(point[0], point[1], point[2]);
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero(), M = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < cams.size(); ++i) {
        cv::Vec3d bc;
        if (cams[i].liftPixel(uv[i], bc) != ft::LIFT_OK) return false;
        const Eigen::Vector3d b = Eigen::Vector3d(bc[0], bc[1], bc[2]).normalized();
        Eigen::Matrix<double, 3, 2> Tc;
        Tc.col(0) = b.unitOrthogonal();
        Tc.col(1) = b.cross(Tc.col(0));
        cv::Vec2d px;
        cv::Matx23d Jc;
        if (cams[i].projectCamJacobian(cv::Vec3d(b.x(), b.y(), b.z()), px, Jc) != ft::LIFT_OK) return false;
        Eigen::Matrix<double, 2, 3> J3;
        Eigen::Matrix3d R;
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) R(r, c) = cams[i].R_cam_from_world(r, c);
            if (r < 2)
                for (int c = 0; c < 3; ++c) J3(r, c) = Jc(r, c);
        }
        const Eigen::Matrix2d J = J3 * Tc;
        const Eigen::Matrix2d A = sigma * sigma * (J.transpose() * J).inverse();
        const Eigen::Matrix3d S = R.transpose() * Tc * A * Tc.transpose() * R;
        const Eigen::Vector3d w = R.transpose() * b;
        const cv::Vec3d ci = cams[i].center();
        const Eigen::Vector3d d = x - Eigen::Vector3d(ci[0], ci[1], ci[2]);
        const double r = d.norm();
        const Eigen::Vector3d u = d / r;
        const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u * u.transpose();
        const Eigen::Vector3d v = P * w;
        H += (u * v.transpose() + v * u.transpose() + u.dot(w) * P) / (r * r);
        M += P * S * P / (r * r);
    }
    *C = H.inverse() * M * H.inverse();
    return true;
}

ft::Camera posed(ft::CameraModel model, const std::vector<double>& p, const cv::Vec3d& centre, const cv::Vec3d& rvec) {
    const Eigen::Vector3d a(rvec[0], rvec[1], rvec[2]);
    const Eigen::Matrix3d E = Eigen::AngleAxisd(a.norm(), a.normalized()).toRotationMatrix();
    cv::Matx33d R;
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) R(r, k) = E(r, k);
    const cv::Vec3d t = -(R * centre);
    return ft::Camera(model, p, cv::Mat(R), cv::Mat(t));
}

}  // namespace

// The covariance the library returns (the one-pass path, UNCERTAINTY_COVARIANCE, and the general
// one that stores each view's noise, UNCERTAINTY_ALL) equals the textbook computation above to
// 1e-9 relative, for every lens model: four posed cameras of a random calibration
// (model_samples), a point near the axis and one about 35 degrees off it, pixels jittered by up
// to 0.9 px, pixelSigma 0.8.
TEST(Uncertainty, CovarianceEqualsTheTextbookSandwichForEveryLensModel) {
    std::mt19937 rng(2727);
    const cv::Vec3d centres[4] = {{-0.4, -0.3, 0.0}, {0.4, -0.3, 0.05}, {0.4, 0.3, -0.05}, {-0.4, 0.3, 0.0}};
    const cv::Vec3d rvecs[4] = {{0.02, -0.01, 0.3}, {-0.03, 0.02, -0.2}, {0.01, 0.03, 1.1}, {-0.02, -0.02, -0.8}};
    const cv::Vec2d jitter[4] = {{0.7, -0.3}, {-0.5, 0.4}, {0.2, 0.9}, {-0.8, -0.6}};
    const cv::Vec3d points[2] = {{0.3, -0.2, 5.0}, {2.0, 1.2, 3.5}};
    for (int m = 0; m <= ft::MODEL_EQUIRECTANGULAR; ++m) {
        const auto model = static_cast<ft::CameraModel>(m);
        std::vector<double> p = model_samples::drawParams(model, rng);
        std::vector<ft::Camera> cams;
        for (int i = 0; i < 4; ++i) cams.push_back(posed(model, p, centres[i], rvecs[i]));
        int checked = 0;
        for (const cv::Vec3d& X : points) {
            std::vector<cv::Vec2d> uv(cams.size());
            bool projects = true;
            for (size_t i = 0; i < cams.size(); ++i) {
                projects = projects && cams[i].projectCam(cams[i].R_cam_from_world * X + cams[i].t_cam_from_world, uv[i]) == ft::LIFT_OK;
                uv[i] += jitter[i];
            }
            if (!projects) continue;
            for (int mode : {ft::UNCERTAINTY_COVARIANCE, ft::UNCERTAINTY_ALL}) {
                ft::TriangulationParams params;
                params.uncertainty = mode;
                params.pixelSigma = 0.8;
                const ft::TriangulationResult r = ft::triangulate(cams, uv, params);
                ASSERT_EQ(ft::STATUS_OK, r.status) << ft::modelToString(model);
                Eigen::Matrix3d ref;
                ASSERT_TRUE(referenceCovariance(cams, uv, r.point, params.pixelSigma, &ref)) << ft::modelToString(model);
                cv::Matx33d expected;
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) expected(a, b) = ref(a, b);
                EXPECT_LT(relativeDifference(r.covariance, expected), 1e-9)
                    << ft::modelToString(model) << " point " << X << " uncertainty " << mode;
            }
            ++checked;
        }
        EXPECT_GE(checked, 1) << ft::modelToString(model);
    }
}

// The one-pass path takes the views four at a time, side by side (LiftedLanes in
// src/uncertainty/lifted_ray.hpp): every view count from 2 to 9 (full and partial groups of four,
// the partial ones padded), all views UNIFIED (their Jacobians formed on the four lanes at once)
// and with one OPENCV_FISHEYE view at each position (a mixed group: the UNIFIED ones then one by
// one), against the textbook computation, to 1e-9 relative.
TEST(Uncertainty, CovarianceOfEveryViewCountAndMixOfLensModelsInGroupsOfFourIsTheTextbookOne) {
    std::mt19937 rng(2729);
    const std::vector<double> pu = model_samples::drawParams(ft::MODEL_UNIFIED, rng);
    const std::vector<double> pk = model_samples::drawParams(ft::MODEL_OPENCV_FISHEYE, rng);
    const cv::Vec3d X(0.4, -0.3, 5.0);
    int checked = 0;
    for (int n = 2; n <= 9; ++n)
        for (int other = -1; other < n; ++other) {  // -1: every view UNIFIED
            std::vector<ft::Camera> cams;
            std::vector<cv::Vec2d> uv;
            for (int i = 0; i < n; ++i) {
                const double a = 2.0 * CV_PI * i / n;
                const cv::Vec3d centre(0.6 * std::cos(a), 0.5 * std::sin(a), 0.1 * std::sin(3.0 * a));
                const cv::Vec3d rvec(0.03 * std::sin(a), -0.02 * std::cos(a), 0.4 * i - 1.0);
                cams.push_back(i == other ? posed(ft::MODEL_OPENCV_FISHEYE, pk, centre, rvec)
                                          : posed(ft::MODEL_UNIFIED, pu, centre, rvec));
                cv::Vec2d px;
                ASSERT_EQ(ft::LIFT_OK, cams.back().projectCam(cams.back().R_cam_from_world * X + cams.back().t_cam_from_world, px));
                uv.push_back(px + cv::Vec2d(0.9 * std::cos(7.0 * a + n), 0.8 * std::sin(5.0 * a - n)));
            }
            ft::TriangulationParams params;
            params.uncertainty = ft::UNCERTAINTY_COVARIANCE;
            params.pixelSigma = 0.7;
            const ft::TriangulationResult r = ft::triangulate(cams, uv, params);
            ASSERT_EQ(ft::STATUS_OK, r.status) << n << " views, other " << other;
            Eigen::Matrix3d ref;
            ASSERT_TRUE(referenceCovariance(cams, uv, r.point, params.pixelSigma, &ref));
            cv::Matx33d expected;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) expected(a, b) = ref(a, b);
            EXPECT_LT(relativeDifference(r.covariance, expected), 1e-9) << n << " views, OPENCV_FISHEYE view " << other;
            ++checked;
        }
    EXPECT_EQ(52, checked);
}

namespace {

// A four-view UNIFIED rig around the origin, scaled by s (centres s c_i, the poses' rotations
// kept), and the pixels of the point s X with a fixed jitter: the same pixels at every scale.
void scaledUnifiedRig(double s, std::vector<ft::Camera>* cams, std::vector<cv::Vec2d>* uv, cv::Vec3d* X) {
    std::mt19937 rng(2728);
    const std::vector<double> p = model_samples::drawParams(ft::MODEL_UNIFIED, rng);
    const cv::Vec3d centres[4] = {{-0.4, -0.3, 0.0}, {0.4, -0.3, 0.05}, {0.4, 0.3, -0.05}, {-0.4, 0.3, 0.0}};
    const cv::Vec3d rvecs[4] = {{0.02, -0.01, 0.3}, {-0.03, 0.02, -0.2}, {0.01, 0.03, 1.1}, {-0.02, -0.02, -0.8}};
    const cv::Vec2d jitter[4] = {{0.7, -0.3}, {-0.5, 0.4}, {0.2, 0.9}, {-0.8, -0.6}};
    *X = s * cv::Vec3d(0.3, -0.2, 5.0);
    cams->clear(), uv->clear();
    for (int i = 0; i < 4; ++i) {
        cams->push_back(posed(ft::MODEL_UNIFIED, p, s * centres[i], rvecs[i]));
        cv::Vec2d px;
        cams->back().projectCam(cams->back().R_cam_from_world * *X + cams->back().t_cam_from_world, px);
        uv->push_back(px + jitter[i]);
    }
}

}  // namespace

TEST(Uncertainty, CovarianceOfTheBatchPathIsTheTextbookOneAtSceneScalesFrom1e6To1eMinus6) {
    // The sums run on x - c_i as they are (no unit of length): the one-pass path (COVARIANCE) and
    // the general one (ALL) must still give the textbook covariance at any scale of the scene.
    for (double s : {1e-6, 1e-3, 1.0, 1e3, 1e6}) {
        std::vector<ft::Camera> cams;
        std::vector<cv::Vec2d> uv;
        cv::Vec3d X;
        scaledUnifiedRig(s, &cams, &uv, &X);
        for (int mode : {ft::UNCERTAINTY_COVARIANCE, ft::UNCERTAINTY_ALL}) {
            ft::TriangulationParams params;
            params.uncertainty = mode;
            const ft::TriangulationResult r = ft::triangulate(cams, uv, params);
            ASSERT_EQ(ft::STATUS_OK, r.status) << "scale " << s;
            Eigen::Matrix3d ref;
            ASSERT_TRUE(referenceCovariance(cams, uv, r.point, params.pixelSigma, &ref)) << "scale " << s;
            cv::Matx33d expected;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) expected(a, b) = ref(a, b);
            EXPECT_LT(relativeDifference(r.covariance, expected), 1e-9) << "scale " << s << " uncertainty " << mode;
        }
    }
}

TEST(Uncertainty, CovarianceSkipsAViewWhosePixelDoesNotLift) {
    // A fifth view whose pixel is outside its image: the one-pass path reads the rays through the
    // views' statuses (not ray j = view j), and the covariance is the four lifted views' own.
    std::vector<ft::Camera> cams;
    std::vector<cv::Vec2d> uv;
    cv::Vec3d X;
    scaledUnifiedRig(1.0, &cams, &uv, &X);
    const std::vector<ft::Camera> lifted = cams;
    const std::vector<cv::Vec2d> liftedUv = uv;
    cams.insert(cams.begin() + 1, cams[0]);
    uv.insert(uv.begin() + 1, cv::Vec2d(-5000.0, -5000.0));
    for (int mode : {ft::UNCERTAINTY_COVARIANCE, ft::UNCERTAINTY_ALL}) {
        ft::TriangulationParams params;
        params.uncertainty = mode;
        params.maxAngularError = 0.05;  // a view that does not lift is then an outlier
        const ft::TriangulationResult r = ft::triangulate(cams, uv, params);
        ASSERT_EQ(ft::STATUS_OK, r.status);
        ASSERT_NE(ft::LIFT_OK, r.viewStatus[1]);
        Eigen::Matrix3d ref;
        ASSERT_TRUE(referenceCovariance(lifted, liftedUv, r.point, params.pixelSigma, &ref));
        cv::Matx33d expected;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) expected(a, b) = ref(a, b);
        EXPECT_LT(relativeDifference(r.covariance, expected), 1e-9) << "uncertainty " << mode;
    }
}

TEST(Uncertainty, ChiSquareQuantileOfThreeDegreesOfFreedom) {
    EXPECT_NEAR(ft::detail::chiSquare3Quantile(0.95), 7.814727903251178, 1e-9);
    EXPECT_NEAR(ft::detail::chiSquare3Quantile(0.5), 2.365973884375338, 1e-9);
    EXPECT_NEAR(ft::detail::chiSquare3Quantile(0.99), 11.344866730144373, 1e-9);
}

TEST(Uncertainty, TheLiftJacobianOfAPinholeIsTheInverseFocalLength) {
    // At the principal point of a pinhole with f = 500, a pixel is 1/500 rad in each direction.
    const ft::Camera cam(ft::MODEL_PINHOLE, std::vector<double>{500, 400, 320, 240});
    ft::detail::BearingNoise n;
    ASSERT_TRUE(ft::detail::liftedBearingNoise(cam, Eigen::Vector3d(0, 0, 1), nullptr, 2.0, &n));
    const Eigen::Matrix3d C = n.covariance();
    EXPECT_NEAR(C(0, 0), 4.0 / (500.0 * 500.0), 1e-12);
    EXPECT_NEAR(C(1, 1), 4.0 / (400.0 * 400.0), 1e-12);
    EXPECT_NEAR(C(2, 2), 0.0, 1e-15);
    // The same one-sided from the pixel the bearing lifts from (triangulate()'s form).
    const cv::Vec2d centre(320, 240);
    ASSERT_TRUE(ft::detail::liftedBearingNoise(cam, Eigen::Vector3d(0, 0, 1), &centre, 2.0, &n));
    EXPECT_NEAR(n.covariance()(0, 0), 4.0 / (500.0 * 500.0), 1e-12);
    EXPECT_NEAR(n.covariance()(1, 1), 4.0 / (400.0 * 400.0), 1e-12);
}

TEST(Uncertainty, TheDefaultGivesIntervalsForPointsAtInfinityOnlyAndCovarianceOnRequest) {
    std::mt19937_64 rng(5);
    std::vector<cv::Vec3d> c, w;
    noisyRays(rng, 4, &c, &w);  // 8 units away, 1 mrad noise: well within 5% in distance
    // The default (UNCERTAINTY_FAR_INTERVAL): no covariance, no interval for a finite point.
    const ft::TriangulationResult byDefault = ft::triangulateRays(rowsOf(c), rowsOf(w));
    ASSERT_EQ(ft::STATUS_OK, byDefault.status);
    EXPECT_TRUE(allNaN(byDefault.covariance));
    EXPECT_TRUE(std::isnan(byDefault.distanceInterval[0]));
    EXPECT_NEAR(cv::norm(byDefault.direction), 1.0, 1e-12);
    ft::TriangulationParams asked;
    asked.uncertainty = ft::UNCERTAINTY_COVARIANCE | ft::UNCERTAINTY_FAR_INTERVAL;
    const ft::TriangulationResult nearPoint = ft::triangulateRays(rowsOf(c), rowsOf(w), asked);
    ASSERT_EQ(ft::STATUS_OK, nearPoint.status);
    EXPECT_TRUE(std::isfinite(nearPoint.covariance(0, 0)));
    EXPECT_TRUE(std::isnan(nearPoint.distanceInterval[0]));
    // Two views at 0.5 degrees of parallax: about 8% in distance per mrad of noise: far.
    const std::vector<cv::Vec3d> c2{{-0.5, 0, 0}, {0.5, 0, 0}};
    const cv::Vec3d X(0.1, 0, 114.6);
    const std::vector<cv::Vec3d> w2{X - c2[0] + cv::Vec3d(0, 0.02, 0), X - c2[1]};
    const ft::TriangulationResult farPoint = ft::triangulateRays(c2, w2, asked);
    ASSERT_EQ(ft::STATUS_OK, farPoint.status);
    EXPECT_TRUE(std::isfinite(farPoint.distanceInterval[0]));
    EXPECT_TRUE(std::isnan(ft::triangulateRays(c2, w2).distanceInterval[0]));  // by default: not at infinity
    ft::TriangulationParams alg = asked;
    alg.method = ft::METHOD_ALGEBRAIC;
    const ft::TriangulationResult a = ft::triangulateRays(rowsOf(c), rowsOf(w), alg);
    ASSERT_EQ(ft::STATUS_OK, a.status);
    EXPECT_TRUE(allNaN(a.covariance));
    ft::TriangulationParams none;
    none.uncertainty = ft::UNCERTAINTY_NONE;
    const ft::TriangulationResult n = ft::triangulateRays(rowsOf(c), rowsOf(w), none);
    EXPECT_TRUE(allNaN(n.covariance));
    EXPECT_NEAR(cv::norm(n.direction), 1.0, 1e-12);  // the direction is always given
}

TEST(Uncertainty, SettingsAreChecked) {
    const std::vector<cv::Vec3d> c{{0, 0, 0}, {1, 0, 0}}, w{{0.1, 0, 1}, {-0.1, 0, 1}};
    ft::TriangulationParams p;
    p.pixelSigma = 0.0;
    expectThrowMentioning([&] { ft::triangulateRays(c, w, p); }, "pixelSigma");
    p = ft::TriangulationParams();
    p.angularSigma = kNaN;
    expectThrowMentioning([&] { ft::triangulateRays(c, w, p); }, "angularSigma");
    p = ft::TriangulationParams();
    p.confidence = 1.0;
    expectThrowMentioning([&] { ft::triangulateRays(c, w, p); }, "confidence");
    p = ft::TriangulationParams();
    p.uncertainty = 8;
    expectThrowMentioning([&] { ft::triangulateRays(c, w, p); }, "uncertainty");
}

namespace {

// Lanes of random views for the lanes' kernel: rotations, unit-ish bearings, centres around the
// point, Jacobian rows (used when the UNIFIED parameters are not) and UNIFIED parameters.
ft::detail::LanesData randomLanes(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    ft::detail::LanesData d{};
    const std::vector<double> p = model_samples::drawParams(ft::MODEL_UNIFIED, rng);
    for (int i = 0; i < ft::detail::LanesData::kLanes; ++i) {
        const Eigen::Matrix3d R =
            Eigen::AngleAxisd(0.3 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1.0).normalized()).toRotationMatrix();
        double* r[9] = {d.r00, d.r01, d.r02, d.r10, d.r11, d.r12, d.r20, d.r21, d.r22};
        for (int e = 0; e < 9; ++e) r[e][i] = R(e / 3, e % 3);
        const Eigen::Vector3d w = (1.0 + 0.1 * u(rng)) * Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 1.0).normalized();
        d.wx[i] = w.x(), d.wy[i] = w.y(), d.wz[i] = w.z();
        d.cx[i] = u(rng), d.cy[i] = u(rng), d.cz[i] = 0.2 * u(rng);
        double* j[6] = {d.j0x, d.j0y, d.j0z, d.j1x, d.j1y, d.j1z};
        for (int e = 0; e < 6; ++e) j[e][i] = 300.0 * u(rng);
        d.fx[i] = p[0] * (1.0 + 0.1 * u(rng)), d.fy[i] = p[1], d.xi[i] = p[4], d.k1[i] = p[5], d.k2[i] = p[6];
        d.p1[i] = p[7], d.p2[i] = p[8], d.skew[i] = 0.01 * u(rng), d.k3[i] = 0.0;
        for (int e = 0; e < 6; ++e) d.H[e][i] = u(rng), d.M[e][i] = u(rng);
    }
    return d;
}

}  // namespace

// The lanes' kernel runs AVX where the CPU has it and SSE2 elsewhere (the CI machine's generic
// x86-64): both must give the same bytes (each lane the same IEEE operations in the same order),
// for full and padded groups, Jacobians given or formed from UNIFIED or perspective parameters
// (randomLanes()' k1 k2 p1 p2 serve both; k3 = 0), and the same
// verdict on a singular lane.
TEST(Uncertainty, LanesKernelGivesTheSameBytesOnAvxAndSse2) {
    namespace dt = ft::detail;
    dt::LanesData probe{};
    bool probeOk = false;
    const double origin[3] = {0.0, 0.0, 5.0};
    if (!dt::addLanesWith(dt::kLanesAvx, &probe, 4, origin, dt::kJacobiansGiven, &probeOk))
        GTEST_SKIP() << "no AVX on this CPU";
    std::mt19937 rng(2731);
    int checked = 0, singular = 0;
    for (int trial = 0; trial < 200; ++trial) {
        dt::LanesData a = randomLanes(rng);
        if (trial % 10 == 9) {  // a singular lane: its Jacobian rows parallel
            a.j1x[1] = 2.0 * a.j0x[1], a.j1y[1] = 2.0 * a.j0y[1], a.j1z[1] = 2.0 * a.j0z[1];
        }
        dt::LanesData b = a;
        const int count = 1 + trial % 4;
        const dt::LanesJacobians jacobians = static_cast<dt::LanesJacobians>((trial / 4) % 3);
        std::uniform_real_distribution<double> u(-0.5, 0.5);
        const double x[3] = {u(rng), u(rng), 4.0 + 4.0 * u(rng)};
        bool okSse2 = false, okAvx = false;
        ASSERT_TRUE(dt::addLanesWith(dt::kLanesSse2, &a, count, x, jacobians, &okSse2));
        ASSERT_TRUE(dt::addLanesWith(dt::kLanesAvx, &b, count, x, jacobians, &okAvx));
        EXPECT_EQ(okSse2, okAvx) << "trial " << trial;
        EXPECT_EQ(0, std::memcmp(a.H, b.H, sizeof a.H)) << "trial " << trial;
        EXPECT_EQ(0, std::memcmp(a.M, b.M, sizeof a.M)) << "trial " << trial;
        singular += !okSse2;
        ++checked;
    }
    EXPECT_EQ(200, checked);
    EXPECT_GE(singular, 1);  // the singular lanes were seen as such (not every trial sums lane 1)
}

// The kernel chosen at run time can be switched (tests, benchmarks) and the covariance does not
// depend on which one runs: the same bytes from triangulate() with either.
TEST(Uncertainty, CovarianceIsTheSameBytesWithEitherLanesKernel) {
    namespace dt = ft::detail;
    const dt::LanesKernel before = dt::lanesKernel();
    if (!dt::setLanesKernel(dt::kLanesAvx)) GTEST_SKIP() << "no AVX on this CPU";
    std::vector<ft::Camera> cams;
    std::vector<cv::Vec2d> uv;
    cv::Vec3d X;
    scaledUnifiedRig(1.0, &cams, &uv, &X);
    cams.push_back(cams[0]), cams.push_back(cams[2]);  // six views: a full group and a padded one
    uv.push_back(uv[0] + cv::Vec2d(0.3, -0.2)), uv.push_back(uv[2] + cv::Vec2d(-0.4, 0.1));
    ft::TriangulationParams params;
    params.uncertainty = ft::UNCERTAINTY_COVARIANCE;
    const ft::TriangulationResult avx = ft::triangulate(cams, uv, params);
    ASSERT_TRUE(dt::setLanesKernel(dt::kLanesSse2));
    EXPECT_EQ(dt::kLanesSse2, dt::lanesKernel());
    const ft::TriangulationResult sse2 = ft::triangulate(cams, uv, params);
    dt::setLanesKernel(before);
    ASSERT_EQ(ft::STATUS_OK, avx.status);
    ASSERT_TRUE(std::isfinite(avx.covariance(0, 0)));
    EXPECT_EQ(0, std::memcmp(avx.covariance.val, sse2.covariance.val, sizeof avx.covariance.val));
}

// The perspective family's Jacobians formed on the lanes (perspective::projectionJacobianLanes,
// polynomial radial term) are bit for bit the scalar projectionJacobian's at R w: the kernel's sums
// with them equal, byte for byte, those with the scalar Jacobians given, on either kernel, for
// every model of the family (FULL_OPENCV with k4 = k5 = k6 = 0).
TEST(Uncertainty, PerspectiveLanesJacobiansAreTheScalarOnesBitForBit) {
    namespace dt = ft::detail;
    std::mt19937 rng(2732);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int checked = 0;
    for (ft::CameraModel model : {ft::MODEL_PINHOLE, ft::MODEL_SIMPLE_PINHOLE, ft::MODEL_SIMPLE_RADIAL, ft::MODEL_RADIAL,
                                  ft::MODEL_OPENCV, ft::MODEL_FULL_OPENCV})
        for (int trial = 0; trial < 20; ++trial) {
            std::vector<double> p = model_samples::drawParams(model, rng);
            if (model == ft::MODEL_FULL_OPENCV) p[9] = p[10] = p[11] = 0.0;
            const dt::perspective::Params q =
                dt::perspective::Params::from(model, p.data(), std::numeric_limits<double>::infinity());
            ASSERT_TRUE(dt::perspective::polynomialRadial(q));
            dt::LanesData given = randomLanes(rng);
            for (int i = 0; i < dt::LanesData::kLanes; ++i) {
                given.fx[i] = q.f.fx, given.fy[i] = q.f.fy, given.k1[i] = q.k1, given.k2[i] = q.k2, given.k3[i] = q.k3;
                given.p1[i] = q.p1, given.p2[i] = q.p2;
                // b = R w as the kernel forms it, and the scalar Jacobian there.
                const Eigen::Vector3d b(given.r00[i] * given.wx[i] + given.r01[i] * given.wy[i] + given.r02[i] * given.wz[i],
                                        given.r10[i] * given.wx[i] + given.r11[i] * given.wy[i] + given.r12[i] * given.wz[i],
                                        given.r20[i] * given.wx[i] + given.r21[i] * given.wy[i] + given.r22[i] * given.wz[i]);
                const ft::detail::ProjectionJacobian J = dt::perspective::projectionJacobian(q, b);
                double* j[6] = {given.j0x, given.j0y, given.j0z, given.j1x, given.j1y, given.j1z};
                for (int e = 0; e < 6; ++e) j[e][i] = J(e / 3, e % 3);
            }
            const double x[3] = {0.3 * u(rng), 0.3 * u(rng), 5.0 + u(rng)};
            const int count = 1 + trial % 4;
            for (dt::LanesKernel kernel : {dt::kLanesSse2, dt::kLanesAvx}) {
                dt::LanesData a = given, b = given;
                bool okA = false, okB = false;
                if (!dt::addLanesWith(kernel, &a, count, x, dt::kJacobiansGiven, &okA)) continue;  // no AVX
                ASSERT_TRUE(dt::addLanesWith(kernel, &b, count, x, dt::kJacobiansPerspective, &okB));
                EXPECT_TRUE(okA);
                EXPECT_EQ(okA, okB);
                EXPECT_EQ(0, std::memcmp(a.H, b.H, sizeof a.H)) << ft::modelToString(model) << " trial " << trial;
                EXPECT_EQ(0, std::memcmp(a.M, b.M, sizeof a.M)) << ft::modelToString(model) << " trial " << trial;
                ++checked;
            }
        }
    EXPECT_GE(checked, 120);
}
