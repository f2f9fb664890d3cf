// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The public entry points: boundary checks, lifting, per-view errors, the batch loop.
#include "opencv2/fisheyetri/triangulation.hpp"

#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "input.hpp"
#include "observations.hpp"
#include "params.hpp"
#include "rays.hpp"
#include "solve_point.hpp"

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

// The reprojection error of the result's point in every camera (NaN where it cannot be imaged).
void describeViews(const std::vector<Camera>& cameras, const std::vector<Vec2d>& pixels, TriangulationResult* r) {
    const int n = static_cast<int>(cameras.size());
    r->reprojectionErrors.resize(n);
    for (int i = 0; i < n; ++i) {
        Vec2d p;
        const Camera& cam = cameras[i];
        r->reprojectionErrors[i] = cam.projectCam(cam.R_cam_from_world * r->point + cam.t_cam_from_world, p) == LIFT_OK
                                       ? norm(p - pixels[i])
                                       : std::numeric_limits<double>::quiet_NaN();
    }
}

// The triangulation of already-checked input: lift, then the ray-level core. The core shared by
// triangulate and triangulatePoints. Writes every field of *out; allocates only when a per-view
// vector of *out (or the thread's ray buffer) has to grow.
void triangulateChecked(const std::vector<Camera>& cameras, const std::vector<Vec2d>& pixels,
                        const TriangulationParams& params, const detail::SolverOptions& options, const char* where,
                        TriangulationResult* out) {
    thread_local detail::Rays rays;
    detail::resetResult(out);
    out->method = params.method;
    if (!detail::liftToRays(cameras, pixels, &rays, &out->viewStatus)) {
        out->status = STATUS_OUTSIDE_VALID_REGION;
        out->inliers.assign(cameras.size(), false);  // no point is estimated from any view
        return;
    }
    detail::solvePoint(rays, params, options, where, out);
    if (out->angularErrors.empty()) return;  // no point (degenerate)
    describeViews(cameras, pixels, out);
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

// The views of one track that see it (per thread, reused across tracks).
struct TrackBuffers {
    std::vector<Camera> cameras;
    std::vector<Vec2d> pixels;
    std::vector<int> index;  //!< the camera index of each seen view
    TriangulationResult seen;  //!< the result over the seen views; its vectors are reused
    void reserve(int V) { cameras.reserve(V), pixels.reserve(V), index.reserve(V); }
};

// One track (row of 2V doubles, NaN where a view does not see it) into *r, with per-view arrays
// over all V cameras. Independent of every other track, so any thread count gives identical
// results.
void triangulateTrack(const std::vector<Camera>& cameras, const double* row, const TriangulationParams& params,
                      const detail::SolverOptions& options, const char* where, TrackBuffers* b, TriangulationResult* r) {
    const int V = static_cast<int>(cameras.size());
    b->cameras.clear(), b->pixels.clear(), b->index.clear();
    for (int v = 0; v < V; ++v) {
        if (std::isnan(row[2 * v]) || std::isnan(row[2 * v + 1])) continue;
        b->cameras.push_back(cameras[v]);
        b->pixels.emplace_back(row[2 * v], row[2 * v + 1]);
        b->index.push_back(v);
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (b->cameras.size() < 2) {
        r->method = params.method;
        r->status = STATUS_DEGENERATE;
        r->viewStatus.assign(V, LIFT_NOT_OBSERVED);
        r->angularErrors.assign(V, nan);
        r->reprojectionErrors.assign(V, nan);
        r->inliers.assign(V, false);
        for (size_t k = 0; k < b->index.size(); ++k) {
            Vec3d bearing;
            r->viewStatus[b->index[k]] = b->cameras[k].liftPixel(b->pixels[k], bearing);
        }
        return;
    }
    if (static_cast<int>(b->cameras.size()) == V) {  // every view seen: no re-indexing
        triangulateChecked(b->cameras, b->pixels, params, options, where, r);
        return;
    }
    TriangulationResult& seen = b->seen;
    triangulateChecked(b->cameras, b->pixels, params, options, where, &seen);
    // The per-view arrays are re-laid over all V cameras, NaN where not seen. They are moved out
    // of `seen` around the copy of its scalar fields, and back after, for reuse.
    std::vector<double> angular = std::move(seen.angularErrors), reprojection = std::move(seen.reprojectionErrors);
    std::vector<int> views = std::move(seen.viewStatus);
    std::vector<bool> inliers = std::move(seen.inliers);
    *r = seen;
    r->angularErrors.assign(V, nan);
    r->reprojectionErrors.assign(V, nan);
    r->viewStatus.assign(V, LIFT_NOT_OBSERVED);
    r->inliers.assign(V, false);
    for (size_t k = 0; k < b->index.size(); ++k) {
        r->viewStatus[b->index[k]] = views[k];
        if (k < inliers.size()) r->inliers[b->index[k]] = inliers[k];
        if (!angular.empty()) {
            r->angularErrors[b->index[k]] = angular[k];
            r->reprojectionErrors[b->index[k]] = reprojection[k];
        }
    }
    seen.angularErrors = std::move(angular);
    seen.reprojectionErrors = std::move(reprojection);
    seen.viewStatus = std::move(views);
    seen.inliers = std::move(inliers);
}

}  // namespace

TriangulationResult triangulate(const std::vector<Camera>& cameras, InputArray imagePoints,
                                const TriangulationParams& params) {
    const char* where = "triangulate";
    params.check(where);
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
    triangulateChecked(cameras, pixels, params, detail::solverOptionsOf(params), where, &result);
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
    result.reprojectionErrors.assign(n, std::numeric_limits<double>::quiet_NaN());
    return result;
}

std::vector<TriangulationResult> triangulatePoints(const std::vector<Camera>& cameras, InputArray imagePoints,
                                                   const TriangulationParams& params) {
    const char* where = "triangulatePoints";
    params.check(where);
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
    const detail::SolverOptions options = detail::solverOptionsOf(params);
    auto range = [&](const Range& rg) {
        TrackBuffers buffers;
        buffers.reserve(V);
        for (int p = rg.start; p < rg.end; ++p)
            triangulateTrack(cameras, flat.ptr<double>(p), params, options, where, &buffers, &results[p]);
    };
    const int threads = getNumThreads();
    if (threads <= 1 || P < 64) range(Range(0, P));
    else parallel_for_(Range(0, P), range, static_cast<double>(threads) * 4.0);
    return results;
}

}  // namespace fisheyetri
}  // namespace cv
