// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Instructions per point of the three group-loop entry points, for callgrind (a noise-free figure
// on a shared machine): one warm pass, then one pass between the collection toggles. Public API
// only, so the same file builds against an older library for a before / after comparison
// (g++ -O3 -I<its include> ... <its libfisheyetri.a>). Prints nothing; read callgrind's total:
//
//   valgrind --tool=callgrind --instr-atstart=no --collect-atstart=no bench/bench_instructions MODE [P=200]
//
// MODE: tri_alg, tri_auto (triangulate on the protocol's points, 4 views, bench_auto's seed),
// pts_alg, pts_auto (triangulatePoints on bench_auto's batch tracks: instance 0's rig, the views
// that image the point), obs_alg, obs_auto (triangulateObservations, bench_observations' rows).
// Instructions per point = callgrind's "Collected" / P.
#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#endif
#endif
#ifndef CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_STOP_INSTRUMENTATION
#define CALLGRIND_TOGGLE_COLLECT
#endif
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>
#include "opencv2/fisheyetri.hpp"
namespace ft = cv::fisheyetri;
volatile double sinkv = 0;
int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: bench_instructions tri_alg|tri_auto|pts_alg|pts_auto|obs_alg|obs_auto [P=200]\n");
        return 2;
    }
    const std::string mode = argv[1];
    const int P = argc > 2 ? std::atoi(argv[2]) : 200;
    ft::SyntheticSettings s;
    s.numCameras = 4; s.imageNoise = 1.0; s.calibrationError = 0.5; s.seed = 99;
    std::vector<ft::SyntheticInstance> inst;
    for (int k = 0; k < P; ++k) inst.push_back(ft::makeSyntheticInstance(s, k));
    ft::TriangulationParams p;
    p.method = mode.find("alg") != std::string::npos ? ft::METHOD_ALGEBRAIC : ft::METHOD_AUTO;
    ft::setNumThreads(1);
    // dense tracks on instance 0's rig, as bench_auto's batch set
    cv::RNG noise(7);
    cv::Mat tracks(P, 8, CV_64F, cv::Scalar(std::nan("")));
    for (int t = 0, k = 0; t < P; ++k) {
        const cv::Vec3d X = k < P ? inst[k].point : ft::makeSyntheticInstance(s, k).point;
        std::vector<int> seen; std::vector<cv::Vec2d> px;
        for (int v = 0; v < 4; ++v) {
            const ft::Camera& c = inst[0].trueCameras[v]; cv::Vec2d q;
            if (c.projectCam(c.R_cam_from_world * X + c.t_cam_from_world, q) != ft::LIFT_OK) continue;
            seen.push_back(v); px.push_back(q + cv::Vec2d(noise.uniform(-1.0, 1.0), noise.uniform(-1.0, 1.0)));
        }
        if (seen.size() < 2) continue;
        for (size_t j = 0; j < seen.size(); ++j) tracks.at<double>(t, 2 * seen[j]) = px[j][0], tracks.at<double>(t, 2 * seen[j] + 1) = px[j][1];
        ++t;
    }
    std::vector<ft::Camera> cams; std::vector<int64_t> pid; std::vector<int32_t> cid; std::vector<double> uv;
    for (int k = 0; k < P; ++k) for (int v = 0; v < 4; ++v) {
        pid.push_back(k); cid.push_back((int32_t)cams.size()); cams.push_back(inst[k].cameras[v]);
        uv.push_back(inst[k].imagePoints[v][0]); uv.push_back(inst[k].imagePoints[v][1]);
    }
    ft::ObservationBatch out;
    auto body = [&] {
        if (mode.rfind("tri", 0) == 0) for (int k = 0; k < P; ++k) sinkv = sinkv + ft::triangulate(inst[k].cameras, inst[k].imagePoints, p).residual;
        else if (mode.rfind("pts", 0) == 0) sinkv = sinkv + ft::triangulatePoints(inst[0].cameras, tracks, p).back().residual;
        else { ft::triangulateObservations(cams, pid.size(), pid.data(), cid.data(), uv.data(), p, &out); sinkv = sinkv + out.residual.back(); }
    };
    body();  // warm: thread-local buffers grown
    CALLGRIND_START_INSTRUMENTATION;
    CALLGRIND_TOGGLE_COLLECT;
    body();
    CALLGRIND_TOGGLE_COLLECT;
    CALLGRIND_STOP_INSTRUMENTATION;
    return 0;
}
