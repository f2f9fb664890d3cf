// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_AUTO: the cheapest step that proves the local optimum global.
#include "auto_method.hpp"

#include <algorithm>
#include <cmath>

#include "certificate_inverse_depth.hpp"
#include "certificate_sparse.hpp"
#include "certificate_weighted.hpp"
#include "multiplier_pattern.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

WeightedCascadeCounters& weightedCascadeCounters() {
    thread_local WeightedCascadeCounters counters;
    return counters;
}

Estimate solveAuto(const PointProblem& problem, const Eigen::Vector3d& x0, const AutoOptions& o, SdpTriangulator* sdp,
                   AutoStats* stats) {
    AutoStats localStats;
    AutoStats& st = stats ? *stats : localStats;
    st = AutoStats();
    st.local = solveGaussNewton(problem, x0, o.local, &st.localStats);
    Estimate out = st.local;
    if (!out.feasible) return out;
    // An optimum against a constraint is not certified. At rho or within ~eps of a centre depth
    // is not observable. On the cheirality boundary certificate 1 does not exist (an active
    // cheirality zeroes a diagonal block of L), certificate 2 has no region (f >= 1/n there) and
    // the staged SDP proved none of 31 such optima in bench/auto_limits_study, at tens of ms each.
    st.onBoundary = st.localStats.minCosine <= kCheiralityBoundary || problem.atInfinity(out.point) ||
                    problem.atCentre(out.point);
    if (st.onBoundary) return out;
    // On the iteration's way, a set that moves on from this point needs no certificate.
    if (o.deferExpensive && o.movesOn && o.movesOn(o.movesOnContext, problem.toWorld(out.point))) {
        st.deferred = true;
        return out;
    }

    // Forward motion (nearly collinear centres): the weighted multipliers first, as certificate
    // 1's minimum-Frobenius ones rarely prove those points and cost the full Cholesky to fail.
    const bool weightedFirst = o.useWeightedLagrangian && nearlyCollinearCentres(problem.rays);
    // The sparse pattern's multipliers first (certificate_sparse.hpp), the full ones when they do
    // not certify: each attempt is decided on its own (either l is a valid choice of multipliers),
    // so the cascade certifies every point the full ones alone certify, and its bound is the larger.
    const auto weighted = [&]() {
        WeightedCascadeCounters& counters = weightedCascadeCounters();
        const int n = problem.size();
        // Band b + k hubs holds every pair when n <= 2k + b + 1 (the n - 2k non-hubs lie within b
        // places of each other): then the full multipliers alone, without building the pattern.
        if (o.sparseWeightedFirst && n >= 3 && n >= o.sparseMinViews && n > 2 * o.sparseHubs + o.sparseBand + 1) {
            thread_local MultiplierPattern pattern;
            assignBandPlusHubsPattern(problem.rays, o.sparseBand, o.sparseHubs, &pattern);
            if (pattern.pairCount() < n * (n - 1) / 2) {
                ++counters.sparseTried;
                const CertificateBound c1s = sparseWeightedLagrangianBoundAt(problem.rays, out.point, pattern, o.certificate);
                out.residualLowerBound = std::max(out.residualLowerBound, c1s.residualLowerBound);
                if (c1s.certified) {
                    ++counters.sparseCertified;
                    out.exact = true;
                    st.certifiedBy = CERTIFIED_LAGRANGIAN;
                    st.weightedMultipliers = st.sparseMultipliers = true;
                    st.sparseBand = o.sparseBand;
                    st.sparseHubs = o.sparseHubs;
                    return true;
                }
            }
        }
        ++counters.fullTried;
        const CertificateBound c1w = weightedLagrangianBoundAt(problem.rays, out.point, o.certificate);
        out.residualLowerBound = std::max(out.residualLowerBound, c1w.residualLowerBound);
        if (!c1w.certified) return false;
        ++counters.fullCertified;
        out.exact = true;
        st.certifiedBy = CERTIFIED_LAGRANGIAN;
        st.weightedMultipliers = true;
        return true;
    };
    // Many views with little parallax: the sublevel set in inverse-depth coordinates, where f is
    // convex (certificate_inverse_depth.hpp).
    const auto inverseDepth = [&]() {
        const CertificateBound c3 = inverseDepthBoundAt(problem.rays, out.point, o.certificate);
        out.residualLowerBound = std::max(out.residualLowerBound, c3.residualLowerBound);
        if (!c3.certified) return false;
        out.exact = true;
        st.certifiedBy = CERTIFIED_CONVEXITY;
        st.inverseDepth = true;
        return true;
    };
    if (weightedFirst && weighted()) return out;
    // Deferred: the full solve's next step is the inverse-depth certificate here.
    if (weightedFirst && o.deferExpensive && o.useInverseDepth) {
        st.deferred = true;
        return out;
    }
    // Where the weighted multipliers fail on nearly collinear centres, the minimum-Frobenius ones
    // hardly ever prove the point (doc/hard_tail.md) and cost the 3n x 3n Cholesky to fail: the
    // inverse-depth certificate goes first.
    if (weightedFirst && o.useInverseDepth && inverseDepth()) return out;
    if (o.useLagrangian) {
        // out.point is feasible (out.feasible) and off the boundary: lagrangianCertificate's
        // feasibility test would pass, so its bound alone decides.
        const CertificateBound c1 = lagrangianBoundAt(problem.rays, out.point, o.certificate);
        out.residualLowerBound = std::max(out.residualLowerBound, c1.residualLowerBound);
        if (c1.certified) {
            out.exact = true;
            st.certifiedBy = CERTIFIED_LAGRANGIAN;
            return out;
        }
    }
    // Certificate 1's inequality with baseline-weighted multipliers (certificate_weighted.hpp).
    if (o.useWeightedLagrangian && !weightedFirst && problem.size() >= 3 && weighted()) return out;
    if (o.deferExpensive) {
        st.deferred = true;
        return out;
    }
    if (o.useInverseDepth && !weightedFirst && problem.size() >= 3 && inverseDepth()) return out;
    if (o.useConvexity) {
        const Estimate c2 = convexityCertificate(problem, out.point, o.certificate);
        out.residualLowerBound = std::max(out.residualLowerBound, c2.residualLowerBound);
        if (c2.exact) {
            out.exact = true;
            st.certifiedBy = CERTIFIED_CONVEXITY;
            return out;
        }
    }
    const int n = problem.size();
    // Under sdpWorkBudget the sparse relaxation is not run: it needs ~20 ms at 8 views and ~90 ms
    // at 16 (the header), so within ~5 ms it only spends the budget (bench/bench_forward: none of
    // the forward-motion points at 10-40 views was proven so, at 1.5-3 ms each).
    const bool capped = o.sdpWorkBudget > 0.0;
    const bool dense = n <= o.maxSdpViews, sparse = !dense && !capped && n <= o.maxSparseSdpViews;
    if (o.useSdp && sdp && (dense || sparse)) {
        SdpOptions so = o.sdp;
        so.sparse = so.sparse || sparse;
        if (o.sdpWorkBudget > 0.0 && (!(so.workBudget > 0.0) || o.sdpWorkBudget < so.workBudget)) so.workBudget = o.sdpWorkBudget;
        SdpStats sdpStats;
        const Estimate s = sdp->solve(problem, out.point, so, &sdpStats);
        st.sdpRan = true;
        st.sdpInfo = sdpStats.info;
        out.iterations += s.iterations;
        if (std::isfinite(s.residual) && s.residual < out.residual && problem.isFeasible(s.point)) {
            out.point = s.point;
            out.residual = s.residual;
        }
        if (std::isfinite(s.residualLowerBound)) out.residualLowerBound = std::max(out.residualLowerBound, s.residualLowerBound);
        if (s.exact) {
            out.exact = true;
            st.certifiedBy = CERTIFIED_SDP;
            if (so.keepCertificate) st.sdpCertificate = std::move(sdpStats.certificate);
        }
    }
    // Not proven: when the criterion's limit at infinity (along the mean bearing) is feasible and
    // lower, the optimum is out there and the point is not; the local solve can stop short of it
    // where f is flat (diverging rays: f - f_inf ~ 1/||x||), at a place that depends on round-off,
    // so that one similarity of the world gave NOT_CERTIFIED at a worse point and another
    // BEHIND_CAMERA at the far bound (Properties.Similarity..., 4 of 10^5 instances).
    if (!out.exact) {
        const Estimate far = farEstimateAlongTheMeanBearing(problem);
        if (far.feasible && far.residual < out.residual) {
            out.point = far.point;
            out.residual = far.residual;
            st.movedToInfinity = true;
        }
    }
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
