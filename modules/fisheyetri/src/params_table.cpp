// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The settings table: one row per TriangulationParams field (name, range, documentation; the
// default is the struct's initializer). Adding a field is its struct member plus one row here.
#include "opencv2/fisheyetri/params_table.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <type_traits>

namespace cv {
namespace fisheyetri {

namespace {

using P = TriangulationParams;

ParamBound closedAt(double v) { return {v, formatSettingNumber(v), false}; }
ParamBound openAt(double v) { return {v, formatSettingNumber(v), true}; }
/** pi / d as a bound ("pi", "pi/2"). */
ParamBound piOver(int d, bool open) { return {M_PI / d, d == 1 ? "pi" : "pi/" + std::to_string(d), open}; }

/** A row of a numeric (int or double) field. */
template <typename V>
ParamField numeric(const char* name, V P::*member, ParamBound low, ParamBound high, const char* doc,
                   const char* defaultDoc = "", const char* rangeDoc = "", const char* unit = "",
                   const char* rangeNote = "") {
    ParamField f;
    f.name = name;
    f.member = member;
    f.low = std::move(low);
    f.high = std::move(high);
    f.unit = unit;
    f.rangeNote = rangeNote;
    f.doc = doc;
    f.defaultDoc = defaultDoc;
    f.rangeDoc = rangeDoc;
    return f;
}

ParamField choice(const char* name, int P::*member, std::vector<ParamChoice> choices, const char* doc,
                  const char* defaultDoc = "") {
    ParamField f;
    f.name = name;
    f.member = member;
    f.choices = std::move(choices);
    f.doc = doc;
    f.defaultDoc = defaultDoc;
    return f;
}

ParamField flag(const char* name, bool P::*member, const char* doc, const char* defaultDoc = "") {
    ParamField f;
    f.name = name;
    f.member = member;
    f.doc = doc;
    f.defaultDoc = defaultDoc;
    return f;
}

}  // namespace

const std::vector<ParamField>& triangulationParamFields() {
    static const std::vector<ParamField> table = {
        choice("method", &P::method,
               {{"METHOD_ALGEBRAIC", METHOD_ALGEBRAIC, "linear least squares"},
                {"METHOD_LOCAL", METHOD_LOCAL, "the constrained local solver"},
                {"METHOD_SDP", METHOD_SDP, "certified: the SOS/LMI relaxation with its exactness test"},
                {"METHOD_AUTO", METHOD_AUTO, "certified optimum at close to the algebraic method's speed"}},
               "the method, a TriangulationMethod", "certified at close to METHOD_LOCAL's speed"),
        numeric("minDistanceRel", &P::minDistanceRel, closedAt(1e-12), closedAt(1e-2),
                "the papers' eps: the point keeps a distance >= minDistanceRel * scale from every centre, scale being "
                "the largest distance of a centre from the centres' mean; METHOD_AUTO reports a local optimum within "
                "10 * minDistanceRel * scale of a centre as STATUS_DEGENERATE",
                "",
                "eps > 0: the relaxation divides by it (eps = 0 gave non-finite SDP data); eps above 1e-2 of the "
                "rig's size makes the SDP stall (seconds per point)"),
        numeric("maxDistanceRel", &P::maxDistanceRel, closedAt(10.0), closedAt(1e12),
                "the papers' rho: the point stays within maxDistanceRel * scale of the centres' mean (the papers "
                "bound ||x||; this bounds the distance from the rig, which is origin-free); a local optimum on this "
                "sphere is reported as STATUS_DEGENERATE",
                "",
                "rho stands for infinity: a point within 0.99 rho of it is reported at infinity, so rho must be far "
                "from the rig; above 1e12 the local solve spends its whole budget on the way out"),
        numeric("degenerateTol", &P::degenerateTol, closedAt(0.0), openAt(1.0),
                "rays whose normal matrix sum_i (I - w_i w_i^T) has lambda_min / lambda_max below this are reported "
                "as STATUS_DEGENERATE (parallel rays)"),
        numeric("localXtolRel", &P::localXtolRel, openAt(0.0), closedAt(1e-2),
                "local solver: relative tolerance on x (normalized frame)"),
        numeric("localMaxIterations", &P::localMaxIterations, closedAt(10), closedAt(100000),
                "local solver: iteration (evaluation) cap", "",
                "below 10 evaluations the local solve cannot converge and every point falls through to the SDP "
                "(16 s for 50 points x 8 views at 1)"),
        flag("sdpSparse", &P::sdpSparse,
             "METHOD_SDP: use the correlatively sparse relaxation (cliques {x, y_i}) instead of the dense one; the "
             "sparse one is used anyway from 10 views on, where the dense relaxation would exceed the per-point SDP "
             "work budget (about 0.5 s of CPU; a point whose budget runs out is STATUS_NOT_CERTIFIED); beyond 64 "
             "views METHOD_SDP does not run the relaxation and reports STATUS_NOT_CERTIFIED"),
        numeric("certRelTol", &P::certRelTol, closedAt(0.0), openAt(1.0),
                "METHOD_SDP, Theorem 2 test on the residual f = 1 - g: certified (\"exact\") when the point is "
                "feasible and f - f_lower <= max(certRelTol * f, certAbsTol)",
                "the relaxation is solved to ~1e-8 of f, and the bound carries a safeguard for the solver's residual, "
                "so 1e-5 leaves a margin above the solver's accuracy"),
        numeric("certAbsTol", &P::certAbsTol, closedAt(0.0), openAt(1.0), "METHOD_SDP: see certRelTol"),
        numeric("sdpMaxIterations", &P::sdpMaxIterations, closedAt(1), closedAt(500),
                "METHOD_SDP: interior-point iteration cap per relaxation"),
        numeric("sdpTolerance", &P::sdpTolerance, closedAt(1e-12), closedAt(1e-3),
                "METHOD_SDP: the solver's relative gap / infeasibility tolerance; the relaxation is scaled so that "
                "its optimum is ~1 (f / f(x0)), so 1e-8 means f_lower to ~1e-8 f; a looser tolerance still gives a "
                "valid bound (it is safeguarded against the solver's residuals), only a weaker one"),
        numeric("maxAngularError", &P::maxAngularError, closedAt(0.0), piOver(2, true),
                "outlier views: the angular threshold tau (radians); when positive, the search starts from a maximum "
                "consensus S, the largest set of views for which some point has every angular error theta_i <= tau, "
                "and inlierRule decides the inlier set from it; a view whose pixel does not lift is then an outlier "
                "(with outlier handling off it makes the point STATUS_OUTSIDE_VALID_REGION)",
                "outlier handling off", "the view cones {x : theta_i(x) <= tau} are convex (second-order cones) only "
                "below 90 degrees",
                "radians", "0 = outlier handling off"),
        numeric("minTriangulationAngle", &P::minTriangulationAngle, closedAt(0.0), piOver(1, true),
                "when the largest angle between two inlier rays, seen from the point, is below this (radians), an "
                "otherwise OK point is STATUS_LOW_PARALLAX (COLMAP's min_tri_angle); applies with outlier handling on "
                "or off (then every view is an inlier)",
                "no point is flagged", "", "radians"),
        numeric("consensusMaxProofViews", &P::consensusMaxProofViews, closedAt(0), closedAt(64),
                "outlier handling: the maximality of S is proven (every set of |S| + 1 views certified infeasible) "
                "for tracks of up to this many views; above, consensusProven is false",
                "the proof's mean / worst cost per track is about 1 / 10 ms at n = 16 with 8-12 outlier views, "
                "3.6 ms mean at n = 20 (bench/bench_consensus_proof)",
                "the proof keeps view sets as 64-bit masks"),
        choice("inlierRule", &P::inlierRule,
               {{"INLIERS_MAX_CONSENSUS", INLIERS_MAX_CONSENSUS,
                 "the proof-first rule: the largest set of views some point sees within the threshold, proven "
                 "maximal"},
                {"INLIERS_AT_POINT", INLIERS_AT_POINT,
                 "the views within the threshold of the returned point, as COLMAP tests them, iterated from the "
                 "maximum consensus; consensusProven only when no view of it was dropped"},
                {"INLIERS_AT_POINT_MSAC", INLIERS_AT_POINT_MSAC,
                 "INLIERS_AT_POINT restarted without each of its views: the fixed point of lowest MSAC score "
                 "sum_i min(theta_i^2, tau^2)"}},
               "outlier handling: which views are the inliers, an InlierRule (no effect with maxAngularError = 0)",
               "fewer outliers pull the point; it used to be INLIERS_MAX_CONSENSUS, set that to keep the former "
               "results"),
        numeric("pixelSigma", &P::pixelSigma, openAt(0.0), closedAt(1e4),
                "uncertainty (TriangulationResult::covariance, distanceInterval): the standard deviation of each pixel "
                "coordinate, independent and isotropic, carried through each view's lift Jacobian",
                "a pixel of noise per coordinate", "", "pixels"),
        numeric("angularSigma", &P::angularSigma, openAt(0.0), closedAt(0.5),
                "uncertainty, triangulateRays (no camera): the standard deviation of each bearing's angle along each "
                "of the two directions of its tangent plane",
                "about a pixel at f = 1000 px", "", "radians"),
        numeric("confidence", &P::confidence, closedAt(0.5), closedAt(0.999999),
                "the level of the confidence region TriangulationResult::distanceInterval bounds"),
        numeric("uncertainty", &P::uncertainty, closedAt(0), closedAt(7),
                "which uncertainty fields to compute, UncertaintyOutput bit flags (UNCERTAINTY_COVARIANCE 1, "
                "UNCERTAINTY_INTERVAL 2, UNCERTAINTY_FAR_INTERVAL 4)",
                "UNCERTAINTY_FAR_INTERVAL: only STATUS_AT_INFINITY points pay (their interval); the covariance costs "
                "about 0.7 us per point at 4 views (+55% on METHOD_AUTO), so it is asked for (UNCERTAINTY_COVARIANCE, "
                "5 with the far intervals)", "", "", "UNCERTAINTY_* bit flags"),
        flag("exportCertificates", &P::exportCertificates,
             "fill TriangulationResult::certificate with what a verifier needs to re-check the proof of a point "
             "certified by certificate 1 (kind 1, or kind 4 with the baseline-weighted multipliers: n centres, "
             "bearings and an n x n multiplier matrix per point) or by the convexity region (kind 2: centres, "
             "bearings, point); certificate.hpp, verifyCertificate",
             "certificates are large, so they are exported only on request"),
    };
    return table;
}

std::string formatSettingNumber(double v) {
    if (std::isfinite(v) && v > 0) {
        for (int k = -30; k <= 30; ++k) {
            if (k > -2 && k < 6) continue;
            const std::string text = "1e" + std::to_string(k);
            if (std::strtod(text.c_str(), nullptr) == v) return text;
        }
    }
    char buf[40];
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
        std::snprintf(buf, sizeof buf, "%.0f", v);
        return buf;
    }
    for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v || !std::isfinite(v)) return buf;
    }
    return std::to_string(v);  // not reached: 17 digits read back
}

std::string ParamField::typeName() const {
    if (std::holds_alternative<double P::*>(member)) return "float";
    if (std::holds_alternative<bool P::*>(member)) return "bool";
    return "int";
}

double ParamField::value(const TriangulationParams& p) const {
    return std::visit([&](auto m) { return static_cast<double>(p.*m); }, member);
}

std::string ParamField::valueText(const TriangulationParams& p) const {
    if (std::holds_alternative<bool P::*>(member)) return p.*std::get<bool P::*>(member) ? "true" : "false";
    const double v = value(p);
    for (const ParamChoice& c : choices)
        if (c.value == v) return c.name;
    return formatSettingNumber(v);
}

std::string ParamField::rangeText() const {
    if (isEnum()) {
        std::string s;
        for (size_t i = 0; i < choices.size(); ++i)
            s += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i].name;
        return s;
    }
    if (std::holds_alternative<bool P::*>(member)) return "";
    std::string s = "in " + std::string(low.open ? "(" : "[") + low.text + ", " + high.text + (high.open ? ")" : "]");
    if (!unit.empty()) s += " " + unit;
    if (!rangeNote.empty()) s += " (" + rangeNote + ")";
    return s;
}

bool ParamField::accepts(const TriangulationParams& p) const {
    if (std::holds_alternative<bool P::*>(member)) return true;
    const double v = value(p);
    if (isEnum()) {
        for (const ParamChoice& c : choices)
            if (c.value == v) return true;
        return false;
    }
    return std::isfinite(v) && (low.open ? v > low.value : v >= low.value) &&
           (high.open ? v < high.value : v <= high.value);
}

std::string ParamField::refusal(const TriangulationParams& p, const char* where) const {
    if (isEnum())
        return format("%s: %s %d is not available (use %s)", where, name.c_str(), static_cast<int>(value(p)),
                      rangeText().c_str());
    return format("%s: %s = %.17g is out of range; it must be %s", where, name.c_str(), value(p), rangeText().c_str());
}

}  // namespace fisheyetri
}  // namespace cv
