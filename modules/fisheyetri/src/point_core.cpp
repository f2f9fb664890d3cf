// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The per-point core: one point from every one of its rays, and the record helpers.
#include "point_core.hpp"

#include <cmath>
#include <exception>
#include <limits>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate_export.hpp"
#include "local_refine.hpp"
#include "problem.hpp"
#include "sdp_method.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

// The embedded solver's report as the public SolverInfo.
void describeSolver(const sdp::Info& info, SolverInfo* si) {
    si->status = static_cast<int>(info.status);
    si->statusName = sdp::toString(info.status);
    si->iterations = info.iterations;
    si->primalObjective = info.primalObjective;
    si->dualObjective = info.dualObjective;
    si->primalResidual = info.primalResidual;
    si->dualResidual = info.dualResidual;
    si->gap = info.gap;
    si->solveTime = info.solveTime;
}

// The point, g, f, the bound and the angular errors of the estimate (normalized frame; the
// criterion and the angles are invariant under the normalization).
void describeEstimate(const PointProblem& problem, const Estimate& e, TriangulationResult* r) {
    const Eigen::Vector3d point = problem.toWorld(e.point);
    r->point = Vec3d(point.x(), point.y(), point.z());
    r->residual = residual(problem.rays, e.point);
    r->cost = 1.0 - r->residual;
    const int n = problem.size();
    // push_back into room for n: resize() on the reset, empty vector zero-fills it out of line first.
    std::vector<double>& angular = r->angularErrors;
    angular.clear();
    if (angular.capacity() < static_cast<size_t>(n)) angular.reserve(n);
    for (int i = 0; i < n; ++i)
        angular.push_back(angularError(problem.rays.centers[i], problem.rays.bearings[i], e.point));
    if (std::isfinite(e.residualLowerBound)) {
        r->residualLowerBound = e.residualLowerBound;
        r->bound = 1.0 - e.residualLowerBound;
        r->gap = r->residual - r->residualLowerBound;
    }
}

// The method on the problem, from the algebraic estimate x0; the SDP's report in *solver.
Estimate runMethod(const PointProblem& problem, const Eigen::Vector3d& x0, const TriangulationParams& params,
                   const SolverOptions& options, TriangulationResult* r, AutoStats* autoStats) {
    thread_local SdpTriangulator triangulator;  // relaxation structures and workspaces, per thread
    if (params.method == METHOD_AUTO) {
        AutoStats& stats = *autoStats;
        const Estimate e = solveAuto(problem, x0, options.automatic, &triangulator, &stats);
        r->certifiedBy = stats.certifiedBy;
        if (stats.sdpRan) describeSolver(stats.sdpInfo, &r->solver);
        if (options.deferred) *options.deferred = stats.deferred;
        return e;
    }
    Estimate local = refineLocal(problem, x0, options.local);
    if (params.method != METHOD_SDP || classify(problem, local, x0, false) != STATUS_OK) return local;
    // Beyond the sparse relaxation's view limit the SDP is not run (seconds per point at 64
    // views): the point is NOT_CERTIFIED. Beyond the dense relaxation's, the sparse one runs.
    const int n = problem.size();
    if (n > options.automatic.maxSparseSdpViews) return local;
    SdpOptions sdpOptions = options.sdp;
    sdpOptions.sparse = sdpOptions.sparse || n > kMaxDenseSdpViews;
    // The relaxation, re-centred at the local optimum (TAC 2014 Theorems 1-2).
    SdpStats stats;
    Estimate e = triangulator.solve(problem, local.point, sdpOptions, &stats);
    e.iterations += local.iterations;
    if (e.exact && autoStats) {
        autoStats->certifiedBy = CERTIFIED_SDP;  // for the export only (METHOD_SDP reports no certifiedBy)
        autoStats->sdpCertificate = std::move(stats.certificate);
    }
    describeSolver(stats.info, &r->solver);
    return e;
}

}  // namespace

// resetResult() resets the members of the record's lists and these three; a member added to
// TriangulationResult outside them changes its size and stops the build here.
struct ResultMembers {
    int method;
    CV_FISHEYETRI_POINT_FIELDS(CV_FISHEYETRI_DECLARE_MEMBER)
    CV_FISHEYETRI_VIEW_FIELDS(CV_FISHEYETRI_DECLARE_VIEWS)
    SolverInfo solver;
    Certificate certificate;
};
static_assert(sizeof(ResultMembers) == sizeof(TriangulationResult), "resetResult() must reset every member");

void resetResult(TriangulationResult* r) {
    // Member by member (a default result moved in cost ~300 instructions a point: a temporary
    // with its string and vectors, and their frees); the per-view vectors keep their capacity.
    r->method = METHOD_AUTO;
#define FT_INIT(Type, name, batchName, BatchType, init, doc) r->name = init;
    CV_FISHEYETRI_POINT_FIELDS(FT_INIT)
#undef FT_INIT
#define FT_CLEAR(Type, name, BatchType, missing, doc) r->name.clear();
    CV_FISHEYETRI_VIEW_FIELDS(FT_CLEAR)
#undef FT_CLEAR
    r->solver = SolverInfo();
    r->certificate = Certificate();
}

void spreadOverLiftedViews(const std::vector<int>& viewStatus, TriangulationResult* out) {
    const int k = static_cast<int>(viewStatus.size());
    thread_local std::vector<double> angular;
    thread_local std::vector<bool> inliers;
    const bool hasPoint = !out->angularErrors.empty();
    angular.assign(k, std::numeric_limits<double>::quiet_NaN());
    inliers.assign(k, false);
    for (int i = 0, j = 0; i < k; ++i) {
        if (viewStatus[i] != LIFT_OK) continue;
        if (j < static_cast<int>(out->angularErrors.size())) angular[i] = out->angularErrors[j];
        if (j < static_cast<int>(out->inliers.size())) inliers[i] = out->inliers[j];
        ++j;
    }
    out->inliers.swap(inliers);
    if (hasPoint) out->angularErrors.swap(angular);
}

void solveAllViews(const Rays& worldRays, const TriangulationParams& params, const SolverOptions& options,
                   const char* where, TriangulationResult* out) {
    thread_local PointProblem problem;  // its ray buffers are reused across points
    out->method = params.method;
    if (!makeProblem(worldRays, params.minDistanceRel, params.maxDistanceRel, &problem)) {
        out->status = STATUS_DEGENERATE;  // zero baseline: depth is not observable
        return;
    }
    AlgebraicStats alg;
    const Estimate x0 = solveAlgebraic(problem, params.degenerateTol, &alg);
    if (alg.degenerate) {
        out->status = STATUS_DEGENERATE;  // parallel rays
        return;
    }
    Estimate e;
    AutoStats autoStats;  // METHOD_AUTO's report: which certificate proved the point (exportCertificates)
    try {
        e = params.method == METHOD_ALGEBRAIC ? estimateAt(problem, x0.point)
                                              : runMethod(problem, x0.point, params, options, out, &autoStats);
    } catch (const cv::Exception&) {
        throw;
    } catch (const std::exception& ex) {
        CV_Error(Error::StsInternal, format("%s: internal solver error: %s", where, ex.what()));
    }
    const bool certifying = params.method == METHOD_SDP || params.method == METHOD_AUTO;
    out->status = classify(problem, e, x0.point, certifying);
    out->exact = e.exact && out->status == STATUS_OK;
    if (!out->exact) out->certifiedBy = 0;
    out->iterations = e.iterations;
    describeEstimate(problem, e, out);
    if (params.exportCertificates && out->exact) {
        if (params.method != METHOD_SDP) autoStats.certifiedBy = out->certifiedBy;
        exportCertificate(problem, worldRays, e.point, autoStats, &out->certificate);
    }
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
