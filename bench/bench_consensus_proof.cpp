// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// What the maximality proof of outlier handling costs (prints figures; not a test). On the
// protocol of test_consensus.cpp (1 px inliers, k views moved by 40-300 px, 2-degree threshold):
//  - default: per (n, k) of bench_consensus.py, the time per track of triangulateRays with the
//    proof off (consensusMaxProofViews = 0) and on (12), in one run, and the cone solves per
//    track of the proof;
//  - `worst`: the heavy cells (n = 12, 16, 20 with n/2 to n - 3 outliers) with the proof limit
//    raised to n: mean and worst time per track, proven share.
//     build/bench/bench_consensus_proof
//     build/bench/bench_consensus_proof worst
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "opencv2/fisheyetri.hpp"
#include "internal.hpp"

namespace ft = cv::fisheyetri;
namespace d = cv::fisheyetri::detail;

namespace {

constexpr double kTau = 2.0 * M_PI / 180.0;

struct Track {
    cv::Mat centers, bearings;
};

// The track of test_consensus.cpp's makeTrack (same seeds).
bool makeTrack(int n, int k, int index, Track* t) {
    ft::SyntheticSettings s;
    s.numCameras = n;
    s.imageNoise = 1.0;
    s.seed = 1300 + 97 * n + k;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, index);
    ft::SyntheticRandom rng(s.seed + 1, index);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(rng.uniform() * (i + 1))]);
    std::vector<bool> outlier(n, false);
    for (int j = 0; j < k; ++j) outlier[order[j]] = true;
    t->centers = cv::Mat(n, 3, CV_64F);
    t->bearings = cv::Mat(n, 3, CV_64F);
    for (int i = 0; i < n; ++i) {
        cv::Vec3d b;
        bool lifted = false;
        for (int attempt = 0; attempt < 50 && !lifted; ++attempt) {
            cv::Vec2d uv = inst.imagePoints[i];
            if (outlier[i]) {
                const double r = rng.uniform(40.0, 300.0), a = rng.uniform(0.0, 2.0 * M_PI);
                uv += cv::Vec2d(r * std::cos(a), r * std::sin(a));
            }
            lifted = inst.cameras[i].liftPixel(uv, b) == ft::LIFT_OK;
        }
        if (!lifted) return false;
        const cv::Vec3d w = inst.cameras[i].R_world_from_cam() * b, c = inst.cameras[i].center();
        for (int q = 0; q < 3; ++q) t->centers.at<double>(i, q) = c[q], t->bearings.at<double>(i, q) = w[q];
    }
    return true;
}

std::vector<Track> tracks(int n, int k, int count) {
    std::vector<Track> out;
    for (int i = 0; i < count; ++i) {
        Track t;
        if (makeTrack(n, k, i, &t)) out.push_back(t);
    }
    return out;
}

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void heavyCells() {
    for (int n : {12, 16, 20})
        for (int k : {n / 2, n - 4, n - 3}) {
            const std::vector<Track> ts = tracks(n, k, 20);
            ft::TriangulationParams p;
            p.maxAngularError = kTau;
            p.consensusMaxProofViews = n;
            int proven = 0;
            double worst = 0.0;
            const auto t0 = std::chrono::steady_clock::now();
            for (const Track& t : ts) {
                const auto a = std::chrono::steady_clock::now();
                proven += ft::triangulateRays(t.centers, t.bearings, p).consensusProven;
                worst = std::max(worst, seconds(a));
            }
            std::printf("n %2d k %2d (proof limit n): mean %.2f ms, worst %.2f ms, proven %d/%zu\n", n, k,
                        1e3 * seconds(t0) / ts.size(), 1e3 * worst, proven, ts.size());
        }
}

void protocolCells() {
    for (int n : {5, 8, 12})
        for (int k = 1; k <= 4; ++k) {
            if (n == 5 && k > 2) continue;
            const std::vector<Track> ts = tracks(n, k, 100);
            double perTrack[2];
            int proven = 0;
            for (int on = 0; on < 2; ++on) {
                ft::TriangulationParams p;
                p.maxAngularError = kTau;
                p.consensusMaxProofViews = on ? 12 : 0;
                const auto t0 = std::chrono::steady_clock::now();
                for (int rep = 0; rep < 3; ++rep)
                    for (const Track& t : ts) {
                        const ft::TriangulationResult r = ft::triangulateRays(t.centers, t.bearings, p);
                        if (on && rep == 0) proven += r.consensusProven;
                    }
                perTrack[on] = seconds(t0) / (3 * ts.size());
            }
            // The proof's cone solves, from the consensus search itself.
            long solves = 0;
            d::ConeWorkspace ws;
            for (const Track& t : ts) {
                d::Rays rays;
                for (int i = 0; i < n; ++i) {
                    rays.centers.emplace_back(t.centers.ptr<double>(i)[0], t.centers.ptr<double>(i)[1],
                                              t.centers.ptr<double>(i)[2]);
                    rays.bearings.push_back(Eigen::Vector3d(t.bearings.ptr<double>(i)[0], t.bearings.ptr<double>(i)[1],
                                                            t.bearings.ptr<double>(i)[2])
                                                .normalized());
                }
                d::PointProblem problem;
                const ft::TriangulationParams p;
                if (!d::makeProblem(rays, p.minDistanceRel, p.maxDistanceRel, &problem)) continue;
                d::ConsensusOptions co;
                co.tau = kTau;
                co.maxProofViews = 12;
                solves += d::findConsensus(problem, co, &ws).coneSolves;
            }
            std::printf("n %2d k %d: proof off %.1f us, on %.1f us per track (on/off %.2f), %.2f cone solves per "
                        "track, proven %d/%zu\n",
                        n, k, 1e6 * perTrack[0], 1e6 * perTrack[1], perTrack[1] / perTrack[0],
                        static_cast<double>(solves) / ts.size(), proven, ts.size());
        }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "worst") == 0) heavyCells();
    else protocolCells();
    return 0;
}
