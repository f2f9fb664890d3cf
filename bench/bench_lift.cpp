// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Lens models: ns per lifted pixel (Camera::liftPixel) and per projected point for every model,
// and the METHOD_AUTO time per point at n = 4 views with OPENCV_FISHEYE cameras beside UNIFIED
// ones (same poses, same points, same pixel noise), in one run. Prints a table and a JSON line.
// Usage: bench_lift [pixels=20000] [points=2000] [min_seconds=0.3]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

volatile double sink = 0.0;

struct Lens {
    ft::CameraModel model;
    std::vector<double> params;
};

const std::vector<Lens> kLenses{
    {ft::MODEL_UNIFIED, {410, 395, 640, 480, 1.2, -0.04, 0.008, 6e-4, -4e-4}},
    {ft::MODEL_UNIFIED, {410, 395, 640, 480, 1.2, 0, 0, 0, 0}},
    {ft::MODEL_UCM, {300, 305, 640, 480, 0.6}},
    {ft::MODEL_EUCM, {350, 352, 640, 480, 0.6, 1.1}},
    {ft::MODEL_DOUBLE_SPHERE, {158.286, 158.2, 254.9, 256.9, -0.17213, 0.59312}},
    {ft::MODEL_OPENCV_FISHEYE, {380, 381, 640, 480, 0.02, -0.003, 0.0005, -0.00003}},
    {ft::MODEL_FOV, {300, 301, 640, 480, 0.9}},
    {ft::MODEL_PINHOLE, {500, 510, 320, 240}},
    {ft::MODEL_SIMPLE_PINHOLE, {500, 320, 240}},
    {ft::MODEL_SIMPLE_RADIAL, {500, 320, 240, -0.05}},
    {ft::MODEL_RADIAL, {500, 320, 240, -0.1, 0.01}},
    {ft::MODEL_OPENCV, {500, 510, 320, 240, -0.28, 0.07, 1e-4, -2e-4}},
    {ft::MODEL_FULL_OPENCV, {500, 510, 320, 240, 0.2, -0.1, 1e-4, -2e-4, 0.01, 0.3, -0.05, 0.02}},
    {ft::MODEL_EQUIRECTANGULAR, {2000, 1000}},
};

std::string labelOf(const Lens& l) {
    std::string s = ft::modelToString(l.model);
    if (l.model == ft::MODEL_UNIFIED) s += l.params[5] != 0.0 ? " (radtan)" : " (none)";
    return s;
}

// Pixels of rays spread up to 90% of the lens's largest ray angle (80 degrees for a perspective
// lens without a fold).
std::vector<cv::Vec2d> pixelsFor(const ft::Camera& cam, int count) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const double limit = cam.maxRayAngle();
    const double thetaMax = std::abs(limit - 0.5 * CV_PI) < 1e-12 ? 80.0 * CV_PI / 180.0 : 0.9 * limit;
    std::vector<cv::Vec2d> px;
    while (static_cast<int>(px.size()) < count) {
        const double theta = thetaMax * std::sqrt(U(rng)), phi = 2.0 * CV_PI * U(rng);
        cv::Vec2d p;
        if (cam.projectCam(cv::Vec3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)), p) == ft::LIFT_OK)
            px.push_back(p);
    }
    return px;
}

}  // namespace

int main(int argc, char** argv) {
    const int pixels = argc > 1 ? std::atoi(argv[1]) : 20000;
    const int points = argc > 2 ? std::atoi(argv[2]) : 2000;
    const double minSeconds = argc > 3 ? std::atof(argv[3]) : 0.3;

    std::printf("bench_lift: %d pixels per model, one thread, CPU time\n", pixels);
    std::printf("%-26s | %10s %10s | %9s\n", "model", "lift ns", "project ns", "max angle");
    std::string json = "{\"bench\":\"bench_lift\",\"pixels\":" + std::to_string(pixels) + ",\"models\":[";
    for (size_t k = 0; k < kLenses.size(); ++k) {
        const ft::Camera cam(kLenses[k].model, kLenses[k].params);
        const std::vector<cv::Vec2d> px = pixelsFor(cam, pixels);
        std::vector<cv::Vec3d> rays(px.size());
        for (size_t i = 0; i < px.size(); ++i) cam.liftPixel(px[i], rays[i]);
        const double lift = cpuSecondsPerCall(pixels, minSeconds, [&](int i) {
            cv::Vec3d b;
            sink = sink + cam.liftPixel(px[i], b) + b[2];
        });
        const double project = cpuSecondsPerCall(pixels, minSeconds, [&](int i) {
            cv::Vec2d p;
            sink = sink + cam.projectCam(rays[i], p) + p[0];
        });
        const double deg = cam.maxRayAngle() * 180.0 / CV_PI;
        std::printf("%-26s | %10.1f %10.1f | %9.2f\n", labelOf(kLenses[k]).c_str(), lift * 1e9, project * 1e9, deg);
        json += cv::format("%s{\"model\":\"%s\",\"ns_lift\":%.2f,\"ns_project\":%.2f,\"max_ray_angle_deg\":%.3f}", k ? "," : "",
                           labelOf(kLenses[k]).c_str(), lift * 1e9, project * 1e9, deg);
    }
    json += "]";

    // METHOD_AUTO at n = 4: the protocol's true rigs and points (seed 99), pixels re-projected
    // through UNIFIED (the protocol's own cameras) and through OPENCV_FISHEYE cameras with the
    // same poses and focal lengths, each with the same 1 px Gaussian noise.
    ft::SyntheticSettings s;
    s.numCameras = 4;
    s.seed = 99;
    const std::vector<double> kb{0.02, -0.003, 0.0005, -0.00003};
    std::vector<std::vector<ft::Camera>> unifiedRigs, kbRigs;
    std::vector<std::vector<cv::Point2d>> unifiedPx, kbPx;
    cv::RNG noise(7);
    for (int k = 0; k < points; ++k) {
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        std::vector<ft::Camera> uni, fish;
        std::vector<cv::Point2d> pu, pk;
        bool ok = true;
        for (const ft::Camera& c : inst.trueCameras) {
            const ft::Camera f(ft::MODEL_OPENCV_FISHEYE,
                               std::vector<double>{c.K()(0, 0), c.K()(1, 1), c.K()(0, 2), c.K()(1, 2), kb[0], kb[1], kb[2], kb[3]},
                               c.R_cam_from_world, c.t_cam_from_world);
            const cv::Vec3d Xc = c.R_cam_from_world * inst.point + c.t_cam_from_world;
            cv::Vec2d a, b;
            ok = ok && c.projectCam(Xc, a) == ft::LIFT_OK && f.projectCam(Xc, b) == ft::LIFT_OK;
            const cv::Vec2d e(noise.gaussian(1.0), noise.gaussian(1.0));
            uni.push_back(c), fish.push_back(f);
            pu.emplace_back(a[0] + e[0], a[1] + e[1]);
            pk.emplace_back(b[0] + e[0], b[1] + e[1]);
        }
        if (!ok) continue;
        unifiedRigs.push_back(uni), kbRigs.push_back(fish), unifiedPx.push_back(pu), kbPx.push_back(pk);
    }
    const int m = static_cast<int>(unifiedRigs.size());
    ft::TriangulationParams pa;
    pa.method = ft::METHOD_AUTO;
    double tu = 1e30, tk = 1e30;
    for (int rep = 0; rep < 3; ++rep) {  // interleaved, best of 3: the machine is shared
        tu = std::min(tu, cpuSecondsPerCall(m, minSeconds, [&](int i) { sink = sink + ft::triangulate(unifiedRigs[i], unifiedPx[i], pa).residual; }));
        tk = std::min(tk, cpuSecondsPerCall(m, minSeconds, [&](int i) { sink = sink + ft::triangulate(kbRigs[i], kbPx[i], pa).residual; }));
    }
    int exactU = 0, exactK = 0;
    for (int i = 0; i < m; ++i) {
        exactU += ft::triangulate(unifiedRigs[i], unifiedPx[i], pa).exact;
        exactK += ft::triangulate(kbRigs[i], kbPx[i], pa).exact;
    }
    std::printf("\nMETHOD_AUTO, n = 4, %d points (eta_IN 1 px, true calibration), us/point:\n", m);
    std::printf("%-16s | %9s | %9s\n", "cameras", "us/point", "certified");
    std::printf("%-16s | %9.3f | %8.2f%%\n", "UNIFIED", tu * 1e6, 100.0 * exactU / m);
    std::printf("%-16s | %9.3f | %8.2f%%\n", "OPENCV_FISHEYE", tk * 1e6, 100.0 * exactK / m);
    std::printf("ratio OPENCV_FISHEYE / UNIFIED: %.3f (goal <= 1.3)\n", tk / tu);
    json += cv::format(",\"auto_n4\":{\"points\":%d,\"us_unified\":%.4f,\"us_opencv_fisheye\":%.4f,\"ratio\":%.4f,"
                       "\"certified_unified\":%.5f,\"certified_opencv_fisheye\":%.5f}}",
                       m, tu * 1e6, tk * 1e6, tk / tu, static_cast<double>(exactU) / m, static_cast<double>(exactK) / m);
    std::printf("%s\n", json.c_str());
    return sink == 12345.678 ? 1 : 0;
}
