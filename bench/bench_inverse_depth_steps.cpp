// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The inverse-depth certificate alone (certificate_inverse_depth.hpp) on forward-motion tracks or
// on a rays file: CPU per call, what it proves, its ellipsoid steps and Hessian boxes, and (--dump)
// every track's bound, so that two builds can be compared track by track (doc/inverse_depth_shrink.md).
//   bench_inverse_depth_steps [REPS] [--rays FILE] [--dump]
// (bench_inverse_depth: the same certificate per track-length bin, with its box counts.)
// REPS (default 20): timed sweeps over the tracks. Without --rays: bench_forward --profile's tracks
// (200 per n = 12, 20, 30, 40, seed 1, both lenses); with it, every track of >= 3 views. The point
// is METHOD_AUTO's local solve without certificates, in the normalized frame, as in --profile.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_clock.hpp"
#include "certificate_inverse_depth.hpp"
#include "forward_tracks.hpp"
#include "internal.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

struct Set {
    std::vector<detail::Rays> rays;
    std::vector<Eigen::Vector3d> points;
};

void add(const forward_tracks::Track& t, Set* set) {
    if (t.centers.size() < 3) return;
    detail::PointProblem p;
    if (!detail::makeProblem(forward_tracks::raysOf(t), 1e-6, 1e6, &p)) return;
    const detail::Estimate x0 = detail::solveAlgebraic(p, 1e-12);
    detail::AutoOptions o;
    o.useSdp = o.useWeightedLagrangian = o.useConvexity = o.useLagrangian = o.useInverseDepth = false;
    const detail::Estimate e = detail::solveAuto(p, x0.point, o, nullptr);
    set->rays.push_back(p.rays);
    set->points.push_back(e.point);
}

void run(const char* label, const Set& set, int reps, bool dump) {
    int certified = 0, finite = 0;
    long steps = 0, boxes = 0;
    for (size_t i = 0; i < set.rays.size(); ++i) {
        detail::InverseDepthStats st;
        const detail::CertificateBound b = detail::inverseDepthBoundAt(set.rays[i], set.points[i], detail::CertificateOptions(), &st);
        certified += b.certified;
        finite += std::isfinite(b.residualLowerBound);
        steps += st.shrinkSteps;
        boxes += st.boxesTested;
        if (dump)
            std::printf("track %s %zu: certified %d, steps %d, boxes %d, bound %.17g\n", label, i, static_cast<int>(b.certified),
                        st.shrinkSteps, st.boxesTested, b.residualLowerBound);
    }
    const double t0 = cpuSeconds();
    for (int r = 0; r < reps; ++r)
        for (size_t i = 0; i < set.rays.size(); ++i) detail::inverseDepthBoundAt(set.rays[i], set.points[i], detail::CertificateOptions());
    const double us = set.rays.empty() || reps == 0 ? 0.0 : 1e6 * (cpuSeconds() - t0) / reps / set.rays.size();
    const double count = std::max<double>(1.0, set.rays.size());
    std::printf("%s: %zu tracks, certified %d, finite bounds %d, %.2f ellipsoid steps and %.2f boxes per call, %.2f us per call\n", label,
                set.rays.size(), certified, finite, steps / count, boxes / count, us);
}

}  // namespace

int main(int argc, char** argv) {
    int reps = 20;
    bool dump = false;
    const char* raysFile = nullptr;
    for (int a = 1; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--dump")) dump = true;
        else if (!std::strcmp(argv[a], "--rays") && a + 1 < argc) raysFile = argv[++a];
        else reps = std::atoi(argv[a]);
    }
    if (raysFile) {
        std::vector<forward_tracks::Track> tracks;
        if (!forward_tracks::readRaysFile(raysFile, &tracks)) {
            std::fprintf(stderr, "cannot read %s\n", raysFile);
            return 1;
        }
        Set set;
        for (const forward_tracks::Track& t : tracks) add(t, &set);
        run(raysFile, set, reps, dump);
        return 0;
    }
    forward_tracks::Settings s;
    for (int n : {12, 20, 30, 40}) {
        s.minViews = s.maxViews = n;
        Set set;
        for (int k = 0; k < 200; ++k) add(forward_tracks::makeTrack(s, k % 2, 1, k), &set);
        const std::string label = "n=" + std::to_string(n);
        run(label.c_str(), set, reps, dump);
    }
    return 0;
}
