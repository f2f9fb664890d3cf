// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// TriangulationParams::check() and the mapping of the settings to the solvers' options.
#include "params.hpp"

#include <algorithm>
#include <cmath>

namespace cv {
namespace fisheyetri {

namespace {

void fail(const char* where, const char* field, double value, const char* range) {
    CV_Error(Error::StsBadArg, format("%s: %s = %.17g is out of range; it must be %s", where, field, value, range));
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

void TriangulationParams::check(const char* where) const {
    if (method != METHOD_ALGEBRAIC && method != METHOD_LOCAL && method != METHOD_SDP && method != METHOD_AUTO)
        CV_Error(Error::StsBadArg,
                 format("%s: method %d is not available (use METHOD_ALGEBRAIC, METHOD_LOCAL, METHOD_SDP or METHOD_AUTO)",
                        where, method));
    // eps > 0: the relaxation divides by it (eps = 0 gave non-finite SDP data); eps above 1e-2 of
    // the rig's size makes the SDP stall (seconds per point).
    if (!(finite(minDistanceRel) && minDistanceRel >= 1e-12 && minDistanceRel <= 1e-2))
        fail(where, "minDistanceRel", minDistanceRel, "in [1e-12, 1e-2]");
    // rho stands for infinity: a point within 0.99 rho of it is reported at infinity, so rho must be
    // far from the rig; above 1e12 the local solve spends its whole budget on the way out.
    if (!(finite(maxDistanceRel) && maxDistanceRel >= 10.0 && maxDistanceRel <= 1e12))
        fail(where, "maxDistanceRel", maxDistanceRel, "in [10, 1e12]");
    if (!(finite(degenerateTol) && degenerateTol >= 0.0 && degenerateTol < 1.0))
        fail(where, "degenerateTol", degenerateTol, "in [0, 1)");
    if (!(finite(localXtolRel) && localXtolRel > 0.0 && localXtolRel <= 1e-2))
        fail(where, "localXtolRel", localXtolRel, "in (0, 1e-2]");
    // Below 10 evaluations the local solve cannot converge and every point falls through to the
    // SDP (16 s for 50 points x 8 views at 1).
    if (!(localMaxIterations >= 10 && localMaxIterations <= 100000))
        fail(where, "localMaxIterations", localMaxIterations, "in [10, 100000]");
    if (!(finite(certRelTol) && certRelTol >= 0.0 && certRelTol < 1.0))
        fail(where, "certRelTol", certRelTol, "in [0, 1)");
    if (!(finite(certAbsTol) && certAbsTol >= 0.0 && certAbsTol < 1.0))
        fail(where, "certAbsTol", certAbsTol, "in [0, 1)");
    if (!(sdpMaxIterations >= 1 && sdpMaxIterations <= 500))
        fail(where, "sdpMaxIterations", sdpMaxIterations, "in [1, 500]");
    if (!(finite(sdpTolerance) && sdpTolerance >= 1e-12 && sdpTolerance <= 1e-3))
        fail(where, "sdpTolerance", sdpTolerance, "in [1e-12, 1e-3]");
    // The view cones {x : theta_i(x) <= tau} are convex (second-order cones) only below 90 degrees.
    if (!(finite(maxAngularError) && maxAngularError >= 0.0 && maxAngularError < M_PI / 2))
        fail(where, "maxAngularError", maxAngularError, "in [0, pi/2) radians (0 = outlier handling off)");
    if (!(finite(minTriangulationAngle) && minTriangulationAngle >= 0.0 && minTriangulationAngle < M_PI))
        fail(where, "minTriangulationAngle", minTriangulationAngle, "in [0, pi) radians");
    if (inlierRule != INLIERS_MAX_CONSENSUS && inlierRule != INLIERS_AT_POINT && inlierRule != INLIERS_AT_POINT_MSAC)
        CV_Error(Error::StsBadArg,
                 format("%s: inlierRule %d is not available (use INLIERS_MAX_CONSENSUS, INLIERS_AT_POINT or "
                        "INLIERS_AT_POINT_MSAC)",
                        where, inlierRule));
    // The proof keeps view sets as 64-bit masks.
    if (!(consensusMaxProofViews >= 0 && consensusMaxProofViews <= 64))
        fail(where, "consensusMaxProofViews", consensusMaxProofViews, "in [0, 64]");
    if (!(finite(pixelSigma) && pixelSigma > 0.0 && pixelSigma <= 1e4))
        fail(where, "pixelSigma", pixelSigma, "in (0, 1e4] pixels");
    if (!(finite(angularSigma) && angularSigma > 0.0 && angularSigma <= 0.5))
        fail(where, "angularSigma", angularSigma, "in (0, 0.5] radians");
    if (!(finite(confidence) && confidence >= 0.5 && confidence <= 0.999999))
        fail(where, "confidence", confidence, "in [0.5, 0.999999]");
    if (!(uncertainty >= 0 && uncertainty <= 7))
        fail(where, "uncertainty", uncertainty, "in [0, 7] (UNCERTAINTY_* bit flags)");
}

namespace detail {

SolverOptions solverOptionsOf(const TriangulationParams& p) {
    SolverOptions o;
    o.local.xtolRel = p.localXtolRel;
    o.local.maxIterations = p.localMaxIterations;
    o.sdp.sparse = p.sdpSparse;
    o.sdp.certRelTol = p.certRelTol;
    o.sdp.certAbsTol = p.certAbsTol;
    o.sdp.polishOptions = o.local;
    o.sdp.settings.maxIterations = p.sdpMaxIterations;
    o.sdp.settings.tolerance = p.sdpTolerance;
    // A loose tolerance (above the solver's default inaccurate level) is also the inaccurate one.
    o.sdp.settings.inaccurateTolerance = std::max(o.sdp.settings.inaccurateTolerance, p.sdpTolerance);
    o.automatic.local.nlopt = o.local;
    o.automatic.sdp = o.sdp;
    return o;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
