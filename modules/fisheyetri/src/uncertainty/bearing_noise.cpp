// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The noise of one lifted bearing, through the pseudo-inverse of the projection's Jacobian.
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
    n.G = sigma * tangentBasis(w);
    return n;
}

bool liftedBearingNoise(const Camera& camera, const Eigen::Vector3d& b, const Vec2d* /*pixel*/, double pixelSigma,
                        BearingNoise* noise) {
    // b was lifted by this camera: it lies in the model's valid region, where the closed form holds.
    const ProjectionJacobian Jc = projectionJacobianWithModel(CameraAccess::model(camera), CameraAccess::params(camera),
                                                              CameraAccess::limit(camera), b);
    Eigen::Vector3d g0, g1;
    if (!liftFactor(Jc, &g0, &g1)) return false;
    // G = pixelSigma |b| R^T (g0 g1): the noise of b / |b| (Jc at b is |b|^-1 times Jc at b / |b|,
    // so its pseudo-inverse |b| times that of the unit bearing).
    const double scale = pixelSigma / std::sqrt(b.squaredNorm());
    const Matx33d& R = camera.R_cam_from_world;
    for (int r = 0; r < 3; ++r) {
        noise->G(r, 0) = scale * (R(0, r) * g0.x() + R(1, r) * g0.y() + R(2, r) * g0.z());
        noise->G(r, 1) = scale * (R(0, r) * g1.x() + R(1, r) * g1.y() + R(2, r) * g1.z());
    }
    return noise->G.allFinite();
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
