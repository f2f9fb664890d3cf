// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Camera::projectCamJacobian, the closed-form d pixel / d X_cam of every lens model, against
// differences of projectCam on random calibrations and rays over the whole sphere.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"
#include "model_samples.hpp"

namespace ft = cv::fisheyetri;

namespace {

// Central differences of projectCam with step h, Richardson-extrapolated from h and h/2 (error
// O(h^4)); false when one of the points does not project.
bool extrapolated(const ft::Camera& cam, const cv::Vec3d& X, double h, cv::Matx23d* R) {
    for (int k = 0; k < 3; ++k) {
        cv::Vec2d D[2];
        for (int level = 0; level < 2; ++level) {
            const double s = level ? 0.5 * h : h;
            cv::Vec3d e(0, 0, 0);
            e[k] = s;
            cv::Vec2d pp, pm;
            if (cam.projectCam(X + e, pp) != ft::LIFT_OK || cam.projectCam(X - e, pm) != ft::LIFT_OK) return false;
            D[level] = (pp - pm) * (0.5 / s);
        }
        const cv::Vec2d d = (4.0 * D[1] - D[0]) * (1.0 / 3.0);
        (*R)(0, k) = d[0], (*R)(1, k) = d[1];
    }
    return true;
}

// The differences' Jacobian at a step small enough for the ray: h from 1e-3 down by 4 until two
// successive extrapolations agree to 1e-9 of their norm (near a model's edge, a grazing pinhole
// ray with z ~ 1e-3 say, the projection is steep and needs h << z). *spread is that agreement (an
// estimate of the differences' own error); false when it never settles or a stencil leaves the
// valid region.
bool differenceJacobian(const ft::Camera& cam, const cv::Vec3d& X, cv::Matx23d* D, double* spread) {
    cv::Matx23d prev;
    bool havePrev = false;
    for (double h = 1e-3; h > 1e-8; h *= 0.25) {
        cv::Matx23d R;
        if (!extrapolated(cam, X, h, &R)) return false;
        if (havePrev) {
            *spread = cv::norm(R - prev);
            if (*spread <= 1e-9 * cv::norm(R)) {
                *D = R;
                return true;
            }
        }
        prev = R, havePrev = true;
    }
    return false;
}

}  // namespace

// For every model: 40 random calibrations (the LiftDomain ranges) x 500 rays uniform on the
// sphere. Where projectCam returns LIFT_OK, projectCamJacobian returns LIFT_OK, the same pixel bit
// for bit, and a Jacobian within 1e-7 of its norm of the extrapolated central differences
// (differenceJacobian: settled to 1e-9 of the norm; its round-off, ~1e-16 |pixel| / h, stays
// below 1e-7 of Jacobians of hundreds of px per unit down to h ~ 1e-8; a wrong term is of the
// Jacobian's own size). The Jacobian of a central projection kills the ray itself (J X = 0, to
// 1e-9 of |J|). Rays whose stencil leaves the valid region or whose differences do not settle
// are skipped (counted, and at most 2% of the projected rays).
TEST(ProjectionJacobian, ClosedFormMatchesDifferencesOfTheProjectionForEveryModel) {
    std::mt19937 rng(2707);
    for (int m = 0; m <= ft::MODEL_EQUIRECTANGULAR; ++m) {
        const auto model = static_cast<ft::CameraModel>(m);
        int checked = 0, skipped = 0, bad = 0;
        double worst = 0.0, worstRadial = 0.0;
        for (int cal = 0; cal < 40; ++cal) {
            std::vector<double> p = model_samples::drawParams(model, rng);
            if (model == ft::MODEL_UNIFIED && cal % 2) p.push_back(0.01 * p[0]);  // a skew K(0, 1) on half of them
            const ft::Camera cam(model, p);
            for (int k = 0; k < 500; ++k) {
                const cv::Vec3d ray = model_samples::uniformRay(rng);
                cv::Vec2d px, pj(-1, -1);
                cv::Matx23d J;
                const int s = cam.projectCam(ray, px);
                const int sj = cam.projectCamJacobian(ray, pj, J);
                ASSERT_EQ(s, sj) << ft::modelToString(model) << " ray " << ray;
                if (s != ft::LIFT_OK) continue;
                ASSERT_EQ(px[0], pj[0]);
                ASSERT_EQ(px[1], pj[1]);
                cv::Matx23d D;
                double spread = 0.0;
                if (!differenceJacobian(cam, ray, &D, &spread)) {
                    ++skipped;
                    continue;
                }
                ++checked;
                const double scale = cv::norm(D);
                const double err = cv::norm(J - D) / scale;
                const double radial = cv::norm(J * ray) / cv::norm(J);
                worst = std::max(worst, err);
                worstRadial = std::max(worstRadial, radial);
                if ((err > 1e-7 || !(radial <= 1e-9)) && ++bad <= 3)
                    ADD_FAILURE() << ft::modelToString(model) << " " << cv::Mat(p).t() << " ray " << ray << ": relative error "
                                  << err << ", |J X| / |J| " << radial << "\nclosed form " << J << "\ndifferences " << D;
            }
        }
        std::printf("[ jacobian ] %-16s checked %5d skipped %4d bad %d, worst relative error %.2e, |J X|/|J| %.1e\n",
                    ft::modelToString(model).c_str(), checked, skipped, bad, worst, worstRadial);
        EXPECT_EQ(bad, 0) << ft::modelToString(model);
        EXPECT_GT(checked, 1000) << ft::modelToString(model);
        EXPECT_LE(skipped, 0.02 * (checked + skipped)) << ft::modelToString(model);
    }
}

// Failure leaves the outputs alone, as projectCam does.
TEST(ProjectionJacobian, ARayOutsideTheModelLeavesTheOutputsUnchanged) {
    const ft::Camera cam(ft::MODEL_PINHOLE, std::vector<double>{500, 500, 320, 240});
    cv::Vec2d px(7, 8);
    cv::Matx23d J = cv::Matx23d::all(3.0);
    EXPECT_EQ(cam.projectCamJacobian(cv::Vec3d(0, 0, -1), px, J), ft::LIFT_OUTSIDE_MODEL);
    EXPECT_EQ(px, cv::Vec2d(7, 8));
    EXPECT_EQ(J, cv::Matx23d::all(3.0));
}
