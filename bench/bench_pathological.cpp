// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Settings and inputs that could make one triangulate() call pathologically slow (issue 15 item 5):
// the worst and median time per point of each, at n = 4, 8, 16 views, on the synthetic protocol
// (noisy, with outliers) and on hostile geometries. Prints a table and, with --json=FILE, JSON.
//   build/bench/bench_pathological [--instances=N] [--views=4,8,16] [--json=FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

struct Setting {
    const char* name;
    std::function<void(ft::TriangulationParams&)> apply;
};

// One line per suspicious setting (the defaults first: the baseline).
const std::vector<Setting> kSettings = {
    {"defaults", [](ft::TriangulationParams&) {}},
    {"localMaxIterations=1", [](ft::TriangulationParams& p) { p.localMaxIterations = 1; }},
    {"localMaxIterations=3", [](ft::TriangulationParams& p) { p.localMaxIterations = 3; }},
    {"localMaxIterations=10", [](ft::TriangulationParams& p) { p.localMaxIterations = 10; }},
    {"localMaxIterations=1e6", [](ft::TriangulationParams& p) { p.localMaxIterations = 1000000; }},
    {"localXtolRel=1e-300", [](ft::TriangulationParams& p) { p.localXtolRel = 1e-300; }},
    {"localXtolRel=1e-2", [](ft::TriangulationParams& p) { p.localXtolRel = 1e-2; }},
    {"sdpMaxIterations=1e6", [](ft::TriangulationParams& p) { p.sdpMaxIterations = 1000000; }},
    {"sdpTolerance=1e-12", [](ft::TriangulationParams& p) { p.sdpTolerance = 1e-12; }},
    {"certRelTol=0,certAbsTol=0", [](ft::TriangulationParams& p) { p.certRelTol = 0, p.certAbsTol = 0; }},
    {"maxDistanceRel=1e300", [](ft::TriangulationParams& p) { p.maxDistanceRel = 1e300; }},
    {"maxDistanceRel=1e-5", [](ft::TriangulationParams& p) { p.maxDistanceRel = 1e-5; }},
    {"minDistanceRel=0.5", [](ft::TriangulationParams& p) { p.minDistanceRel = 0.5; }},
    {"minDistanceRel=0", [](ft::TriangulationParams& p) { p.minDistanceRel = 0; }},
    {"degenerateTol=0", [](ft::TriangulationParams& p) { p.degenerateTol = 0; }},
    {"sdpSparse", [](ft::TriangulationParams& p) { p.sdpSparse = true; }},
    {"localMaxIterations=1,sdpMaxIterations=1e6",
     [](ft::TriangulationParams& p) { p.localMaxIterations = 1, p.sdpMaxIterations = 1000000; }},
    // The extremes TriangulationParams::check() accepts (every one must stay within the bound).
    {"localMaxIterations=1e5", [](ft::TriangulationParams& p) { p.localMaxIterations = 100000; }},
    {"localMaxIterations=1e5,localXtolRel=1e-300",
     [](ft::TriangulationParams& p) { p.localMaxIterations = 100000, p.localXtolRel = 1e-300; }},
    {"sdpMaxIterations=500", [](ft::TriangulationParams& p) { p.sdpMaxIterations = 500; }},
    {"sdpMaxIterations=500,sdpTolerance=1e-12",
     [](ft::TriangulationParams& p) { p.sdpMaxIterations = 500, p.sdpTolerance = 1e-12; }},
    {"sdpTolerance=1e-3", [](ft::TriangulationParams& p) { p.sdpTolerance = 1e-3; }},
    {"maxDistanceRel=1e12", [](ft::TriangulationParams& p) { p.maxDistanceRel = 1e12; }},
    {"maxDistanceRel=10", [](ft::TriangulationParams& p) { p.maxDistanceRel = 10; }},
    {"minDistanceRel=1e-2", [](ft::TriangulationParams& p) { p.minDistanceRel = 1e-2; }},
    {"minDistanceRel=1e-12", [](ft::TriangulationParams& p) { p.minDistanceRel = 1e-12; }},
    {"degenerateTol=0.999", [](ft::TriangulationParams& p) { p.degenerateTol = 0.999; }},
    {"certRelTol=0.999", [](ft::TriangulationParams& p) { p.certRelTol = 0.999; }},
    {"maxAngularError=0.05", [](ft::TriangulationParams& p) { p.maxAngularError = 0.05; }},
    {"maxAngularError=1.5,consensusMaxProofViews=64",
     [](ft::TriangulationParams& p) { p.maxAngularError = 1.5, p.consensusMaxProofViews = 64; }},
    {"maxAngularError=0.05,inlierRule=AT_POINT",
     [](ft::TriangulationParams& p) { p.maxAngularError = 0.05, p.inlierRule = ft::INLIERS_AT_POINT; }},
    {"maxAngularError=0.05,inlierRule=AT_POINT_MSAC",
     [](ft::TriangulationParams& p) { p.maxAngularError = 0.05, p.inlierRule = ft::INLIERS_AT_POINT_MSAC; }},
    {"maxAngularError=0.5,inlierRule=AT_POINT_MSAC",
     [](ft::TriangulationParams& p) { p.maxAngularError = 0.5, p.inlierRule = ft::INLIERS_AT_POINT_MSAC; }},
    {"minTriangulationAngle=3", [](ft::TriangulationParams& p) { p.minTriangulationAngle = 3.0; }},
    {"sdpSparse,sdpMaxIterations=500,sdpTolerance=1e-12",
     [](ft::TriangulationParams& p) { p.sdpSparse = true, p.sdpMaxIterations = 500, p.sdpTolerance = 1e-12; }},
    {"all slow: local 10, sdp 500 at 1e-12, rho 1e12, eps 1e-2",
     [](ft::TriangulationParams& p) {
         p.localMaxIterations = 10, p.sdpMaxIterations = 500, p.sdpTolerance = 1e-12, p.maxDistanceRel = 1e12,
         p.minDistanceRel = 1e-2;
     }},
};

// The per-point bound of issue 15 item 5: about a second at n <= 16 with any valid settings.
constexpr double kBoundMs = 1000.0;

struct Scene {
    std::vector<ft::Camera> cameras;
    std::vector<cv::Vec2d> pixels;
};

// One line per input family: the protocol (noise, outliers, wide lens) and hostile geometries.
using Family = std::function<Scene(int n, int k)>;
Scene protocol(int n, int k, double noise, bool outlier, double xi, double fov) {
    ft::SyntheticSettings s;
    s.numCameras = n, s.imageNoise = noise, s.calibrationError = 1.0, s.outlier = outlier;
    s.xi = xi, s.maxRayAngleDeg = fov, s.seed = 1515;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
    return {inst.cameras, inst.imagePoints};
}
const std::vector<std::pair<const char*, Family>> kFamilies = {
    {"protocol", [](int n, int k) { return protocol(n, k, 1.0, false, 0.5, 90); }},
    {"outlier+noise20", [](int n, int k) { return protocol(n, k, 20.0, true, 0.5, 90); }},
    {"wide xi=1.5", [](int n, int k) { return protocol(n, k, 5.0, false, 1.5, 120); }},
    {"same pixel", [](int n, int k) {  // every view sees (about) view 0's pixel: rays that nearly meet nowhere
         Scene s = protocol(n, k, 0.0, false, 0.5, 90);
         for (size_t i = 0; i < s.pixels.size(); ++i) s.pixels[i] = s.pixels[0] + cv::Vec2d(1e-3 * i, 0);
         return s;
     }},
    {"diverging", [](int n, int k) {  // pixels at the image corners: rays that do not meet in front
         Scene s = protocol(n, k, 0.0, false, 0.5, 90);
         for (size_t i = 0; i < s.pixels.size(); ++i) s.pixels[i] = cv::Vec2d(i % 2 ? 50 : 1150, (i / 2) % 2 ? 50 : 750);
         return s;
     }},
};

// CPU time of this thread in ms. The machine this runs on is shared (load 10 on 2 cores is
// common), so wall time is several times the work; the bound is checked on CPU time, and the
// worst wall time is printed beside it.
double cpuMs() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * t.tv_sec + 1e-6 * t.tv_nsec;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    const cv::CommandLineParser cl(argc, argv, "{instances|10|}{views|4,8,16|}{json||}{methods|AUTO,SDP|}{help h||}");
    if (cl.has("help")) {
        std::printf("bench_pathological [--instances=N] [--views=4,8,16] [--methods=AUTO,SDP] [--json=FILE]\n");
        return 0;
    }
    const int instances = cl.get<int>("instances");
    std::vector<int> views;
    {
        std::string s = cl.get<std::string>("views");
        for (size_t a = 0; a <= s.size();) {
            const size_t b = std::min(s.find(',', a), s.size());
            if (b > a) views.push_back(std::stoi(s.substr(a, b - a)));
            a = b + 1;
        }
    }
    std::vector<int> methods;
    {
        const std::string m = cl.get<std::string>("methods");
        for (int code : {ft::METHOD_ALGEBRAIC, ft::METHOD_LOCAL, ft::METHOD_SDP, ft::METHOD_AUTO})
            if (m.find(ft::methodToString(code)) != std::string::npos) methods.push_back(code);
    }
    std::FILE* json = cl.get<std::string>("json").empty() ? nullptr : std::fopen(cl.get<std::string>("json").c_str(), "w");
    if (json) std::fprintf(json, "[\n");
    bool firstJson = true;
    // Per setting: the worst time per point over every method, input and n where the setting is
    // valid (settings that check() refuses throw before any solve: no time to bound).
    std::vector<std::pair<double, std::string>> worstOf(kSettings.size(), {0.0, std::string("refused")});
    // Warm-up: the per-thread relaxation structures of every shape, built once per thread (their
    // construction is a one-time cost, reported separately).
    {
        const double c0 = cpuMs();
        for (int method : methods)
            for (int n : views) {
                const Scene s = kFamilies[3].second(n, 1);  // same pixel (instance 1 is feasible): every stage runs
                for (bool sparse : {false, true}) {
                    ft::TriangulationParams p;
                    p.method = method, p.sdpSparse = sparse;
                    ft::triangulate(s.cameras, s.pixels, p);
                }
            }
        std::printf("warm-up (relaxation structures of every shape, once per thread): %.1f ms CPU\n", cpuMs() - c0);
    }
    std::printf("%-42s %-6s %-16s %3s %10s %10s %10s %5s %8s  %s\n", "setting", "method", "input", "n", "median ms",
                "worst ms", "wall ms", "at k", "iters", "statuses");
    std::printf("(median and worst: CPU time per point; wall: the worst instance's wall time)\n");
    for (size_t si = 0; si < kSettings.size(); ++si)
        for (int method : methods)
            for (const auto& family : kFamilies)
                for (int n : views) {
                    const Setting& setting = kSettings[si];
                    std::vector<double> ms, wallMs;
                    std::map<std::string, int> statuses;
                    int worstIters = 0;
                    bool threw = false;
                    std::vector<bool> solved;  // per instance: not refused
                    for (int k = 0; k < instances; ++k) {
                        const Scene s = family.second(n, k);
                        ft::TriangulationParams p;
                        p.method = method;
                        setting.apply(p);
                        const auto t0 = std::chrono::steady_clock::now();
                        const double c0 = cpuMs();
                        try {
                            const ft::TriangulationResult r = ft::triangulate(s.cameras, s.pixels, p);
                            ++statuses[ft::statusToString(r.status)];
                            worstIters = std::max(worstIters, r.iterations);
                            solved.push_back(true);
                        } catch (const std::exception& e) {
                            threw = true;
                            solved.push_back(false);
                            ++statuses[dynamic_cast<const cv::Exception*>(&e) ? "cv::Exception" : "std::exception"];
                        }
                        ms.push_back(cpuMs() - c0);
                        wallMs.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
                    }
                    std::string st;
                    for (const auto& kv : statuses) st += kv.first + ":" + std::to_string(kv.second) + " ";
                    const auto worstAt = std::max_element(ms.begin(), ms.end());
                    const double worst = *worstAt;
                    std::printf("%-42s %-6s %-16s %3d %10.3f %10.3f %10.3f %5d %8d  %s%s\n", setting.name,
                                ft::methodToString(method), family.first, n, median(ms), worst, wallMs[worstAt - ms.begin()],
                                static_cast<int>(worstAt - ms.begin()), worstIters,
                                st.c_str(), worst > kBoundMs ? " <-- over 1 s" : "");
                    for (size_t k = 0; k < ms.size(); ++k)
                        if (solved[k] && (ms[k] >= worstOf[si].first || worstOf[si].second == "refused")) {
                            char where[96];
                            std::snprintf(where, sizeof where, "%s %s n=%d k=%d", ft::methodToString(method),
                                          family.first, n, static_cast<int>(k));
                            worstOf[si] = {std::max(ms[k], worstOf[si].first), where};
                        }
                    std::fflush(stdout);
                    if (json) {
                        std::fprintf(json, "%s  {\"setting\": \"%s\", \"method\": \"%s\", \"input\": \"%s\", \"n\": %d, "
                                           "\"median_cpu_ms\": %.4f, \"worst_cpu_ms\": %.4f, \"worst_wall_ms\": %.4f, "
                                           "\"worst_instance\": %d, \"worst_iterations\": %d, \"threw\": %s}",
                                     firstJson ? "" : ",\n", setting.name, ft::methodToString(method), family.first, n,
                                     median(ms), worst, wallMs[worstAt - ms.begin()], static_cast<int>(worstAt - ms.begin()),
                                     worstIters,
                                     threw ? "true" : "false");
                        firstJson = false;
                    }
                }
    std::printf("\nworst CPU time per point of each setting (where check() accepts it; bound %.0f ms):\n", kBoundMs);
    bool allPass = true;
    for (size_t si = 0; si < kSettings.size(); ++si) {
        const bool refused = worstOf[si].second == "refused";
        const bool pass = refused || worstOf[si].first <= kBoundMs;
        allPass = allPass && pass;
        std::printf("%-52s %10.3f ms  %-36s %s\n", kSettings[si].name, worstOf[si].first, worstOf[si].second.c_str(),
                    refused ? "refused by check()" : pass ? "PASS" : "FAIL");
    }
    std::printf("%s: every valid setting within %.0f ms CPU per point at n in {%s}\n", allPass ? "PASS" : "FAIL", kBoundMs,
                cl.get<std::string>("views").c_str());
    if (json) {
        std::fprintf(json, "\n]\n");
        std::fclose(json);
    }
    return 0;
}
