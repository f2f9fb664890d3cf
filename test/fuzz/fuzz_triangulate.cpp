// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// triangulate / triangulatePoints on cameras, pixels and settings decoded from bytes: a
// cv::Exception (misuse) or a result that keeps its contract (statuses, finite OK points, sizes).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "harness.hpp"
#include "opencv2/fisheyetri.hpp"
#include "triangulate_input.hpp"

namespace ft = cv::fisheyetri;

namespace fisheyetri_fuzz {

namespace {

void checkResult(const ft::TriangulationResult& r, size_t views, const std::string& where) {
    auto fail = [&](const std::string& what) { throw Violation(where + ": " + what); };
    if (r.status < ft::STATUS_OK || r.status > ft::STATUS_NOT_CONVERGED) fail("status out of range");
    if (r.method < ft::METHOD_ALGEBRAIC || r.method > ft::METHOD_AUTO) fail("method out of range");
    if (r.exact && r.status != ft::STATUS_OK) fail("exact without STATUS_OK");
    if (r.certifiedBy < 0 || r.certifiedBy > 3) fail("certifiedBy out of range");
    if (r.viewStatus.size() != views) fail("viewStatus has the wrong size");
    for (int s : r.viewStatus)
        if (s < ft::LIFT_OK || s > ft::LIFT_NOT_OBSERVED) fail("view status out of range");
    if (r.status == ft::STATUS_OK) {
        if (!(std::isfinite(r.point[0]) && std::isfinite(r.point[1]) && std::isfinite(r.point[2])))
            fail("STATUS_OK with a non-finite point");
        if (!(r.cost >= -1.0 - 1e-9 && r.cost <= 1.0 + 1e-9)) fail("STATUS_OK with cost outside [-1, 1]");
        if (!(r.residual >= -1e-12)) fail("STATUS_OK with a negative or NaN residual");
        if (r.angularErrors.size() != views) fail("angularErrors has the wrong size");
    }
    if (r.exact && std::isfinite(r.gap) && r.gap < -1e-6 * (1.0 + std::abs(r.residual)))
        fail("exact with a lower bound above the residual");
}

// The entry points fed by this target: one line each (triangulateRays and
// triangulateObservations are added here when they exist).
using EntryPoint = std::function<void(const Decoded&)>;
const std::vector<std::pair<const char*, EntryPoint>> kEntryPoints = {
    {"triangulate",
     [](const Decoded& d) {
         checkResult(ft::triangulate(d.cameras, d.pixels(0), d.params), d.cameras.size(), "triangulate");
     }},
    {"triangulatePoints",
     [](const Decoded& d) {
         const std::vector<ft::TriangulationResult> rs = ft::triangulatePoints(d.cameras, d.trackMatrix(), d.params);
         if (rs.size() != static_cast<size_t>(d.numTracks)) throw Violation("triangulatePoints: wrong result count");
         for (const auto& r : rs) checkResult(r, d.cameras.size(), "triangulatePoints");
     }},
};

}  // namespace

void fuzzTriangulate(const uint8_t* data, size_t size) {
    Decoded d;
    if (!decodeTriangulateInput(data, size, kEntryPoints.size(), &d)) return;  // a camera the constructor refused
    try {
        kEntryPoints[d.entryPoint].second(d);
    } catch (const cv::Exception&) {
        // misuse reported as documented
    }
}

}  // namespace fisheyetri_fuzz
