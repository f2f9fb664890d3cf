// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Calibration of SdpOptions::workBudget (issue 15 item 5; prints figures, not a test): for every
// relaxation shape METHOD_SDP and METHOD_AUTO solve (n views, dense or sparse, stages 1-3), the
// size of the SDP, the work model of one interior-point iteration (sdpIterationWork()) and the
// measured CPU time per iteration, on the 'same pixel' input of bench_pathological (every stage runs to
// its cap there), so ns per work unit. The budget is chosen from the largest ns/unit.
//   build/bench/sdp_work_study [--views=2,3,4,6,8,12,16] [--iterations=10]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "bench_clock.hpp"
#include "internal.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

// CPU time of this thread in ms: on a shared machine (load 10 on 2 cores) wall time is several
// times the work; CPU time is what the work model predicts.
double cpuMs() { return 1e3 * cpuSeconds(); }

// n rays that meet nowhere (every view sees about the same pixel of instance `index` of the
// protocol): the relaxations stall, the work the study measures.
detail::PointProblem stallingProblem(int n, double calibrationError, uint64_t index) {
    ft::SyntheticSettings s;
    s.numCameras = n, s.imageNoise = 0.0, s.calibrationError = calibrationError, s.seed = 1515;
    ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, index);
    for (size_t i = 0; i < inst.imagePoints.size(); ++i)
        inst.imagePoints[i] = inst.imagePoints[0] + cv::Vec2d(1e-3 * i, 0);
    detail::Rays rays;
    detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
    detail::PointProblem problem;
    detail::makeProblem(rays, 1e-6, 1e6, &problem);
    return problem;
}

}  // namespace

int main(int argc, char** argv) {
    const cv::CommandLineParser cl(argc, argv, "{views|2,3,4,6,8,12,16|}{iterations|10|}{dense-max|12|}{help h||}");
    if (cl.has("help")) {
        std::printf("sdp_work_study [--views=2,3,4,6,8,12,16] [--iterations=10] [--dense-max=12]\n");
        return 0;
    }
    std::vector<int> views;
    {
        const std::string s = cl.get<std::string>("views");
        for (size_t a = 0; a <= s.size();) {
            const size_t b = std::min(s.find(',', a), s.size());
            if (b > a) views.push_back(std::stoi(s.substr(a, b - a)));
            a = b + 1;
        }
    }
    const int iterations = cl.get<int>("iterations");
    const int denseMax = cl.get<int>("dense-max");
    const detail::SdpOptions defaults;
    const detail::RelaxationOptions stages[3] = {defaults.relaxation, defaults.tightened, defaults.further};
    std::printf("%3s %-6s %5s %6s %6s %8s %10s %12s %10s %9s\n", "n", "relax", "stage", "m", "blocks", "maxBlock",
                "setup ms", "work/iter", "cpu ms/it", "ns/unit");
    for (int n : views)
        for (bool sparse : {false, true}) {
            if (!sparse && n > denseMax) continue;
            const detail::PointProblem problem = stallingProblem(n, 0.0, 0);
            const detail::Estimate x0 = detail::solveAlgebraic(problem, 1e-12, nullptr);
            const detail::RelaxationFrame frame =
                detail::makeFrame(problem.rays, x0.point, problem.minDistance, problem.maxDistance);
            for (int st = sparse ? 1 : 0; st < 3; ++st) {
                const double t0 = cpuMs();
                detail::MomentRelaxation relaxation(n, sparse, stages[st]);
                cv::fisheyetri::sdp::Problem sdpProblem;
                relaxation.build(problem.rays, frame, &sdpProblem);
                cv::fisheyetri::sdp::Workspace ws;
                ws.setup(sdpProblem);
                const double setupMs = cpuMs() - t0;
                cv::fisheyetri::sdp::Settings settings;
                settings.maxIterations = iterations;
                cv::fisheyetri::sdp::Solution sol;
                const double t1 = cpuMs();
                const cv::fisheyetri::sdp::Info info = cv::fisheyetri::sdp::solve(sdpProblem, settings, ws, &sol);
                const double ms = cpuMs() - t1;
                const double work = detail::sdpIterationWork(sdpProblem);
                const int it = std::max(info.iterations, 1);
                int maxBlock = 0;
                for (int b : sdpProblem.psdBlockSizes) maxBlock = std::max(maxBlock, b);
                std::printf("%3d %-6s %5d %6d %6zu %8d %10.2f %12.4g %10.4f %9.3f  (%d it, %s)\n", n,
                            sparse ? "sparse" : "dense", st + 1, sdpProblem.numConstraints(),
                            sdpProblem.psdBlockSizes.size(), maxBlock, setupMs, work, ms / it, 1e6 * ms / it / work,
                            info.iterations, cv::fisheyetri::sdp::toString(info.status));
                std::fflush(stdout);
            }
        }
    // The budget's effect in one run: every view seeing the same pixel (bench_pathological's
    // instance 1, a feasible local optimum), the SDP pipeline with the budget off and on.
    std::printf("\nsame pixel, SdpTriangulator::solve (CPU ms per point; budget off = workBudget 0):\n");
    std::printf("%3s %-6s %12s %8s %12s %8s %8s %6s\n", "n", "relax", "off ms", "off it", "on ms", "on it", "ratio", "exact");
    for (int n : views)
        for (bool sparse : {false, true}) {
            if (!sparse && n > denseMax) continue;
            const detail::PointProblem problem = stallingProblem(n, 1.0, 1);
            const detail::Estimate x0 = detail::solveAlgebraic(problem, 1e-12, nullptr);
            const detail::Estimate local = detail::refineLocal(problem, x0.point, detail::LocalOptions());
            if (!local.feasible) continue;
            detail::SdpTriangulator sdp;
            detail::SdpOptions off, on;
            off.sparse = on.sparse = sparse;
            off.workBudget = 0.0;
            detail::SdpStats so, sn;
            sdp.solve(problem, local.point, off, &so);  // builds the shapes (not timed)
            sdp.solve(problem, local.point, on, &sn);
            double t = cpuMs();
            const bool exactOff = sdp.solve(problem, local.point, off, &so).exact;
            const double offMs = cpuMs() - t;
            t = cpuMs();
            const bool exactOn = sdp.solve(problem, local.point, on, &sn).exact;
            const double onMs = cpuMs() - t;
            std::printf("%3d %-6s %12.2f %8d %12.2f %8d %8.1f %3d/%d%s\n", n, sparse ? "sparse" : "dense", offMs,
                        so.totalIterations, onMs, sn.totalIterations, offMs / onMs, exactOff, exactOn,
                        sn.denseOverBudget ? " (dense over budget: sparse)" : "");
            std::fflush(stdout);
        }
    return 0;
}
