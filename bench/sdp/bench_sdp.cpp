// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Benchmark of the embedded SDP solver on triangulation-shaped moment relaxations (n = 2, 3, 4
// cameras), compared with Clarabel's own solve time on the same problems in the same run.
//
// Usage: fisheyetri_bench_sdp [--problems N] [--repeats R] [--nt] [--tolerance T]
//                             [--no-nt-fallback] [--no-clarabel] [--variants LIST]
//                             [--python PATH] [--clarabel-script PATH] [--json PATH]
// --variants: comma-separated from "conditioned" (default rows: the relaxation as the product
// poses it, normalized frame, variables re-centred at a noisy estimate and scaled) and "raw"
// (the same SDP shape in the paper's raw coordinates, badly conditioned); default both.
// --python defaults to $FISHEYETRI_SDP_PYTHON, else "python3" (it needs numpy, scipy, clarabel).
#include "../bench_clock.hpp"
#include "moment_problem.hpp"
#include "sdp_text_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <time.h>

namespace sdp = cv::fisheyetri::sdp;

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Value of "key" in a flat JSON line (number or string).
std::string jsonField(const std::string& line, const std::string& key) {
    const std::string pat = "\"" + key + "\": ";
    const size_t p = line.find(pat);
    if (p == std::string::npos) return "";
    size_t s = p + pat.size();
    if (line[s] == '"') {
        const size_t e = line.find('"', s + 1);
        return line.substr(s + 1, e - s - 1);
    }
    const size_t e = line.find_first_of(",}", s);
    return line.substr(s, e - s);
}

struct ClarabelResult {
    std::string status;
    double objective = 0.0;
    double solveTime = 0.0;
    double iterations = 0.0;
    double cpuTime = 0.0;
};

std::vector<ClarabelResult> runClarabel(const std::string& python, const std::string& script,
                                        const std::vector<std::string>& files, int repeats) {
    std::string cmd = python + " " + script + " --repeat " + std::to_string(repeats);
    for (const std::string& f : files) cmd += " " + f;
    std::vector<ClarabelResult> out;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return out;
    char buf[4096];
    while (std::fgets(buf, sizeof(buf), pipe)) {
        const std::string line(buf);
        ClarabelResult r;
        r.status = jsonField(line, "status");
        r.objective = std::atof(jsonField(line, "dual_objective").c_str());
        r.solveTime = std::atof(jsonField(line, "solve_time").c_str());
        r.iterations = std::atof(jsonField(line, "iterations").c_str());
        r.cpuTime = std::atof(jsonField(line, "cpu_time").c_str());
        out.push_back(r);
    }
    pclose(pipe);
    return out;
}

struct Row {
    std::string variant;
    int cameras = 0, moments = 0, m = 0, momentBlock = 0, localizingBlocks = 0, problems = 0;
    double medianTime = 0.0, p90Time = 0.0, medianIterations = 0.0;
    int solved = 0, inaccurate = 0, other = 0;
    double clarabelMedian = 0.0, ratio = 0.0, maxRelDiff = 0.0;
    double medianCpu = 0.0, clarabelCpuMedian = 0.0, cpuRatio = 0.0;
    double maxRelDiffSolved = 0.0;  ///< over the problems Clarabel reports "Solved"
    int clarabelSolved = 0;
    double clarabelIterations = 0.0;
    int belowTruePoint = 0;  ///< our bound below the objective at the true point (must be 0)
};

}  // namespace

int main(int argc, char** argv) {
    int problems = 20, repeats = 5;
    bool useClarabel = true;
    sdp::Settings settings;
    const char* envPython = std::getenv("FISHEYETRI_SDP_PYTHON");
    std::string python = envPython ? envPython : "python3";
    std::string script = FISHEYETRI_SDP_CLARABEL_SCRIPT;
    std::string jsonPath;
    std::vector<std::string> variants{"conditioned", "raw"};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--problems" && i + 1 < argc) problems = std::max(1, std::atoi(argv[++i]));
        else if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
        else if (a == "--nt") settings.direction = sdp::Direction::NT;
        else if (a == "--tolerance" && i + 1 < argc) settings.tolerance = std::atof(argv[++i]);
        else if (a == "--no-nt-fallback") settings.ntFallback = false;
        else if (a == "--verbose") settings.verbose = true;
        else if (a == "--no-clarabel") useClarabel = false;
        else if (a == "--python" && i + 1 < argc) python = argv[++i];
        else if (a == "--clarabel-script" && i + 1 < argc) script = argv[++i];
        else if (a == "--json" && i + 1 < argc) jsonPath = argv[++i];
        else if (a == "--variants" && i + 1 < argc) {
            variants.clear();
            std::stringstream ss(argv[++i]);
            std::string v;
            while (std::getline(ss, v, ','))
                if (v == "conditioned" || v == "raw") variants.push_back(v);
                else {
                    std::fprintf(stderr, "unknown variant %s (conditioned, raw)\n", v.c_str());
                    return 2;
                }
        }
        else {
            std::fprintf(stderr, "unknown argument %s (see the header of bench_sdp.cpp)\n", argv[i]);
            return 2;
        }
    }
    char dirTemplate[] = "/tmp/fisheyetri_bench_sdp_XXXXXX";
    const char* dir = mkdtemp(dirTemplate);
    if (!dir) {
        std::perror("mkdtemp");
        return 1;
    }

    std::vector<Row> rows;
    for (const std::string& variant : variants)
    for (int cameras = 2; cameras <= 4; ++cameras) {
        const sdpbench::Conditioning cond = variant == "raw" ? sdpbench::Conditioning::Raw
                                                             : sdpbench::Conditioning::Normalized;
        Row row;
        row.variant = variant;
        row.cameras = cameras;
        row.problems = problems;
        std::vector<double> times, cpuTimes, iterations;
        std::vector<double> ours;
        std::vector<std::string> files;
        sdp::Workspace ws;
        sdp::Solution sol;
        for (int p = 0; p < problems; ++p) {
            const sdpbench::MomentProblem mp = sdpbench::makeMomentProblem(cameras, 1000u * cameras + p, cond);
            row.moments = mp.numMoments;
            row.m = mp.problem.numConstraints();
            row.momentBlock = mp.problem.psdBlockSizes[0];
            row.localizingBlocks = static_cast<int>(mp.problem.psdBlockSizes.size()) - 1;
            sdp::solve(mp.problem, settings, ws, &sol);  // warm-up: sizes the workspace
            std::vector<double> t, tc;
            sdp::Info info;
            for (int r = 0; r < repeats; ++r) {
                const double c0 = cpuSeconds();
                info = sdp::solve(mp.problem, settings, ws, &sol);
                tc.push_back(cpuSeconds() - c0);
                t.push_back(info.solveTime);
            }
            times.push_back(median(t));
            cpuTimes.push_back(median(tc));
            iterations.push_back(info.iterations);
            ours.push_back(info.dualObjective);
            // The relaxation bounds h from above: its value must not be below h(true point).
            if (info.dualObjective + mp.objectiveConstant <
                mp.valueAtTruePoint - 1e-6 * (1.0 + std::abs(mp.valueAtTruePoint)))
                ++row.belowTruePoint;
            if (info.status == sdp::SOLVED) ++row.solved;
            else if (info.status == sdp::SOLVED_INACCURATE) ++row.inaccurate;
            else ++row.other;
            const std::string file = std::string(dir) + "/moment_" + variant + "_n" + std::to_string(cameras) + "_" +
                                     std::to_string(p) + ".txt";
            std::ofstream(file) << [&] {
                std::ostringstream os;
                sdptext::write(os, mp.problem);
                return os.str();
            }();
            files.push_back(file);
        }
        row.medianTime = median(times);
        row.medianCpu = median(cpuTimes);
        std::vector<double> sorted = times;
        std::sort(sorted.begin(), sorted.end());
        row.p90Time = sorted[std::min(sorted.size() - 1, static_cast<size_t>(0.9 * sorted.size()))];
        row.medianIterations = median(iterations);
        if (useClarabel) {
            const std::vector<ClarabelResult> cl = runClarabel(python, script, files, repeats);
            if (cl.size() == files.size()) {
                std::vector<double> ct, ci, cc;
                for (size_t p = 0; p < cl.size(); ++p) {
                    ct.push_back(cl[p].solveTime);
                    cc.push_back(cl[p].cpuTime);
                    ci.push_back(cl[p].iterations);
                    if (cl[p].status == "Solved") ++row.clarabelSolved;
                    const double diff = std::abs(ours[p] - cl[p].objective) /
                                        std::max(1.0, std::abs(cl[p].objective));
                    row.maxRelDiff = std::max(row.maxRelDiff, diff);
                    if (cl[p].status == "Solved") row.maxRelDiffSolved = std::max(row.maxRelDiffSolved, diff);
                }
                row.clarabelMedian = median(ct);
                row.clarabelIterations = median(ci);
                row.ratio = row.clarabelMedian / row.medianTime;
                row.clarabelCpuMedian = median(cc);
                row.cpuRatio = row.clarabelCpuMedian / row.medianCpu;
            } else {
                std::fprintf(stderr, "Clarabel run failed (%s %s); use --python or --no-clarabel\n",
                             python.c_str(), script.c_str());
                useClarabel = false;
            }
        }
        rows.push_back(row);
    }

    std::printf("Moment relaxations (Chesi 2014 shape), %d problems per size, median of %d solves "
                "each, one thread, direction %s, tolerance %g, NT fallback %s\n",
                problems, repeats, settings.direction == sdp::Direction::NT ? "NT" : "HKM",
                settings.tolerance, settings.ntFallback ? "on" : "off");
    std::printf("variant conditioned: the relaxation as the product poses it (normalized frame, "
                "re-centred and scaled); raw: the same shape in raw coordinates (ill-conditioned "
                "stress test)\n");
    std::printf("times: wall (median ms) and thread CPU (cpu ms) per solve; Clarabel: its reported solve "
                "time and its solve() CPU time; speedup = Clarabel / ours, wall and CPU; max|dobj| = "
                "largest relative difference of the optimal values, all problems / those Clarabel "
                "reports Solved (Cl.ok)\n");
    std::printf("%-12s %-2s %-4s %-8s %-9s %-9s %-9s %-5s %-7s %-10s %-10s %-5s %-5s %-8s %-8s %-8s %-8s\n",
                "variant", "n", "m", "blocks", "median ms", "p90 ms", "cpu ms", "iters",
                "ok/inac", "Clar. ms", "Clar. cpu", "Cl.it", "Cl.ok", "speedup", "cpu x", "max|dobj|", "(Cl.ok)");
    for (const Row& r : rows) {
        char blocks[32];
        std::snprintf(blocks, sizeof(blocks), "%d+%dx%d", r.momentBlock, r.localizingBlocks,
                      r.cameras + 4);
        char solved[32];
        std::snprintf(solved, sizeof(solved), "%d/%d%s", r.solved, r.inaccurate,
                      r.other ? ("/" + std::to_string(r.other) + "!").c_str() : "");
        char okDiff[32] = "-";
        if (r.clarabelSolved > 0) std::snprintf(okDiff, sizeof(okDiff), "%.1e", r.maxRelDiffSolved);
        std::printf("%-12s %-2d %-4d %-8s %-9.3f %-9.3f %-9.3f %-5.0f %-7s %-10.2f %-10.2f %-5.0f %-5d %-8.1f %-8.1f %-9.1e %-8s\n",
                    r.variant.c_str(), r.cameras, r.m, blocks, r.medianTime * 1e3,
                    r.p90Time * 1e3, r.medianCpu * 1e3, r.medianIterations, solved,
                    r.clarabelMedian * 1e3, r.clarabelCpuMedian * 1e3, r.clarabelIterations,
                    r.clarabelSolved, r.ratio, r.cpuRatio, r.maxRelDiff, okDiff);
        if (r.belowTruePoint)
            std::printf("  WARNING: %d bound(s) below the objective at the true point\n",
                        r.belowTruePoint);
    }
    std::ostringstream js;
    js << "{\"benchmark\": \"sdp_moment_relaxation\", \"direction\": \""
       << (settings.direction == sdp::Direction::NT ? "NT" : "HKM") << "\", \"tolerance\": "
       << settings.tolerance << ", \"nt_fallback\": " << (settings.ntFallback ? "true" : "false")
       << ", \"rows\": [";
    for (size_t i = 0; i < rows.size(); ++i) {
        const Row& r = rows[i];
        js << (i ? ", " : "") << "{\"variant\": \"" << r.variant << "\", \"cameras\": " << r.cameras << ", \"moments\": " << r.moments
           << ", \"m\": " << r.m << ", \"moment_block\": " << r.momentBlock
           << ", \"localizing_blocks\": " << r.localizingBlocks << ", \"problems\": " << r.problems
           << ", \"median_time_s\": " << r.medianTime << ", \"median_cpu_time_s\": " << r.medianCpu << ", \"p90_time_s\": " << r.p90Time
           << ", \"median_iterations\": " << r.medianIterations << ", \"solved\": " << r.solved
           << ", \"solved_inaccurate\": " << r.inaccurate << ", \"other\": " << r.other
           << ", \"clarabel_median_solve_time_s\": " << r.clarabelMedian
           << ", \"clarabel_median_cpu_time_s\": " << r.clarabelCpuMedian
           << ", \"speedup_vs_clarabel_cpu\": " << r.cpuRatio
           << ", \"max_rel_dual_objective_diff_clarabel_solved\": " << r.maxRelDiffSolved
           << ", \"clarabel_solved\": " << r.clarabelSolved
           << ", \"clarabel_median_iterations\": " << r.clarabelIterations
           << ", \"bounds_below_true_point\": " << r.belowTruePoint << ", \"speedup_vs_clarabel\": " << r.ratio
           << ", \"max_rel_dual_objective_diff\": " << r.maxRelDiff << "}";
    }
    js << "]}";
    std::printf("%s\n", js.str().c_str());
    if (!jsonPath.empty()) std::ofstream(jsonPath) << js.str() << "\n";
    std::printf("problem files: %s\n", dir);
    return 0;
}
