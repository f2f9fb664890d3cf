// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Issue 27's figures (they print, they do not pass or fail).
//
//   bench_uncertainty statuses [tracks=2000] [seed=1] [minViews=10 maxViews=40 minParDeg=1 maxParDeg=6]
//     forward-motion tracks (bench/forward_tracks.hpp, both lenses), METHOD_AUTO through
//     triangulateRays: the count of each status.
//   bench_uncertainty consistency [draws=4000] [seed=1]
//     Monte Carlo cells (two-view perspective, four-view fisheye with rays past 90 degrees, a mixed
//     DOUBLE_SPHERE / OPENCV_FISHEYE (KB4) / EUCM rig, equirectangular): pixel noise of pixelSigma
//     added to the exact projections, one triangulate() per draw (METHOD_AUTO); the NEES
//     e^T C^-1 e with the covariance returned by that noisy call: its mean (3 when C is right) and
//     the share below chi2_3(0.95) = 7.815 (95%).
//   bench_uncertainty coverage [draws=4000] [seed=1]
//     low-parallax cells (0.5 to 5 degrees, two views and ten views along a line): the share of
//     draws whose distanceInterval holds the true distance (target >= confidence = 0.95) and the
//     share open-ended (hi = inf), with the NEES figures beside them.
//   bench_uncertainty cost [tracks=2000] [seed=1]
//     CPU per point of triangulate() / triangulateRays() (METHOD_AUTO) and of the uncertainty
//     steps alone on the same points (lift Jacobians, covariance, interval), forward-motion tracks
//     and the consistency cells.
//   bench_uncertainty sweeps [points=2000] [rounds=20] [sse2]
//     bench_auto's and bench_observations' AUTO protocols, uncertainty 4 and 5 alternated in one
//     process: the covariance's added time; "sse2": the lanes' portable kernel instead of the
//     one chosen at run time (AVX where the CPU has it).
#include <chrono>
#include <iostream>
#include <cmath>
#include <ctime>
#include <random>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "forward_tracks.hpp"
#include "bench_clock.hpp"
#include "opencv2/fisheyetri.hpp"
#include "internal.hpp"
#include "uncertainty/lifted_lanes.hpp"

namespace ft = cv::fisheyetri;

namespace {

cv::Mat asMat(const std::vector<Eigen::Vector3d>& v) {
    cv::Mat m(static_cast<int>(v.size()), 3, CV_64F);
    for (int i = 0; i < m.rows; ++i)
        for (int k = 0; k < 3; ++k) m.at<double>(i, k) = v[i][k];
    return m;
}

int statuses(int tracks, uint64_t seed, int argc, char** argv) {
    forward_tracks::Settings s;
    if (argc > 4) s.minViews = std::atoi(argv[4]);
    if (argc > 5) s.maxViews = std::atoi(argv[5]);
    if (argc > 6) s.minParallaxDeg = std::atof(argv[6]);
    if (argc > 7) s.maxParallaxDeg = std::atof(argv[7]);
    std::printf("views %d-%d, parallax %.2g-%.2g deg, noise %.2g-%.2g px at f = %.0f px\n", s.minViews, s.maxViews,
                s.minParallaxDeg, s.maxParallaxDeg, s.minNoisePx, s.maxNoisePx, s.focal);
    ft::TriangulationParams params;
    for (int lens = 0; lens < 2; ++lens) {
        std::map<int, int> count;
        for (int k = 0; k < tracks; ++k) {
            const forward_tracks::Track t = forward_tracks::makeTrack(s, lens, seed, k);
            const ft::TriangulationResult r = ft::triangulateRays(asMat(t.centers), asMat(t.bearings), params);
            ++count[r.status];
        }
        std::printf("%s, %d tracks:", lens == 0 ? "wide-angle" : "fisheye", tracks);
        for (const auto& kv : count) std::printf(" %s %d (%.2f%%)", ft::statusToString(kv.first), kv.second, 100.0 * kv.second / tracks);
        std::printf("\n");
    }
    return 0;
}

cv::Matx33d rotationOf(double rx, double ry, double rz) {
    const Eigen::Vector3d a(rx, ry, rz);
    const Eigen::Matrix3d E = a.norm() > 0 ? Eigen::AngleAxisd(a.norm(), a.normalized()).toRotationMatrix()
                                           : Eigen::Matrix3d::Identity();
    cv::Matx33d R;
    for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) R(r, k) = E(r, k);
    return R;
}

// A camera of `model` at centre c with rotation R (world -> camera).
ft::Camera cameraAt(ft::CameraModel model, const std::vector<double>& params, const cv::Vec3d& c, const cv::Matx33d& R,
                    cv::Size size = cv::Size()) {
    const cv::Vec3d t = -(R * c);
    return ft::Camera(model, params, cv::Mat(R), cv::Mat(t), size);
}

struct Cell {
    std::string name;
    std::vector<ft::Camera> cameras;
    cv::Vec3d point;
    double sigma = 1.0;
};

double parallaxDeg(const Cell& c) {
    double best = 0.0;
    for (size_t i = 0; i < c.cameras.size(); ++i)
        for (size_t j = i + 1; j < c.cameras.size(); ++j) {
            const cv::Vec3d a = c.point - c.cameras[i].center(), b = c.point - c.cameras[j].center();
            best = std::max(best, std::atan2(cv::norm(a.cross(b)), a.dot(b)));
        }
    return best * 180.0 / M_PI;
}

double maxRayAngleDeg(const Cell& c) {
    double best = 0.0;
    for (const ft::Camera& cam : c.cameras) {
        const cv::Vec3d X = cam.R_cam_from_world * c.point + cam.t_cam_from_world;
        best = std::max(best, std::atan2(std::hypot(X[0], X[1]), X[2]));
    }
    return best * 180.0 / M_PI;
}

std::vector<Cell> consistencyCells() {
    std::vector<Cell> cells;
    const std::vector<double> pinhole{500, 500, 320, 240};
    {
        Cell c;
        c.name = "two-view perspective (PINHOLE f=500, b=1, depth 6)";
        c.cameras = {cameraAt(ft::MODEL_PINHOLE, pinhole, {0, 0, 0}, rotationOf(0, 0, 0), {640, 480}),
                     cameraAt(ft::MODEL_PINHOLE, pinhole, {1, 0, 0}, rotationOf(0, -0.05, 0), {640, 480})};
        c.point = {0.4, 0.3, 6.0};
        cells.push_back(c);
    }
    {
        // Four fisheyes on a square, all looking up (+z); the point below their horizon.
        Cell c;
        c.name = "four-view fisheye (OPENCV_FISHEYE f=300, rays past 90 deg)";
        const std::vector<double> kb{300, 300, 640, 640, 0.02, -0.005, 0.001, 0.0};
        const double h = 0.5;
        c.cameras = {cameraAt(ft::MODEL_OPENCV_FISHEYE, kb, {-h, -h, 0}, rotationOf(0.02, 0.01, 0.3), {1280, 1280}),
                     cameraAt(ft::MODEL_OPENCV_FISHEYE, kb, {h, -h, 0}, rotationOf(-0.01, 0.03, 1.2), {1280, 1280}),
                     cameraAt(ft::MODEL_OPENCV_FISHEYE, kb, {h, h, 0}, rotationOf(0.03, -0.02, 2.0), {1280, 1280}),
                     cameraAt(ft::MODEL_OPENCV_FISHEYE, kb, {-h, h, 0}, rotationOf(-0.02, -0.01, -0.7), {1280, 1280})};
        c.point = {3.0, 0.8, -0.45};
        cells.push_back(c);
    }
    {
        Cell c;
        c.name = "mixed rig (DOUBLE_SPHERE, OPENCV_FISHEYE, EUCM)";
        c.cameras = {cameraAt(ft::MODEL_DOUBLE_SPHERE, {350, 350, 640, 480, -0.2, 0.6}, {0, 0, 0}, rotationOf(0, 0, 0),
                              {1280, 960}),
                     cameraAt(ft::MODEL_OPENCV_FISHEYE, {300, 300, 640, 480, 0.02, -0.005, 0.001, 0.0}, {0.8, 0, 0},
                              rotationOf(0.05, -0.3, 0.1), {1280, 960}),
                     cameraAt(ft::MODEL_EUCM, {400, 400, 640, 480, 0.6, 1.1}, {0.3, 0.6, 0.1}, rotationOf(-0.2, 0.1, 0),
                              {1280, 960})};
        c.point = {1.9, 0.9, 3.0};
        cells.push_back(c);
    }
    {
        Cell c;
        c.name = "equirectangular (2000 x 1000, three views)";
        const std::vector<double> eq{2000, 1000};
        c.cameras = {cameraAt(ft::MODEL_EQUIRECTANGULAR, eq, {0, 0, 0}, rotationOf(0, 0, 0), {2000, 1000}),
                     cameraAt(ft::MODEL_EQUIRECTANGULAR, eq, {1, 0, 0.2}, rotationOf(0, 0.4, 0), {2000, 1000}),
                     cameraAt(ft::MODEL_EQUIRECTANGULAR, eq, {0.2, 0.9, 0}, rotationOf(0.1, 0, 0.2), {2000, 1000})};
        c.point = {-1.5, 2.5, -3.0};
        cells.push_back(c);
    }
    return cells;
}

// Two lateral views (baseline 1) or ten along a line (length 1) at the given parallax.
Cell lowParallaxCell(double parallaxDeg, int views) {
    Cell c;
    const std::vector<double> pinhole{500, 500, 320, 240};
    const double par = parallaxDeg * M_PI / 180.0;
    if (views == 2) {
        const double depth = 1.0 / (2.0 * std::tan(0.5 * par));
        c.cameras = {cameraAt(ft::MODEL_PINHOLE, pinhole, {-0.5, 0, 0}, rotationOf(0, 0, 0), {640, 480}),
                     cameraAt(ft::MODEL_PINHOLE, pinhole, {0.5, 0, 0}, rotationOf(0, 0, 0), {640, 480})};
        c.point = {0.2, 0.1, depth};
    } else {
        // Forward motion along z, the point 25 degrees off the axis: parallax ~ sin(25 deg) / depth.
        const double phi = 25.0 * M_PI / 180.0, depth = std::sin(phi) / par;
        for (int k = 0; k < views; ++k)
            c.cameras.push_back(cameraAt(ft::MODEL_PINHOLE, pinhole, {0, 0, k / (views - 1.0)}, rotationOf(0, 0, 0), {640, 480}));
        c.point = cv::Vec3d(std::sin(phi), 0, std::cos(phi)) * depth + cv::Vec3d(0, 0, 0.5);
    }
    char name[96];
    std::snprintf(name, sizeof name, "%s, parallax %.1f deg", views == 2 ? "two views" : "ten views forward", parallaxDeg);
    c.name = name;
    return c;
}

struct Figures {
    int draws = 0, withCov = 0, inside95 = 0, covered = 0, withInterval = 0, open = 0;
    double neesSum = 0.0;
    std::map<int, int> statuses;
    std::vector<double> nees;
};

Figures runCell(const Cell& c, int draws, uint64_t seed) {
    Figures f;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> G(0.0, 1.0);
    ft::TriangulationParams params;
    params.pixelSigma = c.sigma;
    params.uncertainty = ft::UNCERTAINTY_ALL;
    std::vector<cv::Vec2d> exact(c.cameras.size()), noisy(c.cameras.size());
    for (size_t i = 0; i < c.cameras.size(); ++i) {
        const ft::Camera& cam = c.cameras[i];
        if (cam.projectCam(cam.R_cam_from_world * c.point + cam.t_cam_from_world, exact[i]) != ft::LIFT_OK)
            std::fprintf(stderr, "%s: view %zu does not image the point\n", c.name.c_str(), i);
    }
    cv::Vec3d cbar(0, 0, 0);
    for (const ft::Camera& cam : c.cameras) cbar += cam.center();
    cbar *= 1.0 / c.cameras.size();
    const double trueDistance = cv::norm(c.point - cbar);
    for (int k = 0; k < draws; ++k) {
        for (size_t i = 0; i < exact.size(); ++i) noisy[i] = exact[i] + c.sigma * cv::Vec2d(G(rng), G(rng));
        const ft::TriangulationResult r = ft::triangulate(c.cameras, noisy, params);
        ++f.draws;
        ++f.statuses[r.status];
        if (std::isfinite(r.distanceInterval[0])) {
            ++f.withInterval;
            f.covered += r.distanceInterval[0] <= trueDistance && trueDistance <= r.distanceInterval[1];
            f.open += std::isinf(r.distanceInterval[1]);
        }
        if (!std::isfinite(r.covariance(0, 0))) continue;
        const cv::Vec3d e = r.point - c.point;
        const cv::Matx33d Ci = r.covariance.inv(cv::DECOMP_CHOLESKY);
        const double nees = e.dot(Ci * e);
        if (!std::isfinite(nees)) continue;
        ++f.withCov;
        f.neesSum += nees;
        f.inside95 += nees <= 7.814727903251178;
        f.nees.push_back(nees);
    }
    return f;
}

void printStatuses(const Figures& f) {
    std::printf("    statuses:");
    for (const auto& kv : f.statuses) std::printf(" %s %d", ft::statusToString(kv.first), kv.second);
    std::printf("\n");
}

int consistency(int draws, uint64_t seed) {
    std::printf("Monte Carlo consistency, %d draws per cell, METHOD_AUTO, pixelSigma = noise = 1 px\n", draws);
    for (const Cell& c : consistencyCells()) {
        const Figures f = runCell(c, draws, seed);
        std::printf("%s: parallax %.1f deg, largest ray angle %.1f deg\n", c.name.c_str(), parallaxDeg(c), maxRayAngleDeg(c));
        std::printf("    NEES mean %.3f (target [2.7, 3.3]), inside the 95%% ellipsoid %.2f%% (target 93-97%%), %d of %d draws with a covariance\n",
                    f.withCov ? f.neesSum / f.withCov : NAN, f.withCov ? 100.0 * f.inside95 / f.withCov : NAN, f.withCov, f.draws);
        std::printf("    distance interval: holds the true distance in %.2f%%, open-ended %.2f%%\n",
                    f.withInterval ? 100.0 * f.covered / f.withInterval : NAN, f.withInterval ? 100.0 * f.open / f.withInterval : NAN);
        printStatuses(f);
    }
    return 0;
}

int coverage(int draws, uint64_t seed) {
    std::printf("Monte Carlo coverage, %d draws per cell, METHOD_AUTO, PINHOLE f = 500, 1 px noise, confidence 0.95\n", draws);
    for (int views : {2, 10})
        for (double par : {0.5, 1.0, 2.0, 5.0}) {
            const Cell c = lowParallaxCell(par, views);
            const Figures f = runCell(c, draws, seed);
            cv::Vec3d cbar(0, 0, 0);
            for (const ft::Camera& cam : c.cameras) cbar += cam.center();
            cbar *= 1.0 / c.cameras.size();
            std::printf("%s (distance %.1f): interval holds the truth in %.2f%% (target >= 95%%), open-ended %.2f%%, "
                        "%d draws with an interval; NEES mean %.3f, inside 95%%: %.2f%% (%d with a covariance)\n",
                        c.name.c_str(), cv::norm(c.point - cbar), f.withInterval ? 100.0 * f.covered / f.withInterval : NAN,
                        f.withInterval ? 100.0 * f.open / f.withInterval : NAN, f.withInterval,
                        f.withCov ? f.neesSum / f.withCov : NAN, f.withCov ? 100.0 * f.inside95 / f.withCov : NAN, f.withCov);
            printStatuses(f);
        }
    return 0;
}

// The covariance against the estimator's numeric Jacobian: each ray's bearing moved by +-h along
// its tangent basis, the point re-solved, C_num = sum J_i (sigma^2 I) J_i^T.
int jacobianCheck() {
    for (const Cell& c : consistencyCells()) {
        std::vector<Eigen::Vector3d> centers, bearings;
        for (const ft::Camera& cam : c.cameras) {
            const cv::Vec3d cc = cam.center(), d = c.point - cc;
            centers.emplace_back(cc[0], cc[1], cc[2]);
            bearings.push_back(Eigen::Vector3d(d[0], d[1], d[2]).normalized());
        }
        // Perturb the truth a little so that the residual is not zero.
        std::mt19937_64 rng(3);
        std::normal_distribution<double> G(0.0, 1e-3);
        for (auto& b : bearings) b = (b + Eigen::Vector3d(G(rng), G(rng), G(rng))).normalized();
        ft::TriangulationParams params;
        params.angularSigma = 1e-3;
        const ft::TriangulationResult r = ft::triangulateRays(asMat(centers), asMat(bearings), params);
        Eigen::Matrix3d Cnum = Eigen::Matrix3d::Zero();
        const double h = 1e-7;
        for (size_t i = 0; i < bearings.size(); ++i) {
            const auto T = cv::fisheyetri::detail::tangentBasis(bearings[i]);
            for (int k = 0; k < 2; ++k) {
                auto bp = bearings, bm = bearings;
                bp[i] = (bearings[i] + h * T.col(k)).normalized();
                bm[i] = (bearings[i] - h * T.col(k)).normalized();
                const cv::Vec3d xp = ft::triangulateRays(asMat(centers), asMat(bp), params).point;
                const cv::Vec3d xm = ft::triangulateRays(asMat(centers), asMat(bm), params).point;
                const Eigen::Vector3d J = Eigen::Vector3d(xp[0] - xm[0], xp[1] - xm[1], xp[2] - xm[2]) / (2 * h);
                Cnum += 1e-6 * J * J.transpose();
            }
        }
        Eigen::Matrix3d C;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) C(a, b) = r.covariance(a, b);
        std::cout << C << "\n--\n" << Cnum << "\n";
        std::printf("%s: status %s, |C - C_num| / |C_num| = %.2e (trace C %.4g, C_num %.4g)\n", c.name.c_str(),
                    ft::statusToString(r.status), (C - Cnum).norm() / Cnum.norm(), C.trace(), Cnum.trace());
    }
    return 0;
}

namespace detail = cv::fisheyetri::detail;

struct Cost {
    double total = 0, covariance = 0, interval = 0, worstShare = 0, worstTotal = 0;
    int points = 0;
    long profiles = 0, evaluations = 0;
};

void printCost(const char* what, const Cost& c) {
    const double base = (c.total - c.covariance - c.interval) / c.points;
    std::printf("%s: %d points, triangulate %.1f us/point (of which the uncertainty fields %.1f us), covariance %.2f us "
                "= %.1f%% of the rest, interval %.2f us = %.1f%% of the rest; worst point %.1f us\n",
                what, c.points, 1e6 * c.total / c.points, 1e6 * (c.covariance + c.interval) / c.points, 1e6 * c.covariance / c.points,
                100.0 * c.covariance / c.points / base, 1e6 * c.interval / c.points, 100.0 * c.interval / c.points / base,
                1e6 * c.worstTotal);
    std::printf("    interval: %.1f profile minimizations, %.1f evaluations of S per point\n", double(c.profiles) / c.points,
                double(c.evaluations) / c.points);
}

// The uncertainty's parts on one result, timed: covariance (noise + sandwich) and interval.
void timeParts(const detail::Rays& rays, const std::vector<ft::Camera>* cameras, const ft::TriangulationParams& params,
               const ft::TriangulationResult& r, Cost* cost) {
    std::vector<detail::BearingNoise> noise(rays.size());
    const Eigen::Vector3d x(r.point[0], r.point[1], r.point[2]);
    double t0 = cpuSeconds();
    for (int j = 0; j < rays.size(); ++j) {
        if (cameras) {
            const ft::Camera& cam = (*cameras)[j];
            const Eigen::Vector3d w = rays.bearings[j];
            Eigen::Vector3d b;
            for (int k = 0; k < 3; ++k)
                b[k] = cam.R_cam_from_world(k, 0) * w.x() + cam.R_cam_from_world(k, 1) * w.y() + cam.R_cam_from_world(k, 2) * w.z();
            detail::liftedBearingNoise(cam, b, nullptr, params.pixelSigma, &noise[j]);
        } else noise[j] = detail::isotropicBearingNoise(rays.bearings[j], params.angularSigma);
    }
    Eigen::Matrix3d C;
    if (r.status == ft::STATUS_OK || r.status == ft::STATUS_NOT_CERTIFIED || r.status == ft::STATUS_LOW_PARALLAX)
        detail::pointCovariance(rays, noise, x, &C);
    double t1 = cpuSeconds();
    if (x.allFinite())
    {
        const detail::DistanceInterval di = detail::distanceInterval(rays, noise, x, r.status == ft::STATUS_AT_INFINITY, params.confidence);
        cost->profiles += di.profiles;
        cost->evaluations += di.evaluations;
    }
    double t2 = cpuSeconds();
    cost->covariance += t1 - t0;
    cost->interval += t2 - t1;
}

// The same calls with uncertainty NONE / COVARIANCE / ALL, interleaved point by point (the
// machine's noise hits the three alike): the added share of each over NONE.
struct Modes {
    double t[4] = {0, 0, 0, 0};
    int points = 0;
};

template <class Call>
void timeModes(Call call, Modes* m) {
    const int modes[4] = {ft::UNCERTAINTY_NONE, ft::UNCERTAINTY_COVARIANCE, ft::UNCERTAINTY_ALL,
                          ft::UNCERTAINTY_COVARIANCE | ft::UNCERTAINTY_FAR_INTERVAL};
    double t[4];
    for (int rep = 0; rep < 3; ++rep)
        for (int k = 0; k < 4; ++k) {
            ft::TriangulationParams p;
            p.uncertainty = modes[k];
            const double t0 = cpuSeconds();
            call(p);
            const double dt = cpuSeconds() - t0;
            t[k] = rep == 0 ? dt : std::min(t[k], dt);  // the best of three: the call, not the machine
        }
    for (int k = 0; k < 4; ++k) m->t[k] += t[k];
    ++m->points;
}

void printModes(const char* what, const Modes& m) {
    std::printf("%s: %d points, METHOD_AUTO without uncertainty %.2f us/point; covariance adds %.2f us (%.1f%%), "
                "covariance + interval add %.2f us (%.1f%%), the default (covariance + far interval) %.2f us (%.1f%%)\n",
                what, m.points, 1e6 * m.t[0] / m.points, 1e6 * (m.t[1] - m.t[0]) / m.points, 100.0 * (m.t[1] - m.t[0]) / m.t[0],
                1e6 * (m.t[2] - m.t[0]) / m.points, 100.0 * (m.t[2] - m.t[0]) / m.t[0], 1e6 * (m.t[3] - m.t[0]) / m.points,
                100.0 * (m.t[3] - m.t[0]) / m.t[0]);
}

int cost(int tracks, uint64_t seed) {
    {
        std::printf("Added cost, best of 3 interleaved calls per point, one thread\n");
        forward_tracks::Settings s;
        for (int lens = 0; lens < 2; ++lens) {
            Modes m;
            for (int k = 0; k < tracks; ++k) {
                const forward_tracks::Track t = forward_tracks::makeTrack(s, lens, seed, k);
                const cv::Mat cm = asMat(t.centers), wm = asMat(t.bearings);
                timeModes([&](const ft::TriangulationParams& p) { ft::triangulateRays(cm, wm, p); }, &m);
            }
            printModes(lens == 0 ? "forward tracks, wide-angle, triangulateRays, 10-40 views" : "forward tracks, fisheye, triangulateRays, 10-40 views", m);
        }
        {
            // bench_auto's protocol (n = 4 UNIFIED views, eta_IN 1 px, eta_CE 0.5%, seed 99).
            ft::SyntheticSettings ss;
            ss.numCameras = 4;
            ss.imageNoise = 1.0;
            ss.calibrationError = 0.5;
            ss.seed = 99;
            Modes m;
            for (int k = 0; k < tracks; ++k) {
                const ft::SyntheticInstance inst = ft::makeSyntheticInstance(ss, k);
                timeModes([&](const ft::TriangulationParams& p) { ft::triangulate(inst.cameras, inst.imagePoints, p); }, &m);
            }
            printModes("triangulate, bench_auto's protocol, n = 4 (UNIFIED)", m);
        }
        std::mt19937_64 rng(seed);
        std::normal_distribution<double> G(0.0, 1.0);
        for (const Cell& cell : consistencyCells()) {
            Modes m;
            std::vector<cv::Vec2d> exact(cell.cameras.size()), noisy(cell.cameras.size());
            for (size_t i = 0; i < cell.cameras.size(); ++i)
                cell.cameras[i].projectCam(cell.cameras[i].R_cam_from_world * cell.point + cell.cameras[i].t_cam_from_world, exact[i]);
            for (int k = 0; k < tracks; ++k) {
                for (size_t i = 0; i < exact.size(); ++i) noisy[i] = exact[i] + cv::Vec2d(G(rng), G(rng));
                timeModes([&](const ft::TriangulationParams& p) { ft::triangulate(cell.cameras, noisy, p); }, &m);
            }
            printModes(("triangulate, " + cell.name).c_str(), m);
        }
        std::printf("\\n");
    }
    ft::TriangulationParams params, all;
    all.uncertainty = ft::UNCERTAINTY_ALL;
    std::printf("CPU per point, one thread, METHOD_AUTO, UNCERTAINTY_ALL (the rest = the call without the uncertainty fields)\n");
    forward_tracks::Settings s;
    for (int lens = 0; lens < 2; ++lens) {
        Cost c;
        for (int k = 0; k < tracks; ++k) {
            const forward_tracks::Track t = forward_tracks::makeTrack(s, lens, seed, k);
            const cv::Mat cm = asMat(t.centers), wm = asMat(t.bearings);
            const double t0 = cpuSeconds();
            const ft::TriangulationResult r = ft::triangulateRays(cm, wm, all);
            const double dt = cpuSeconds() - t0;
            c.total += dt;
            c.worstTotal = std::max(c.worstTotal, dt);
            ++c.points;
            detail::Rays rays = forward_tracks::raysOf(t);
            timeParts(rays, nullptr, params, r, &c);
        }
        printCost(lens == 0 ? "forward tracks, wide-angle, triangulateRays (10-40 views)" : "forward tracks, fisheye, triangulateRays (10-40 views)", c);
    }
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> G(0.0, 1.0);
    for (const Cell& cell : consistencyCells()) {
        Cost c;
        std::vector<cv::Vec2d> exact(cell.cameras.size()), noisy(cell.cameras.size());
        for (size_t i = 0; i < cell.cameras.size(); ++i)
            cell.cameras[i].projectCam(cell.cameras[i].R_cam_from_world * cell.point + cell.cameras[i].t_cam_from_world, exact[i]);
        for (int k = 0; k < tracks; ++k) {
            for (size_t i = 0; i < exact.size(); ++i) noisy[i] = exact[i] + cv::Vec2d(G(rng), G(rng));
            const double t0 = cpuSeconds();
            const ft::TriangulationResult r = ft::triangulate(cell.cameras, noisy, all);
            const double dt = cpuSeconds() - t0;
            c.total += dt;
            c.worstTotal = std::max(c.worstTotal, dt);
            ++c.points;
            detail::Rays rays;
            for (size_t i = 0; i < exact.size(); ++i) {
                cv::Vec3d b;
                cell.cameras[i].liftPixel(noisy[i], b);
                const cv::Vec3d w = cell.cameras[i].R_world_from_cam() * b, cc = cell.cameras[i].center();
                rays.centers.emplace_back(cc[0], cc[1], cc[2]);
                rays.bearings.emplace_back(w[0], w[1], w[2]);
            }
            timeParts(rays, &cell.cameras, params, r, &c);
        }
        printCost(("triangulate, " + cell.name).c_str(), c);
    }
    return 0;
}

// bench_auto's AUTO column without its per-process noise: the protocol's points (n = 4 UNIFIED,
// seed 99), whole sweeps of triangulate() over them (no timer read per call), the sweeps of mode 4
// (UNCERTAINTY_FAR_INTERVAL, the default) and mode 5 (COVARIANCE | FAR_INTERVAL) alternated in
// one process, the best sweep of each: the load of a shared machine hits both alike. Then the
// same for bench_observations' OBS AUTO column (one triangulateObservations call per sweep).
int sweeps(int points, int rounds, const char* kernel) {
    // The covariance lanes' kernel: the one chosen at run time, or "sse2" (the portable one, as on
    // a CPU without AVX).
    if (kernel && std::strcmp(kernel, "sse2") == 0 && !ft::detail::setLanesKernel(ft::detail::kLanesSse2)) return 1;
    std::printf("lanes kernel: %s\n", ft::detail::lanesKernel() == ft::detail::kLanesAvx ? "AVX" : "SSE2");
    ft::SyntheticSettings ss;
    ss.numCameras = 4;
    ss.imageNoise = 1.0;
    ss.calibrationError = 0.5;
    ss.seed = 99;
    std::vector<ft::SyntheticInstance> inst;
    for (int k = 0; k < points; ++k) inst.push_back(ft::makeSyntheticInstance(ss, k));
    const int modes[2] = {ft::UNCERTAINTY_FAR_INTERVAL, ft::UNCERTAINTY_COVARIANCE | ft::UNCERTAINTY_FAR_INTERVAL};
    double best[2] = {1e300, 1e300}, sink = 0.0;
    for (int r = 0; r < rounds; ++r)
        for (int m = 0; m < 2; ++m) {
            ft::TriangulationParams p;
            p.method = ft::METHOD_AUTO;
            p.uncertainty = modes[m];
            const double t0 = cpuSeconds();
            for (int i = 0; i < points; ++i) sink += ft::triangulate(inst[i].cameras, inst[i].imagePoints, p).residual;
            best[m] = std::min(best[m], (cpuSeconds() - t0) / points);
        }
    std::printf("triangulate, bench_auto's protocol (n = 4 UNIFIED), %d points, best of %d alternated sweeps: "
                "uncertainty 4 %.3f us/point, 5 %.3f us/point: the covariance adds %.3f us (%.1f%%)%s\n",
                points, rounds, 1e6 * best[0], 1e6 * best[1], 1e6 * (best[1] - best[0]), 100.0 * (best[1] - best[0]) / best[0],
                sink == 12345.678 ? " " : "");
    // bench_observations' OBS AUTO column: the same protocol's points as one observation table
    // (n rows per point, a camera per row), one triangulateObservations call per sweep.
    std::vector<ft::Camera> cameras;
    std::vector<int64_t> pid;
    std::vector<int32_t> cid;
    std::vector<double> uv;
    for (int k = 0; k < points; ++k)
        for (int v = 0; v < ss.numCameras; ++v) {
            pid.push_back(k);
            cid.push_back(static_cast<int32_t>(cameras.size()));
            cameras.push_back(inst[k].cameras[v]);
            uv.push_back(inst[k].imagePoints[v][0]);
            uv.push_back(inst[k].imagePoints[v][1]);
        }
    ft::setNumThreads(1);
    ft::ObservationBatch batch;
    double bestObs[2] = {1e300, 1e300};
    for (int r = 0; r < rounds; ++r)
        for (int m = 0; m < 2; ++m) {
            ft::TriangulationParams p;
            p.method = ft::METHOD_AUTO;
            p.uncertainty = modes[m];
            const double t0 = cpuSeconds();
            ft::triangulateObservations(cameras, pid.size(), pid.data(), cid.data(), uv.data(), p, &batch);
            bestObs[m] = std::min(bestObs[m], (cpuSeconds() - t0) / points);
            sink += static_cast<double>(batch.numPoints());
        }
    std::printf("triangulateObservations, bench_observations' protocol (n = 4 UNIFIED, one thread), %d points, best of %d "
                "alternated calls: uncertainty 4 %.3f us/point, 5 %.3f us/point: the covariance adds %.3f us (%.1f%%)%s\n",
                points, rounds, 1e6 * bestObs[0], 1e6 * bestObs[1], 1e6 * (bestObs[1] - bestObs[0]),
                100.0 * (bestObs[1] - bestObs[0]) / bestObs[0], sink == 12345.678 ? " " : "");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string mode = argc > 1 ? argv[1] : "statuses";
    if (mode == "statuses") return statuses(argc > 2 ? std::atoi(argv[2]) : 2000, argc > 3 ? std::atoll(argv[3]) : 1, argc, argv);
    if (mode == "jacobian") return jacobianCheck();
    if (mode == "cost") return cost(argc > 2 ? std::atoi(argv[2]) : 2000, argc > 3 ? std::atoll(argv[3]) : 1);
    if (mode == "sweeps")
        return sweeps(argc > 2 ? std::atoi(argv[2]) : 2000, argc > 3 ? std::atoi(argv[3]) : 20, argc > 4 ? argv[4] : nullptr);
    if (mode == "consistency") return consistency(argc > 2 ? std::atoi(argv[2]) : 4000, argc > 3 ? std::atoll(argv[3]) : 1);
    if (mode == "coverage") return coverage(argc > 2 ? std::atoi(argv[2]) : 4000, argc > 3 ? std::atoll(argv[3]) : 1);
    std::fprintf(stderr, "usage: bench_uncertainty statuses|consistency|coverage|cost [count] [seed] | sweeps [points] [rounds] [sse2]\n");
    return 2;
}
