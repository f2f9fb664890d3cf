// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_AUTO: local solve -> certificate 1 -> certificate 2 -> METHOD_SDP -> not certified.
#ifndef FISHEYETRI_SRC_AUTO_METHOD_HPP
#define FISHEYETRI_SRC_AUTO_METHOD_HPP

#include "certificate.hpp"
#include "gauss_newton.hpp"
#include "method_options.hpp"
#include "problem.hpp"
#include "sdp_method.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Which step of METHOD_AUTO proved the point optimal (TriangulationResult::certifiedBy). */
enum CertifiedBy { CERTIFIED_NONE = 0, CERTIFIED_LAGRANGIAN = 1, CERTIFIED_CONVEXITY = 2, CERTIFIED_SDP = 3 };

struct AutoStats {
    Estimate local;              //!< the local solve's estimate
    GaussNewtonStats localStats; //!< and its stats
    int certifiedBy = CERTIFIED_NONE;
    bool weightedMultipliers = false;  //!< certified by certificate 1 with the weighted multipliers
    /** Of those, by the sparse-first attempt (AutoOptions::sparseWeightedFirst; the pattern's
     * multipliers); false: by the full weighted multipliers (or not by the weighted ones). */
    bool sparseMultipliers = false;
    int sparseBand = 0, sparseHubs = 0;  //!< with sparseMultipliers: the pattern (AutoOptions::sparseBand, sparseHubs)
    bool inverseDepth = false;         //!< certified by the inverse-depth certificate (certifiedBy 2)
    bool sdpRan = false;
    sdp::Info sdpInfo;           //!< when sdpRan
    /** SdpOptions::keepCertificate: the SDP step's certificate data (certifiedBy 3; also filled
     * by METHOD_SDP's runMethod()). */
    SdpCertificateData sdpCertificate;
    /** The local optimum is on the cheirality boundary, at eps from a centre or at rho
     * (PointProblem::onBoundary): no certificate is attempted (classify() then reports
     * BEHIND_CAMERA or DEGENERATE). */
    bool onBoundary = false;
    /** Not proven, and the criterion's limit at infinity along the mean bearing was feasible and
     * lower than the best point found: the estimate is that far point (classify() then reports
     * BEHIND_CAMERA or DEGENERATE, as for a local optimum at rho). */
    bool movedToInfinity = false;
    /** AutoOptions::deferExpensive: the cheap certificates did not prove the point and the solve
     * stopped before the expensive steps (the estimate is the local optimum, not exact). */
    bool deferred = false;
};

/** Per-thread counts of METHOD_AUTO's weighted-multiplier attempts (for the benches): the
 * sparse-first pattern's tried and certified, the full weighted multipliers' tried and certified. */
struct WeightedCascadeCounters {
    long sparseTried = 0, sparseCertified = 0, fullTried = 0, fullCertified = 0;
};
WeightedCascadeCounters& weightedCascadeCounters();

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
