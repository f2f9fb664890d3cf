// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The noise of one lifted bearing: a covariance on its tangent plane, from the pixel noise through
// the lens model (issue 27).
#ifndef FISHEYETRI_SRC_UNCERTAINTY_BEARING_NOISE_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_BEARING_NOISE_HPP

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "opencv2/fisheyetri/camera.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** The first-order noise of a unit bearing w (world frame): w + G e, e ~ N(0, I_2), G (3 x 2) a
 * factor of its covariance S = G G^T (rank 2), whose columns lie on the tangent plane of w (radians).
 * For a lifted bearing G = pixelSigma Jw^+ (the pseudo-inverse of the projection's Jacobian in the
 * world frame, liftedBearingNoise()); for triangulateRays' isotropic noise G = sigma T, T an
 * orthonormal tangent basis. G is defined up to an orthogonal 2 x 2 factor on the right: S, and
 * everything computed from it, is not. */
struct BearingNoise {
    Eigen::Matrix<double, 3, 2> G = Eigen::Matrix<double, 3, 2>::Zero();
    /** The 3 x 3 covariance G G^T of w (rank 2). */
    Eigen::Matrix3d covariance() const { return G * G.transpose(); }
    bool known() const { return G.allFinite(); }
};

/** An orthonormal basis of the plane orthogonal to the unit vector w (3 x 2): the axis least
 * aligned with w, made orthogonal to it, then w x t1. Inline: one per view on the covariance
 * path. */
inline Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& w) {
    int k = 0;
    if (std::abs(w.y()) < std::abs(w[k])) k = 1;
    if (std::abs(w.z()) < std::abs(w[k])) k = 2;
    // e_k - w_k w, normalized.
    Eigen::Vector3d t1 = -w[k] * w;
    t1[k] += 1.0;
    t1 *= 1.0 / t1.norm();
    Eigen::Matrix<double, 3, 2> T;
    T.col(0) = t1;
    T.col(1) = w.cross(t1);
    return T;
}

/** The columns (g0 g1) = Jc^T (Jc Jc^T)^-1 of the pseudo-inverse of a projection Jacobian Jc
 * (2 x 3, rows j0, j1): with the Gram entries a = j0.j0, b = j0.j1, c = j1.j1 and det = ac - b^2,
 * g0 = (c j0 - b j1) / det, g1 = (a j1 - b j0) / det. `scale` multiplies both (folded into the
 * division). False when det is zero or not finite. Inline: one per view on the covariance path. */
inline bool liftFactor(const Eigen::Matrix<double, 2, 3>& Jc, Eigen::Vector3d* g0, Eigen::Vector3d* g1,
                       double scale = 1.0) {
    const Eigen::Vector3d j0 = Jc.row(0).transpose(), j1 = Jc.row(1).transpose();
    const double a = j0.dot(j0), b = j0.dot(j1), c = j1.dot(j1);
    const double det = a * c - b * b;
    if (!(det != 0.0) || !std::isfinite(det)) return false;
    const double m = scale / det;
    const double ma = m * a, mb = m * b, mc = m * c;
    *g0 = mc * j0 - mb * j1;
    *g1 = ma * j1 - mb * j0;
    return true;
}

/** Isotropic noise of standard deviation sigma (radians) along each tangent direction of the unit
 * world bearing w (triangulateRays' model). */
BearingNoise isotropicBearingNoise(const Eigen::Vector3d& w, double sigma);

/** The noise of the bearing `camera` lifts from a pixel with independent isotropic noise of
 * standard deviation pixelSigma per coordinate. bearingCam is the lifted bearing (camera frame; unit,
 * or of any length |b|: the noise is then that of b / |b|). Jc = d pixel / d X_cam (2 x 3) in closed
 * form from the lens model's own file (the projectionJacobian of Camera::projectCamJacobian, without
 * its projection: bearingCam is a bearing this camera lifted, in its valid region). A central
 * projection does not see the length of X_cam, Jc b = 0, so Jc = J Tc^T with J = Jc Tc the 2 x 2
 * Jacobian on the tangent plane (Tc an orthonormal tangent basis of b), and the lift's Jacobian on
 * that plane is Tc J^-1 = Jc^+ = Jc^T (Jc Jc^T)^-1 (no tangent basis needed). Hence
 *     G = pixelSigma R^T Jc^T (Jc Jc^T)^-1,   S = G G^T = pixelSigma^2 Tc (J^T J)^-1 Tc^T (world frame),
 * the 2 x 2 Gram matrix Jc Jc^T inverted in closed form. `pixel` (the pixel bearingCam was lifted
 * from) is not needed and may be null. Returns false when Jc Jc^T is singular or not finite (the
 * bearing's noise is then unknown). */
bool liftedBearingNoise(const Camera& camera, const Eigen::Vector3d& bearingCam, const Vec2d* pixel, double pixelSigma,
                        BearingNoise* noise);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
