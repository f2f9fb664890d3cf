// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// TriangulationParams -> the solvers' options: the one place where the public settings meet them.
#ifndef FISHEYETRI_SRC_PARAMS_HPP
#define FISHEYETRI_SRC_PARAMS_HPP

#include "opencv2/fisheyetri/result.hpp"

#include "local_refine.hpp"
#include "method_options.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Every solver's options as the settings ask (checked settings: TriangulationParams::check()). */
struct SolverOptions {
    LocalOptions local;  //!< METHOD_LOCAL, the polish of SDP candidates, METHOD_AUTO's NLopt fallback
    SdpOptions sdp;      //!< METHOD_SDP
    AutoOptions automatic;  //!< METHOD_AUTO (its sdp and local parts as above)
    /** With automatic.deferExpensive: set by METHOD_AUTO's solve to whether it stopped before its
     * expensive steps (AutoStats::deferred); null otherwise. */
    bool* deferred = nullptr;
};

SolverOptions solverOptionsOf(const TriangulationParams& params);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
