// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The public entry points triangulate, triangulateRays, triangulatePoints: boundary checks, then
// the batch core (batch_core.hpp; triangulateRays: the per-point solve).
#include "opencv2/fisheyetri/triangulation.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "batch_core.hpp"
#include "input.hpp"
#include "params.hpp"
#include "rays.hpp"
#include "point_core.hpp"
#include "solve_point.hpp"
#include "uncertainty/describe_uncertainty.hpp"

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
        case STATUS_LOW_PARALLAX: return "LOW_PARALLAX";
        case STATUS_NO_CONSENSUS: return "NO_CONSENSUS";
        case STATUS_AT_INFINITY: return "AT_INFINITY";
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

// triangulatePoints' layout: one TriangulationResult per track, per-view arrays over all V
// cameras (NaN errors and LIFT_NOT_OBSERVED where a view does not see the track).
class TrackSink : public detail::GroupSink {
public:
    TrackSink(int V, std::vector<TriangulationResult>* results) : V_(V), results_(results) {}
    void store(int64_t g, const detail::ObservationGroups& groups, TriangulationResult& seen) override {
        TriangulationResult& r = (*results_)[static_cast<size_t>(g)];
        detail::copyPointFields(seen, &r);
        const int k = groups.size(g);
        if (k == V_ && seen.angularErrors.size() == static_cast<size_t>(k)) {
            // Every camera sees the track (its rows are in camera order): the scratch result's
            // per-view vectors are the track's as they are. They move over, and the scratch result
            // takes room for V views (what r would have allocated here), so that no later group
            // grows it again: one allocation per vector and track.
#define FT_MOVE(Type, name, BatchType, missing, doc) \
    r.name.swap(seen.name);                          \
    seen.name.reserve(V_);
            CV_FISHEYETRI_VIEW_FIELDS(FT_MOVE)
#undef FT_MOVE
            return;
        }
#define FT_MISSING(Type, name, BatchType, missing, doc) r.name.assign(V_, missing);
        CV_FISHEYETRI_VIEW_FIELDS(FT_MISSING)
#undef FT_MISSING
        for (int j = 0; j < groups.size(g); ++j) {
            const int v = groups.cameraIndices[groups.row(g, j)];
#define FT_SPREAD(Type, name, BatchType, missing, doc) \
    if (static_cast<size_t>(j) < seen.name.size()) r.name[v] = seen.name[j];
            CV_FISHEYETRI_VIEW_FIELDS(FT_SPREAD)
#undef FT_SPREAD
        }
    }

private:
    int V_;
    std::vector<TriangulationResult>* results_;
};

}  // namespace

TriangulationResult triangulate(const std::vector<Camera>& cameras, InputArray imagePoints,
                                const TriangulationParams& params) {
    const char* where = "triangulate";
    params.check(where);
    if (cameras.size() < 2)
        CV_Error(Error::StsBadArg, format("%s: need at least two views (got %d cameras)", where, static_cast<int>(cameras.size())));
    detail::checkCameras(cameras, where);
    thread_local std::vector<double> uv;  // reused: no allocation per call
    thread_local std::vector<int32_t> cameraIndices;
    thread_local detail::Rays rays;
    detail::readPoints(imagePoints, 2, where, "imagePoints", &uv);
    const int n = static_cast<int>(cameras.size());
    if (uv.size() != 2 * cameras.size())
        CV_Error(Error::StsBadArg, format("%s: imagePoints has %d points for %d cameras; need one per camera",
                                          where, static_cast<int>(uv.size() / 2), n));
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(uv[2 * i]) || !std::isfinite(uv[2 * i + 1]))
            CV_Error(Error::StsBadArg, format("%s: imagePoints[%d] is not finite", where, i));
    // One group of n rows, row i seen by camera i: the batch core's per-group function.
    cameraIndices.resize(n);
    for (int i = 0; i < n; ++i) cameraIndices[i] = i;
    const int64_t offsets[2] = {0, n};
    detail::ObservationGroups group;
    group.cameraIndices = cameraIndices.data();
    group.imagePoints = uv.data();
    group.offsets = offsets;
    group.count = 1;
    const detail::PreparedCameras prepared(cameras, false);  // each camera serves one row: nothing to store
    TriangulationResult result;
    detail::triangulateGroup(prepared, group, 0, params, detail::solverOptionsOf(params), where, &rays, &result);
    return result;
}

TriangulationResult triangulateRays(InputArray centers, InputArray bearings, const TriangulationParams& params) {
    const char* where = "triangulateRays";
    params.check(where);
    thread_local std::vector<double> c, w;  // reused: no allocation per call
    detail::readPoints(centers, 3, where, "centers", &c);
    detail::readPoints(bearings, 3, where, "bearings", &w);
    const int n = static_cast<int>(c.size() / 3);
    if (w.size() != c.size())
        CV_Error(Error::StsBadArg, format("%s: centers has %d rays and bearings %d; need one bearing per centre", where, n,
                                          static_cast<int>(w.size() / 3)));
    if (n < 2) CV_Error(Error::StsBadArg, format("%s: need at least two rays (got %d)", where, n));
    thread_local detail::Rays rays;
    rays.centers.resize(n);
    rays.bearings.resize(n);
    for (int i = 0; i < n; ++i) {
        rays.centers[i] = Eigen::Vector3d(c[3 * i], c[3 * i + 1], c[3 * i + 2]);
        rays.bearings[i] = Eigen::Vector3d(w[3 * i], w[3 * i + 1], w[3 * i + 2]);
        if (!rays.centers[i].allFinite())
            CV_Error(Error::StsBadArg, format("%s: centers[%d] is not finite", where, i));
        if (!rays.bearings[i].allFinite())
            CV_Error(Error::StsBadArg, format("%s: bearings[%d] is not finite", where, i));
        // A direction must survive normalization: its norm squared may neither vanish nor overflow.
        const double norm2 = rays.bearings[i].squaredNorm();
        if (!(norm2 > 1e-200) || !std::isfinite(norm2))
            CV_Error(Error::StsBadArg, format("%s: bearings[%d] has no direction (norm %g)", where, i, std::sqrt(norm2)));
    }
    TriangulationResult result;
    result.viewStatus.assign(n, LIFT_OK);
    detail::solvePoint(rays, params, detail::solverOptionsOf(params), where, &result);
    detail::describeRayUncertainty(rays, params, &result);
    result.reprojectionErrors.assign(n, std::numeric_limits<double>::quiet_NaN());
    return result;
}

std::vector<TriangulationResult> triangulatePoints(const std::vector<Camera>& cameras, InputArray imagePoints,
                                                   const TriangulationParams& params) {
    const char* where = "triangulatePoints";
    params.check(where);
    detail::checkCameras(cameras, where);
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
    // The tracks as observation rows (the views that see each, in camera order), then the
    // observation path: the same per-point results as triangulateObservations().
    std::vector<int64_t> offsets(static_cast<size_t>(P) + 1, 0);
    std::vector<int32_t> cameraIndices;
    std::vector<double> uv;
    cameraIndices.reserve(static_cast<size_t>(P) * V);  // at most every entry: no regrowth
    uv.reserve(static_cast<size_t>(P) * V * 2);
    for (int p = 0; p < P; ++p) {
        const double* row = flat.ptr<double>(p);
        for (int v = 0; v < V; ++v) {
            if (std::isnan(row[2 * v]) || std::isnan(row[2 * v + 1])) continue;
            cameraIndices.push_back(v);
            uv.push_back(row[2 * v]);
            uv.push_back(row[2 * v + 1]);
        }
        offsets[p + 1] = static_cast<int64_t>(cameraIndices.size());
    }
    detail::ObservationGroups groups;
    groups.cameraIndices = cameraIndices.data();
    groups.imagePoints = uv.data();
    groups.offsets = offsets.data();
    groups.count = P;
    std::vector<TriangulationResult> results(static_cast<size_t>(P));
    TrackSink sink(V, &results);
    detail::triangulateGroups(detail::PreparedCameras(cameras), groups, 0, P, params, detail::solverOptionsOf(params),
                              where, &sink);
    return results;
}

}  // namespace fisheyetri
}  // namespace cv
