// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_AUTO: local solve -> certificate 1 -> certificate 2 -> METHOD_SDP -> not certified.
#ifndef FISHEYETRI_SRC_AUTO_METHOD_HPP
#define FISHEYETRI_SRC_AUTO_METHOD_HPP

#include "certificate.hpp"
#include "gauss_newton.hpp"
#include "problem.hpp"
#include "sdp_method.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Which step of METHOD_AUTO proved the point optimal (TriangulationResult::certifiedBy). */
enum CertifiedBy { CERTIFIED_NONE = 0, CERTIFIED_LAGRANGIAN = 1, CERTIFIED_CONVEXITY = 2, CERTIFIED_SDP = 3 };

struct AutoOptions {
    GaussNewtonOptions local;
    CertificateOptions certificate;
    SdpOptions sdp;
    bool useLagrangian = true; //!< run certificate 1 (off only to exercise the later steps)
    /** When certificate 1 fails, its inequality again with baseline-weighted multipliers
     * (certificate_weighted.hpp; reported as CERTIFIED_LAGRANGIAN). Default true. */
    bool useWeightedLagrangian = true;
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

struct AutoStats {
    Estimate local;              //!< the local solve's estimate
    GaussNewtonStats localStats; //!< and its stats
    int certifiedBy = CERTIFIED_NONE;
    bool weightedMultipliers = false;  //!< certified by certificate 1 with the weighted multipliers
    bool inverseDepth = false;         //!< certified by the inverse-depth certificate (certifiedBy 2)
    bool sdpRan = false;
    sdp::Info sdpInfo;           //!< when sdpRan
    /** The local optimum is on the cheirality boundary, at eps from a centre or at rho
     * (PointProblem::onBoundary): no certificate is attempted (classify() then reports
     * BEHIND_CAMERA or DEGENERATE). */
    bool onBoundary = false;
    /** Not proven, and the criterion's limit at infinity along the mean bearing was feasible and
     * lower than the best point found: the estimate is that far point (classify() then reports
     * BEHIND_CAMERA or DEGENERATE, as for a local optimum at rho). */
    bool movedToInfinity = false;
};

/** METHOD_AUTO from the algebraic estimate x0: the local solve, then the first step that proves
 * the point optimal: certificate 1 (Lagrangian), certificate 2 (convexity region), METHOD_SDP
 * re-centred at the local point (via `sdp`, may be null to skip; dense up to maxSdpViews,
 * sparse up to maxSparseSdpViews). The estimate is the best feasible point known, with the
 * largest valid bound (the far point along the mean bearing when that is lower and nothing is
 * proven); iterations count the local solve's and the SDP's. */
Estimate solveAuto(const PointProblem& problem, const Eigen::Vector3d& x0, const AutoOptions& options,
                   SdpTriangulator* sdp, AutoStats* stats = nullptr);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
