// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The distance interval of a confidence region (issue 27).
#ifndef FISHEYETRI_SRC_UNCERTAINTY_DISTANCE_INTERVAL_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_DISTANCE_INTERVAL_HPP

#include <vector>

#include <Eigen/Core>

#include "../rays.hpp"
#include "bearing_noise.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** The q-quantile of the chi-square distribution with 3 degrees of freedom, q in (0, 1)
 * (bisection on its closed-form CDF erf(sqrt(x/2)) - sqrt(2x/pi) exp(-x/2), to 1e-12 relative). */
double chiSquare3Quantile(double q);

/** What distanceInterval() found. */
struct DistanceInterval {
    double lo = 0.0, hi = 0.0;  //!< bounds on ||x - cbar|| over the region (hi may be +inf)
    double minimum = 0.0;       //!< min S found (the region's centre value)
    int profiles = 0;           //!< profile minimizations run (the cost)
    int evaluations = 0;        //!< evaluations of S over the n views (the cost)
    bool valid = false;
};

/** Bounds on the distance from cbar (the centres' mean) over the confidence region
 *     R = {x : S(x) <= S_min + chi2_3(confidence)},   S(x) = sum_i e_i(x)^T A_i^-1 e_i(x),
 * e_i(x) = T_i^T u / (w_i.u) the gnomonic (tangent-plane) coordinates of the direction
 * u = x - c_i seen from w_i (S = +inf behind a view). Under the Gaussian bearing-noise model the
 * true point's S - S_min is chi2_3 when the model is linear in the parameters, so R holds it with
 * probability `confidence`; the parameters are (direction d, inverse distance lambda) of
 * x = cbar + d / lambda, in which the far points' model is nearly linear (and lambda = 0 is the
 * point at infinity, a regular value). The distance's extremes over R are the ends of
 * {lambda >= 0 : min_d S(cbar + d / lambda) <= level}, the profile minimized by Gauss-Newton
 * (Levenberg-Marquardt) over d from the neighbouring lambda; each end is bracketed and the outer
 * end of its final bracket kept (the interval errs wide by the bracket, 1e-3 relative in lambda).
 * The profile is a local minimization: a second, separate part of R would be missed. `start` is a
 * point to start from (the call's estimate; at infinity: any point far along its direction). */
DistanceInterval distanceInterval(const Rays& rays, const std::vector<BearingNoise>& noise, const Eigen::Vector3d& start,
                                  bool startAtInfinity, double confidence);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
