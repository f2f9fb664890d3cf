// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Where METHOD_AUTO stops certifying (prints figures; not a test):
//  1. optima on the cheirality boundary (one ray turned 95..130 degrees away from the point):
//     how many local optima end there (or on a centre, or at infinity), and how often AUTO's SDP
//     step proves them;
//  2. the correlatively sparse SDP as a fallback for many views: exact share and time per point
//     for n = 8..64 on the protocol (eta_IN 1 px, eta_CE 0.5 %).
//
// One SdpTriangulator per part (per n in part 2) is reused across points, as triangulate's
// per-thread one is: a fresh one per point would rebuild the relaxation's structure and the
// solver's workspace each time (7-15% of the time per point, measured).
//
//   auto_limits_study [--boundary=400] [--sparse=10] [--max-views=64]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include <Eigen/Geometry>
#include <opencv2/core/utility.hpp>

#include "internal.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

int main(int argc, char** argv) {
    cv::CommandLineParser cli(argc, argv,
                              "{boundary | 400 | random diverging-ray scenes}"
                              "{sparse | 10 | instances per n for the sparse SDP}"
                              "{max-views | 64 | largest n for the sparse SDP}");
    const int scenes = cli.get<int>("boundary"), perN = cli.get<int>("sparse"), maxViews = cli.get<int>("max-views");

    std::mt19937 rng(3);
    std::normal_distribution<double> N;
    std::uniform_real_distribution<double> U;
    int onBoundary = 0, atInfinity = 0, atCentre = 0, interior = 0, autoExact = 0, sdpBoundValid = 0, sdpSolved = 0;
    detail::SdpTriangulator boundarySdp;
    for (int k = 0; k < scenes; ++k) {
        const int n = 2 + k % 3;
        detail::Rays rays;
        const Eigen::Vector3d X(N(rng), N(rng), 5.0 + N(rng));
        for (int i = 0; i < n; ++i) {
            const Eigen::Vector3d c(2.0 * N(rng), 2.0 * N(rng), 0.3 * N(rng));
            Eigen::Vector3d w = (X - c).normalized();
            if (i == 0) {
                const Eigen::Vector3d axis = w.cross(Eigen::Vector3d(N(rng), N(rng), N(rng))).normalized();
                w = Eigen::AngleAxisd((95.0 + 35.0 * U(rng)) * M_PI / 180.0, axis) * w;
            } else {
                w = (w + 0.01 * Eigen::Vector3d(N(rng), N(rng), N(rng))).normalized();
            }
            rays.centers.push_back(c);
            rays.bearings.push_back(w);
        }
        detail::PointProblem unit;
        if (!detail::makeProblem(rays, 1e-6, 1e6, &unit)) continue;
        detail::AlgebraicStats algStats;
        const detail::Estimate alg = detail::solveAlgebraic(unit, 1e-12, &algStats);
        if (algStats.degenerate) continue;
        detail::AutoOptions o;
        detail::AutoStats st;
        const detail::Estimate a = detail::solveAuto(unit, alg.point, o, &boundarySdp, &st);
        if (!st.onBoundary) {
            ++interior;
        } else if (unit.atInfinity(a.point)) {
            ++atInfinity;
        } else if (unit.atCentre(a.point)) {
            ++atCentre;
        } else {
            ++onBoundary;  // cheirality active: AUTO went to its SDP step
            autoExact += a.exact;
            sdpSolved += st.sdpRan && (st.sdpInfo.status == ft::sdp::Status::SOLVED ||
                                       st.sdpInfo.status == ft::sdp::Status::SOLVED_INACCURATE);
            sdpBoundValid += std::isfinite(a.residualLowerBound) && a.residualLowerBound <= a.residual * (1.0 + 1e-9);
        }
    }
    std::printf("1. diverging rays, %d scenes (n = 2..4): interior optimum %d, at infinity %d, on a camera centre %d, "
                "on the cheirality boundary %d\n", scenes, interior, atInfinity, atCentre, onBoundary);
    std::printf("   AUTO's SDP step on the cheirality-boundary optima: last stage solved %d, finite bound <= f %d, "
                "certified %d (of %d)\n", sdpSolved, sdpBoundValid, autoExact, onBoundary);

    std::printf("2. sparse SDP fallback on the protocol (eta_IN 1 px, eta_CE 0.5%%), %d instances per n\n", perN);
    std::printf("%5s %8s %12s\n", "n", "exact", "ms/point");
    for (int n = 8; n <= maxViews; n *= 2) {
        ft::SyntheticSettings s;
        s.numCameras = n;
        s.imageNoise = 1.0;
        s.calibrationError = 0.5;
        int exact = 0;
        double ms = 0.0;
        detail::SdpTriangulator sdp;  // the first solve builds the structure; it is timed, as in triangulate
        for (int k = 0; k < perN; ++k) {
            const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
            detail::Rays rays;
            detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
            detail::PointProblem unit;
            detail::makeProblem(rays, 1e-6, 1e6, &unit);
            const detail::Estimate alg = detail::solveAlgebraic(unit, 1e-12);
            detail::AutoOptions o;
            const detail::Estimate a = detail::solveAuto(unit, alg.point, o, nullptr);
            detail::SdpOptions so = o.sdp;
            so.sparse = true;
            const auto t0 = std::chrono::steady_clock::now();
            exact += sdp.solve(unit, a.point, so).exact;
            ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        }
        std::printf("%5d %5d/%-3d %12.1f\n", n, exact, perN, ms / perN);
        std::fflush(stdout);
    }
    return 0;
}
