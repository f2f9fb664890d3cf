// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// triangulate(): exactness on clean data, accuracy on the papers' protocol, degeneracies.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <set>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "batch_core.hpp"
#include "local_refine.hpp"
#include "point_core.hpp"
#include "lift_pixels.hpp"
#include "opencv2/fisheyetri.hpp"
#include "rays.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

ft::TriangulationResult run(const ft::SyntheticInstance& inst, int method) {
    ft::TriangulationParams params;
    params.method = method;
    return ft::triangulate(inst.cameras, inst.imagePoints, params);
}

double meanDistanceToCenters(const ft::SyntheticInstance& inst) {
    double d = 0.0;
    for (const auto& c : inst.cameras) d += cv::norm(inst.point - c.center());
    return d / inst.cameras.size();
}

const cv::Matx33d kK(300, 0, 600, 0, 200, 400, 0, 0, 1);

}  // namespace

TEST(Triangulate, NoiseFreeRecoversPointForTwoToEightViews) {
    for (int n = 2; n <= 8; ++n) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        for (uint64_t k = 0; k < 100; ++k) {
            const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
            const double scale = meanDistanceToCenters(inst);
            for (int method : {ft::METHOD_ALGEBRAIC, ft::METHOD_LOCAL}) {
                const ft::TriangulationResult r = run(inst, method);
                ASSERT_EQ(ft::STATUS_OK, r.status) << "n " << n << " instance " << k;
                EXPECT_LT(cv::norm(r.point - inst.point), 1e-9 * scale)
                    << ft::methodToString(method) << " n " << n << " instance " << k;
                EXPECT_LT(r.residual, 1e-20);
            }
        }
    }
}

// Holds by construction: METHOD_LOCAL starts at the algebraic estimate and refineLocal returns its
// start point when it would end worse (local_refine.hpp). It guards that contract, not accuracy;
// LocalReachesTheMultiStartOptimum below tests what can fail.
TEST(Triangulate, LocalCostIsNeverBelowAlgebraicOnNoisyProtocol) {
    for (int n : {2, 3, 4}) {
        for (double eta : {0.5, 1.0, 1.5, 2.0}) {
            ft::SyntheticSettings s;
            s.numCameras = n;
            s.imageNoise = eta;
            for (uint64_t k = 0; k < 500; ++k) {
                const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
                const ft::TriangulationResult alg = run(inst, ft::METHOD_ALGEBRAIC);
                const ft::TriangulationResult loc = run(inst, ft::METHOD_LOCAL);
                ASSERT_EQ(ft::STATUS_OK, loc.status) << "n " << n << " eta " << eta << " instance " << k;
                // On residuals (f = 1 - g) so that the comparison is not lost in round-off of g ~ 1.
                EXPECT_LE(loc.residual, alg.residual) << "n " << n << " eta " << eta << " instance " << k;
            }
        }
    }
}

// METHOD_LOCAL ends at the global optimum (the best of a 20-start multi-start of the same local
// solver, normalized frame) on the papers' protocol with outliers and calibration error, where
// local minima exist. Measured: 999 of 1000 (200/200 per cell but n = 3 with an outlier, 199/200);
// the floor, 98% per cell, keeps three instances of margin. ALGEBRAIC's point (what refineLocal
// would return if it never moved) reaches the optimum on none, so the check can fail.
TEST(Triangulate, LocalReachesTheMultiStartOptimumOnAStatedShare) {
    int total = 0, reached = 0, beaten = 0;
    for (int n : {2, 3, 4}) {
        for (bool outlier : {false, true}) {
            if (outlier && n < 3) continue;
            ft::SyntheticSettings s;
            s.numCameras = n;
            s.imageNoise = 2.0;
            s.calibrationError = 1.0;
            s.outlier = outlier;
            int cellTotal = 0, cellReached = 0;
            for (uint64_t k = 0; k < 200; ++k) {
                const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
                const ft::TriangulationResult loc = run(inst, ft::METHOD_LOCAL);
                if (loc.status != ft::STATUS_OK) continue;
                detail::Rays rays;
                detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
                detail::PointProblem unit;
                ASSERT_TRUE(detail::makeProblem(rays, 1e-6, 1e6, &unit));
                const double fBest = std::min(detail::multiStartLocal(unit, 20, static_cast<uint32_t>(k), detail::LocalOptions()),
                                              loc.residual);
                ++cellTotal;
                // f is invariant under the normalizing similarity, so the two residuals compare.
                if (loc.residual <= fBest * (1.0 + 1e-9) + 1e-15) ++cellReached;
                else ++beaten;
            }
            std::printf("[local vs multi-start] n %d outlier %d: %d/%d reach the optimum\n", n, outlier ? 1 : 0, cellReached,
                        cellTotal);
            EXPECT_GE(cellTotal, 190) << "n " << n << " outlier " << outlier;
            EXPECT_GE(cellReached, 0.98 * cellTotal) << "n " << n << " outlier " << outlier;
            total += cellTotal;
            reached += cellReached;
        }
    }
    std::printf("[local vs multi-start] %d instances, %d reach the optimum, %d beaten\n", total, reached, beaten);
}

TEST(Triangulate, LocalIsMoreAccurateThanAlgebraicForThreeAndFourViews) {
    for (int n : {3, 4}) {
        for (double eta : {0.5, 2.0}) {
            ft::SyntheticSettings s;
            s.numCameras = n;
            s.imageNoise = eta;
            s.calibrationError = 0.5;
            double errAlg = 0.0, errLoc = 0.0;
            for (uint64_t k = 0; k < 500; ++k) {
                const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
                errAlg += cv::norm(run(inst, ft::METHOD_ALGEBRAIC).point - inst.point);
                errLoc += cv::norm(run(inst, ft::METHOD_LOCAL).point - inst.point);
            }
            EXPECT_LT(errLoc, errAlg) << "n " << n << " eta " << eta;
        }
    }
}

TEST(Triangulate, LocalGradientVanishesAtInteriorOptimum) {
    ft::SyntheticSettings s;
    s.numCameras = 4;
    s.imageNoise = 2.0;
    for (uint64_t k = 0; k < 50; ++k) {
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        const ft::TriangulationResult r = run(inst, ft::METHOD_LOCAL);
        // Central differences of f along each axis, relative to f's curvature scale.
        const double h = 1e-4 * meanDistanceToCenters(inst);
        for (int a = 0; a < 3; ++a) {
            cv::Vec3d e(0, 0, 0);
            e[a] = h;
            ft::TriangulationParams p;
            p.method = ft::METHOD_LOCAL;
            auto f = [&](const cv::Vec3d& x) {
                double sum = 0.0;
                for (size_t i = 0; i < inst.cameras.size(); ++i) {
                    cv::Vec3d b;
                    inst.cameras[i].liftPixel(inst.imagePoints[i], b);
                    const cv::Vec3d w = inst.cameras[i].R_world_from_cam() * b;
                    const cv::Vec3d u = cv::normalize(x - inst.cameras[i].center());
                    sum += 0.5 * (u - w).dot(u - w);
                }
                return sum / inst.cameras.size();
            };
            const double fp = f(r.point + e), fm = f(r.point - e), f0 = f(r.point);
            EXPECT_GE(fp - f0, -1e-15);
            EXPECT_GE(fm - f0, -1e-15);
        }
    }
}

TEST(Triangulate, PointBehindImagePlaneIsRecoveredForXiAboveOne) {
    // Two 220-degree lenses (xi = 1.6) both looking along +z; the point is behind both image planes.
    const cv::Vec4d D(0, 0, 0, 0);
    ft::Camera a(kK, D, 1.6, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0));
    ft::Camera b(kK, D, 1.6, cv::Vec3d(0, 0, 0), cv::Vec3d(-2, 0, 0));
    const cv::Vec3d X(1.0, 3.0, -1.0);  // 107 degrees off both axes (the lenses see 129)
    std::vector<cv::Vec2d> uv(2);
    ASSERT_EQ(ft::LIFT_OK, a.projectCam(a.R_cam_from_world * X + a.t_cam_from_world, uv[0]));
    ASSERT_EQ(ft::LIFT_OK, b.projectCam(b.R_cam_from_world * X + b.t_cam_from_world, uv[1]));
    for (int method : {ft::METHOD_ALGEBRAIC, ft::METHOD_LOCAL}) {
        ft::TriangulationParams p;
        p.method = method;
        const ft::TriangulationResult r = ft::triangulate({a, b}, uv, p);
        EXPECT_EQ(ft::STATUS_OK, r.status);
        EXPECT_LT(cv::norm(r.point - X), 1e-9);
    }
}

TEST(Triangulate, ParallelRaysReportDegenerate) {
    ft::Camera a(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0));
    ft::Camera b(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(-1, 0, 0));
    const std::vector<cv::Vec2d> uv{{600, 400}, {600, 400}};  // both on the optical axis
    for (int method : {ft::METHOD_ALGEBRAIC, ft::METHOD_LOCAL}) {
        ft::TriangulationParams p;
        p.method = method;
        EXPECT_EQ(ft::STATUS_DEGENERATE, ft::triangulate({a, b}, uv, p).status);
    }
}

TEST(Triangulate, ZeroBaselineReportsDegenerate) {
    ft::Camera a(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(1, 2, 3));
    ft::Camera b(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0.3, 0), cv::Vec3d(0, 0, 0));
    b.t_cam_from_world = -(b.R_cam_from_world * a.center());  // same centre, other orientation
    const std::vector<cv::Vec2d> uv{{620, 410}, {500, 380}};
    EXPECT_EQ(ft::STATUS_DEGENERATE, ft::triangulate({a, b}, uv).status);
}

TEST(Triangulate, DivergingRaysInFrontReportAtInfinityWithTheirDirection) {
    // Camera b at x = 1 looks along +z; the rays meet only behind a (at z < 0 along a's ray).
    ft::Camera a(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0));
    ft::Camera b(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(-1, 0, 0));
    // a sees a ray tilted towards +x; b a ray tilted further to +x: they diverge in front.
    std::vector<cv::Vec2d> uv(2);
    a.projectCam(cv::Vec3d(0.2, 0, 1), uv[0]);
    b.projectCam(cv::Vec3d(0.6, 0, 1), uv[1]);
    // METHOD_ALGEBRAIC returns the lines' meeting point, which is behind a: BEHIND_CAMERA.
    ft::TriangulationParams alg;
    alg.method = ft::METHOD_ALGEBRAIC;
    EXPECT_EQ(ft::STATUS_BEHIND_CAMERA, ft::triangulate({a, b}, uv, alg).status);
    for (int method : {ft::METHOD_LOCAL, ft::METHOD_AUTO}) {
        ft::TriangulationParams p;
        p.method = method;
        const ft::TriangulationResult r = ft::triangulate({a, b}, uv, p);
        // Both views see the far point in front (angular errors below 90 degrees): the point is
        // known as a direction, not behind a camera (issue 27; it used to be BEHIND_CAMERA).
        EXPECT_EQ(ft::STATUS_AT_INFINITY, r.status) << ft::methodToString(method);
        EXPECT_TRUE(std::isfinite(r.point[0]));
        EXPECT_NEAR(cv::norm(r.direction), 1.0, 1e-12) << ft::methodToString(method);
        EXPECT_GT(r.direction[2], 0.5) << ft::methodToString(method);  // in front of both cameras
        EXPECT_TRUE(std::isinf(r.distanceInterval[1])) << ft::methodToString(method);
    }
}

TEST(Triangulate, AutoReportsAnOptimumOnACameraCentreAsDegenerate) {
    // a's ray passes through b's centre; b's ray leaves it away from a's ray. The criterion then
    // tends to 0 as the point approaches b's centre along b's ray: the optimum sits on the eps
    // constraint, where depth along b's ray is not observable. It must not come back certified.
    ft::Camera a(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0));
    ft::Camera b(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(-1, 0, -2));  // centre (1, 0, 2)
    std::vector<cv::Vec2d> uv(2);
    ASSERT_EQ(ft::LIFT_OK, a.projectCam(cv::Vec3d(1, 0, 2), uv[0]));
    ASSERT_EQ(ft::LIFT_OK, b.projectCam(cv::Vec3d(0.3, 0.2, 1), uv[1]));
    const ft::TriangulationResult r = ft::triangulate({a, b}, uv);
    EXPECT_EQ(ft::STATUS_DEGENERATE, r.status) << ft::statusToString(r.status) << " point " << r.point << " f " << r.residual << " it " << r.iterations;
    EXPECT_FALSE(r.exact);
    EXPECT_LT(cv::norm(r.point - b.center()), 1e-3);  // the best point known is still returned
}

TEST(Triangulate, PixelOutsideValidRegionReportsStatus) {
    ft::Camera a(kK, cv::noArray(), 1.5, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0));
    ft::Camera b(kK, cv::noArray(), 1.5, cv::Vec3d(0, 0, 0), cv::Vec3d(-1, 0, 0));
    const std::vector<cv::Vec2d> uv{{600, 400}, {600 + 300 * 2.0, 400}};  // radius 2 > 1/sqrt(1.25)
    const ft::TriangulationResult r = ft::triangulate({a, b}, uv);
    EXPECT_EQ(ft::STATUS_OUTSIDE_VALID_REGION, r.status);
    ASSERT_EQ(2u, r.viewStatus.size());
    EXPECT_EQ(ft::LIFT_OK, r.viewStatus[0]);
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, r.viewStatus[1]);
    EXPECT_EQ(r.inliers, (std::vector<bool>{false, false}));  // no point is estimated from any view
}

TEST(Triangulate, ResultCarriesPerViewErrors) {
    ft::SyntheticSettings s;
    s.numCameras = 3;
    s.imageNoise = 1.0;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 3);
    const ft::TriangulationResult r = run(inst, ft::METHOD_LOCAL);
    ASSERT_EQ(3u, r.angularErrors.size());
    ASSERT_EQ(3u, r.reprojectionErrors.size());
    // Recomputed from the pixels (as the gradient test above does): each view's angle between its
    // lifted world bearing and the direction from its centre to the point, its reprojection error
    // (the point projected into the camera against the pixel), and f as their mean 1 - cos.
    double f = 0.0;
    for (int i = 0; i < 3; ++i) {
        const ft::Camera& cam = inst.cameras[i];
        cv::Vec3d b;
        ASSERT_EQ(ft::LIFT_OK, cam.liftPixel(inst.imagePoints[i], b));
        const cv::Vec3d w = cv::normalize(cam.R_world_from_cam() * b);
        const cv::Vec3d u = cv::normalize(r.point - cam.center());
        const double angle = std::atan2(cv::norm(u.cross(w)), u.dot(w));
        EXPECT_NEAR(r.angularErrors[i], angle, 1e-9) << "view " << i;
        cv::Vec2d px;
        ASSERT_EQ(ft::LIFT_OK, cam.projectCam(cam.R_cam_from_world * r.point + cam.t_cam_from_world, px));
        EXPECT_NEAR(r.reprojectionErrors[i], cv::norm(px - inst.imagePoints[i]), 1e-9) << "view " << i;
        EXPECT_GT(r.reprojectionErrors[i], 0.0) << "view " << i;  // noisy pixels: no view fits exactly
        f += 1.0 - u.dot(w);
    }
    EXPECT_NEAR(f / 3.0, r.residual, 1e-15);
    EXPECT_NEAR(1.0 - r.residual, r.cost, 1e-15);  // contract check: cost = 1 - residual by definition
}

TEST(TriangulatePoints, BatchMatchesSinglePointAndKeepsEveryTrack) {
    ft::SyntheticSettings s;
    s.numCameras = 4;
    s.imageNoise = 1.0;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // Three tracks over the same 4 cameras: all seen; views 1 and 3 seen; one view only.
    cv::Mat tracks(3, 8, CV_64F, cv::Scalar(nan));
    for (int v = 0; v < 4; ++v) {
        tracks.at<double>(0, 2 * v) = inst.imagePoints[v][0];
        tracks.at<double>(0, 2 * v + 1) = inst.imagePoints[v][1];
    }
    for (int v : {1, 3}) {
        tracks.at<double>(1, 2 * v) = inst.imagePoints[v][0];
        tracks.at<double>(1, 2 * v + 1) = inst.imagePoints[v][1];
    }
    tracks.at<double>(2, 0) = inst.imagePoints[0][0];
    tracks.at<double>(2, 1) = inst.imagePoints[0][1];
    const std::vector<ft::TriangulationResult> batch = ft::triangulatePoints(inst.cameras, tracks);
    ASSERT_EQ(3u, batch.size());
    const ft::TriangulationResult all = ft::triangulate(inst.cameras, inst.imagePoints);
    EXPECT_EQ(all.point, batch[0].point);
    EXPECT_EQ(all.residual, batch[0].residual);
    const ft::TriangulationResult pair =
        ft::triangulate({inst.cameras[1], inst.cameras[3]}, std::vector<cv::Vec2d>{inst.imagePoints[1], inst.imagePoints[3]});
    EXPECT_EQ(pair.point, batch[1].point);
    ASSERT_EQ(4u, batch[1].angularErrors.size());
    EXPECT_TRUE(std::isnan(batch[1].angularErrors[0]));
    EXPECT_EQ(ft::LIFT_NOT_OBSERVED, batch[1].viewStatus[0]);
    EXPECT_EQ(pair.angularErrors[1], batch[1].angularErrors[3]);
    EXPECT_EQ(ft::STATUS_DEGENERATE, batch[2].status);
    EXPECT_TRUE(std::isnan(batch[2].point[0]));
}

TEST(Synthetic, InstancesAreDeterministicAndRespectTheFieldOfView) {
    ft::SyntheticSettings s;
    s.numCameras = 5;
    s.imageNoise = 1.0;
    s.calibrationError = 1.0;
    const ft::SyntheticInstance a = ft::makeSyntheticInstance(s, 42), b = ft::makeSyntheticInstance(s, 42);
    EXPECT_EQ(a.point, b.point);
    EXPECT_EQ(a.imagePoints[4], b.imagePoints[4]);
    EXPECT_LE(cv::norm(a.point), 100.0);
    for (int i = 0; i < 5; ++i) {
        const ft::Camera& cam = a.trueCameras[i];
        EXPECT_LE(cv::norm(cam.center()), 100.0);
        const cv::Vec3d Xc = cam.R_cam_from_world * a.point + cam.t_cam_from_world;
        EXPECT_GT(Xc[2], 0.0);  // within the 180-degree field of view
        EXPECT_LE(std::abs(a.imagePoints[i][0] - a.trueImagePoints[i][0]), 1.0);
        EXPECT_NE(a.cameras[i].K()(0, 0), cam.K()(0, 0));  // calibration error applied
    }
}

// The direction without any lift Jacobian (its own path, describeDirection) is the one computed
// beside the intervals (from the copied inlier rays): the same inlier centres, the same sums,
// with views that do not lift and outlier views among them.
TEST(Uncertainty, DirectionAloneEqualsTheDirectionBesideTheIntervals) {
    ft::SyntheticSettings s;
    s.numCameras = 6;
    s.imageNoise = 1.0;
    s.outlier = true;  // camera 0: 100 px of noise, an outlier view
    int compared = 0, withOutlier = 0;
    for (int k = 0; k < 40; ++k) {
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        std::vector<cv::Vec2d> px = inst.imagePoints;
        if (k % 3 == 0) px[5] = cv::Vec2d(1e7, 1e7);  // does not lift
        ft::TriangulationParams alone, full;
        alone.maxAngularError = full.maxAngularError = 0.01;
        alone.uncertainty = 0;
        full.uncertainty = ft::UNCERTAINTY_INTERVAL;
        const ft::TriangulationResult a = ft::triangulate(inst.cameras, px, alone);
        const ft::TriangulationResult b = ft::triangulate(inst.cameras, px, full);
        ASSERT_EQ(0, std::memcmp(a.point.val, b.point.val, sizeof a.point.val));
        EXPECT_EQ(0, std::memcmp(a.direction.val, b.direction.val, sizeof a.direction.val)) << k;
        EXPECT_TRUE(std::isnan(a.distanceInterval[0]));
        if (std::isfinite(a.direction[0])) ++compared;
        if (std::count(a.inliers.begin(), a.inliers.end(), false) > 0 && std::isfinite(a.direction[0])) ++withOutlier;
        // triangulateRays: its lifted rays, every view a ray.
        std::vector<cv::Vec3d> c, w;
        for (size_t v = 0; v < inst.cameras.size(); ++v) {
            cv::Vec3d bearing;
            if (inst.cameras[v].liftPixel(inst.imagePoints[v], bearing) != ft::LIFT_OK) continue;
            c.push_back(inst.cameras[v].center());
            w.push_back(inst.cameras[v].R_world_from_cam() * bearing);
        }
        const ft::TriangulationResult ra = ft::triangulateRays(c, w, alone);
        const ft::TriangulationResult rb = ft::triangulateRays(c, w, full);
        EXPECT_EQ(0, std::memcmp(ra.direction.val, rb.direction.val, sizeof ra.direction.val)) << k;
    }
    EXPECT_GE(compared, 30);
    EXPECT_GE(withOutlier, 10);  // the inlier test of the direction is exercised
}

// check() remembers the last settings it accepted (a loop of calls checks one struct): any other
// value, in any field, is checked again, before and after an accepted one.
TEST(ParamsCheck, AFieldChangedAfterAnAcceptedCheckIsCheckedAgain) {
    ft::TriangulationParams p;
    p.check("test");
    p.check("test");
    ft::TriangulationParams last = p;
    last.exportCertificates = true;  // the struct's last field
    EXPECT_NO_THROW(last.check("test"));
    last.uncertainty = 8;  // out of [0, 7], next to the last field
    EXPECT_THROW(last.check("test"), cv::Exception);
    p.method = 7;
    EXPECT_THROW(p.check("test"), cv::Exception);
    p.method = ft::METHOD_AUTO;
    p.check("test");
    p.sdpMaxIterations = 501;
    EXPECT_THROW(p.check("test"), cv::Exception);
    EXPECT_THROW(p.check("test"), cv::Exception);  // a refused value is never remembered
    p.sdpMaxIterations = 100;
    EXPECT_NO_THROW(p.check("test"));
    p.minDistanceRel = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(p.check("test"), cv::Exception);
}

// The group loop's scratch result is reset member by member (not by assigning a new one): every
// member must come back to the default a new TriangulationResult has.
TEST(ResetResult, EveryMemberBackToItsDefault) {
    ft::TriangulationResult r;
    r.method = ft::METHOD_SDP;
    // Every record scalar set to a non-default value (bytes 0x5a), every view vector filled.
#define FT_DIRTY(Type, name, batchName, BatchType, init, doc) std::memset(static_cast<void*>(&r.name), 0x5a, sizeof(r.name));
    CV_FISHEYETRI_POINT_FIELDS(FT_DIRTY)
#undef FT_DIRTY
#define FT_DIRTY(Type, name, BatchType, missing, doc) r.name.assign(3, Type());
    CV_FISHEYETRI_VIEW_FIELDS(FT_DIRTY)
#undef FT_DIRTY
    r.solver.statusName = "SOLVED";
    r.solver.iterations = 12;
    r.solver.gap = 0.5;
    r.certificate.kind = 1;
    r.certificate.centers.assign(2, cv::Vec3d(1, 2, 3));
    r.certificate.mu.assign(2, 0.25);
    r.certificate.tau = 2.0;
    cv::fisheyetri::detail::resetResult(&r);
    const ft::TriangulationResult d;
    EXPECT_EQ(d.method, r.method);
#define FT_SAME(Type, name, batchName, BatchType, init, doc) \
    EXPECT_EQ(0, std::memcmp(static_cast<const void*>(&d.name), static_cast<const void*>(&r.name), sizeof(d.name))) << #name;
    CV_FISHEYETRI_POINT_FIELDS(FT_SAME)
#undef FT_SAME
#define FT_EMPTY(Type, name, BatchType, missing, doc) EXPECT_TRUE(r.name.empty()) << #name;
    CV_FISHEYETRI_VIEW_FIELDS(FT_EMPTY)
#undef FT_EMPTY
    EXPECT_EQ(d.solver.statusName, r.solver.statusName);
#define FT_SAME(Type, name, batchName, BatchType, init, doc) EXPECT_EQ(d.solver.name, r.solver.name) << #name;
    CV_FISHEYETRI_SOLVER_FIELDS(FT_SAME)
#undef FT_SAME
    EXPECT_EQ(0, r.certificate.kind);
    EXPECT_TRUE(r.certificate.centers.empty() && r.certificate.mu.empty());
    EXPECT_EQ(d.certificate.tau, r.certificate.tau);
}

// setNumThreads(1) is one thread in the batch loop too, whatever OpenCV's own thread count says
// (the loop had resolved cv::getNumThreads(), one per CPU, and ran triangulatePoints and
// triangulateObservations on OpenCV's pool after setNumThreads(1)).
TEST(TriangulatePoints, OneThreadRunsEveryGroupOnTheCallingThread) {
    class ThreadSink : public cv::fisheyetri::detail::GroupSink {
    public:
        void store(int64_t, const cv::fisheyetri::detail::ObservationGroups&, ft::TriangulationResult&) override {
            std::lock_guard<std::mutex> lock(mutex);
            threads.insert(std::this_thread::get_id());
        }
        std::mutex mutex;
        std::set<std::thread::id> threads;
    };
    ft::SyntheticSettings s;
    s.numCameras = 3;
    const ft::SyntheticInstance rig = ft::makeSyntheticInstance(s, 0);
    const int P = 512;
    std::vector<int32_t> cameraIndices;
    std::vector<double> uv;
    std::vector<int64_t> offsets(1, 0);
    for (int p = 0; p < P; ++p) {
        for (int v = 0; v < 3; ++v) {
            cameraIndices.push_back(v);
            uv.push_back(rig.imagePoints[v][0] + 0.01 * p);
            uv.push_back(rig.imagePoints[v][1]);
        }
        offsets.push_back(static_cast<int64_t>(cameraIndices.size()));
    }
    cv::fisheyetri::detail::ObservationGroups groups;
    groups.cameraIndices = cameraIndices.data();
    groups.imagePoints = uv.data();
    groups.offsets = offsets.data();
    groups.count = P;
    const int openCvThreads = cv::getNumThreads();
    cv::setNumThreads(2);  // OpenCV's pool has two threads, on any machine
    ft::setNumThreads(1);
    ft::TriangulationParams params;
    params.method = ft::METHOD_ALGEBRAIC;
    ThreadSink sink;
    cv::fisheyetri::detail::triangulateGroups(cv::fisheyetri::detail::PreparedCameras(rig.cameras), groups, 0, P, params,
                                              cv::fisheyetri::detail::solverOptionsOf(params), "test", &sink);
    cv::setNumThreads(openCvThreads);
    ASSERT_EQ(1u, sink.threads.size());
    EXPECT_EQ(std::this_thread::get_id(), *sink.threads.begin());
}

TEST(TriangulatePoints, OneAndTwoThreadsGiveIdenticalResults) {
    ft::SyntheticSettings s;
    s.numCameras = 5;
    s.imageNoise = 1.0;
    s.calibrationError = 0.5;
    const int P = 400;
    // Tracks over 5 cameras of instance 0's rig: each track's own point, some views dropped.
    const ft::SyntheticInstance rig = ft::makeSyntheticInstance(s, 0);
    cv::Mat tracks(P, 10, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
    for (int p = 0; p < P; ++p) {
        const cv::Vec3d X = rig.point + cv::Vec3d(0.01 * p, -0.02 * (p % 7), 0.03 * (p % 5));
        for (int v = 0; v < 5; ++v) {
            if ((p + v) % 4 == 0) continue;
            cv::Vec2d px;
            const ft::Camera& c = rig.cameras[v];
            if (c.projectCam(c.R_cam_from_world * X + c.t_cam_from_world, px) != ft::LIFT_OK) continue;
            tracks.at<double>(p, 2 * v) = px[0] + 0.3 * std::sin(p + v);
            tracks.at<double>(p, 2 * v + 1) = px[1] + 0.3 * std::cos(p * v);
        }
    }
    ft::setNumThreads(1);
    const auto one = ft::triangulatePoints(rig.cameras, tracks);
    ft::setNumThreads(2);
    EXPECT_EQ(2, ft::getNumThreads());
    const auto two = ft::triangulatePoints(rig.cameras, tracks);
    ft::setNumThreads(1);
    ASSERT_EQ(one.size(), two.size());
    for (int p = 0; p < P; ++p) {
        EXPECT_EQ(one[p].status, two[p].status);
        EXPECT_EQ(0, std::memcmp(one[p].point.val, two[p].point.val, sizeof(one[p].point.val)));
        EXPECT_EQ(one[p].exact, two[p].exact);
        EXPECT_EQ(0, std::memcmp(&one[p].residual, &two[p].residual, sizeof(double)));
    }
}
