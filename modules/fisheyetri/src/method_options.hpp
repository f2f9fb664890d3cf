// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The options of METHOD_SDP and METHOD_AUTO (SdpOptions, AutoOptions), apart from the methods:
// params.hpp maps the settings to them without pulling in the methods' headers.
#ifndef FISHEYETRI_SRC_METHOD_OPTIONS_HPP
#define FISHEYETRI_SRC_METHOD_OPTIONS_HPP

#include "certificate.hpp"
#include "gauss_newton.hpp"
#include "local_refine.hpp"
#include "relaxation/moment_relaxation.hpp"
#include "sdp/sdp.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** The default SdpOptions::workBudget, in sdpIterationWork() units: its value and its calibration
 * (bench/sdp_work_study, bench/bench_pathological) are in sdp_method.cpp. A build that defines
 * FISHEYETRI_SDP_WORK_BUDGET uses that value instead (the fuzz build: its instrumentation runs
 * ~40x slower, and libFuzzer's timeout is 10 s per input). */
double defaultSdpWorkBudget();

/** How a point is solved: up to three relaxations in the same frame, each only when the previous
 * ones did not certify; every stage's bound is valid, the largest is kept.
 *  1. `relaxation`: the papers' lowest-degree relaxation (skipped for sparse, see below);
 *  2. `tightened` (if `tighten`): + box localizers on the sublevel set {f <= f(x0)};
 *  3. `further` (if `tightenFurther`): + SOS multipliers over (1, eta) for the cheirality
 *     constraints.
 * Stages 2 and 3 use only moments the moment matrix already has. On the papers' protocol
 * (bench/sdp_method_study --cells=test) stage 1 certifies 96-100% per cell, stage 2 is solved for
 * 0-4% of the points and brings every cell to >= 99.2%, stage 3 to >= 99.6%. */
struct SdpOptions {
    bool sparse = false;          //!< correlatively sparse relaxation (cliques {x, y_i})
    RelaxationOptions relaxation;  //!< stage 1 (default: the papers' lowest-degree multipliers)
    bool tighten = true;           //!< stage 2
    RelaxationOptions tightened = withBox(CheiralityMultiplier::CONSTANT);
    bool tightenFurther = true;    //!< stage 3
    RelaxationOptions further = withBox(CheiralityMultiplier::ETA);
    /** Sparse: skip stage 1 and start with `tightened`. The sparse lowest-degree relaxation
     * certifies 0-32% of the papers' protocol (its cliques share only the moments of delta of
     * degree <= 2); with box localizers it certifies 99.6-100% outside the outlier cells, in less
     * time than the dense lowest-degree relaxation. */
    bool sparseTightenedOnly = true;
    static RelaxationOptions withBox(CheiralityMultiplier cheirality) {
        RelaxationOptions o;
        o.boxLocalizers = true;
        o.cheirality = cheirality;
        return o;
    }
    /** Theorem 2 test: f(x) - f_lower <= max(certRelTol f(x), certAbsTol). */
    double certRelTol = 1e-5;
    double certAbsTol = 1e-14;
    /** Keep the data of the stage whose bound is the point's (SdpStats::certificate), for
     * TriangulationParams::exportCertificates (kind CERTIFICATE_SDP). Read-only: the solve is the same. */
    bool keepCertificate = false;
    bool polish = true;           //!< local polish of the extracted candidate before the test
    LocalOptions polishOptions;   //!< the polish's settings (the caller's local settings)
    sdp::Settings settings;
    /** Interior-point iterations of all stages of one point together: each stage gets what is
     * left, at most settings.maxIterations. Bounds the time of a point whose relaxations stall
     * (every view seeing the same pixel: 13 s at n = 8 with three stages of 100). A point whose
     * budget is spent stays uncertified (STATUS_NOT_CERTIFIED). 0 (default): only the per-stage
     * cap; a budget of 100 (= sdpMaxIterations) cost the dense protocol the same 3 cells. */
    int iterationBudget = 0;
    /** A stage that spends its whole iteration cap without converging ends the point
     * (uncertified): the stages after it are larger relaxations of the same data. Default false:
     * on the papers' protocol a first stage that runs to its cap is often followed by a second
     * that certifies (with it on, 3 dense cells fell to 241-245/250, below the 99.5% floor); on
     * every view seeing the same pixel it cuts 8.8 s to 2.3 s per point at n = 8. */
    bool stopAfterStall = false;
    /** Work of all stages of one point together, in the units of sdpIterationWork() (about one
     * floating-point operation each): every interior-point iteration of a stage costs its shape's
     * sdpIterationWork(), and a stage may run only as many iterations as the work left pays for
     * (at most settings.maxIterations). A stage that could not get kMinBudgetedIterations (or its
     * whole cap, if smaller) is not run, and the point stays uncertified (STATUS_NOT_CERTIFIED;
     * SdpStats::budgetSpent). Weighting by the cost of an iteration keeps the full iterations of
     * the small relaxations that certify the papers' protocol (n <= 4: three stages of 100
     * iterations are below 30% of the default) and cuts only the large stalled ones (every view
     * seeing the same pixel: 8.8 s per point at n = 8 before). A dense relaxation too large for
     * the budget is replaced by the sparse one (kTypicalStageIterations). Default
     * defaultSdpWorkBudget(); <= 0: unbounded. */
    double workBudget = defaultSdpWorkBudget();
};

struct AutoOptions {
    GaussNewtonOptions local;
    CertificateOptions certificate;
    SdpOptions sdp;
    bool useLagrangian = true; //!< run certificate 1 (off only to exercise the later steps)
    /** When certificate 1 fails, its inequality again with baseline-weighted multipliers
     * (certificate_weighted.hpp; reported as CERTIFIED_LAGRANGIAN). Default true. */
    bool useWeightedLagrangian = true;
    /** With useWeightedLagrangian: the weighted multipliers restricted to band sparseBand +
     * sparseHubs hubs at each end of the track first (certificate_sparse.hpp; O(n b^2) in place of
     * O(n^3)), and the full weighted multipliers only when that attempt does not certify. Each
     * attempt is decided on its own, so this only adds certified points; off to A/B it (benches).
     * Tracks whose pattern holds every pair (2 sparseHubs + sparseBand + 1 >= n) go straight to
     * the full ones. Default true. */
    bool sparseWeightedFirst = true;
    int sparseBand = 6;  //!< b of the sparse-first pattern (multiplier_pattern.hpp; chosen by bench_consensus_cost --sparse-ab)
    int sparseHubs = 2;  //!< k of the sparse-first pattern: hub views at each end
    /** The sparse-first attempt only on sets of at least this many views. Default 0: thresholds of
     * 14, 18 and 22 views changed bench_consensus_cost --sparse-ab by less than its noise (~1%). */
    int sparseMinViews = 0;
    /** When certificate 1 fails (both multipliers), the inverse-depth certificate
     * (certificate_inverse_depth.hpp; reported as CERTIFIED_CONVEXITY, a convexity region like
     * certificate 2). Default true. */
    bool useInverseDepth = true;
    bool useConvexity = true;  //!< run certificate 2 when certificate 1 fails
    bool useSdp = true;        //!< run METHOD_SDP when both fail
    /** With the at-point MSAC inlier rule, METHOD_AUTO's (and METHOD_SDP's) restarts from R
     * minus a view are first screened by a local solve warm-started at R's point
     * (consensus/robust_point.cpp, restartComesBack): one that comes straight back to R is not
     * run. Off only to check that the screen changes no outcome. Default true. */
    bool screenRestarts = true;
    /** Stop before the expensive steps (the inverse-depth certificate, certificate 2, the SDP step
     * and the move to the far point) when the cheap ones (certificate 1 with either multipliers,
     * in the order of the full solve) do not prove the point, and say so (AutoStats::deferred):
     * for the intermediate sets of the at-point inlier iteration, whose solve only steers it.
     * A result that is not deferred is bit for bit the full solve's. Default false. */
    bool deferExpensive = false;
    /** With deferExpensive: the at-point iteration's guess, at the local optimum (world frame),
     * that the views within the threshold there are not the set being solved, so that the
     * iteration moves on and this solve's certificates would only be thrown away. When it says so,
     * the solve stops before every certificate and says it is deferred; a deferred set the
     * iteration ends on is solved again in full (consensus/robust_point.cpp), so a wrong guess
     * costs time, never an outcome. Null: no guess. */
    bool (*movesOn)(const void* context, const Eigen::Vector3d& xWorld) = nullptr;
    const void* movesOnContext = nullptr;
    /** Up to this many views the fallback is the dense relaxation (~1 ms at n = 2, ~60-70 ms
     * at n = 8, steeply growing). Default 8. */
    int maxSdpViews = 8;
    /** Beyond maxSdpViews and up to this many, the correlatively sparse (staged, box-localized)
     * relaxation: ~20 ms at n = 8, ~90 ms at 16, ~0.6 s at 32, ~3 s at 64 per point that
     * neither certificate proves (bench/auto_limits_study). Beyond it the point stays
     * NOT_CERTIFIED. Default 64. */
    int maxSparseSdpViews = 64;
    /** The SDP fallback's work budget (SdpOptions::workBudget, sdpIterationWork() units), when
     * below the SDP's own: a point whose relaxation cannot be solved within it is NOT_CERTIFIED
     * at its local optimum without running it. Default 2.5e7 (about 5 ms of CPU at the SDP work
     * study's slowest rate, 0.2 ns per unit): the slow SDP solves of the forward-motion tail
     * (bench/bench_forward: 100-200 ms per point at 10-40 views) are not run; METHOD_SDP keeps
     * the full budget. While this cap is on (> 0), the sparse relaxation (n > maxSdpViews) is not
     * run at all: it does not fit in it. <= 0: the SDP's own budget, and the sparse relaxation up
     * to maxSparseSdpViews. */
    double sdpWorkBudget = 2.5e7;
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
