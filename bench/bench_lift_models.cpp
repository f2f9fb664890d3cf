// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The lift (Camera::liftPixel) per lens model, on pixels spread over a real image: ns per lift and
// the round-trip error |project(lift(u)) - u| in pixels (mean and worst), for the 13 models at one
// calibration each (fisheye lenses from published calibrations; perspective ones with strong
// barrel distortion, r_max inside or near the image), and, with --colmap-cameras, on every camera of
// a COLMAP cameras.txt / cameras.bin. Public API only, so the same file builds against an older
// library for a before / after comparison in one run (<src>, <build>: the older tree and its build;
// its headers must be the library's own):
//
//   g++ -O3 -DNDEBUG -std=c++17 -I<src>/modules/fisheyetri/include -Ibench -I/usr/include/opencv4 \
//       -I/usr/include/eigen3 bench/bench_lift_models.cpp -o bench_lift_models_old \
//       <build>/modules/fisheyetri/libfisheyetri.a -lopencv_core -lnlopt -lm \
//       <build>/modules/fisheyetri/src/sdp/libfisheyetri_sdp.a -lyaml-cpp -ltinyxml2
//
// Usage: bench_lift_models [--pixels N] [--min-seconds S] [--colmap-cameras PATH] [--callgrind MODEL]
// --callgrind MODEL: lifts the N pixels of that model once between callgrind's collection toggles
// (instructions per lift = callgrind's "Collected" / N), prints nothing else:
//   valgrind --tool=callgrind --collect-atstart=no bench_lift_models --callgrind SIMPLE_RADIAL
#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#endif
#endif
#ifndef CALLGRIND_TOGGLE_COLLECT
#define CALLGRIND_TOGGLE_COLLECT
#endif
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

volatile double sink = 0.0;

struct Lens {
    const char* label;
    ft::CameraModel model;
    std::vector<double> params;
    cv::Size size;
};

// One calibration per model, with an image size: the pixels are uniform over the image (those
// that lift).
const std::vector<Lens> kLenses{
    {"PINHOLE", ft::MODEL_PINHOLE, {500, 510, 320, 240}, {640, 480}},
    {"SIMPLE_PINHOLE", ft::MODEL_SIMPLE_PINHOLE, {500, 320, 240}, {640, 480}},
    {"SIMPLE_RADIAL", ft::MODEL_SIMPLE_RADIAL, {161, 401, 329, -0.08}, {802, 658}},  // r_max inside the image
    {"RADIAL", ft::MODEL_RADIAL, {300, 400, 300, -0.25, 0.05}, {800, 600}},
    {"OPENCV", ft::MODEL_OPENCV, {525.3, 526.6, 315.1, 239.7, 0.0145, -0.0583, 0.00254, -0.00924}, {640, 480}},
    {"OPENCV (p = 0)", ft::MODEL_OPENCV, {300, 301, 400, 300, -0.28, 0.07, 0, 0}, {800, 600}},
    {"FULL_OPENCV", ft::MODEL_FULL_OPENCV, {500, 510, 320, 240, 0.2, -0.1, 1e-4, -2e-4, 0.01, 0.3, -0.05, 0.02}, {640, 480}},
    {"OPENCV_FISHEYE", ft::MODEL_OPENCV_FISHEYE, {380, 381, 640, 480, 0.02, -0.003, 0.0005, -0.00003}, {1280, 960}},
    {"UNIFIED", ft::MODEL_UNIFIED, {410, 395, 640, 480, 1.2, -0.04, 0.008, 6e-4, -4e-4}, {1280, 960}},
    {"UCM", ft::MODEL_UCM, {300, 305, 640, 480, 0.6}, {1280, 960}},
    {"EUCM", ft::MODEL_EUCM, {350, 352, 640, 480, 0.6, 1.1}, {1280, 960}},
    {"DOUBLE_SPHERE", ft::MODEL_DOUBLE_SPHERE, {158.286, 158.2, 254.9, 256.9, -0.17213, 0.59312}, {512, 512}},
    {"FOV", ft::MODEL_FOV, {300, 301, 640, 480, 0.9}, {1280, 960}},
    {"EQUIRECTANGULAR", ft::MODEL_EQUIRECTANGULAR, {2000, 1000}, {2000, 1000}},
};

struct Figures {
    int pixels = 0;
    double nsLift = 0.0, meanPx = 0.0, worstPx = 0.0;
};

// Pixels uniform over the camera's image that lift.
std::vector<cv::Vec2d> pixelsIn(const ft::Camera& cam, cv::Size size, int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::vector<cv::Vec2d> px;
    for (int tries = 0; static_cast<int>(px.size()) < count && tries < 50 * count; ++tries) {
        const cv::Vec2d p(-0.5 + size.width * U(rng), -0.5 + size.height * U(rng));
        cv::Vec3d b;
        if (cam.liftPixel(p, b) == ft::LIFT_OK) px.push_back(p);
    }
    return px;
}

Figures measure(const ft::Camera& cam, const std::vector<cv::Vec2d>& px, double minSeconds) {
    Figures f;
    f.pixels = static_cast<int>(px.size());
    if (px.empty()) return f;
    f.nsLift = 1e9 * cpuSecondsPerCall(f.pixels, minSeconds, [&](int i) {
        cv::Vec3d b;
        sink = sink + cam.liftPixel(px[i], b) + b[2];
    });
    int n = 0;
    for (const cv::Vec2d& p : px) {
        cv::Vec3d b;
        cv::Vec2d q;
        if (cam.liftPixel(p, b) != ft::LIFT_OK || cam.projectCam(b, q) != ft::LIFT_OK) {
            f.worstPx = INFINITY;
            continue;
        }
        const double e = cv::norm(q - p);
        f.meanPx += e, f.worstPx = std::max(f.worstPx, e), ++n;
    }
    f.meanPx /= std::max(n, 1);
    return f;
}

}  // namespace

int main(int argc, char** argv) {
    int pixels = 20000;
    double minSeconds = 0.3;
    std::string colmap, callgrind;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--pixels" && i + 1 < argc) pixels = std::atoi(argv[++i]);
        else if (a == "--min-seconds" && i + 1 < argc) minSeconds = std::atof(argv[++i]);
        else if (a == "--colmap-cameras" && i + 1 < argc) colmap = argv[++i];
        else if (a == "--callgrind" && i + 1 < argc) callgrind = argv[++i];
        else {
            std::fprintf(stderr, "usage: bench_lift_models [--pixels N] [--min-seconds S] [--colmap-cameras PATH] [--callgrind LABEL]\n");
            return 2;
        }
    }
    if (!callgrind.empty()) {
        for (const Lens& l : kLenses) {
            if (callgrind != l.label) continue;
            const ft::Camera cam(l.model, l.params, cv::noArray(), cv::noArray(), l.size);
            const std::vector<cv::Vec2d> px = pixelsIn(cam, l.size, pixels, 11);
            for (const cv::Vec2d& p : px) {  // warm
                cv::Vec3d b;
                sink = sink + cam.liftPixel(p, b);
            }
            CALLGRIND_TOGGLE_COLLECT;
            for (const cv::Vec2d& p : px) {
                cv::Vec3d b;
                sink = sink + cam.liftPixel(p, b) + b[2];
            }
            CALLGRIND_TOGGLE_COLLECT;
            std::printf("%s: %zu pixels lifted between the toggles\n", l.label, px.size());
            return 0;
        }
        std::fprintf(stderr, "bench_lift_models: unknown label %s\n", callgrind.c_str());
        return 2;
    }
    std::printf("bench_lift_models: pixels uniform over each image (those that lift), one thread, CPU time\n");
    std::printf("%-16s | %7s | %8s | %12s %12s\n", "model", "pixels", "ns/lift", "mean err px", "worst px");
    for (const Lens& l : kLenses) {
        const ft::Camera cam(l.model, l.params, cv::noArray(), cv::noArray(), l.size);
        const Figures f = measure(cam, pixelsIn(cam, l.size, pixels, 11), minSeconds);
        std::printf("%-16s | %7d | %8.1f | %12.3g %12.3g\n", l.label, f.pixels, f.nsLift, f.meanPx, f.worstPx);
    }
    if (colmap.empty()) return 0;
    // Every camera of the file: pixels per camera so that the total is about `pixels`.
    const std::map<int64, ft::Camera> cams = ft::readColmapCameras(colmap);
    std::map<std::string, std::vector<Figures>> byModel;
    const int per = std::max(50, pixels / static_cast<int>(std::max<size_t>(cams.size(), 1)));
    for (const auto& kv : cams) {
        const ft::Camera& cam = kv.second;
        byModel[ft::modelToString(cam.model())].push_back(
            measure(cam, pixelsIn(cam, cam.imageSize, per, static_cast<unsigned>(kv.first)), minSeconds / cams.size()));
    }
    std::printf("\n%s: %zu cameras, about %d pixels each\n", colmap.c_str(), cams.size(), per);
    std::printf("%-16s | %7s | %8s | %12s %12s\n", "model", "cameras", "ns/lift", "mean err px", "worst px");
    for (const auto& kv : byModel) {
        double ns = 0.0, mean = 0.0, worst = 0.0;
        long total = 0;
        for (const Figures& f : kv.second) {
            ns += f.nsLift * f.pixels, mean += f.meanPx * f.pixels, worst = std::max(worst, f.worstPx), total += f.pixels;
        }
        std::printf("%-16s | %7zu | %8.1f | %12.3g %12.3g\n", kv.first.c_str(), kv.second.size(), ns / std::max(total, 1L),
                    mean / std::max(total, 1L), worst);
    }
    return 0;
}
