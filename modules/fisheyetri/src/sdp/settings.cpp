// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Settings validation, status names and the one-line report.
#include "sdp/sdp.hpp"

#include <cmath>
#include <cstdio>

namespace cv {
namespace fisheyetri {
namespace sdp {

const char* toString(Status status) {
    switch (status) {
        case SOLVED: return "SOLVED";
        case SOLVED_INACCURATE: return "SOLVED_INACCURATE";
        case PRIMAL_INFEASIBLE: return "PRIMAL_INFEASIBLE";
        case DUAL_INFEASIBLE: return "DUAL_INFEASIBLE";
        case MAX_ITERATIONS: return "MAX_ITERATIONS";
        case NUMERICAL_ERROR: return "NUMERICAL_ERROR";
        case NOT_RUN: return "NOT_RUN";
    }
    return "UNKNOWN";
}

bool Settings::isValid(std::string* why) const {
    auto bad = [why](const char* msg) {
        if (why) *why = msg;
        return false;
    };
    if (maxIterations < 1) return bad("maxIterations must be >= 1");
    if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0))
        return bad("tolerance must be in (0, 1)");
    if (!(std::isfinite(inaccurateTolerance) && inaccurateTolerance >= tolerance &&
          inaccurateTolerance < 1.0))
        return bad("inaccurateTolerance must be in [tolerance, 1)");
    if (!(std::isfinite(infeasibilityTolerance) && infeasibilityTolerance > 0.0 &&
          infeasibilityTolerance < 1.0))
        return bad("infeasibilityTolerance must be in (0, 1)");
    if (direction != Direction::HKM && direction != Direction::NT)
        return bad("direction must be Direction::HKM or Direction::NT");
    if (!(stepFraction > 0.0 && stepFraction < 1.0)) return bad("stepFraction must be in (0, 1)");
    if (!(centeringExponent >= 1.0 && centeringExponent <= 4.0))
        return bad("centeringExponent must be in [1, 4]");
    if (!(std::isfinite(schurRegularization) && schurRegularization >= 0.0 &&
          schurRegularization <= 1e-4))
        return bad("schurRegularization must be in [0, 1e-4]");
    if (!(std::isfinite(minStep) && minStep > 0.0 && minStep < 1.0))
        return bad("minStep must be in (0, 1)");
    if (why) why->clear();
    return true;
}

std::string Info::report() const {
    char buf[256];
    std::snprintf(buf, sizeof(buf),
                  "%s in %d iterations: primal %.10g dual %.10g, rel. residuals p %.2e d %.2e, "
                  "rel. gap %.2e, %.3f ms",
                  toString(status), iterations, primalObjective, dualObjective, primalResidual,
                  dualResidual, gap, solveTime * 1e3);
    return buf;
}

}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv
