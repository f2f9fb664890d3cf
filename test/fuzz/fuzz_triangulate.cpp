// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// triangulate / triangulatePoints / triangulateRays / triangulateObservations on cameras, pixels
// and settings decoded from bytes. The documented checks run first (TriangulationParams::check,
// Camera::validate, and each entry point's own input checks, doc/bad_inputs.md): input they
// refuse must end in a cv::Exception, and input they accept must give results that keep their
// contract (statuses, finite OK points, sizes) and never a cv::Exception ("a numerical outcome is
// a status, never an exception inside a batch").
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "harness.hpp"
#include "opencv2/fisheyetri.hpp"
#include "triangulate_input.hpp"

namespace ft = cv::fisheyetri;

namespace fisheyetri_fuzz {

namespace {

bool finite(const cv::Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

void checkStatusFields(int status, int method, bool exact, int certifiedBy, const std::string& where) {
    auto fail = [&](const std::string& what) { throw Violation(where + ": " + what); };
    if (status < ft::STATUS_OK || status > ft::STATUS_AT_INFINITY) fail("status out of range");
    if (method < ft::METHOD_ALGEBRAIC || method > ft::METHOD_AUTO) fail("method out of range");
    if (exact && status != ft::STATUS_OK) fail("exact without STATUS_OK");
    if (certifiedBy < 0 || certifiedBy > 3) fail("certifiedBy out of range");
}

void checkResult(const ft::TriangulationResult& r, size_t views, const std::string& where) {
    auto fail = [&](const std::string& what) { throw Violation(where + ": " + what); };
    checkStatusFields(r.status, r.method, r.exact, r.certifiedBy, where);
    if (r.viewStatus.size() != views) fail("viewStatus has the wrong size");
    for (int s : r.viewStatus)
        if (s < ft::LIFT_OK || s > ft::LIFT_NOT_OBSERVED) fail("view status out of range");
    if (r.status == ft::STATUS_OK) {
        if (!finite(r.point)) fail("STATUS_OK with a non-finite point");
        if (!(r.cost >= -1.0 - 1e-9 && r.cost <= 1.0 + 1e-9)) fail("STATUS_OK with cost outside [-1, 1]");
        if (!(r.residual >= -1e-12)) fail("STATUS_OK with a negative or NaN residual");
        if (r.angularErrors.size() != views) fail("angularErrors has the wrong size");
    }
    if (r.exact && std::isfinite(r.gap) && r.gap < -1e-6 * (1.0 + std::abs(r.residual)))
        fail("exact with a lower bound above the residual");
}

// Bitwise equality, NaN equal to NaN (the documented "same result bit for bit").
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

// The world rays of track 0: each camera's centre, and its pixel's lifted world bearing, or
// (u, v, 1) from the raw pixel where the lift fails (so that non-finite and zero bearings reach
// the entry point's own checks).
void raysOf(const Decoded& d, cv::Mat* centers, cv::Mat* bearings) {
    const int n = static_cast<int>(d.cameras.size());
    const std::vector<cv::Vec2d> px = d.pixels(0);
    *centers = cv::Mat(n, 3, CV_64F);
    *bearings = cv::Mat(n, 3, CV_64F);
    for (int i = 0; i < n; ++i) {
        const ft::Camera& c = d.cameras[i];
        const cv::Vec3d centre = c.center();
        cv::Vec3d b;
        cv::Vec3d w = c.liftPixel(px[i], b) == ft::LIFT_OK ? c.R_world_from_cam() * b : cv::Vec3d(px[i][0], px[i][1], 1.0);
        for (int k = 0; k < 3; ++k) centers->at<double>(i, k) = centre[k], bearings->at<double>(i, k) = w[k];
    }
}

// The observation rows of every track: (track, view, pixel) wherever the pixel is not NaN (NaN is
// "unseen" in triangulatePoints' layout; Inf stays, a LIFT_NOT_FINITE status in both).
struct Rows {
    std::vector<int64_t> points;
    std::vector<int> cameras;
    std::vector<cv::Vec2d> pixels;
};
Rows rowsOf(const Decoded& d) {
    Rows rows;
    const int n = static_cast<int>(d.cameras.size());
    for (int p = 0; p < d.numTracks; ++p)
        for (int v = 0; v < n; ++v) {
            const cv::Vec2d& uv = d.allPixels[static_cast<size_t>(p) * n + v];
            if (std::isnan(uv[0]) || std::isnan(uv[1])) continue;
            rows.points.push_back(p), rows.cameras.push_back(v), rows.pixels.push_back(uv);
        }
    return rows;
}

/** An entry point: `refuses` says whether its documented input checks refuse the decoded input
 * (beyond TriangulationParams::check and, when it takes cameras, Camera::validate); `run` calls it
 * and checks what it returns. */
struct EntryPoint {
    const char* name;
    bool takesCameras;
    std::function<bool(const Decoded&)> refuses;
    std::function<void(const Decoded&)> run;
};

const std::vector<EntryPoint> kEntryPoints = {
    {"triangulate", true,
     [](const Decoded& d) {  // imagePoints[i] is not finite
         for (const cv::Vec2d& uv : d.pixels(0))
             if (!std::isfinite(uv[0]) || !std::isfinite(uv[1])) return true;
         return false;
     },
     [](const Decoded& d) {
         checkResult(ft::triangulate(d.cameras, d.pixels(0), d.params), d.cameras.size(), "triangulate");
     }},
    {"triangulatePoints", true, [](const Decoded&) { return false; },  // NaN is unseen, Inf a status
     [](const Decoded& d) {
         const std::vector<ft::TriangulationResult> rs = ft::triangulatePoints(d.cameras, d.trackMatrix(), d.params);
         if (rs.size() != static_cast<size_t>(d.numTracks)) throw Violation("triangulatePoints: wrong result count");
         for (const auto& r : rs) checkResult(r, d.cameras.size(), "triangulatePoints");
     }},
    {"triangulateRays", false,
     [](const Decoded& d) {  // centers[i] / bearings[i] not finite, or a bearing without a direction
         cv::Mat c, w;
         raysOf(d, &c, &w);
         for (int i = 0; i < c.rows; ++i) {
             const cv::Vec3d ci(c.ptr<double>(i)), wi(w.ptr<double>(i));
             const double norm2 = wi.dot(wi);
             if (!finite(ci) || !finite(wi) || !(norm2 > 1e-200) || !std::isfinite(norm2)) return true;
         }
         return false;
     },
     [](const Decoded& d) {
         cv::Mat c, w;
         raysOf(d, &c, &w);
         const ft::TriangulationResult r = ft::triangulateRays(c, w, d.params);
         checkResult(r, d.cameras.size(), "triangulateRays");
         for (int s : r.viewStatus)
             if (s != ft::LIFT_OK) throw Violation("triangulateRays: a view status other than LIFT_OK");
     }},
    {"triangulateObservations", true, [](const Decoded&) { return false; },  // NaN / Inf pixels are statuses
     [](const Decoded& d) {
         const Rows rows = rowsOf(d);
         const ft::ObservationBatch b = ft::triangulateObservations(d.cameras, rows.points, rows.cameras, rows.pixels, d.params);
         const size_t M = rows.points.size();
         std::map<int64_t, size_t> index;  // point -> its entry
         for (size_t k = 0; k < b.numPoints(); ++k) index[b.pointIndices[k]] = k;
         std::map<int64_t, int> counts;
         for (int64_t p : rows.points) ++counts[p];
         if (index.size() != counts.size() || b.numPoints() != counts.size())
             throw Violation("triangulateObservations: the points are not the distinct point indices");
         if (b.viewStatus.size() != M || b.angularErrors.size() != M || b.reprojectionErrors.size() != M ||
             b.inliers.size() != M)
             throw Violation("triangulateObservations: a per-row array has the wrong size");
         const size_t P = b.numPoints();
         if (b.points.size() != P || b.status.size() != P || b.exact.size() != P || b.residual.size() != P ||
             b.certifiedBy.size() != P || b.numObservations.size() != P || b.numInliers.size() != P)
             throw Violation("triangulateObservations: a per-point array has the wrong size");
         // Each point is triangulatePoints on the views that see it: the same result, bit for bit.
         const std::vector<ft::TriangulationResult> ref = ft::triangulatePoints(d.cameras, d.trackMatrix(), d.params);
         for (const auto& [p, k] : index) {
             const std::string where = "triangulateObservations point " + std::to_string(p);
             checkStatusFields(b.status[k], b.method, b.exact[k] != 0, b.certifiedBy[k], where);
             if (b.numObservations[k] != counts[p]) throw Violation(where + ": numObservations is not its row count");
             if (b.status[k] == ft::STATUS_OK && !finite(b.points[k])) throw Violation(where + ": STATUS_OK with a non-finite point");
             const ft::TriangulationResult& r = ref[static_cast<size_t>(p)];
             if (b.status[k] != r.status || (b.exact[k] != 0) != r.exact || !sameBits(b.residual[k], r.residual) ||
                 !sameBits(b.points[k][0], r.point[0]) || !sameBits(b.points[k][1], r.point[1]) ||
                 !sameBits(b.points[k][2], r.point[2]))
                 throw Violation(where + ": differs from triangulatePoints on the same track (status " +
                                 std::to_string(b.status[k]) + " vs " + std::to_string(r.status) + ")");
         }
     }},
};

// The checks every entry point runs on its settings and cameras: true when they refuse.
bool commonChecksRefuse(const Decoded& d, bool cameras) {
    try {
        d.params.check("fuzz");
        if (cameras)
            for (const ft::Camera& c : d.cameras) c.validate("fuzz");
    } catch (const cv::Exception&) {
        return true;
    }
    return false;
}

}  // namespace

void fuzzTriangulate(const uint8_t* data, size_t size) {
    Decoded d;
    if (!decodeTriangulateInput(data, size, kEntryPoints.size(), &d)) return;  // a camera the constructor refused
    const EntryPoint& entry = kEntryPoints[d.entryPoint];
    const bool refused = commonChecksRefuse(d, entry.takesCameras) || entry.refuses(d);
    try {
        entry.run(d);
    } catch (const cv::Exception& e) {
        if (refused) return;  // misuse reported as documented
        throw Violation(std::string(entry.name) + ": a cv::Exception on input its checks accept: " + e.what());
    }
    if (refused) throw Violation(std::string(entry.name) + ": input its checks refuse returned without a cv::Exception");
}

}  // namespace fisheyetri_fuzz
