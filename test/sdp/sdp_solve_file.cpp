// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Harness: solve SDPs given as text files (sdp_text_format.hpp) and print one JSON object per
// file on its own line. Usage: fisheyetri_sdp_solve_file [--nt] [--verbose] [--step-fraction F] [--tolerance T] [--regularization R] [--centering E] [--repeat N] FILE...
// With --repeat N each problem is solved N times through one workspace and "median_time" is the
// median wall time of those solves in seconds.
#include "sdp_text_format.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

namespace sdp = cv::fisheyetri::sdp;

int main(int argc, char** argv) {
    sdp::Settings settings;
    int repeat = 1;
    std::vector<std::string> files;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--nt") == 0) settings.direction = sdp::Direction::NT;
        else if (std::strcmp(argv[i], "--verbose") == 0) settings.verbose = true;
        else if (std::strcmp(argv[i], "--step-fraction") == 0 && i + 1 < argc) settings.stepFraction = std::atof(argv[++i]);
        else if (std::strcmp(argv[i], "--tolerance") == 0 && i + 1 < argc) settings.tolerance = std::atof(argv[++i]);
        else if (std::strcmp(argv[i], "--regularization") == 0 && i + 1 < argc) settings.schurRegularization = std::atof(argv[++i]);
        else if (std::strcmp(argv[i], "--centering") == 0 && i + 1 < argc) settings.centeringExponent = std::atof(argv[++i]);
        else if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else files.push_back(argv[i]);
    }
    if (files.empty()) {
        std::fprintf(stderr, "usage: %s [--nt] [--verbose] [--step-fraction F] [--tolerance T] [--regularization R] [--centering E] [--repeat N] FILE...\n", argv[0]);
        return 2;
    }
    int failures = 0;
    sdp::Workspace ws;
    sdp::Solution sol;
    for (const std::string& f : files) {
        try {
            const sdp::Problem pb = sdptext::readFile(f);
            std::vector<double> times;
            sdp::Info info;
            for (int r = 0; r < repeat; ++r) {
                info = sdp::solve(pb, settings, ws, &sol);
                times.push_back(info.solveTime);
            }
            std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
            std::printf(
                "{\"file\": \"%s\", \"status\": \"%s\", \"iterations\": %d, "
                "\"primal_objective\": %.17g, \"dual_objective\": %.17g, "
                "\"primal_residual\": %.3e, \"dual_residual\": %.3e, \"gap\": %.3e, "
                "\"solve_time\": %.6e, \"median_time\": %.6e}\n",
                f.c_str(), sdp::toString(info.status), info.iterations, info.primalObjective,
                info.dualObjective, info.primalResidual, info.dualResidual, info.gap,
                info.solveTime, times[times.size() / 2]);
        } catch (const std::exception& e) {
            ++failures;
            std::printf("{\"file\": \"%s\", \"status\": \"ERROR\", \"error\": \"%s\"}\n", f.c_str(),
                        e.what());
        }
    }
    return failures == 0 ? 0 : 1;
}
