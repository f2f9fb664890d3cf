// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// A large batch end to end (prints figures; not a test): P tracks over an 8-camera rig, each
// seen by a random 2..8 of the cameras, through triangulatePoints with METHOD_AUTO on 1 and 2
// threads; tracks/s, certified share, and the peak resident memory.
//
//   bench_batch [--tracks=1000000]
#include <chrono>
#include <cstdio>
#include <random>

#include <sys/resource.h>

#include <opencv2/core/utility.hpp>

#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

int main(int argc, char** argv) {
    cv::CommandLineParser cli(argc, argv, "{tracks | 1000000 | number of tracks}");
    const int P = cli.get<int>("tracks");
    ft::SyntheticSettings s;
    s.numCameras = 8;
    const ft::SyntheticInstance rig = ft::makeSyntheticInstance(s, 1);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    cv::Mat tracks(P, 16, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
    for (int p = 0; p < P; ++p) {
        const cv::Vec3d X = rig.point + 5.0 * cv::Vec3d(U(rng), U(rng), U(rng));
        const int seen = 2 + static_cast<int>(rng() % 7);  // 2..8 views
        int count = 0;
        for (int v = 0; v < 8 && count < seen; ++v) {
            const ft::Camera& c = rig.trueCameras[(v + p) % 8];
            cv::Vec2d px;
            if (c.projectCam(c.R_cam_from_world * X + c.t_cam_from_world, px) != ft::LIFT_OK) continue;
            const int col = (v + p) % 8;
            tracks.at<double>(p, 2 * col) = px[0] + U(rng);
            tracks.at<double>(p, 2 * col + 1) = px[1] + U(rng);
            ++count;
        }
    }
    std::printf("%d tracks over 8 cameras, 2..8 views each, eta_IN = 1 px, METHOD_AUTO\n", P);
    std::printf("%8s %10s %12s %10s %14s\n", "threads", "seconds", "tracks/s", "exact %", "peak RSS MB");
    for (int threads : {1, 2}) {
        ft::setNumThreads(threads);
        const auto t0 = std::chrono::steady_clock::now();
        const std::vector<ft::TriangulationResult> out = ft::triangulatePoints(rig.trueCameras, tracks);
        const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        size_t exact = 0;
        for (const auto& r : out) exact += r.exact;
        rusage ru;
        getrusage(RUSAGE_SELF, &ru);
        std::printf("%8d %10.2f %12.0f %10.2f %14.1f\n", threads, sec, P / sec, 100.0 * exact / P, ru.ru_maxrss / 1024.0);
        std::fflush(stdout);
    }
    std::printf("(sizeof(TriangulationResult) = %zu bytes plus its per-view vectors)\n", sizeof(ft::TriangulationResult));
    return 0;
}
