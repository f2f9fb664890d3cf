// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The noise of one lifted bearing, through the projection's Jacobian on the tangent plane.
#include "bearing_noise.hpp"

#include "../camera_access.hpp"
#include "../models/models.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace cv {
namespace fisheyetri {
namespace detail {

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
    // b was lifted by this camera: it lies in the model's valid region, where the closed form holds.
    const ProjectionJacobian J3 = projectionJacobianWithModel(CameraAccess::model(camera), CameraAccess::params(camera),
                                                              CameraAccess::limit(camera), b);
    const Eigen::Matrix<double, 3, 2> Tc = tangentBasis(b);
    const Eigen::Vector3d t0 = Tc.col(0), t1 = Tc.col(1);
    const Eigen::Vector3d j0 = J3.row(0).transpose(), j1 = J3.row(1).transpose();
    const double J00 = j0.dot(t0), J01 = j0.dot(t1), J10 = j1.dot(t0), J11 = j1.dot(t1);
    // A = sigma^2 (J^T J)^-1 = (sigma J^-1)(sigma J^-1)^T, J^-1 = (J11 -J01; -J10 J00) / det.
    const double det = J00 * J11 - J01 * J10;
    if (!(det != 0.0) || !std::isfinite(det)) return false;
    const double a = pixelSigma / det;
    const double i00 = a * J11, i01 = -a * J01, i10 = -a * J10, i11 = a * J00;
    noise->A(0, 0) = i00 * i00 + i01 * i01;
    noise->A(0, 1) = noise->A(1, 0) = i00 * i10 + i01 * i11;
    noise->A(1, 1) = i10 * i10 + i11 * i11;
    // T = R^T Tc (camera -> world).
    const Matx33d& R = camera.R_cam_from_world;
    for (int r = 0; r < 3; ++r) {
        noise->T(r, 0) = R(0, r) * t0.x() + R(1, r) * t0.y() + R(2, r) * t0.z();
        noise->T(r, 1) = R(0, r) * t1.x() + R(1, r) * t1.y() + R(2, r) * t1.z();
    }
    return noise->A.allFinite();
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
