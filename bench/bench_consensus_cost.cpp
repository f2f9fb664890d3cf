// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The consensus side of METHOD_AUTO's cost on the forward-motion tracks (issue 28): per track
// the per-point core path (detail::solveRobustPoint, what triangulateRays runs per track) with
// METHOD_AUTO and with METHOD_ALGEBRAIC. Prints per track-length bin: mean and worst CPU per
// track of each, the solves per track of the at-point iteration (full: with the certificates;
// explore: the MSAC restarts' local solve only), the pair hypotheses per track and the MSAC
// restarts run and screened out (detail::robustPointCounters), and per track how AUTO's restart
// screen decided them (detail::restartScreenCounters: step 0's bound, the downdate, the warm
// solve, not decided; restart_screen.hpp) with step 0's share, and step 1's one-pass share and its
// passes over the views per restart it decides. --one-pass-ab runs AUTO twice per track instead,
// with step 1's one-pass test (AUTO+1pass) and without it (AUTO-1pass, as at 4cf0698), in
// alternating order in one process: the ratio of their means is the test's saving, free of the
// machine's drift between runs. With --dump FILE, one line per
// track and method (status, exact, certifiedBy, point and residual in hex, inliers) to compare
// two builds' outcomes bit for bit (diff the files). --sparse-ab runs AUTO with the sparse-first
// weighted multipliers (AutoOptions::sparseWeightedFirst, AUTO+sp) and without them (AUTO-sp), in
// alternating order, and prints per bin the weighted attempts per track (sparse tried / certified,
// full tried / certified; auto_method.hpp WeightedCascadeCounters); --sparse-pattern B K sets the
// pattern (band B + K hubs at each end), --sparse-min-views N the least views it is tried on,
// --no-sparse turns the sparse attempt off.
//
// Usage: bench_consensus_cost [tracks=1000] [seed=1] [--consensus DEG=2] [--lens wide|fisheye|both]
//                             [--jitter J] [--rays FILE] [--dump FILE] [--auto-only] (for a profile)
//                             [--one-pass-ab] [--sparse-ab] [--sparse-pattern B K] [--sparse-min-views N] [--no-sparse]
//   nice build/bench/bench_consensus_cost 1000 1 --consensus 2 --lens wide
//   nice build/bench/bench_consensus_cost --rays /work/models/softmurata+BundleAdjustment.rays.txt
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "internal.hpp"
#include "bench_clock.hpp"
#include "consensus/restart_screen.hpp"
#include "consensus/robust_point.hpp"
#include "auto_method.hpp"
#include "forward_tracks.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

struct Bin {
    int lo, hi;
    int tracks = 0;
    double sum[2] = {0, 0}, worst[2] = {0, 0};  // AUTO, ALGEBRAIC
    detail::RobustPointCounters count[2];
    detail::RestartScreenCounters screen;  // AUTO's
    detail::RestartScreenCounters screenOff;  // --one-pass-ab: AUTO-1pass's
    detail::WeightedCascadeCounters cascade[2];  // per method (AUTO+sp, AUTO-sp with --sparse-ab)
};

void add(detail::RobustPointCounters* to, const detail::RobustPointCounters& c) {
    to->points += c.points, to->hypotheses += c.hypotheses, to->fullSolves += c.fullSolves;
    to->exploreSolves += c.exploreSolves, to->restartsRun += c.restartsRun, to->restartsScreened += c.restartsScreened;
    to->movedOnUncertified += c.movedOnUncertified, to->deferredRedone += c.deferredRedone;
}

void dump(FILE* f, int lens, int k, int method, const ft::TriangulationResult& r) {
    std::fprintf(f, "%d %d %d status %d exact %d by %d point %a %a %a residual %a inliers ", lens, k, method, r.status,
                 r.exact ? 1 : 0, r.certifiedBy, r.point[0], r.point[1], r.point[2], r.residual);
    for (bool b : r.inliers) std::fputc(b ? '1' : '0', f);
    std::fputc('\n', f);
}

}  // namespace

int main(int argc, char** argv) {
    int tracks = 1000;
    uint64_t seed = 1;
    double consensusDeg = 2.0;
    std::string lensArg = "both", raysFile, dumpFile;
    bool autoOnly = false, oneAb = false, invAb = false, moveAb = false, sparseAb = false, noSparse = false;
    int sparseBand = -1, sparseHubs = -1, sparseMinViews = -1;
    int positional = 0;
    forward_tracks::Settings settings;
    for (int a = 1; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--consensus") && a + 1 < argc) consensusDeg = std::atof(argv[++a]);
        else if (!std::strcmp(argv[a], "--lens") && a + 1 < argc) lensArg = argv[++a];
        else if (!std::strcmp(argv[a], "--rays") && a + 1 < argc) raysFile = argv[++a];
        else if (!std::strcmp(argv[a], "--dump") && a + 1 < argc) dumpFile = argv[++a];
        else if (!std::strcmp(argv[a], "--auto-only")) autoOnly = true;
        else if (!std::strcmp(argv[a], "--one-pass-ab")) oneAb = true;
        else if (!std::strcmp(argv[a], "--inverse-depth-ab")) invAb = true, oneAb = false;
        else if (!std::strcmp(argv[a], "--move-on-ab")) moveAb = true, oneAb = invAb = false;
        else if (!std::strcmp(argv[a], "--jitter") && a + 1 < argc) settings.jitter = std::atof(argv[++a]);
        else if (!std::strcmp(argv[a], "--sparse-ab")) sparseAb = true, oneAb = invAb = moveAb = false;
        else if (!std::strcmp(argv[a], "--no-sparse")) noSparse = true;
        else if (!std::strcmp(argv[a], "--sparse-min-views") && a + 1 < argc) sparseMinViews = std::atoi(argv[++a]);
        else if (!std::strcmp(argv[a], "--sparse-pattern") && a + 2 < argc)
            sparseBand = std::atoi(argv[a + 1]), sparseHubs = std::atoi(argv[a + 2]), a += 2;
        else if (positional == 0) tracks = std::atoi(argv[a]), ++positional;
        else seed = std::strtoull(argv[a], nullptr, 10), ++positional;
    }
    if (!(consensusDeg > 0.0)) {
        std::fprintf(stderr, "bench_consensus_cost: --consensus must be > 0 (the consensus path)\n");
        return 1;
    }
    ft::TriangulationParams params[2];
    params[0].method = ft::METHOD_AUTO;
    params[1].method = ft::METHOD_ALGEBRAIC;
    params[0].maxAngularError = params[1].maxAngularError = consensusDeg * M_PI / 180.0;
    detail::SolverOptions options[2] = {detail::solverOptionsOf(params[0]), detail::solverOptionsOf(params[1])};
    if (sparseBand >= 0) options[0].automatic.sparseBand = sparseBand, options[0].automatic.sparseHubs = sparseHubs;
    if (noSparse) options[0].automatic.sparseWeightedFirst = false;
    if (sparseMinViews >= 0) options[0].automatic.sparseMinViews = sparseMinViews;
    detail::SolverOptions withoutSparse = options[0];
    withoutSparse.automatic.sparseWeightedFirst = false;
    std::vector<forward_tracks::Track> fileTracks;
    if (!raysFile.empty()) {
        if (!forward_tracks::readRaysFile(raysFile, &fileTracks)) {
            std::fprintf(stderr, "bench_consensus_cost: cannot read %s\n", raysFile.c_str());
            return 1;
        }
        tracks = static_cast<int>(fileTracks.size());
    }
    FILE* out = dumpFile.empty() ? nullptr : std::fopen(dumpFile.c_str(), "w");
    if (!dumpFile.empty() && !out) {
        std::fprintf(stderr, "bench_consensus_cost: cannot write %s\n", dumpFile.c_str());
        return 1;
    }
    std::printf("bench_consensus_cost: %d tracks%s%s, seed %llu, maxAngularError %.2f deg, core path (solveRobustPoint), "
                "thread CPU per track\n",
                tracks, raysFile.empty() ? " per lens" : " from ", raysFile.c_str(), static_cast<unsigned long long>(seed),
                consensusDeg);
    const char* names[2] = {"AUTO", "ALGEBRAIC"};
    if (oneAb) names[0] = "AUTO+1pass", names[1] = "AUTO-1pass";
    if (invAb) names[0] = "AUTO+0b", names[1] = "AUTO-0b";
    if (moveAb) names[0] = "AUTO+guess", names[1] = "AUTO-guess";
    if (sparseAb) names[0] = "AUTO+sp", names[1] = "AUTO-sp";
    if (sparseAb || sparseBand >= 0 || sparseMinViews >= 0)
        std::printf("sparse-first pattern: band %d + %d hubs at each end, from %d views%s\n", options[0].automatic.sparseBand,
                    options[0].automatic.sparseHubs, options[0].automatic.sparseMinViews,
                    options[0].automatic.sparseWeightedFirst ? "" : " (off)");
    for (int lens : {forward_tracks::WIDE_ANGLE, forward_tracks::FISHEYE}) {
        if (lensArg == "wide" && lens != forward_tracks::WIDE_ANGLE) continue;
        if (lensArg == "fisheye" && lens != forward_tracks::FISHEYE) continue;
        if (!fileTracks.empty() && lens != forward_tracks::WIDE_ANGLE) continue;
        std::vector<Bin> bins = {{10, 15}, {16, 25}, {26, 40}};
        if (!fileTracks.empty()) bins = {{2, 4}, {5, 9}, {10, 15}, {16, 25}, {26, 40}, {41, 1 << 30}};
        bins.push_back(Bin{2, 1 << 30});  // every track
        for (int k = 0; k < tracks; ++k) {
            const forward_tracks::Track t = fileTracks.empty() ? forward_tracks::makeTrack(settings, lens, seed, k) : fileTracks[k];
            detail::Rays rays = forward_tracks::raysOf(t);
            const int n = rays.size();
            thread_local ft::TriangulationResult rec[2];
            double dt[2] = {0.0, 0.0};
            detail::RobustPointCounters c[2];
            detail::RestartScreenCounters sc, scOff;
            detail::WeightedCascadeCounters wc[2];
            for (int q = 0; q < 2; ++q) {
                const int m = (k % 2 == 0) ? q : 1 - q;  // alternate the order
                if (oneAb || invAb || moveAb) {  // AUTO with step 1's one-pass test, step 0b or the move-on guess (m = 0) and without it (m = 1)
                    if (moveAb) detail::atPointMoveOnGuess() = m == 0 ? 1 : 0;
                    else (oneAb ? detail::restartScreenOnePass() : detail::restartScreenInverseDepth()) = m == 0;
                    detail::robustPointCounters() = detail::RobustPointCounters();
                    detail::restartScreenCounters() = detail::RestartScreenCounters();
                    const double c0 = cpuSeconds();
                    detail::solveRobustPoint(rays, params[0], options[0], "bench", &rec[m]);
                    dt[m] = cpuSeconds() - c0;
                    c[m] = detail::robustPointCounters();
                    (m == 0 ? sc : scOff) = detail::restartScreenCounters();
                    detail::restartScreenOnePass() = detail::restartScreenInverseDepth() = true;
                    detail::atPointMoveOnGuess() = 1;
                    continue;
                }
                if (autoOnly && m == 1) continue;
                detail::robustPointCounters() = detail::RobustPointCounters();
                detail::restartScreenCounters() = detail::RestartScreenCounters();
                detail::weightedCascadeCounters() = detail::WeightedCascadeCounters();
                const double c0 = cpuSeconds();
                if (sparseAb) detail::solveRobustPoint(rays, params[0], m == 0 ? options[0] : withoutSparse, "bench", &rec[m]);
                else detail::solveRobustPoint(rays, params[m], options[m], "bench", &rec[m]);
                dt[m] = cpuSeconds() - c0;
                c[m] = detail::robustPointCounters();
                wc[m] = detail::weightedCascadeCounters();
                if (m == 0) sc = detail::restartScreenCounters();
            }
            if (out) dump(out, lens, k, 0, rec[0]), dump(out, lens, k, 1, rec[1]);
            for (Bin& b : bins) {
                if (n < b.lo || n > b.hi) continue;
                ++b.tracks;
                for (int m = 0; m < 2; ++m) {
                    b.sum[m] += dt[m], b.worst[m] = std::max(b.worst[m], dt[m]);
                    add(&b.count[m], c[m]);
                    b.cascade[m].sparseTried += wc[m].sparseTried, b.cascade[m].sparseCertified += wc[m].sparseCertified;
                    b.cascade[m].fullTried += wc[m].fullTried, b.cascade[m].fullCertified += wc[m].fullCertified;
                }
                b.screen.byBound += sc.byBound, b.screen.byDowndate += sc.byDowndate;
                b.screen.bySolve += sc.bySolve, b.screen.notDecided += sc.notDecided;
                b.screen.byOnePass += sc.byOnePass, b.screen.downdatePasses += sc.downdatePasses;
                b.screen.byInverseDepth += sc.byInverseDepth;
                b.screenOff.byBound += scOff.byBound, b.screenOff.bySolve += scOff.bySolve;
                b.screenOff.byDowndate += scOff.byDowndate, b.screenOff.downdatePasses += scOff.downdatePasses;
            }
        }
        std::printf("lens %s\n", fileTracks.empty() ? (lens == forward_tracks::WIDE_ANGLE ? "wide" : "fisheye") : "(file)");
        for (const Bin& b : bins) {
            if (b.tracks == 0) continue;
            const double m = b.tracks;
            if (b.hi == 1 << 30 && b.lo == 2) std::printf("  all views (%d tracks):\n", b.tracks);
            else std::printf("  %d-%d views (%d tracks):\n", b.lo, std::min(b.hi, 9999), b.tracks);
            for (int w = 0; w < 2; ++w)
                std::printf("    %-9s mean %.4f ms, worst %.3f ms; solves per track %.2f full + %.2f explore; hypotheses %.1f; "
                            "restarts run %.2f, screened out %.2f\n",
                            names[w], 1e3 * b.sum[w] / m, 1e3 * b.worst[w], b.count[w].fullSolves / m,
                            b.count[w].exploreSolves / m, b.count[w].hypotheses / m, b.count[w].restartsRun / m,
                            b.count[w].restartsScreened / m);
            for (int w = 0; w < (sparseAb ? 2 : 1); ++w)
                std::printf("    %-9s weighted attempts per track: sparse %.3f tried, %.3f certified; full %.3f tried, %.3f certified\n",
                            names[w], b.cascade[w].sparseTried / m, b.cascade[w].sparseCertified / m, b.cascade[w].fullTried / m,
                            b.cascade[w].fullCertified / m);
            if (sparseAb && b.sum[1] > 0)
                std::printf("    AUTO+sp / AUTO-sp mean CPU per track: %.4f\n", b.sum[0] / b.sum[1]);
            std::printf("    %-9s at-point solves without certificates (moving on) %.3f per track, deferred sets solved again %.3f\n",
                        names[0], b.count[0].movedOnUncertified / m, b.count[0].deferredRedone / m);
            if (moveAb)
                std::printf("    %-9s deferred sets solved again %.3f per track\n", names[1], b.count[1].deferredRedone / m);
            const detail::RestartScreenCounters& q = b.screen;
            const double screened = static_cast<double>(q.byBound + q.byDowndate + q.bySolve + q.notDecided);
            std::printf("    AUTO's restart screen per track: %.2f by the bounds (steps 0 and 0b), %.2f by the downdate, %.2f by the "
                        "warm solve, %.2f not decided; steps 0 and 0b decide %.1f%% of the restarts screened\n",
                        q.byBound / m, q.byDowndate / m, q.bySolve / m, q.notDecided / m,
                        screened > 0 ? 100.0 * q.byBound / screened : 0.0);
            std::printf("    AUTO's downdate (step 1): %.1f%% of its restarts in one pass, %.2f passes over the views per "
                        "restart it decides\n",
                        q.byDowndate > 0 ? 100.0 * q.byOnePass / q.byDowndate : 0.0,
                        q.byDowndate > 0 ? static_cast<double>(q.downdatePasses) / q.byDowndate : 0.0);
            std::printf("    AUTO's step 0b (inverse depth): %.2f per track, %.1f%% of the restarts screened; steps 0 and 0b "
                        "decide %.1f%% in O(1)\n",
                        q.byInverseDepth / m, screened > 0 ? 100.0 * q.byInverseDepth / screened : 0.0,
                        screened > 0 ? 100.0 * q.byBound / screened : 0.0);
            if (invAb)
                std::printf("    AUTO-0b's restart screen per track: %.2f by step 0, %.2f by the downdate, %.2f by the warm solve\n",
                            b.screenOff.byBound / m, b.screenOff.byDowndate / m, b.screenOff.bySolve / m);
            if (oneAb && b.screenOff.byDowndate > 0)
                std::printf("    AUTO-1pass's downdate: %.2f passes over the views per restart it decides\n",
                            static_cast<double>(b.screenOff.downdatePasses) / b.screenOff.byDowndate);
        }
    }
    if (out) std::fclose(out);
    return 0;
}
