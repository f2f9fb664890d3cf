// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The observation path's cost per point against the ALGEBRAIC core on pre-lifted rays, one
// thread, in the same run (prints figures; not a test). The protocol of bench_auto (eta_IN 1 px,
// eta_CE 0.5%, seed 99): every point in its own rig of n views, so the observation list has P
// points over n * P cameras, each row lifted through its camera. Columns (CPU us per point):
//   ALGcore   solveAlgebraic on normalized rays in memory (bench_auto's ALGcore)
//   AUTOcore  solveAlgebraic + solveAuto on the same (bench_auto's AUTOcore)
//   OBS ALG   triangulateObservations, METHOD_ALGEBRAIC, rows sorted by point
//   OBS AUTO  triangulateObservations, METHOD_AUTO, rows sorted by point
//   OBS shuf  the same with the rows shuffled (the grouping sort included)
//   cam chk   the same call on no rows: the per-call camera checks and rotations (4 cameras per point here)
// and OBS AUTO / ALGcore, per point and per certified point (time / certified share).
//
// Usage: bench_observations [points=2000] [min_seconds=0.5] [n=4] [only_obs]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "internal.hpp"
#include "bench_clock.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

template <class F>
double perCall(double minSeconds, F body) {
    long calls = 0;
    const double t0 = cpuSeconds();
    double elapsed = 0.0;
    do {
        body();
        ++calls;
        elapsed = cpuSeconds() - t0;
    } while (elapsed < minSeconds);
    return elapsed / calls;
}

volatile double sink = 0.0;

}  // namespace

int main(int argc, char** argv) {
    const int points = argc > 1 ? std::atoi(argv[1]) : 2000;
    const double minSeconds = argc > 2 ? std::atof(argv[2]) : 0.5;
    const int n = argc > 3 ? std::atoi(argv[3]) : 4;
    const bool onlyObs = argc > 4 && std::string(argv[4]) == "only_obs";
    ft::SyntheticSettings s;
    s.numCameras = n;
    s.imageNoise = 1.0;
    s.calibrationError = 0.5;
    s.seed = 99;
    std::vector<ft::Camera> cameras;
    std::vector<int64_t> pid;
    std::vector<int32_t> cid;
    std::vector<double> uv;
    std::vector<detail::PointProblem> unit(points);
    for (int k = 0; k < points; ++k) {
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        detail::Rays rays;
        detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
        detail::makeProblem(rays, 1e-6, 1e6, &unit[k]);
        for (int v = 0; v < n; ++v) {
            pid.push_back(k);
            cid.push_back(static_cast<int32_t>(cameras.size()));
            cameras.push_back(inst.cameras[v]);
            uv.push_back(inst.imagePoints[v][0]);
            uv.push_back(inst.imagePoints[v][1]);
        }
    }
    const size_t M = pid.size();
    std::vector<size_t> perm(M);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937_64(1));
    std::vector<int64_t> pidS(M);
    std::vector<int32_t> cidS(M);
    std::vector<double> uvS(2 * M);
    for (size_t r = 0; r < M; ++r) {
        pidS[r] = pid[perm[r]], cidS[r] = cid[perm[r]];
        uvS[2 * r] = uv[2 * perm[r]], uvS[2 * r + 1] = uv[2 * perm[r] + 1];
    }
    ft::setNumThreads(1);
    ft::TriangulationParams pa, pu;
    pa.method = ft::METHOD_ALGEBRAIC;
    pu.method = ft::METHOD_AUTO;
    // FISHEYETRI_BENCH_UNCERTAINTY: TriangulationParams::uncertainty, as in bench_auto.
    if (const char* u = std::getenv("FISHEYETRI_BENCH_UNCERTAINTY")) pa.uncertainty = pu.uncertainty = std::atoi(u);
    ft::ObservationBatch out;
    const auto obs = [&](const ft::TriangulationParams& p, const std::vector<int64_t>& P_, const std::vector<int32_t>& C_,
                         const std::vector<double>& U_) {
        return perCall(minSeconds, [&] {
                   ft::triangulateObservations(cameras, M, P_.data(), C_.data(), U_.data(), p, &out);
                   sink = sink + out.residual.back();
               }) / points;
    };
    double algCore = 0, autoCore = 0, obsAlg = 0;
    if (!onlyObs) {
        algCore = perCall(minSeconds, [&] {
                      for (int i = 0; i < points; ++i) sink = sink + detail::solveAlgebraic(unit[i], 1e-12).point.x();
                  }) / points;
        detail::AutoOptions ao;
        detail::SdpTriangulator sdp;
        autoCore = perCall(minSeconds, [&] {
                       for (int i = 0; i < points; ++i) {
                           const detail::Estimate a = detail::solveAlgebraic(unit[i], 1e-12);
                           sink = sink + detail::solveAuto(unit[i], a.point, ao, &sdp).residual;
                       }
                   }) / points;
        obsAlg = obs(pa, pid, cid, uv);
    }
    // The per-call part that scales with the cameras (their checks and world rotations, O(V)):
    // the same call on no rows. This bench has 4 cameras per point; an SfM batch has far fewer.
    const double cameraChecks = onlyObs ? 0.0 : perCall(minSeconds, [&] {
        ft::triangulateObservations(cameras, 0, nullptr, nullptr, nullptr, pu, &out);
    }) / points;
    const double obsAuto = obs(pu, pid, cid, uv);
    size_t certified = 0;
    for (uchar e : out.exact) certified += e;
    const double share = static_cast<double>(certified) / points;
    const double obsShuffled = onlyObs ? 0.0 : obs(pu, pidS, cidS, uvS);
    const double us = 1e6;
    std::printf("bench_observations: %d points, n = %d views each (%zu rows over %zu cameras), one thread, CPU us/point\n",
                points, n, M, cameras.size());
    std::printf("%9s %9s %9s %9s %9s %9s | %10s %12s %9s %12s\n", "ALGcore", "AUTOcore", "OBS ALG", "OBS AUTO", "OBS shuf",
                "cam chk", "certified", "OBS/ALGcore", "per cert", "AUTOcore/ALG");
    std::printf("%9.3f %9.3f %9.3f %9.3f %9.3f %9.3f | %9.2f%% %12.2f %9.2f %12.2f\n", algCore * us, autoCore * us,
                obsAlg * us, obsAuto * us, obsShuffled * us, cameraChecks * us, 100.0 * share,
                algCore > 0 ? obsAuto / algCore : 0.0, algCore > 0 ? obsAuto / share / algCore : 0.0,
                algCore > 0 ? autoCore / algCore : 0.0);
    std::printf("{\"bench\":\"bench_observations\",\"points\":%d,\"n\":%d,\"us_algebraic_core\":%.4f,\"us_auto_core\":%.4f,"
                "\"us_camera_checks\":%.4f,\"us_obs_algebraic\":%.4f,\"us_obs_auto\":%.4f,\"us_obs_auto_shuffled\":%.4f,\"certified_share\":%.5f,"
                "\"ratio_obs_auto_algebraic_core\":%.3f,\"ratio_per_certified_point\":%.3f}\n",
                points, n, algCore * us, autoCore * us, cameraChecks * us, obsAlg * us, obsAuto * us, obsShuffled * us, share,
                algCore > 0 ? obsAuto / algCore : 0.0, algCore > 0 ? obsAuto / share / algCore : 0.0);
    return sink == 12345.678 ? 1 : 0;
}
