// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Settings and inputs that could make one triangulate() call pathologically slow (issue 15 item 5):
// the worst and median time per point of each, at n = 4, 8, 16 views, on the synthetic protocol
// (noisy, with outliers) and on hostile geometries. Prints a table and, with --json=FILE, JSON.
//   build/bench/bench_pathological [--instances=N] [--views=4,8,16] [--json=FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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
};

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
    std::printf("%-42s %-6s %-16s %3s %10s %10s %5s %8s  %s\n", "setting", "method", "input", "n", "median ms", "worst ms",
                "at k", "iters", "statuses");
    for (const Setting& setting : kSettings)
        for (int method : methods)
            for (const auto& family : kFamilies)
                for (int n : views) {
                    if (method == ft::METHOD_SDP && n > 8 && std::string(setting.name) != "sdpSparse") continue;
                    std::vector<double> ms;
                    std::map<std::string, int> statuses;
                    int worstIters = 0;
                    bool threw = false;
                    for (int k = 0; k < instances; ++k) {
                        const Scene s = family.second(n, k);
                        ft::TriangulationParams p;
                        p.method = method;
                        setting.apply(p);
                        const auto t0 = std::chrono::steady_clock::now();
                        try {
                            const ft::TriangulationResult r = ft::triangulate(s.cameras, s.pixels, p);
                            ++statuses[ft::statusToString(r.status)];
                            worstIters = std::max(worstIters, r.iterations);
                        } catch (const std::exception& e) {
                            threw = true;
                            ++statuses[dynamic_cast<const cv::Exception*>(&e) ? "cv::Exception" : "std::exception"];
                        }
                        ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
                    }
                    std::string st;
                    for (const auto& kv : statuses) st += kv.first + ":" + std::to_string(kv.second) + " ";
                    const auto worstAt = std::max_element(ms.begin(), ms.end());
                    const double worst = *worstAt;
                    std::printf("%-42s %-6s %-16s %3d %10.3f %10.3f %5d %8d  %s%s\n", setting.name, ft::methodToString(method),
                                family.first, n, median(ms), worst, static_cast<int>(worstAt - ms.begin()), worstIters,
                                st.c_str(), worst > 1000.0 ? " <-- over 1 s" : "");
                    std::fflush(stdout);
                    if (json) {
                        std::fprintf(json, "%s  {\"setting\": \"%s\", \"method\": \"%s\", \"input\": \"%s\", \"n\": %d, "
                                           "\"median_ms\": %.4f, \"worst_ms\": %.4f, \"worst_instance\": %d, \"worst_iterations\": %d, "
                                           "\"threw\": %s}",
                                     firstJson ? "" : ",\n", setting.name, ft::methodToString(method), family.first, n,
                                     median(ms), worst, static_cast<int>(worstAt - ms.begin()), worstIters,
                                     threw ? "true" : "false");
                        firstJson = false;
                    }
                }
    if (json) {
        std::fprintf(json, "\n]\n");
        std::fclose(json);
    }
    return 0;
}
