// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_AUTO throughput: points/s of ALGEBRAIC, AUTO and SDP through triangulate() and on the core
// path (detail::Rays, normalized), the AUTO/ALGEBRAIC time ratio in the same run, and which step
// certified, and the same through the batch call triangulatePoints. Prints a table and a JSON line.
//
// Two track sets per n: the protocol's (every point in its own rig, n views; the triangulate()
// and core columns) and the batch set (one rig, instance 0's, for triangulatePoints and for
// triangulate() on the same tracks, "AUTOcall1"). A protocol point seen by that rig lands up to
// 120 degrees off some axes; a view is kept where the unified model images it. Points seen by
// fewer than two views are skipped (and the next instance's point drawn), so no track is a free
// DEGENERATE result; the batch tracks have fewer views than n on average ("views" column), so
// compare the batch column with AUTOcall1, not with the protocol's AUTO. Certified points per
// second count certified points only (certified / time for all tracks).
//
// Usage: bench_auto [points=2000] [min_seconds=0.3] [only_n] [nosdp]
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "internal.hpp"
#include "bench_clock.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

detail::Rays raysOf(const ft::SyntheticInstance& inst) {
    detail::Rays rays;
    detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
    return rays;
}

volatile double sink = 0.0;

struct Row {
    int n = 0;
    double alg = 0, autoApi = 0, algBatch = 0, autoBatch = 0, sdp = 0, algCore = 0, autoCore = 0, gnCore = 0, cert1Core = 0;
    double autoBatchCall = 0;  // triangulate() per point on the batch tracks
    int total = 0, by[4] = {0, 0, 0, 0}, weighted = 0, nlopt = 0, batchExact = 0, batchTracks = 0, batchSkipped = 0;
    double batchViews = 0;  // mean views per batch track
};

}  // namespace

int main(int argc, char** argv) {
    const int points = argc > 1 ? std::atoi(argv[1]) : 2000;
    const double minSeconds = argc > 2 ? std::atof(argv[2]) : 0.3;
    const int only = argc > 3 ? std::atoi(argv[3]) : 0;  // run only this n (for profiling)
    const bool withSdp = !(argc > 4 && std::string(argv[4]) == "nosdp");
    std::vector<Row> rows;
    for (int n : {2, 4, 8, 16, 32, 64}) {
        if (only && n != only) continue;
        ft::SyntheticSettings s;
        s.numCameras = n;
        s.imageNoise = 1.0;
        s.calibrationError = 0.5;
        s.seed = 99;
        std::vector<ft::SyntheticInstance> inst;
        std::vector<detail::PointProblem> unit;
        std::vector<Eigen::Vector3d> x0;
        for (int k = 0; k < points; ++k) {
            inst.push_back(ft::makeSyntheticInstance(s, k));
            unit.emplace_back();
            detail::makeProblem(raysOf(inst.back()), 1e-6, 1e6, &unit.back());
            x0.push_back(detail::solveAlgebraic(unit.back(), 1e-12).point);
        }
        Row row;
        row.n = n;
        ft::TriangulationParams pa, pu, ps;
        pa.method = ft::METHOD_ALGEBRAIC;
        pu.method = ft::METHOD_AUTO;
        ps.method = ft::METHOD_SDP;
        // FISHEYETRI_BENCH_UNCERTAINTY=0..3: TriangulationParams::uncertainty (default 3, all).
        if (const char* u = std::getenv("FISHEYETRI_BENCH_UNCERTAINTY")) pa.uncertainty = pu.uncertainty = ps.uncertainty = std::atoi(u);
        row.alg = cpuSecondsPerCall(points, minSeconds, [&](int i) { sink = sink + ft::triangulate(inst[i].cameras, inst[i].imagePoints, pa).residual; });
        row.autoApi = cpuSecondsPerCall(points, minSeconds, [&](int i) { sink = sink + ft::triangulate(inst[i].cameras, inst[i].imagePoints, pu).residual; });
        if (n <= 4 && withSdp) {
            const int few = std::min(points, 100);
            row.sdp = cpuSecondsPerCall(few, minSeconds, [&](int i) { sink = sink + ft::triangulate(inst[i].cameras, inst[i].imagePoints, ps).residual; });
        }
        // Batch path: triangulatePoints on one rig (instance 0's cameras), the protocol's points
        // projected into its true cameras with the protocol's pixel noise (uniform in
        // [-eta_IN, eta_IN] per coordinate, as makeSyntheticInstance draws it), NaN where a view
        // does not image the point; one thread. Checks happen once per call, not per point.
        {
            cv::RNG noise(7);
            cv::Mat tracks(points, 2 * n, CV_64F, cv::Scalar(std::nan("")));
            std::vector<std::vector<ft::Camera>> trackCameras;  // the same tracks for triangulate()
            std::vector<std::vector<cv::Vec2d>> trackPixels;
            long views = 0;
            for (uint64_t k = 0; static_cast<int>(trackPixels.size()) < points; ++k) {
                const cv::Vec3d X = k < inst.size() ? inst[k].point : ft::makeSyntheticInstance(s, k).point;
                std::vector<ft::Camera> cams;
                std::vector<cv::Vec2d> pixels;
                std::vector<int> seenBy;
                for (int v = 0; v < n; ++v) {
                    const ft::Camera& c = inst[0].trueCameras[v];
                    cv::Vec2d px;
                    if (c.projectCam(c.R_cam_from_world * X + c.t_cam_from_world, px) != ft::LIFT_OK) continue;
                    seenBy.push_back(v);
                    cams.push_back(inst[0].cameras[v]);
                    pixels.push_back(px + cv::Vec2d(noise.uniform(-s.imageNoise, s.imageNoise), noise.uniform(-s.imageNoise, s.imageNoise)));
                }
                if (seenBy.size() < 2) {
                    ++row.batchSkipped;
                    continue;
                }
                const int t = static_cast<int>(trackPixels.size());
                for (size_t j = 0; j < seenBy.size(); ++j) {
                    tracks.at<double>(t, 2 * seenBy[j]) = pixels[j][0];
                    tracks.at<double>(t, 2 * seenBy[j] + 1) = pixels[j][1];
                }
                views += static_cast<long>(seenBy.size());
                trackCameras.push_back(cams);
                trackPixels.push_back(pixels);
            }
            row.batchTracks = points;
            row.batchViews = static_cast<double>(views) / points;
            ft::setNumThreads(1);
            const auto batch = [&](const ft::TriangulationParams& p) {
                long calls = 0;
                const double t0 = cpuSeconds();
                double elapsed = 0.0;
                do {
                    const std::vector<ft::TriangulationResult> out = ft::triangulatePoints(inst[0].cameras, tracks, p);
                    sink = sink + out.back().residual;
                    calls += points;
                    elapsed = cpuSeconds() - t0;
                } while (elapsed < minSeconds);
                return elapsed / calls;
            };
            row.algBatch = batch(pa);
            row.autoBatch = batch(pu);
            row.autoBatchCall = cpuSecondsPerCall(points, minSeconds, [&](int i) {
                sink = sink + ft::triangulate(trackCameras[i], trackPixels[i], pu).residual;
            });
            const std::vector<ft::TriangulationResult> out = ft::triangulatePoints(inst[0].cameras, tracks, pu);
            for (const auto& r : out) row.batchExact += r.exact;
        }
        // Core path: normalized rays in memory; the same steps as detail::triangulateGroup minus lifting,
        // normalization and the per-view errors.
        detail::AutoOptions ao;
        detail::SdpTriangulator sdp;
        row.algCore = cpuSecondsPerCall(points, minSeconds, [&](int i) { sink = sink + detail::solveAlgebraic(unit[i], 1e-12).point.x(); });
        row.autoCore = cpuSecondsPerCall(points, minSeconds, [&](int i) {
            const detail::Estimate a = detail::solveAlgebraic(unit[i], 1e-12);
            sink = sink + detail::solveAuto(unit[i], a.point, ao, &sdp).residual;
        });
        row.gnCore = cpuSecondsPerCall(points, minSeconds, [&](int i) { sink = sink + detail::solveGaussNewton(unit[i], x0[i], ao.local).residual; });
        std::vector<Eigen::Vector3d> xs;
        for (int i = 0; i < points; ++i) xs.push_back(detail::solveGaussNewton(unit[i], x0[i], ao.local).point);
        row.cert1Core = cpuSecondsPerCall(points, minSeconds, [&](int i) { sink = sink + detail::lagrangianCertificate(unit[i], xs[i], ao.certificate).residualLowerBound; });
        for (int i = 0; i < points; ++i) {
            detail::AutoStats a;
            detail::solveAuto(unit[i], x0[i], ao, &sdp, &a);
            ++row.total;
            ++row.by[a.certifiedBy];
            row.weighted += a.certifiedBy == 1 && a.weightedMultipliers;  // exported as kind 4 (certificate.hpp)
            row.nlopt += a.localStats.usedNlopt;
        }
        rows.push_back(row);
    }
    std::printf("bench_auto: %d protocol points per n (eta_IN 1 px, eta_CE 0.5%%), one thread, CPU time in us/point\n"
                "  ALG, AUTO, SDP, core: the protocol's tracks (a rig per point, n views); ALGbatch, AUTObatch\n"
                "  (triangulatePoints) and AUTOcall1 (triangulate): the batch tracks (instance 0's rig, the views that\n"
                "  image the point, mean 'views', >= 2; 'skipped' points seen by fewer; the protocol's uniform pixel\n"
                "  noise); pt/s: certified points per second\n",
                points);
    std::printf("%4s | %9s %9s %9s %9s | %9s %9s %9s %9s %9s %11s %6s %7s | %9s %9s %9s %9s %9s | %9s %11s | %7s %7s %7s %7s %6s\n", "n", "ALG", "AUTO",
                "SDP", "AUTO/ALG", "ALGbatch", "AUTObatch", "AUTOcall1", "batch/ALG", "batch/call", "batch pt/s", "views", "skipped", "ALGcore",
                "AUTOcore", "GNcore", "cert1", "core/ALG", "AUTO pt/s", "AUTOcore pt/s", "cert1%", "cert2%", "SDP%", "none%", "nlopt");
    std::string json = "{\"bench\":\"bench_auto\",\"points\":" + std::to_string(points) + ",\"rows\":[";
    for (size_t k = 0; k < rows.size(); ++k) {
        const Row& r = rows[k];
        const double us = 1e6;
        auto pct = [&](int c) { return 100.0 * c / r.total; };
        const double batchCertifiedPerSecond = static_cast<double>(r.batchExact) / r.batchTracks / r.autoBatch;
        char sdpUs[32] = "n/a";  // SDP runs for n <= 4 only
        if (r.sdp > 0) std::snprintf(sdpUs, sizeof sdpUs, "%.1f", r.sdp * us);
        std::printf("%4d | %9.3f %9.3f %9s %9.1f | %9.3f %9.3f %9.3f %9.1f %9.2f %11.0f %6.2f %7d | %9.3f %9.3f %9.3f %9.3f %9.1f | %9.0f %11.0f | %7.2f %7.2f %7.2f %7.2f %6d\n",
                    r.n, r.alg * us, r.autoApi * us, sdpUs, r.autoApi / r.alg, r.algBatch * us, r.autoBatch * us, r.autoBatchCall * us,
                    r.autoBatch / r.algBatch, r.autoBatch / r.autoBatchCall, batchCertifiedPerSecond, r.batchViews, r.batchSkipped, r.algCore * us, r.autoCore * us,
                    r.gnCore * us, r.cert1Core * us, r.autoCore / r.algCore, pct(r.by[1] + r.by[2] + r.by[3]) / 100.0 / r.autoApi,
                    pct(r.by[1] + r.by[2] + r.by[3]) / 100.0 / r.autoCore, pct(r.by[1]), pct(r.by[2]), pct(r.by[3]),
                    pct(r.by[0]), r.nlopt);
        char buf[1200];
        std::snprintf(buf, sizeof buf,
                      "%s{\"n\":%d,\"us_algebraic\":%.4f,\"us_auto\":%.4f,\"us_algebraic_batch\":%.4f,\"us_auto_batch\":%.4f,"
                      "\"us_auto_call_batch_tracks\":%.4f,\"batch_tracks\":%d,\"batch_mean_views\":%.3f,\"batch_skipped\":%d,\"batch_certified\":%d,"
                      "\"certified_points_per_s_batch\":%.0f,\"us_sdp\":%.2f,\"ratio_auto_algebraic\":%.2f,"
                      "\"us_algebraic_core\":%.4f,\"us_auto_core\":%.4f,\"us_gauss_newton_core\":%.4f,\"us_certificate1_core\":%.4f,"
                      "\"ratio_auto_algebraic_core\":%.2f,\"certified_points_per_s\":%.0f,\"certified_points_per_s_core\":%.0f,"
                      "\"share_lagrangian\":%.5f,\"share_convexity\":%.5f,\"share_sdp\":%.5f,\"share_none\":%.5f,\"nlopt_fallbacks\":%d}",
                      k ? "," : "", r.n, r.alg * us, r.autoApi * us, r.algBatch * us, r.autoBatch * us, r.autoBatchCall * us,
                      r.batchTracks, r.batchViews, r.batchSkipped, r.batchExact, batchCertifiedPerSecond, r.sdp * us, r.autoApi / r.alg, r.algCore * us,
                      r.autoCore * us, r.gnCore * us, r.cert1Core * us, r.autoCore / r.algCore,
                      pct(r.by[1] + r.by[2] + r.by[3]) / 100.0 / r.autoApi, pct(r.by[1] + r.by[2] + r.by[3]) / 100.0 / r.autoCore,
                      pct(r.by[1]) / 100, pct(r.by[2]) / 100, pct(r.by[3]) / 100, pct(r.by[0]) / 100, r.nlopt);
        json += buf;
    }
    json += "]}";
    for (const Row& r : rows)
        std::printf("n %d: certified by certificate 1 with the weighted multipliers (Certificate kind 4) %d of %d points\n", r.n,
                    r.weighted, r.total);
    std::printf("%s\n", json.c_str());
    return sink == 12345.678 ? 1 : 0;
}
