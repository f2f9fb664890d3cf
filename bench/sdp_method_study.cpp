// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Study of METHOD_SDP on the papers' protocol (prints figures; not a test):
// exact rate, how often each extraction certifies by itself (before any polish), dense vs sparse
// tightness, and the median time per point.
//
//   sdp_method_study [--systems=500] [--seed=2014] [--cells=study|test] [--relax=dense,sparse]
//                    [--dump=failing.txt] [--starts=20] [--compare] (see --help for the relaxation switches)
//
// --cells=test runs the cells of test/test_sdp_method.cpp (seed 77, 250 systems: pass
// --seed=77 --systems=250 for the same instances) as the test does (the SDP only where
// triangulate(METHOD_SDP) runs it); 'exact%' is then the test's count. --compare also solves
// every instance with the lowest-degree relaxation alone ('plain', the behaviour before the
// staged default), in the same loop. With --starts > 0 every non-exact instance is compared
// with a multi-start of LOCAL ('ms-better': the multi-start found a strictly better feasible
// point, so the local estimate was not the global optimum) and the false certificates and bound
// violations are counted over all instances; without it those three columns print n/a (not
// measured). --dump writes each non-exact instance (normalized rays, local estimate, f, bound)
// for study.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "internal.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

struct Tally {
    int systems = 0, exact = 0, twoStages = 0, momentsAlone = 0, eigenvectorAlone = 0, solved = 0, msBetter = 0, falseCert = 0,
        boundViolations = 0, notRun = 0;
    std::vector<double> ms;
};

// The instance's problem (normalized frame, default eps and rho).
detail::PointProblem problemOf(const ft::SyntheticInstance& inst) {
    detail::Rays rays;
    detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
    detail::PointProblem problem;
    detail::makeProblem(rays, 1e-6, 1e6, &problem);
    return problem;
}

double mean(const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / v.size();
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

// The best feasible local optimum over `starts` starts in the normalized frame (as the test's).
double multiStart(const detail::PointProblem& unit, int starts, uint32_t seed) {
    return detail::multiStartLocal(unit, starts, seed, detail::LocalOptions());
}

}  // namespace

int main(int argc, char** argv) {
    cv::CommandLineParser cli(argc, argv,
                              "{systems | 500 | systems per cell}{seed | 2014 | generator seed}"
                              "{cells | study | study or test}{relax | dense,sparse | relaxations}"
                              "{cheirality | 0 | tightened stage: cheirality multipliers 0 constant, 1 SOS over (1, eta), 2 SOS over (1, delta, eta)}"
                              "{box | true | tightened stage: box localizers}{box1 | false | first stage: box localizers}{ball | false | tightened stage: ball rows}"
                              "{views | 2,3,4 | numbers of views (study cells; test cells use 2,3,4)}{compare | false | also the lowest-degree relaxation alone (before the staged default), same loop}"
                              "{further | 1 | third stage: box + cheirality multipliers 1 (1, eta) or 2 (1, delta, eta); 0: none}"
                              "{sparsebox | true | sparse: the tightened stage only}{tighten | true | second, tightened stage when the first fails}"
                              "{verbose | 0 | print the solver report of the first N instances per cell}{sdpverbose | false | solver iterations}"
                              "{tol | 1e-8 | solver tolerance (triangulate's default sdpTolerance)}{ntfallback | true | NT fallback}{nt | false | NT direction}"
                              "{dump | | file for the non-exact instances}{starts | 0 | multi-start of LOCAL per instance}");
    const int systems = cli.get<int>("systems");
    const uint64_t seed = static_cast<uint64_t>(cli.get<double>("seed"));
    const bool testCells = cli.get<std::string>("cells") == "test";
    const std::string relax = cli.get<std::string>("relax");
    const std::string dumpPath = cli.get<std::string>("dump");
    const int starts = cli.get<int>("starts");
    const int cheirality = cli.get<int>("cheirality");
    const int verbose = cli.get<int>("verbose");
    const bool compare = cli.get<bool>("compare");
    const bool sdpVerbose = cli.get<bool>("sdpverbose");
    FILE* dump = dumpPath.empty() ? nullptr : std::fopen(dumpPath.c_str(), "w");
    const bool box = cli.get<bool>("box"), tighten = cli.get<bool>("tighten");
    std::printf("stages: 1 lowest-degree (dense%s); 2 %s (cheirality multipliers %d, box localizers %d); 3 %s (cheirality multipliers %d)%s\n",
                cli.get<bool>("sparsebox") ? ", sparse skips it" : " and sparse", tighten ? "on" : "off", cheirality, box ? 1 : 0,
                cli.get<int>("further") > 0 ? "on" : "off", cli.get<int>("further"),
                cli.get<bool>("compare") ? "; 'plain' rows: stage 1 alone" : "");
    std::printf("METHOD_SDP study, %d systems per cell, seed %llu; 'alone' = the raw extracted point passes the\n"
                "Theorem 2 test without polish (moments: first-order moments; eigvec: smallest Gram eigenvector)\n\n",
                systems, static_cast<unsigned long long>(seed));
    std::printf("%-13s %2s %-22s %8s %10s %10s %8s %10s %8s %9s %9s %6s %6s %8s\n", "relax", "n", "cell", "exact%", "moments%",
                "eigvec%", "solved%", "median ms", "mean ms", "not-run", "ms-better", "false", "bound>", "staged%");
    struct CellSpec {
        std::string name;
        int n;
        double eta, ce;
        bool outlier;
    };
    std::vector<CellSpec> cells;
    if (testCells) {
        for (int n : {2, 3, 4}) {
            cells.push_back({"eta_IN=0.5", n, 0.5, 0.0, false});
            cells.push_back({"eta_IN=2", n, 2.0, 0.0, false});
            cells.push_back({"eta_CE=0.5", n, 0.0, 0.5, false});
            cells.push_back({"eta_CE=2", n, 0.0, 2.0, false});
        }
        cells.push_back({"outlier,IN=1,CE=1", 4, 1.0, 1.0, true});
        cells.push_back({"outlier,IN=2,CE=1", 4, 2.0, 1.0, true});
    } else {
        std::vector<int> views;
        {
            const std::string list = cli.get<std::string>("views");
            size_t at = 0;
            while (at < list.size()) {
                const size_t comma = list.find(',', at);
                views.push_back(std::stoi(list.substr(at, comma == std::string::npos ? std::string::npos : comma - at)));
                if (comma == std::string::npos) break;
                at = comma + 1;
            }
        }
        for (int n : views) {
            cells.push_back({"eta_IN=1", n, 1.0, 0.0, false});
            cells.push_back({"eta_CE=1", n, 0.0, 1.0, false});
            cells.push_back({"eta_IN=1,eta_CE=1", n, 1.0, 1.0, false});
            if (n == 4) cells.push_back({"outlier,eta_IN=1", n, 1.0, 0.0, true});
        }
    }
    detail::SdpTriangulator triangulator;
    for (bool sparse : {false, true}) {
        if (relax.find(sparse ? "sparse" : "dense") == std::string::npos) continue;
        for (const CellSpec& cell : cells) {
            ft::SyntheticSettings s;
            s.numCameras = cell.n;
            s.imageNoise = cell.eta;
            s.calibrationError = cell.ce;
            s.outlier = cell.outlier;
            s.seed = seed;
            detail::SdpOptions options;
            options.sparse = sparse;
            options.tighten = tighten;
            options.tightened.cheirality = static_cast<detail::CheiralityMultiplier>(cheirality);
            options.tightened.boxLocalizers = box;
            options.tightened.ballRows = cli.get<bool>("ball");
            options.tightenFurther = cli.get<int>("further") > 0;
            if (options.tightenFurther)
                options.further.cheirality = static_cast<detail::CheiralityMultiplier>(cli.get<int>("further"));
            options.relaxation.boxLocalizers = cli.get<bool>("box1");
            options.sparseTightenedOnly = cli.get<bool>("sparsebox");
            options.settings.verbose = sdpVerbose;
            options.settings.tolerance = cli.get<double>("tol");
            options.settings.ntFallback = cli.get<bool>("ntfallback");
            if (cli.get<bool>("nt")) options.settings.direction = cv::fisheyetri::sdp::Direction::NT;
            // --compare: the lowest-degree relaxation alone (the behaviour before the tightened
            // stages), solved on the same instances in the same loop, timed alternately.
            std::vector<detail::SdpOptions> configs{options};
            std::vector<std::string> labels{compare ? "staged" : ""};
            if (compare) {
                detail::SdpOptions before = options;
                before.tighten = before.tightenFurther = before.sparseTightenedOnly = false;
                configs.insert(configs.begin(), before);
                labels.insert(labels.begin(), "plain");
            }
            std::vector<Tally> tallies(configs.size());
            for (int k = 0; k < systems; ++k) {
                const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, static_cast<uint64_t>(k));
                const detail::PointProblem problem = problemOf(inst);
                const detail::Rays& rays = problem.rays;
                const detail::Estimate alg = detail::solveAlgebraic(problem, 1e-12);
                const detail::Estimate local = detail::refineLocal(problem, alg.point, detail::LocalOptions());
                double msf = std::numeric_limits<double>::quiet_NaN();
                if (starts > 0) msf = multiStart(problem, starts, static_cast<uint32_t>(k));
                int notRun = 0;
                if (testCells) {
                    ft::TriangulationParams params;
                    params.method = ft::METHOD_SDP;
                    params.sdpSparse = sparse;
                    const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints, params);
                    // The SDP runs only where triangulate runs it (status OK after LOCAL).
                    if (r.solver.status < 0) notRun = 1;
                }
                for (size_t c = 0; c < configs.size(); ++c) {
                const detail::SdpOptions& options = configs[c];
                Tally& t = tallies[c];
                const auto t0 = std::chrono::steady_clock::now();
                detail::SdpStats stats;
                const detail::Estimate out = triangulator.solve(problem, local.point, options, &stats);
                t.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                ++t.systems;
                if (k < verbose)
                    std::printf("  k %d f %.6e lower %.6e exact %d %s\n", k, out.residual, out.residualLowerBound, out.exact ? 1 : 0,
                                stats.info.report().c_str());
                bool exact = out.exact && !notRun;
                t.notRun += notRun;
                double lower = out.residualLowerBound, fBest = out.residual;
                t.exact += exact;
                t.twoStages += stats.stages > 1;
                t.solved += stats.info.status == cv::fisheyetri::sdp::SOLVED;
                t.momentsAlone += detail::certifies(stats.fromMoments.residual, stats.fromMoments.feasible, out.residualLowerBound, options);
                t.eigenvectorAlone += detail::certifies(stats.fromEigenvector.residual, stats.fromEigenvector.feasible, out.residualLowerBound, options);
                if (starts > 0) {
                    if (std::isfinite(lower) && lower > msf * (1.0 + 1e-9) + 1e-15) ++t.boundViolations;
                    if (out.exact && msf < fBest * (1.0 - 1e-9) - 1e-15) ++t.falseCert;
                    if (!exact && msf < fBest * (1.0 - 1e-9) - 1e-15) ++t.msBetter;
                }
                if (dump && !exact) {
                    std::fprintf(dump, "cell %s n %d k %d sparse %d status %d f %.17g lower %.17g ms %.17g\n", cell.name.c_str(),
                                 cell.n, k, sparse ? 1 : 0, static_cast<int>(stats.info.status), fBest, lower, msf);
                    std::fprintf(dump, "x0 %.17g %.17g %.17g\n", local.point.x(), local.point.y(), local.point.z());
                    for (int i = 0; i < rays.size(); ++i)
                        std::fprintf(dump, "ray %.17g %.17g %.17g %.17g %.17g %.17g\n", rays.centers[i].x(), rays.centers[i].y(),
                                     rays.centers[i].z(), rays.bearings[i].x(), rays.bearings[i].y(), rays.bearings[i].z());
                }
                }
            }
            for (size_t c = 0; c < configs.size(); ++c) {
            const Tally& t = tallies[c];
            const std::string relaxName = std::string(sparse ? "sparse" : "dense") + (labels[c].empty() ? "" : "/" + labels[c]);
            // Counts that need the multi-start print n/a unless it ran.
            const auto measured = [&](int count) { return starts > 0 ? std::to_string(count) : std::string("n/a"); };
            std::printf("%-13s %2d %-22s %8.1f %10.1f %10.1f %8.1f %10.3f %8.3f %9d %9s %6s %6s %8.1f\n", relaxName.c_str(), cell.n,
                        cell.name.c_str(), 100.0 * t.exact / t.systems, 100.0 * t.momentsAlone / t.systems,
                        100.0 * t.eigenvectorAlone / t.systems, 100.0 * t.solved / t.systems, median(t.ms), mean(t.ms), t.notRun,
                        measured(t.msBetter).c_str(), measured(t.falseCert).c_str(), measured(t.boundViolations).c_str(),
                        100.0 * t.twoStages / t.systems);
            }
            std::fflush(stdout);
        }
    }
    if (dump) std::fclose(dump);
    return 0;
}
