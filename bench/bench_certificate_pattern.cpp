// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1's decision on multipliers that vanish outside a pattern P (issue 28): the dense
// pair loop (lagrangianBoundWithMultipliers(), O(n^2) passes, dense n x n and 3n x 3n Cholesky)
// against lagrangianBoundWithPattern() (O(|P|) passes, envelope Cholesky in the pattern's
// elimination order) on the same multipliers: the weighted ones (weightedMultipliersAt()) masked
// to P, at METHOD_AUTO's local optimum of forward tracks. Per track-length bin and pattern: CPU
// time per call of each (alternated in rounds, the same calls), their ratio, which proof step
// decided (the 3n x 3n Cholesky dominates the dense cost), and how many outcomes differ in any
// bit (0 expected: certificate.hpp, lagrangianBoundWithPattern()).
//
//   bench_certificate_pattern [tracks=300] [seed=1] [--lens wide|fisheye|both] [--rays FILE] [--rounds R=5]
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "bench_clock.hpp"
#include "certificate.hpp"
#include "certificate_weighted.hpp"
#include "forward_tracks.hpp"
#include "multiplier_pattern.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

struct Call {
    detail::Rays rays;
    Eigen::Vector3d x;
    detail::MultiplierPattern pattern;
    std::vector<double> l;  //!< the weighted multipliers, zero outside the pattern
};

uint64_t bitsOf(double x) {
    uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

}  // namespace

int main(int argc, char** argv) {
    int tracks = 300, rounds = 5;
    uint64_t seed = 1;
    std::string lensArg = "both", raysFile;
    int positional = 0;
    for (int a = 1; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--lens") && a + 1 < argc) lensArg = argv[++a];
        else if (!std::strcmp(argv[a], "--rays") && a + 1 < argc) raysFile = argv[++a];
        else if (!std::strcmp(argv[a], "--rounds") && a + 1 < argc) rounds = std::atoi(argv[++a]);
        else if (positional == 0) tracks = std::atoi(argv[a]), ++positional;
        else seed = std::strtoull(argv[a], nullptr, 10), ++positional;
    }
    std::vector<forward_tracks::Track> source;
    if (!raysFile.empty()) {
        if (!forward_tracks::readRaysFile(raysFile, &source)) {
            std::fprintf(stderr, "bench_certificate_pattern: cannot read %s\n", raysFile.c_str());
            return 1;
        }
        if (static_cast<int>(source.size()) > tracks) source.resize(tracks);
    } else {
        forward_tracks::Settings s;
        for (int k = 0; k < tracks; ++k) {
            const int lens = lensArg == "wide" ? 0 : lensArg == "fisheye" ? 1 : k % 2;
            source.push_back(forward_tracks::makeTrack(s, lens, seed, k));
        }
    }
    // METHOD_AUTO's local optimum on the normalized rays and the weighted multipliers there.
    struct Point {
        detail::Rays rays;
        Eigen::Vector3d x;
        std::vector<double> l;
    };
    std::vector<Point> points;
    for (const forward_tracks::Track& t : source) {
        detail::PointProblem unit;
        if (!detail::makeProblem(forward_tracks::raysOf(t), 1e-6, 1e6, &unit)) continue;
        const int n = unit.rays.size();
        if (n < 10 || n > 40) continue;
        detail::AutoOptions o;
        o.useSdp = false;
        Point p;
        p.rays = unit.rays;
        p.x = detail::solveAuto(unit, detail::solveAlgebraic(unit, 1e-12).point, o, nullptr).point;
        if (!detail::weightedMultipliersAt(p.rays, p.x, &p.l)) continue;
        points.push_back(p);
    }
    const int bins[3][2] = {{10, 15}, {16, 25}, {26, 40}};
    const int patterns[3][2] = {{1, 1}, {2, 1}, {4, 2}};
    const detail::CertificateOptions options;
    const char* proofName[] = {"none", "fG", "G", "CW", "cmpChol", "3nChol"};
    std::printf("bench_certificate_pattern: %zu points (n 10-40), %d rounds alternated, CPU time per call\n", points.size(),
                rounds);
    std::printf("%-7s %-6s %6s %8s %12s %12s %8s %7s %6s  %s\n", "n", "(b,k)", "calls", "|P|/all", "dense us", "pattern us",
                "ratio", "differ", "cert", "proof steps (dense)");
    for (const auto& bin : bins) {
        for (const auto& bk : patterns) {
            std::vector<Call> calls;
            double pairShare = 0.0;
            for (const Point& p : points) {
                const int n = p.rays.size();
                if (n < bin[0] || n > bin[1]) continue;
                Call c;
                c.rays = p.rays;
                c.x = p.x;
                c.pattern = detail::bandPlusHubsPattern(p.rays, bk[0], bk[1]);
                c.l.assign(p.l.size(), 0.0);
                for (int i = 0; i < n; ++i)
                    for (int j = 0; j < n; ++j)
                        if (c.pattern.has(i, j)) c.l[static_cast<size_t>(i) * n + j] = p.l[static_cast<size_t>(i) * n + j];
                pairShare += c.pattern.pairCount() / (0.5 * n * (n - 1));
                calls.push_back(c);
            }
            if (calls.empty()) continue;
            const int count = static_cast<int>(calls.size());
            // Outcomes: the proof steps and any differing bit.
            int differ = 0, steps[6] = {}, certified = 0;
            for (const Call& c : calls) {
                detail::CertificateStats ds, ps;
                const detail::CertificateBound d = detail::lagrangianBoundWithMultipliers(c.rays, c.x, c.l.data(), options, &ds);
                const detail::CertificateBound q = detail::lagrangianBoundWithPattern(c.rays, c.x, c.l.data(), c.pattern, options, &ps);
                ++steps[ds.shiftProof];
                certified += d.certified;
                differ += d.certified != q.certified || bitsOf(d.residualLowerBound) != bitsOf(q.residualLowerBound) ||
                          bitsOf(ds.lambdaLowerBound) != bitsOf(ps.lambdaLowerBound) ||
                          bitsOf(ds.kktResidual) != bitsOf(ps.kktResidual) || ds.shiftProof != ps.shiftProof;
            }
            double dense = 0.0, pattern = 0.0, sink = 0.0;
            for (int r = 0; r < rounds; ++r) {
                dense += cpuSecondsPerCall(count, 0.05, [&](int i) {
                    const Call& c = calls[i];
                    sink += detail::lagrangianBoundWithMultipliers(c.rays, c.x, c.l.data(), options).residualLowerBound;
                });
                pattern += cpuSecondsPerCall(count, 0.05, [&](int i) {
                    const Call& c = calls[i];
                    sink += detail::lagrangianBoundWithPattern(c.rays, c.x, c.l.data(), c.pattern, options).residualLowerBound;
                });
            }
            char bkName[16], binName[16], stepText[128];
            std::snprintf(bkName, sizeof bkName, "(%d,%d)", bk[0], bk[1]);
            std::snprintf(binName, sizeof binName, "%d-%d", bin[0], bin[1]);
            int at = 0;
            stepText[0] = '\0';
            for (int s = 0; s < 6; ++s)
                if (steps[s]) at += std::snprintf(stepText + at, sizeof stepText - at, "%s %d  ", proofName[s], steps[s]);
            std::printf("%-7s %-6s %6d %8.2f %12.2f %12.2f %8.2f %7d %6d  %s%s\n", binName, bkName, count, pairShare / count,
                        1e6 * dense / rounds, 1e6 * pattern / rounds, dense / pattern, differ, certified, stepText,
                        std::isnan(sink) ? "" : "");
        }
    }
    return 0;
}
