// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The inverse-depth certificate alone (certificate_inverse_depth.hpp), timed per track-length bin:
// on the forward-motion tracks of bench_forward (both lenses) or on the tracks of a rays file
// (--rays FILE, bench/forward_tracks.hpp's format), each at METHOD_AUTO's local optimum on all
// its views (no consensus, no other certificate). Prints per bin: tracks, proved, mean and worst
// CPU per call, the mean number of boxes of step (4), the most boxes a proved point needed and the
// mean CPU of the calls that prove nothing. Built against an older library it
// measures the same calls (only the public detail API is used), so two builds can be compared.
//
// Usage: bench_inverse_depth [tracks=1000] [seed=1] [--rays FILE] [--reps R (default 5)]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate.hpp"
#include "certificate_inverse_depth.hpp"
#include "forward_tracks.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

double cpuSeconds() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Bin {
    int lo, hi;
    int tracks = 0, proved = 0;
    double total = 0.0, worst = 0.0, failedTotal = 0.0;
    long boxes = 0;
    int mostBoxesProved = 0;
};

}  // namespace

int main(int argc, char** argv) {
    int tracks = 1000, reps = 5, positional = 0;
    uint64_t seed = 1;
    std::string raysFile;
    for (int a = 1; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--rays") && a + 1 < argc) raysFile = argv[++a];
        else if (!std::strcmp(argv[a], "--reps") && a + 1 < argc) reps = std::max(1, std::atoi(argv[++a]));
        else if (positional == 0) tracks = std::atoi(argv[a]), ++positional;
        else seed = std::strtoull(argv[a], nullptr, 10), ++positional;
    }
    std::vector<forward_tracks::Track> all;
    if (!raysFile.empty()) {
        if (!forward_tracks::readRaysFile(raysFile, &all)) {
            std::fprintf(stderr, "bench_inverse_depth: cannot read %s\n", raysFile.c_str());
            return 1;
        }
    } else {
        forward_tracks::Settings s;
        for (int k = 0; k < tracks; ++k) all.push_back(forward_tracks::makeTrack(s, k % 2, seed, k));
    }
    std::vector<Bin> bins = {{3, 4}, {5, 9}, {10, 15}, {16, 25}, {26, 40}, {41, 1 << 30}};
    Bin sum{3, 1 << 30};
    for (const forward_tracks::Track& t : all) {
        const detail::Rays rays = forward_tracks::raysOf(t);
        if (rays.size() < 3) continue;
        detail::PointProblem p;
        if (!detail::makeProblem(rays, 1e-6, 1e6, &p)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(p, 1e-12);
        detail::AutoOptions o;
        o.useSdp = o.useWeightedLagrangian = o.useConvexity = o.useLagrangian = o.useInverseDepth = false;
        const detail::Estimate e = detail::solveAuto(p, x0.point, o, nullptr);
        if (!e.feasible) continue;
        detail::InverseDepthStats st;
        bool proved = false;
        const double c0 = cpuSeconds();
        for (int r = 0; r < reps; ++r) proved = detail::inverseDepthBoundAt(p.rays, e.point, detail::CertificateOptions(), &st).certified;
        const double us = 1e6 * (cpuSeconds() - c0) / reps;
        for (Bin* b : {&sum, static_cast<Bin*>(nullptr)}) {
            if (!b) {
                for (Bin& c : bins)
                    if (p.rays.size() >= c.lo && p.rays.size() <= c.hi) b = &c;
                if (!b) continue;
            }
            ++b->tracks;
            b->proved += proved;
            b->total += us;
            b->worst = std::max(b->worst, us);
            b->boxes += st.boxesTested;
            if (proved) b->mostBoxesProved = std::max(b->mostBoxesProved, st.boxesTested);
            else b->failedTotal += us;
        }
    }
    std::printf("bench_inverse_depth: %s, %d calls per track, thread CPU\n",
                raysFile.empty() ? "forward-motion tracks (both lenses)" : raysFile.c_str(), reps);
    std::printf("  views  tracks  proved   mean us  worst us  boxes  most boxes (proved)  unproved: mean us\n");
    bins.push_back(sum);
    for (const Bin& b : bins) {
        if (!b.tracks) continue;
        char range[32];
        if (b.hi >= (1 << 30)) std::snprintf(range, sizeof range, "%d+", b.lo);
        else std::snprintf(range, sizeof range, "%d-%d", b.lo, b.hi);
        std::printf("  %6s %7d %7d %9.1f %9.1f %6.2f %20d %18.1f\n", range, b.tracks, b.proved, b.total / b.tracks, b.worst,
                    static_cast<double>(b.boxes) / b.tracks, b.mostBoxesProved,
                    b.tracks > b.proved ? b.failedTotal / (b.tracks - b.proved) : 0.0);
    }
    return 0;
}
