// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// TriangulationParams::check() (from the settings table) and the mapping of the settings to the solvers' options.
#include "params.hpp"

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "opencv2/fisheyetri/params_table.hpp"

namespace cv {
namespace fisheyetri {

void TriangulationParams::check(const char* where) const {
    // The same bytes as the settings this thread accepted last: accepted (a loop of single calls
    // checks one struct again and again; the table's walk costs ~700 instructions a call, the
    // comparison ~30). Any difference, padding included, walks the table.
    static_assert(std::is_trivially_copyable<TriangulationParams>::value, "check() compares the bytes");
    thread_local bool haveAccepted = false;
    thread_local unsigned char accepted[sizeof(TriangulationParams)];
    if (haveAccepted && std::memcmp(accepted, this, sizeof accepted) == 0) return;
    // The ranges, their reasons and the messages are the rows of the settings table (params_table.cpp).
    for (const ParamField& f : triangulationParamFields())
        if (!f.accepts(*this)) CV_Error(Error::StsBadArg, f.refusal(*this, where));
    std::memcpy(accepted, this, sizeof accepted);
    haveAccepted = true;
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
    o.sdp.keepCertificate = p.exportCertificates;  // read only (kind CERTIFICATE_SDP)
    o.automatic.local.nlopt = o.local;
    o.automatic.sdp = o.sdp;
    return o;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
