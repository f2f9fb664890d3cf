// triangulate(): boundary checks, lifting, the method dispatch and the per-view errors.
#include "opencv2/fisheyetri/triangulation.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "algebraic.hpp"
#include "certificate.hpp"
#include "input.hpp"
#include "local_refine.hpp"
#include "observations.hpp"
#include "rays.hpp"
#include "sdp_method.hpp"

namespace cv {
namespace fisheyetri {

namespace {
std::atomic<int> gNumThreads{1};
}  // namespace

void setNumThreads(int numThreads) {
    if (numThreads < 1) numThreads = std::max(1, cv::getNumberOfCPUs());
    gNumThreads.store(numThreads);
}

int getNumThreads() { return gNumThreads.load(); }

const char* statusToString(int status) {
    switch (status) {
        case STATUS_OK: return "OK";
        case STATUS_DEGENERATE: return "DEGENERATE";
        case STATUS_BEHIND_CAMERA: return "BEHIND_CAMERA";
        case STATUS_OUTSIDE_VALID_REGION: return "OUTSIDE_VALID_REGION";
        case STATUS_NOT_CERTIFIED: return "NOT_CERTIFIED";
        case STATUS_NOT_CONVERGED: return "NOT_CONVERGED";
        default: return "UNKNOWN";
    }
}

const char* methodToString(int method) {
    switch (method) {
        case METHOD_ALGEBRAIC: return "ALGEBRAIC";
        case METHOD_LOCAL: return "LOCAL";
        case METHOD_SDP: return "SDP";
        case METHOD_AUTO: return "AUTO";
        default: return "UNKNOWN";
    }
}

namespace {

void checkParams(const TriangulationParams& p, const char* where) {
    if (p.method != METHOD_ALGEBRAIC && p.method != METHOD_LOCAL && p.method != METHOD_SDP && p.method != METHOD_AUTO)
        CV_Error(Error::StsBadArg, format("%s: method %d is not available (use METHOD_ALGEBRAIC, METHOD_LOCAL, METHOD_SDP or METHOD_AUTO)",
                                          where, p.method));
    if (!(p.certRelTol >= 0.0) || !(p.certAbsTol >= 0.0) || p.sdpMaxIterations < 1)
        CV_Error(Error::StsBadArg, format("%s: certRelTol >= 0, certAbsTol >= 0 and sdpMaxIterations >= 1 required", where));
    if (!(p.minDistanceRel >= 0.0) || !(p.maxDistanceRel > p.minDistanceRel) || !std::isfinite(p.maxDistanceRel))
        CV_Error(Error::StsBadArg, format("%s: need 0 <= minDistanceRel < maxDistanceRel < inf", where));
    if (!(p.degenerateTol >= 0.0) || !(p.localXtolRel > 0.0) || p.localMaxIterations < 1)
        CV_Error(Error::StsBadArg, format("%s: degenerateTol >= 0, localXtolRel > 0 and localMaxIterations >= 1 required", where));
}

// Fills the per-view errors, g and f of the point xn of the normalized frame (world point
// origin + scale * xn). The criterion and the angles are invariant under the normalization.
void describePoint(const std::vector<Camera>& cameras, const std::vector<Vec2d>& pixels, const detail::Rays& unit,
                   const detail::Normalization& nrm, const Eigen::Vector3d& xn, TriangulationResult* r) {
    const int n = unit.size();
    const Eigen::Vector3d point = nrm.origin + nrm.scale * xn;
    r->point = Vec3d(point.x(), point.y(), point.z());
    r->residual = detail::residual(unit, xn);
    r->cost = 1.0 - r->residual;
    r->angularErrors.resize(n);
    r->reprojectionErrors.resize(n);
    for (int i = 0; i < n; ++i) {
        r->angularErrors[i] = detail::angularError(unit.centers[i], unit.bearings[i], xn);
        Vec2d p;
        const Camera& cam = cameras[i];
        r->reprojectionErrors[i] = cam.projectCam(cam.R_cam_from_world * r->point + cam.t_cam_from_world, p) == LIFT_OK
                                       ? norm(p - pixels[i])
                                       : std::numeric_limits<double>::quiet_NaN();
    }
}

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

// METHOD_AUTO on the normalized rays (see certificate.hpp); the statuses follow METHOD_LOCAL's.
void runAuto(const detail::Rays& unit, const Eigen::Vector3d& x0, const TriangulationParams& params,
             TriangulationResult* result, Eigen::Vector3d* xn) {
    thread_local detail::SdpTriangulator triangulator;
    detail::AutoOptions o;
    o.local.minDistance = o.sdp.minDistance = params.minDistanceRel;
    o.local.maxDistance = o.sdp.maxDistance = params.maxDistanceRel;
    o.local.nloptXtolRel = params.localXtolRel;
    o.local.nloptMaxIterations = params.localMaxIterations;
    o.sdp.sparse = params.sdpSparse;
    o.sdp.certRelTol = params.certRelTol;
    o.sdp.certAbsTol = params.certAbsTol;
    o.sdp.settings.maxIterations = params.sdpMaxIterations;
    o.sdp.settings.tolerance = params.sdpTolerance;
    const detail::AutoOutcome a = detail::solveAuto(unit, x0, o, &triangulator);
    *xn = a.point;
    result->iterations = a.local.iterations;
    result->status = STATUS_OK;
    if (!a.local.feasible) result->status = STATUS_NOT_CONVERGED;
    if (a.point.norm() > 0.99 * o.local.maxDistance)
        result->status = detail::minCosine(unit, x0) < 0.0 ? STATUS_BEHIND_CAMERA : STATUS_DEGENERATE;
    else if (detail::atCentre(unit, a.point, o.local.minDistance))
        result->status = STATUS_DEGENERATE;  // the optimum collapsed onto a camera centre
    else if (result->status == STATUS_OK && detail::minCosine(unit, a.point) <= 1e-9)
        result->status = STATUS_BEHIND_CAMERA;
    if (result->status == STATUS_OK && !a.exact) result->status = STATUS_NOT_CERTIFIED;
    result->exact = a.exact && result->status == STATUS_OK;
    result->certifiedBy = result->exact ? a.certifiedBy : 0;
    if (std::isfinite(a.residualLowerBound)) {
        result->residualLowerBound = a.residualLowerBound;
        result->bound = 1.0 - a.residualLowerBound;
    }
    if (a.sdpRan) {
        result->iterations += a.sdpInfo.iterations;
        describeSolver(a.sdpInfo, &result->solver);
    }
}

// Resets every field of *r to its default, keeping the capacity of its per-view vectors.
void resetResult(TriangulationResult* r) {
    std::vector<double> angular = std::move(r->angularErrors), reprojection = std::move(r->reprojectionErrors);
    std::vector<int> views = std::move(r->viewStatus);
    *r = TriangulationResult();
    angular.clear(), reprojection.clear(), views.clear();
    r->angularErrors = std::move(angular);
    r->reprojectionErrors = std::move(reprojection);
    r->viewStatus = std::move(views);
}

// The triangulation of already-checked input: the core shared by triangulate and
// triangulatePoints. Writes every field of *out; allocates only when a per-view vector of *out
// (or the thread's ray buffer) has to grow.
void triangulateChecked(const std::vector<Camera>& cameras, const std::vector<Vec2d>& pixels,
                        const TriangulationParams& params, TriangulationResult* out) {
    thread_local detail::Rays unitBuffer;
    resetResult(out);
    TriangulationResult& result = *out;
    result.method = params.method;
    detail::Rays& unit = unitBuffer;
    if (!detail::liftToRays(cameras, pixels, &unit, &result.viewStatus)) {
        result.status = STATUS_OUTSIDE_VALID_REGION;
        return;
    }
    const detail::Normalization nrm = detail::normalizationOf(unit);
    if (!(nrm.scale > 1e-12 * (1.0 + nrm.origin.norm()))) {
        result.status = STATUS_DEGENERATE;  // zero baseline: depth is not observable
        return;
    }
    detail::normalizeInPlace(&unit, nrm);
    const detail::AlgebraicSolution alg = detail::solveAlgebraic(unit, params.degenerateTol);
    if (alg.degenerate) {
        result.status = STATUS_DEGENERATE;
        return;
    }
    Eigen::Vector3d xn = alg.point;
    result.status = STATUS_OK;
    if (params.method == METHOD_AUTO) {
        runAuto(unit, alg.point, params, &result, &xn);
        describePoint(cameras, pixels, unit, nrm, xn, &result);
        if (std::isfinite(result.residualLowerBound)) result.gap = result.residual - result.residualLowerBound;
        return;
    }
    if (params.method == METHOD_LOCAL || params.method == METHOD_SDP) {
        detail::LocalOptions options;
        options.minDistance = params.minDistanceRel;
        options.maxDistance = params.maxDistanceRel;
        options.xtolRel = params.localXtolRel;
        options.maxIterations = params.localMaxIterations;
        const detail::LocalSolution local = detail::refineLocal(unit, alg.point, options);
        xn = local.point;
        result.iterations = local.iterations;
        if (!local.converged && !local.feasible) result.status = STATUS_NOT_CONVERGED;
        // An optimum on the cheirality boundary, or at infinity when the rays meet only behind
        // a camera, means the rays diverge; at infinity otherwise, they are (nearly) parallel.
        const bool atInfinity = xn.norm() > 0.99 * options.maxDistance;
        const bool raysMeetBehind = detail::minCosine(unit, alg.point) < 0.0;
        if (atInfinity) result.status = raysMeetBehind ? STATUS_BEHIND_CAMERA : STATUS_DEGENERATE;
        if (result.status == STATUS_OK && detail::minCosine(unit, xn) <= 1e-9) result.status = STATUS_BEHIND_CAMERA;
    } else if (detail::minCosine(unit, xn) < 0.0) {
        result.status = STATUS_BEHIND_CAMERA;
    }
    if (params.method == METHOD_SDP && result.status == STATUS_OK) {
        // The relaxation, re-centred at the local optimum (TAC 2014 Theorems 1-2).
        thread_local detail::SdpTriangulator triangulator;
        detail::SdpOptions options;
        options.sparse = params.sdpSparse;
        options.minDistance = params.minDistanceRel;
        options.maxDistance = params.maxDistanceRel;
        options.certRelTol = params.certRelTol;
        options.certAbsTol = params.certAbsTol;
        options.settings.maxIterations = params.sdpMaxIterations;
        options.settings.tolerance = params.sdpTolerance;
        const detail::SdpOutcome sdp = triangulator.solve(unit, xn, options);
        xn = sdp.point;
        result.exact = sdp.exact;
        if (std::isfinite(sdp.residualLowerBound)) {
            result.residualLowerBound = sdp.residualLowerBound;
            result.bound = 1.0 - sdp.residualLowerBound;
        }
        result.status = sdp.exact ? STATUS_OK : STATUS_NOT_CERTIFIED;
        result.iterations += sdp.info.iterations;
        describeSolver(sdp.info, &result.solver);
    }
    describePoint(cameras, pixels, unit, nrm, xn, &result);
    if (std::isfinite(result.residualLowerBound)) result.gap = result.residual - result.residualLowerBound;
}

void checkCameras(const std::vector<Camera>& cameras, const char* where) {
    for (size_t i = 0; i < cameras.size(); ++i) {
        try {
            cameras[i].validate(where);
        } catch (const cv::Exception&) {
            // Only on failure: validate again with the camera's index in the message.
            cameras[i].validate(format("%s: camera %d", where, static_cast<int>(i)).c_str());
        }
    }
}

}  // namespace

TriangulationResult triangulate(const std::vector<Camera>& cameras, InputArray imagePoints,
                                const TriangulationParams& params) {
    const char* where = "triangulate";
    checkParams(params, where);
    if (cameras.size() < 2)
        CV_Error(Error::StsBadArg, format("%s: need at least two views (got %d cameras)", where, static_cast<int>(cameras.size())));
    checkCameras(cameras, where);
    thread_local std::vector<double> uv;  // reused: no allocation per call
    thread_local std::vector<Vec2d> pixels;
    detail::readPoints(imagePoints, 2, where, "imagePoints", &uv);
    if (uv.size() != 2 * cameras.size())
        CV_Error(Error::StsBadArg, format("%s: imagePoints has %d points for %d cameras; need one per camera",
                                          where, static_cast<int>(uv.size() / 2), static_cast<int>(cameras.size())));
    pixels.resize(cameras.size());
    for (size_t i = 0; i < cameras.size(); ++i) {
        pixels[i] = Vec2d(uv[2 * i], uv[2 * i + 1]);
        if (!std::isfinite(pixels[i][0]) || !std::isfinite(pixels[i][1]))
            CV_Error(Error::StsBadArg, format("%s: imagePoints[%d] is not finite", where, static_cast<int>(i)));
    }
    TriangulationResult result;
    triangulateChecked(cameras, pixels, params, &result);
    return result;
}

std::vector<TriangulationResult> triangulatePoints(const std::vector<Camera>& cameras, InputArray imagePoints,
                                                   const TriangulationParams& params) {
    const char* where = "triangulatePoints";
    checkParams(params, where);
    checkCameras(cameras, where);
    const int V = static_cast<int>(cameras.size());
    if (V < 2) CV_Error(Error::StsBadArg, format("%s: need at least two cameras (got %d)", where, V));
    Mat m = imagePoints.getMat();
    if (m.depth() != CV_64F && m.depth() != CV_32F)
        CV_Error(Error::StsBadArg, format("%s: imagePoints must be CV_32F or CV_64F", where));
    int P = 0;
    if (m.dims == 2 && m.channels() == 1 && m.cols == 2 * V) P = m.rows;
    else if (m.dims == 2 && m.channels() == 2 && m.cols == V) P = m.rows;
    else if (m.dims == 3 && m.channels() == 1 && m.size[1] == V && m.size[2] == 2) P = m.size[0];
    else
        CV_Error(Error::StsBadArg, format("%s: imagePoints must be (P, V, 2), (P, 2V) or P x V 2-channel with V = %d cameras",
                                          where, V));
    Mat flat;  // (P, 2V) doubles: a view of the input when it is already CV_64F and continuous
    if (m.depth() == CV_64F && m.isContinuous()) flat = m.reshape(1, P);
    else {
        Mat converted;  // continuous, whatever the input's strides
        m.convertTo(converted, CV_64F);
        flat = converted.reshape(1, P);
    }
    std::vector<TriangulationResult> results(static_cast<size_t>(P));
    // One track: independent of every other, so any thread count gives identical results.
    auto track = [&](int p, std::vector<Camera>& seenCams, std::vector<Vec2d>& seenPixels, std::vector<int>& seenIndex) {
        seenCams.clear();
        seenPixels.clear();
        seenIndex.clear();
        const double* row = flat.ptr<double>(p);
        for (int v = 0; v < V; ++v) {
            if (std::isnan(row[2 * v]) || std::isnan(row[2 * v + 1])) continue;
            seenCams.push_back(cameras[v]);
            seenPixels.emplace_back(row[2 * v], row[2 * v + 1]);
            seenIndex.push_back(v);
        }
        TriangulationResult& r = results[p];
        if (seenCams.size() < 2) {
            r.method = params.method;
            r.status = STATUS_DEGENERATE;
            r.viewStatus.assign(V, LIFT_NOT_OBSERVED);
            r.angularErrors.assign(V, std::numeric_limits<double>::quiet_NaN());
            r.reprojectionErrors.assign(V, std::numeric_limits<double>::quiet_NaN());
            for (size_t k = 0; k < seenIndex.size(); ++k) {
                Vec3d b;
                r.viewStatus[seenIndex[k]] = seenCams[k].liftPixel(seenPixels[k], b);
            }
            return;
        }
        if (static_cast<int>(seenCams.size()) == V) {  // every view seen: no re-indexing
            triangulateChecked(seenCams, seenPixels, params, &r);
            return;
        }
        thread_local TriangulationResult seen;  // its per-view vectors are reused across tracks
        triangulateChecked(seenCams, seenPixels, params, &seen);
        // The per-view arrays are re-laid over all V cameras, NaN where not seen. They are moved
        // out of `seen` around the copy of its scalar fields, and back after, for reuse.
        std::vector<double> angular = std::move(seen.angularErrors), reprojection = std::move(seen.reprojectionErrors);
        std::vector<int> views = std::move(seen.viewStatus);
        r = seen;
        r.angularErrors.assign(V, std::numeric_limits<double>::quiet_NaN());
        r.reprojectionErrors.assign(V, std::numeric_limits<double>::quiet_NaN());
        r.viewStatus.assign(V, LIFT_NOT_OBSERVED);
        for (size_t k = 0; k < seenIndex.size(); ++k) {
            r.viewStatus[seenIndex[k]] = views[k];
            if (!angular.empty()) {
                r.angularErrors[seenIndex[k]] = angular[k];
                r.reprojectionErrors[seenIndex[k]] = reprojection[k];
            }
        }
        seen.angularErrors = std::move(angular);
        seen.reprojectionErrors = std::move(reprojection);
        seen.viewStatus = std::move(views);
    };
    const int threads = getNumThreads();
    auto range = [&](const Range& rg) {
        std::vector<Camera> seenCams;
        std::vector<Vec2d> seenPixels;
        std::vector<int> seenIndex;
        seenCams.reserve(V), seenPixels.reserve(V), seenIndex.reserve(V);
        for (int p = rg.start; p < rg.end; ++p) track(p, seenCams, seenPixels, seenIndex);
    };
    if (threads <= 1 || P < 64) range(Range(0, P));
    else parallel_for_(Range(0, P), range, static_cast<double>(threads) * 4.0);
    return results;
}

}  // namespace fisheyetri
}  // namespace cv
