// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// First-order covariance of the mean-cosine optimum (issue 27).
#ifndef FISHEYETRI_SRC_UNCERTAINTY_POINT_COVARIANCE_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_POINT_COVARIANCE_HPP

#include <vector>

#include <Eigen/Core>

#include "../rays.hpp"
#include "bearing_noise.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** The covariance (world frame) of the point x maximizing g(x) = mean_i w_i.u_i(x) over the rays,
 * to first order in the bearings' noise. x is an interior stationary point (no constraint
 * active: cheirality, eps and rho hold strictly there, so their multipliers are zero and the
 * optimality condition is grad f(x; w) = 0). The implicit-function theorem gives
 * dx = -H^-1 sum_i (d grad f / d w_i) dw_i with H = d2f/dx2 and d grad f / d w_i = -P_i / (n r_i),
 * P_i = I - u_i u_i^T, r_i = ||x - c_i||, so
 *     C = H^-1 (sum_i P_i S_i P_i / r_i^2) H^-1 / n^2,   S_i = T_i A_i T_i^T,
 * (the n^-2 cancels with H's 1/n: H is used without it). Computed on x - c_i in units of
 * s = ||x - c_0||, then scaled back (C -> s^2 C). The bearings must be unit. Returns false (and
 * leaves *C alone) when x is not finite, a centre coincides with x, or H is not positive definite
 * (not a strict local minimum of f: the first-order covariance is not defined). */
bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const Eigen::Vector3d& x,
                     Eigen::Matrix3d* C);

/** The same on the subset index[0..count) of the rays (and of noise, indexed alike), read where
 * they are (nothing copied); those bearings need not be unit (each is normalized on the way, as
 * the caller would). pointCovariance(rays, noise, x, C) is this on every ray, unit bearings. */
bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const int* index, int count,
                     const Eigen::Vector3d& x, Eigen::Matrix3d* C);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
