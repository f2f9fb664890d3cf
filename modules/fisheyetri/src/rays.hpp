// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// World-frame rays of one scene point, and the criterion of Chesi (2013, 2014) on them.
#ifndef FISHEYETRI_SRC_RAYS_HPP
#define FISHEYETRI_SRC_RAYS_HPP

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace cv {
namespace fisheyetri {
namespace detail {

/** n rays: centres c_i and unit world-frame bearings w_i = R_i^T b_i. */
struct Rays {
    std::vector<Eigen::Vector3d> centers;
    std::vector<Eigen::Vector3d> bearings;
    int size() const { return static_cast<int>(centers.size()); }
};

/** A similarity that maps the rig into a unit ball: x_normalized = (x - origin) / scale. */
struct Normalization {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    double scale = 1.0;  //!< largest distance of a centre from the centres' mean (0 for one centre)
};

/** The centres' mean and spread. */
Normalization normalizationOf(const Rays& rays);

/** The rays in the normalized frame (bearings unchanged). */
Rays normalized(const Rays& rays, const Normalization& nrm);

/** The same, in place (no allocation). */
void normalizeInPlace(Rays* rays, const Normalization& nrm);

/** f(x) = (1/n) sum_i ||u_i(x) - w_i||^2 / 2 = 1 - g(x), u_i(x) = (x - c_i)/||x - c_i||:
 * the papers' criterion as a residual, free of the cancellation in 1 - cos. Gradient when
 * non-null: -(1/n) sum_i (I - u_i u_i^T) w_i / r_i. */
double residual(const Rays& rays, const Eigen::Vector3d& x, Eigen::Vector3d* gradient = nullptr);

/** Hessian of residual(): (1/n) sum_i (u v^T + v u^T + (u.w) P) / r^2, P = I - u u^T, v = P w. */
Eigen::Matrix3d residualHessian(const Rays& rays, const Eigen::Vector3d& x);

/** min_i of w_i . (x - c_i) / ||x - c_i|| = cos(theta_i): >= 0 when x is on the observed side
 * of every centre (the cheirality used throughout; valid for any field of view). */
double minCosine(const Rays& rays, const Eigen::Vector3d& x);

/** The constraints of the criterion: cheirality w_i.(x - c_i) >= 0, ||x - c_i|| >= minDistance
 * and ||x|| <= maxDistance (normalized frame, origin at the centres' mean). */
bool isFeasible(const Rays& rays, const Eigen::Vector3d& x, double minDistance, double maxDistance);

/** Orthonormal a, b with (w, a, b) a right-handed frame, w unit: a basis of the plane normal to
 * w (the cone tests' frames, the weighted multipliers' equations). */
inline void orthonormalPair(const Eigen::Vector3d& w, Eigen::Vector3d* a, Eigen::Vector3d* b) {
    const Eigen::Vector3d helper = std::abs(w.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    *a = w.cross(helper).normalized();
    *b = w.cross(*a);
}

/** The centres' scatter matrix about their mean, sum_i (c_i - mean)(c_i - mean)^T, and the mean
 * in *mean when given (n >= 1). */
Eigen::Matrix3d centreScatter(const Rays& rays, Eigen::Vector3d* mean = nullptr);

/** Angle theta_i (radians) between u_i(x) and w_i, by atan2 (accurate near 0). */
double angularError(const Eigen::Vector3d& center, const Eigen::Vector3d& bearing, const Eigen::Vector3d& x);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
