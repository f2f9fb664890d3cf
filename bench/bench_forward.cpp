// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The hard tail: synthetic forward-motion tracks (bench/forward_tracks.hpp: 10-40 views, 1-6
// degrees of parallax, 0.5-2 px of noise at f = 161 px, one observation in ten three times
// noisier; wide-angle and fisheye lenses), triangulated one call per track through
// triangulateRays with METHOD_AUTO and METHOD_ALGEBRAIC (one thread, thread CPU time per call).
// Prints per lens and track-length bin: certified share of the solved points, certifiedBy counts,
// mean and worst CPU per point, the same for ALGEBRAIC, and the done-when bars of issue 28.
// With --diagnose, one line per point that certificate 1 did not prove: views, parallax, noise,
// f*, certificate 1's smallest-eigenvalue bound and KKT residual, the smallest eigenvalue of its L
// (dense eigen-solve), the out-of-plane spread of the centres, and what proved it.
//
// With --before, also METHOD_AUTO as before issue 28 on the same tracks in the same run (the core
// path, every view: detail::solveAuto without the weighted multipliers and with the SDP's own
// work budget), against today's on the same path.
//
// With --unscreened, also the per-point core path (detail::solveRobustPoint, what triangulateRays
// runs per track) with and without the screen of the MSAC restarts (AutoOptions::screenRestarts,
// consensus/restart_screen.hpp), in alternated order on the same tracks, and METHOD_ALGEBRAIC on
// the same path: the "before" of session 10 in the same run.
//
// With --rays FILE, the tracks are read from FILE instead (one line per track: n, then n times a
// world centre and bearing, 6 numbers; e.g. a real COLMAP model's tracks as lifted by
// fisheyetri), binned by views 2-4, 5-9, 10-15, 16-25, 26-40, 41+.
//
// With --layers, also the layers of METHOD_AUTO's cost on every track (the consensus search
// findConsensus; on every view, the algebraic start with the local solve, and certificate 1 at
// its point), in total and on the tracks of more than 40 views.
//
// With --profile, the CPU time of each step at fixed view counts (local solve, certificate 1, the
// weighted multipliers, the inverse-depth certificate) on the forward tracks; then METHOD_AUTO
// without the SDP in its own order, the weighted multipliers' least-norm solve alone and
// certificate 1's O(n) factored path alone (with what each proves), and which step proved the
// weighted decision's lambda_min bound (CertificateStats::shiftProof).
//
// With --kinds, METHOD_AUTO exports its certificates (TriangulationParams::exportCertificates) and
// the exported kinds are counted (1: certificate 1, 2: the convexity region, 4: the weighted
// multipliers; certified without one: the inverse-depth certificate or the SDP step), each checked
// with verifyCertificate; the timings then include the export.
//
// Usage: bench_forward [tracks=2000] [seed=1] [--consensus DEG] [--diagnose] [--before] [--unscreened] [--profile] [--kinds]
//                      [--lens wide|fisheye|both]
//                      [--jitter J] (lateral wobble of the path in baselines, default 0.002) [--rays FILE]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "internal.hpp"
#include "forward_tracks.hpp"
#include "bench_clock.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

struct Bin {
    int lo, hi;
    int tracks = 0, solved = 0, certified = 0, by[4] = {0, 0, 0, 0}, notCertified = 0;
    double autoSum = 0, autoMax = 0, algSum = 0, algMax = 0;
};

cv::Mat asMat(const std::vector<Eigen::Vector3d>& v) {
    cv::Mat m(static_cast<int>(v.size()), 3, CV_64F);
    for (int i = 0; i < m.rows; ++i)
        for (int k = 0; k < 3; ++k) m.at<double>(i, k) = v[i](k);
    return m;
}

// Largest distance of a centre from the line fitted through the centres (relative to the spread).
double offLine(const std::vector<Eigen::Vector3d>& c) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& x : c) mean += x;
    mean /= c.size();
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (const auto& x : c) S += (x - mean) * (x - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(S);
    return std::sqrt(std::max(e.eigenvalues()(1), 0.0) / std::max(e.eigenvalues()(2), 1e-300));
}

}  // namespace

int main(int argc, char** argv) {
    int tracks = 2000;
    uint64_t seed = 1;
    double consensusDeg = 0.0;
    bool diagnose = false, before = false, profile = false, unscreened = false, layers = false, kinds = false;
    int sparseBand = detail::AutoOptions().sparseBand, sparseHubs = detail::AutoOptions().sparseHubs;  // --profile
    std::string lensArg = "both", raysFile;
    int positional = 0;
    forward_tracks::Settings settings;
    for (int a = 1; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--consensus") && a + 1 < argc) consensusDeg = std::atof(argv[++a]);
        else if (!std::strcmp(argv[a], "--diagnose")) diagnose = true;
        else if (!std::strcmp(argv[a], "--before")) before = true;
        else if (!std::strcmp(argv[a], "--unscreened")) unscreened = true;
        else if (!std::strcmp(argv[a], "--layers")) layers = true;
        else if (!std::strcmp(argv[a], "--profile")) profile = true;
        else if (!std::strcmp(argv[a], "--kinds")) kinds = true;
        else if (!std::strcmp(argv[a], "--sparse-pattern") && a + 2 < argc)
            sparseBand = std::atoi(argv[a + 1]), sparseHubs = std::atoi(argv[a + 2]), a += 2;
        else if (!std::strcmp(argv[a], "--lens") && a + 1 < argc) lensArg = argv[++a];
        else if (!std::strcmp(argv[a], "--rays") && a + 1 < argc) raysFile = argv[++a];
        else if (!std::strcmp(argv[a], "--jitter") && a + 1 < argc) settings.jitter = std::atof(argv[++a]);
        else if (positional == 0) tracks = std::atoi(argv[a]), ++positional;
        else seed = std::strtoull(argv[a], nullptr, 10), ++positional;
    }
    ft::TriangulationParams pu, pa;
    pu.method = ft::METHOD_AUTO;
    pa.method = ft::METHOD_ALGEBRAIC;
    pu.maxAngularError = pa.maxAngularError = consensusDeg * M_PI / 180.0;
    pu.exportCertificates = kinds;
    long kindCount[8] = {0, 0, 0, 0, 0, 0, 0, 0}, kindsRejected = 0;  // --kinds: [0] certified without a certificate
    double exportOn = 0.0, exportOff = 0.0, exportCalls = 0.0;  // --kinds: AUTO's CPU with the export on / off
    const forward_tracks::Settings& s = settings;
    if (profile) {
        forward_tracks::Settings ps = settings;
        for (int n : {12, 20, 30, 40}) {
            ps.minViews = ps.maxViews = n;
            double tLocal = 0, t1 = 0, tw = 0, ti = 0, twm = 0, tAuto = 0, tsp = 0, tcas = 0;
            int csp = 0, ccas = 0, sparseTracks = 0;
            double tpat = 0, tspm = 0;
            int sparseShift[6] = {0, 0, 0, 0, 0, 0};  // CertificateStats::ShiftProof of the sparse decision
            int autoCertified = 0, collinear = 0, cf = 0;
            double tf = 0;
            int c1 = 0, cw = 0, ci = 0, count = 0;
            long idSteps = 0, idBoxes = 0, idCheap = 0;
            int shiftProofs[6] = {0, 0, 0, 0, 0, 0};  // CertificateStats::ShiftProof of the weighted decision
            int idMaxBoxes = 0;
            for (int k = 0; k < std::min(tracks, 200); ++k) {
                const forward_tracks::Track t = forward_tracks::makeTrack(ps, k % 2, seed, k);
                detail::Rays rays = forward_tracks::raysOf(t);
                detail::PointProblem p;
                if (!detail::makeProblem(rays, 1e-6, 1e6, &p)) continue;
                const detail::Estimate x0 = detail::solveAlgebraic(p, 1e-12);
                detail::AutoOptions o;
                o.useSdp = o.useWeightedLagrangian = o.useConvexity = o.useLagrangian = o.useInverseDepth = false;
                double c0 = cpuSeconds();
                const detail::Estimate e = detail::solveAuto(p, x0.point, o, nullptr);
                tLocal += cpuSeconds() - c0;
                const int reps = 10;
                c0 = cpuSeconds();
                for (int r = 0; r < reps; ++r) c1 += (r == 0) * detail::lagrangianBoundAt(p.rays, e.point, detail::CertificateOptions()).certified;
                t1 += (cpuSeconds() - c0) / reps;
                c0 = cpuSeconds();
                for (int r = 0; r < reps; ++r) cw += (r == 0) * detail::weightedLagrangianBoundAt(p.rays, e.point, detail::CertificateOptions()).certified;
                tw += (cpuSeconds() - c0) / reps;
                {
                    // The sparse-first attempt (pattern built inside the timing, as METHOD_AUTO does),
                    // and the cascade: sparse, then the full weighted multipliers when it fails.
                    const int nv = p.size();
                    detail::MultiplierPattern pat;
                    c0 = cpuSeconds();
                    for (int r = 0; r < reps; ++r) {
                        detail::assignBandPlusHubsPattern(p.rays, sparseBand, sparseHubs, &pat);
                        csp += (r == 0) * detail::sparseWeightedLagrangianBoundAt(p.rays, e.point, pat, detail::CertificateOptions()).certified;
                    }
                    tsp += (cpuSeconds() - c0) / reps;
                    sparseTracks += pat.pairCount() < nv * (nv - 1) / 2;
                    c0 = cpuSeconds();
                    for (int r = 0; r < reps; ++r) detail::assignBandPlusHubsPattern(p.rays, sparseBand, sparseHubs, &pat);
                    tpat += (cpuSeconds() - c0) / reps;
                    std::vector<double> sl;
                    c0 = cpuSeconds();
                    for (int r = 0; r < reps; ++r) detail::sparseWeightedMultipliersAt(p.rays, e.point, pat, &sl);
                    tspm += (cpuSeconds() - c0) / reps;
                    detail::CertificateStats ss;
                    detail::sparseWeightedLagrangianBoundAt(p.rays, e.point, pat, detail::CertificateOptions(), &ss);
                    ++sparseShift[std::min(std::max(ss.shiftProof, 0), 5)];
                    c0 = cpuSeconds();
                    for (int r = 0; r < reps; ++r) {
                        detail::assignBandPlusHubsPattern(p.rays, sparseBand, sparseHubs, &pat);
                        bool ok = pat.pairCount() < nv * (nv - 1) / 2 &&
                                  detail::sparseWeightedLagrangianBoundAt(p.rays, e.point, pat, detail::CertificateOptions()).certified;
                        if (!ok) ok = detail::weightedLagrangianBoundAt(p.rays, e.point, detail::CertificateOptions()).certified;
                        ccas += (r == 0) * ok;
                    }
                    tcas += (cpuSeconds() - c0) / reps;
                }
                {
                    detail::CertificateStats ws;
                    detail::weightedLagrangianBoundAt(p.rays, e.point, detail::CertificateOptions(), &ws);
                    ++shiftProofs[std::min(std::max(ws.shiftProof, 0), 5)];
                }
                c0 = cpuSeconds();
                detail::InverseDepthStats is;
                bool proved = false;
                for (int r = 0; r < reps; ++r) {
                    const bool c = detail::inverseDepthBoundAt(p.rays, e.point, detail::CertificateOptions(), &is).certified;
                    if (r == 0) ci += c, proved = c;
                }
                ti += (cpuSeconds() - c0) / reps;
                if (proved) idMaxBoxes = std::max(idMaxBoxes, is.boxesTested);
                // The weighted multipliers alone (their least-norm solve), and the certificate steps of
                // METHOD_AUTO in its own order (defaults, no SDP) after the local solve.
                c0 = cpuSeconds();
                for (int r = 0; r < reps; ++r)
                    cf += (r == 0) * detail::lagrangianBoundFactored(p.rays, e.point, nullptr, nullptr, nullptr, detail::CertificateOptions()).certified;
                tf += (cpuSeconds() - c0) / reps;
                c0 = cpuSeconds();
                std::vector<double> wl;
                for (int r = 0; r < reps; ++r) detail::weightedMultipliersAt(p.rays, e.point, &wl);
                twm += (cpuSeconds() - c0) / reps;
                detail::AutoOptions od;
                od.useSdp = false;
                detail::AutoStats as;
                c0 = cpuSeconds();
                for (int r = 0; r < reps; ++r) detail::solveAuto(p, x0.point, od, nullptr, r == 0 ? &as : nullptr);
                tAuto += (cpuSeconds() - c0) / reps;
                autoCertified += as.certifiedBy != 0;
                collinear += detail::nearlyCollinearCentres(p.rays);
                idSteps += is.shrinkSteps;
                idBoxes += is.boxesTested;
                idCheap += is.boxesLipschitz;
                ++count;
            }
            std::printf("profile n=%d (%d tracks): local solve %.1f us, certificate 1 %.1f us (proves %d), weighted multipliers %.1f us (prove %d), "
                        "inverse depth %.1f us (proves %d; %.1f ellipsoid steps, %.1f boxes, at most %d on a proved point; %.1f boxes by the Lipschitz test)\n",
                        n, count, 1e6 * tLocal / count, 1e6 * t1 / count, c1, 1e6 * tw / count, cw, 1e6 * ti / count, ci,
                        static_cast<double>(idSteps) / count, static_cast<double>(idBoxes) / count, idMaxBoxes,
                        static_cast<double>(idCheap) / count);
            std::printf("  n=%d: METHOD_AUTO without the SDP %.1f us (certifies %d; %d tracks nearly collinear, weighted first), "
                        "of which the weighted multipliers' solve %.1f us; certificate 1's factored path alone %.1f us (proves %d)\n",
                        n, 1e6 * tAuto / count, autoCertified, collinear, 1e6 * twm / count, 1e6 * tf / count, cf);
            std::printf("  n=%d: sparse-first (band %d + %d hubs, %d tracks sparse): the sparse attempt %.1f us (proves %d), "
                        "sparse then full on failure %.1f us (proves %d), against the full weighted multipliers %.1f us (prove %d): "
                        "ratio %.3f\n",
                        n, sparseBand, sparseHubs, sparseTracks, 1e6 * tsp / count, csp, 1e6 * tcas / count, ccas, 1e6 * tw / count, cw,
                        tcas / tw);
            std::printf("  n=%d: the sparse attempt's pattern %.1f us, multipliers %.1f us (with the symmetric copy); its decision's "
                        "lambda_min(L) bound by Gershgorin %d, Collatz-Wielandt %d, the n x n comparison Cholesky %d, the 3n x 3n "
                        "Cholesky %d, none %d\n",
                        n, 1e6 * tpat / count, 1e6 * tspm / count,
                        sparseShift[detail::CertificateStats::GERSHGORIN] + sparseShift[detail::CertificateStats::FACTORED_GERSHGORIN],
                        sparseShift[detail::CertificateStats::COLLATZ_WIELANDT], sparseShift[detail::CertificateStats::COMPARISON_CHOLESKY],
                        sparseShift[detail::CertificateStats::FULL_CHOLESKY], sparseShift[detail::CertificateStats::NONE]);
            std::printf("  n=%d: the weighted decision's lambda_min(L) bound proved by Gershgorin %d, Collatz-Wielandt %d, the n x n "
                        "comparison Cholesky %d, the 3n x 3n Cholesky %d, none %d\n",
                        n, shiftProofs[detail::CertificateStats::GERSHGORIN] + shiftProofs[detail::CertificateStats::FACTORED_GERSHGORIN],
                        shiftProofs[detail::CertificateStats::COLLATZ_WIELANDT], shiftProofs[detail::CertificateStats::COMPARISON_CHOLESKY],
                        shiftProofs[detail::CertificateStats::FULL_CHOLESKY], shiftProofs[detail::CertificateStats::NONE]);
        }
        return 0;
    }
    std::printf("bench_forward: %d tracks per lens, seed %llu, one call per track (triangulateRays), thread CPU;\n"
                "  maxAngularError %.2f deg (0: every view); certified = exact of the OK points\n",
                tracks, static_cast<unsigned long long>(seed), consensusDeg);
    struct CoreTally {
        int tracks = 0, exact = 0;
        double sum = 0, worst = 0;
    } coreNow, coreBefore;
    // --unscreened: the core path, screened / unscreened / ALGEBRAIC, and the tracks whose records differ.
    double screenSum[3] = {0, 0, 0}, screenWorst[3] = {0, 0, 0};
    int screenTracks = 0, screenDiffer = 0;
    // --layers: findConsensus, algebraic + local solve, certificate 1; [0] every track, [1] more than 40 views.
    double layerConsensus[2] = {0, 0}, layerLocal[2] = {0, 0}, layerCert1[2] = {0, 0};
    int layerTracks[2] = {0, 0};
    double totAuto = 0, totAlg = 0, worst = 0;
    long totSolved = 0, totCert = 0;
    std::vector<forward_tracks::Track> fileTracks;
    if (!raysFile.empty()) {
        if (!forward_tracks::readRaysFile(raysFile, &fileTracks)) {
            std::fprintf(stderr, "bench_forward: cannot read %s\n", raysFile.c_str());
            return 1;
        }
        tracks = static_cast<int>(fileTracks.size());
        std::printf("tracks from %s: %d\n", raysFile.c_str(), tracks);
    }
    for (int lens : {forward_tracks::WIDE_ANGLE, forward_tracks::FISHEYE}) {
        if (lensArg == "wide" && lens != forward_tracks::WIDE_ANGLE) continue;
        if (lensArg == "fisheye" && lens != forward_tracks::FISHEYE) continue;
        if (!fileTracks.empty() && lens != forward_tracks::WIDE_ANGLE) continue;  // the file's tracks once
        std::vector<Bin> bins = {{10, 15}, {16, 25}, {26, 40}};
        Bin all{10, 40};
        if (!fileTracks.empty()) bins = {{2, 4}, {5, 9}, {10, 15}, {16, 25}, {26, 40}, {41, 1 << 30}}, all = Bin{2, 1 << 30};
        volatile double sink = 0;
        for (int k = 0; k < tracks; ++k) {
            const forward_tracks::Track t = fileTracks.empty() ? forward_tracks::makeTrack(s, lens, seed, k) : fileTracks[k];
            const int n = static_cast<int>(t.centers.size());
            const cv::Mat C = asMat(t.centers), W = asMat(t.bearings);
            double t0 = cpuSeconds();
            const ft::TriangulationResult ra = ft::triangulateRays(C, W, pa);
            const double dAlg = cpuSeconds() - t0;
            t0 = cpuSeconds();
            const ft::TriangulationResult ru = ft::triangulateRays(C, W, pu);
            const double dAuto = cpuSeconds() - t0;
            sink = sink + ra.residual + ru.residual;
            if (kinds) {
                if (ru.exact) {
                    ++kindCount[std::min(std::max(ru.certificate.kind, 0), 7)];
                    kindsRejected += ru.certificate.kind != 0 && !ft::verifyCertificate(ru.certificate);
                }
                // The export's cost: the same call again with the export on and off, in alternated order.
                ft::TriangulationParams off = pu;
                off.exportCertificates = false;
                for (int q = 0; q < 2; ++q) {
                    const bool on = (q == 0) == (k % 2 == 0);
                    const double c0 = cpuSeconds();
                    sink = sink + ft::triangulateRays(C, W, on ? pu : off).residual;
                    (on ? exportOn : exportOff) += cpuSeconds() - c0;
                }
                exportCalls += 1.0;
            }
            for (Bin* b : {&all, &*std::find_if(bins.begin(), bins.end(), [&](const Bin& b) { return n >= b.lo && n <= b.hi; })}) {
                ++b->tracks;
                b->algSum += dAlg;
                b->algMax = std::max(b->algMax, dAlg);
                b->autoSum += dAuto;
                b->autoMax = std::max(b->autoMax, dAuto);
                const bool solved = ru.status == ft::STATUS_OK || ru.status == ft::STATUS_NOT_CERTIFIED;
                b->solved += solved;
                b->certified += ru.exact;
                b->notCertified += ru.status == ft::STATUS_NOT_CERTIFIED;
                if (ru.exact) ++b->by[ru.certifiedBy];
            }
            if (before) {
                detail::Rays rays = forward_tracks::raysOf(t);
                detail::PointProblem p;
                if (detail::makeProblem(rays, pu.minDistanceRel, pu.maxDistanceRel, &p)) {
                    thread_local detail::SdpTriangulator sdp;
                    detail::AutoOptions now, old;
                    old.useWeightedLagrangian = false;
                    old.useInverseDepth = false;
                    old.sdpWorkBudget = 0.0;
                    for (int which = 0; which < 2; ++which) {
                        const double c0 = cpuSeconds();
                        const detail::Estimate x0 = detail::solveAlgebraic(p, pu.degenerateTol);
                        const detail::Estimate e = detail::solveAuto(p, x0.point, which ? old : now, &sdp);
                        const double dt = cpuSeconds() - c0;
                        CoreTally& c = which ? coreBefore : coreNow;
                        ++c.tracks;
                        c.exact += e.exact;
                        c.sum += dt;
                        c.worst = std::max(c.worst, dt);
                    }
                }
            }
            if (unscreened) {
                detail::Rays rays = forward_tracks::raysOf(t);
                detail::SolverOptions on = detail::solverOptionsOf(pu), off = on;
                off.automatic.screenRestarts = false;
                thread_local ft::TriangulationResult rec[3];
                for (int q = 0; q < 3; ++q) {
                    const int which = (k % 2 == 0) ? q : (q < 2 ? 1 - q : 2);  // alternate the order of on / off
                    const double c0 = cpuSeconds();
                    if (which == 2) detail::solveRobustPoint(rays, pa, detail::solverOptionsOf(pa), "bench", &rec[2]);
                    else detail::solveRobustPoint(rays, pu, which == 0 ? on : off, "bench", &rec[which]);
                    const double dt = cpuSeconds() - c0;
                    screenSum[which] += dt;
                    screenWorst[which] = std::max(screenWorst[which], dt);
                }
                ++screenTracks;
                screenDiffer += rec[0].inliers != rec[1].inliers || rec[0].status != rec[1].status || rec[0].exact != rec[1].exact ||
                                rec[0].point != rec[1].point;
            }
            if (layers) {
                detail::Rays rays = forward_tracks::raysOf(t);
                detail::PointProblem p;
                if (detail::makeProblem(rays, pu.minDistanceRel, pu.maxDistanceRel, &p)) {
                    const detail::SolverOptions o = detail::solverOptionsOf(pu);
                    thread_local detail::ConeWorkspace cones;
                    detail::ConsensusOptions co;
                    co.tau = pu.maxAngularError > 0 ? pu.maxAngularError : 2.0 * M_PI / 180.0;
                    co.maxProofViews = pu.consensusMaxProofViews;
                    co.local = o.automatic.local;
                    double c0 = cpuSeconds();
                    const detail::ConsensusOutcome c = detail::findConsensus(p, co, &cones);
                    const double dCons = cpuSeconds() - c0;
                    c0 = cpuSeconds();
                    const detail::Estimate x0 = detail::solveAlgebraic(p, pu.degenerateTol);
                    const detail::Estimate e = detail::solveGaussNewton(p, x0.point, o.automatic.local);
                    const double dLocal = cpuSeconds() - c0;
                    c0 = cpuSeconds();
                    const bool proved = detail::lagrangianBoundAt(p.rays, e.point, o.automatic.certificate).certified;
                    const double dCert = cpuSeconds() - c0;
                    sink = sink + c.count + proved;
                    for (int q = 0; q < (n > 40 ? 2 : 1); ++q)
                        layerConsensus[q] += dCons, layerLocal[q] += dLocal, layerCert1[q] += dCert, ++layerTracks[q];
                }
            }
            if (diagnose && ru.certifiedBy != 1) {
                // Certificate 1 at AUTO's local point, on the inliers' rays, with L's spectrum.
                detail::Rays rays;
                for (int i = 0; i < n; ++i)
                    if (ru.inliers.empty() || ru.inliers[i]) rays.centers.push_back(t.centers[i]), rays.bearings.push_back(t.bearings[i]);
                detail::PointProblem p;
                if (!detail::makeProblem(rays, pu.minDistanceRel, pu.maxDistanceRel, &p)) continue;
                const Eigen::Vector3d x = (Eigen::Vector3d(ru.point[0], ru.point[1], ru.point[2]) - p.normalization.origin) / p.normalization.scale;
                detail::CertificateStats cs;
                const detail::Estimate c1 = detail::lagrangianCertificate(p, x, detail::CertificateOptions(), &cs);
                detail::CertificateStats ws;
                const detail::CertificateBound cw = detail::weightedLagrangianBoundAt(p.rays, x, detail::CertificateOptions(), &ws);
                detail::InverseDepthStats is;
                const double ci0 = cpuSeconds();
                const detail::CertificateBound ci = detail::inverseDepthBoundAt(p.rays, x, detail::CertificateOptions(), &is);
                const double dInv = cpuSeconds() - ci0;
                double maxErr = 0;
                for (double e : ru.angularErrors) maxErr = std::max(maxErr, e);
                const double far = detail::farEstimateAlongTheMeanBearing(p).residual;
                std::printf("diag lens=%d n=%d inl=%d parallax=%.2f noise=%.2f depth=%.1f offline=%.4f f=%.3e f_inf-f=%.3e maxerr=%.3f "
                            "cert1: lambdaLb=%.2e kkt=%.2e bound-f=%.2e weighted: lambdaLb=%.2e kkt=%.2e bound-f=%.2e "
                            "inverse-depth: %s steps=%d boxes=%d region=%d convex=%d slack=%.1e bound-f=%.2e %.0fus by=%d status=%d cpu=%.2fms\n",
                            lens, n, rays.size(), t.parallaxDeg, t.noisePx, t.depth, offLine(t.centers), c1.residual, far - c1.residual,
                            maxErr * 180 / M_PI, cs.lambdaLowerBound, cs.kktResidual, c1.residualLowerBound - c1.residual,
                            ws.lambdaLowerBound, ws.kktResidual, cw.residualLowerBound - c1.residual,
                            ci.certified ? "proved" : "failed", is.shrinkSteps, is.boxesTested, is.regionFound, is.convex, is.slack,
                            ci.residualLowerBound - c1.residual, 1e6 * dInv, ru.certifiedBy, ru.status, dAuto * 1e3);
            }
        }
        if (fileTracks.empty())
            std::printf("\nlens %s (f = %.0f px):\n", lens == forward_tracks::WIDE_ANGLE ? "wide-angle (pinhole)" : "fisheye (equidistant)", s.focal);
        else
            std::printf("\ntracks of %s:\n", raysFile.c_str());
        std::printf("%7s %6s %6s %9s %6s %6s %6s %6s | %10s %10s | %10s %10s | %8s\n", "views", "tracks", "solved", "certified", "by1",
                    "by2", "bySDP", "notC", "AUTO mean", "AUTO worst", "ALG mean", "ALG worst", "AUTO/ALG");
        bins.push_back(all);
        for (const Bin& b : bins) {
            if (!b.tracks) continue;
            if (b.hi > 1000) std::printf("%3d+    %6d %6d %8.2f%% %6d %6d %6d %6d | %8.3fms %8.3fms | %8.3fms %8.3fms | %8.2f\n", b.lo, b.tracks,
                        b.solved, 100.0 * b.certified / std::max(b.solved, 1), b.by[1], b.by[2], b.by[3], b.notCertified,
                        1e3 * b.autoSum / b.tracks, 1e3 * b.autoMax, 1e3 * b.algSum / b.tracks, 1e3 * b.algMax, b.autoSum / b.algSum);
            else std::printf("%3d-%-3d %6d %6d %8.2f%% %6d %6d %6d %6d | %8.3fms %8.3fms | %8.3fms %8.3fms | %8.2f\n", b.lo, b.hi, b.tracks,
                        b.solved, 100.0 * b.certified / std::max(b.solved, 1), b.by[1], b.by[2], b.by[3], b.notCertified,
                        1e3 * b.autoSum / b.tracks, 1e3 * b.autoMax, 1e3 * b.algSum / b.tracks, 1e3 * b.algMax, b.autoSum / b.algSum);
        }
        totAuto += all.autoSum;
        totAlg += all.algSum;
        worst = std::max(worst, all.autoMax);
        totSolved += all.solved;
        totCert += all.certified;
    }
    if (kinds)
        std::printf("exported certificates of the certified points: kind 1 %ld, kind 2 %ld, kind 4 (weighted) %ld, other kinds %ld, "
                    "none (not exported: inverse depth or SDP) %ld; rejected by verifyCertificate %ld\n",
                    kindCount[1], kindCount[2], kindCount[4], kindCount[3] + kindCount[5] + kindCount[6] + kindCount[7], kindCount[0],
                    kindsRejected);
    if (kinds)
        std::printf("export cost (every call again with and without exportCertificates, alternated): on %.3f us/point, off %.3f "
                    "us/point, ratio %.3f\n", 1e6 * exportOn / std::max(exportCalls, 1.0), 1e6 * exportOff / std::max(exportCalls, 1.0),
                    exportOn / std::max(exportOff, 1e-300));
    if (before)
        for (int which = 0; which < 2; ++which) {
            const CoreTally& c = which ? coreBefore : coreNow;
            std::printf("core path, every view, %s: %d tracks, exact %.2f%%, CPU mean %.3f ms, worst %.2f ms, total %.3f s\n",
                        which ? "before (no weighted multipliers, SDP's own budget)" : "now", c.tracks, 100.0 * c.exact / std::max(c.tracks, 1),
                        1e3 * c.sum / std::max(c.tracks, 1), 1e3 * c.worst, c.sum);
        }
    if (unscreened)
        std::printf("core path (solveRobustPoint), %d tracks: AUTO screened %.3f s (worst %.2f ms), unscreened %.3f s (worst %.2f ms), "
                    "ALGEBRAIC %.3f s; AUTO/ALG screened %.2f, unscreened %.2f; screened/unscreened %.2f; records that differ: %d\n",
                    screenTracks, screenSum[0], 1e3 * screenWorst[0], screenSum[1], 1e3 * screenWorst[1], screenSum[2],
                    screenSum[0] / screenSum[2], screenSum[1] / screenSum[2], screenSum[0] / screenSum[1], screenDiffer);
    if (layers)
        for (int q = 0; q < 2; ++q)
            std::printf("layers, %s (%d tracks): findConsensus %.3f s, algebraic + local solve on every view %.3f s, certificate 1 at "
                        "its point %.3f s\n", q ? "tracks of more than 40 views" : "every track", layerTracks[q], layerConsensus[q],
                        layerLocal[q], layerCert1[q]);
    if (totSolved == 0 || !(totAlg > 0.0)) {  // no track (or none solved): no figure to hold to a bar
        std::printf("\nbars (issue 28): no solved track, nothing measured\n");
        return 0;
    }
    std::printf("\nbars (issue 28): certified %.2f%% of solved points (>= 99.5%%): %s; AUTO/ALGEBRAIC CPU %.2f (<= 3): %s; "
                "slowest AUTO call %.2f ms (<= 5 ms): %s\n",
                100.0 * totCert / std::max(totSolved, 1L), 100.0 * totCert >= 99.5 * totSolved ? "met" : "NOT met", totAuto / totAlg,
                totAuto <= 3 * totAlg ? "met" : "NOT met", worst * 1e3, worst <= 5e-3 ? "met" : "NOT met");
    return 0;
}
