// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The noise of one lifted bearing, through the projection's Jacobian on the tangent plane.
#include "bearing_noise.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace cv {
namespace fisheyetri {
namespace detail {

Eigen::Matrix<double, 3, 2> tangentBasis(const Eigen::Vector3d& w) {
    // The axis least aligned with w, made orthogonal to it.
    int k = 0;
    if (std::abs(w.y()) < std::abs(w[k])) k = 1;
    if (std::abs(w.z()) < std::abs(w[k])) k = 2;
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[k] = 1.0;
    const Eigen::Vector3d t1 = (e - w.dot(e) * w).normalized();
    Eigen::Matrix<double, 3, 2> T;
    T.col(0) = t1;
    T.col(1) = w.cross(t1);
    return T;
}

BearingNoise isotropicBearingNoise(const Eigen::Vector3d& w, double sigma) {
    BearingNoise n;
    n.T = tangentBasis(w);
    n.A = sigma * sigma * Eigen::Matrix2d::Identity();
    return n;
}

bool liftedBearingNoise(const Camera& camera, const Eigen::Vector3d& b, const Vec2d* /*pixel*/, double pixelSigma,
                        BearingNoise* noise) {
    // The projection's Jacobian at the bearing, in closed form from the lens model, restricted
    // to the tangent plane: J = (d pixel / d X_cam) Tc (2 x 2, pixels per radian).
    Vec2d p;
    Matx23d J3;
    if (camera.projectCamJacobian(Vec3d(b.x(), b.y(), b.z()), p, J3) != LIFT_OK) return false;
    const Eigen::Matrix<double, 3, 2> Tc = tangentBasis(b);
    Eigen::Matrix2d J;
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) J(r, c) = J3(r, 0) * Tc(0, c) + J3(r, 1) * Tc(1, c) + J3(r, 2) * Tc(2, c);
    // A = sigma^2 (J^T J)^-1 = sigma^2 J^-1 J^-T, in closed form.
    const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    if (!(det != 0.0) || !std::isfinite(det)) return false;
    const double a = pixelSigma / det;
    // Ji = J^-1 sigma = a (J11 -J01; -J10 J00); A = Ji Ji^T.
    const double i00 = a * J(1, 1), i01 = -a * J(0, 1), i10 = -a * J(1, 0), i11 = a * J(0, 0);
    noise->A(0, 0) = i00 * i00 + i01 * i01;
    noise->A(0, 1) = noise->A(1, 0) = i00 * i10 + i01 * i11;
    noise->A(1, 1) = i10 * i10 + i11 * i11;
    // T = R^T Tc (camera -> world).
    const Matx33d& R = camera.R_cam_from_world;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 2; ++c) noise->T(r, c) = R(0, r) * Tc(0, c) + R(1, r) * Tc(1, c) + R(2, r) * Tc(2, c);
    return noise->A.allFinite();
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
