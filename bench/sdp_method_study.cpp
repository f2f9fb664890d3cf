// Study of METHOD_SDP on the papers' protocol (prints figures; not a test):
// exact rate, how often each extraction certifies by itself (before any polish), dense vs sparse
// tightness, and the median time per point.
//
//   sdp_method_study [--systems=500] [--seed=2014]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "algebraic.hpp"
#include "local_refine.hpp"
#include "opencv2/fisheyetri.hpp"
#include "observations.hpp"
#include "rays.hpp"
#include "sdp_method.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

struct Tally {
    int systems = 0, exact = 0, momentsAlone = 0, eigenvectorAlone = 0, solved = 0;
    std::vector<double> ms;
};

detail::Rays unitRays(const ft::SyntheticInstance& inst) {
    detail::Rays rays;
    detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
    return detail::normalized(rays, detail::normalizationOf(rays));
}

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    cv::CommandLineParser cli(argc, argv, "{systems | 500 | systems per cell}{seed | 2014 | generator seed}");
    const int systems = cli.get<int>("systems");
    const uint64_t seed = static_cast<uint64_t>(cli.get<double>("seed"));
    std::printf("METHOD_SDP study, %d systems per cell, seed %llu; 'alone' = the raw extracted point passes the\n"
                "Theorem 2 test without polish (moments: first-order moments; eigvec: smallest Gram eigenvector)\n\n",
                systems, static_cast<unsigned long long>(seed));
    std::printf("%-6s %2s %-22s %8s %10s %10s %8s %10s\n", "relax", "n", "cell", "exact%", "moments%", "eigvec%", "solved%", "median ms");
    struct CellSpec {
        const char* name;
        double eta, ce;
        bool outlier;
    };
    const CellSpec cells[] = {{"eta_IN=1", 1.0, 0.0, false}, {"eta_CE=1", 0.0, 1.0, false},
                              {"eta_IN=1,eta_CE=1", 1.0, 1.0, false}, {"outlier,eta_IN=1", 1.0, 0.0, true}};
    detail::SdpTriangulator triangulator;
    for (bool sparse : {false, true}) {
        for (int n : {2, 3, 4}) {
            for (const CellSpec& cell : cells) {
                if (cell.outlier && n != 4) continue;
                ft::SyntheticSettings s;
                s.numCameras = n;
                s.imageNoise = cell.eta;
                s.calibrationError = cell.ce;
                s.outlier = cell.outlier;
                s.seed = seed;
                Tally t;
                detail::SdpOptions options;
                options.sparse = sparse;
                for (int k = 0; k < systems; ++k) {
                    const detail::Rays rays = unitRays(ft::makeSyntheticInstance(s, static_cast<uint64_t>(k)));
                    const detail::AlgebraicSolution alg = detail::solveAlgebraic(rays, 1e-12);
                    const detail::LocalSolution local = detail::refineLocal(rays, alg.point, detail::LocalOptions());
                    const auto t0 = std::chrono::steady_clock::now();
                    const detail::SdpOutcome out = triangulator.solve(rays, local.point, options);
                    t.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
                    ++t.systems;
                    t.exact += out.exact;
                    t.solved += out.info.status == cv::fisheyetri::sdp::SOLVED;
                    t.momentsAlone += detail::certifies(out.fromMoments.residual, out.fromMoments.feasible, out.residualLowerBound, options);
                    t.eigenvectorAlone += detail::certifies(out.fromEigenvector.residual, out.fromEigenvector.feasible, out.residualLowerBound, options);
                }
                std::printf("%-6s %2d %-22s %8.1f %10.1f %10.1f %8.1f %10.3f\n", sparse ? "sparse" : "dense", n, cell.name,
                            100.0 * t.exact / t.systems, 100.0 * t.momentsAlone / t.systems,
                            100.0 * t.eigenvectorAlone / t.systems, 100.0 * t.solved / t.systems, median(t.ms));
                std::fflush(stdout);
            }
        }
    }
    return 0;
}
