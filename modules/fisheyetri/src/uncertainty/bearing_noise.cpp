// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The noise of one lifted bearing, through the projection's Jacobian on the tangent plane.
#include "bearing_noise.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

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

bool liftedBearingNoise(const Camera& camera, const Eigen::Vector3d& b, const Vec2d* pixel, double pixelSigma,
                        BearingNoise* noise) {
    const double h = 1e-6;
    const Eigen::Matrix<double, 3, 2> Tc = tangentBasis(b);
    Vec2d p0;
    bool centreKnown = false;
    Eigen::Matrix2d J;
    for (int k = 0; pixel && k < 2; ++k) {
        // One-sided from the pixel: + h, else - h.
        const Eigen::Vector3d plus = b + h * Tc.col(k), minus = b - h * Tc.col(k);
        Vec2d p;
        Vec2d d;
        if (camera.projectCam(Vec3d(plus.x(), plus.y(), plus.z()), p) == LIFT_OK) d = (p - *pixel) * (1.0 / h);
        else if (camera.projectCam(Vec3d(minus.x(), minus.y(), minus.z()), p) == LIFT_OK) d = (*pixel - p) * (1.0 / h);
        else return false;
        J(0, k) = d[0];
        J(1, k) = d[1];
    }
    for (int k = 0; !pixel && k < 2; ++k) {
        const Eigen::Vector3d plus = b + h * Tc.col(k), minus = b - h * Tc.col(k);
        Vec2d pp, pm;
        const bool okPlus = camera.projectCam(Vec3d(plus.x(), plus.y(), plus.z()), pp) == LIFT_OK;
        const bool okMinus = camera.projectCam(Vec3d(minus.x(), minus.y(), minus.z()), pm) == LIFT_OK;
        Vec2d d;
        if (okPlus && okMinus) d = (pp - pm) * (0.5 / h);
        else {
            if (!centreKnown) {
                if (camera.projectCam(Vec3d(b.x(), b.y(), b.z()), p0) != LIFT_OK) return false;
                centreKnown = true;
            }
            if (okPlus) d = (pp - p0) * (1.0 / h);
            else if (okMinus) d = (p0 - pm) * (1.0 / h);
            else return false;
        }
        J(0, k) = d[0];
        J(1, k) = d[1];
    }
    const Eigen::Matrix2d JtJ = J.transpose() * J;
    const double det = JtJ.determinant();
    if (!(det > 0.0) || !std::isfinite(det)) return false;
    Eigen::Matrix3d Rt;  // camera -> world
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) Rt(r, c) = camera.R_cam_from_world(c, r);
    noise->T = Rt * Tc;
    noise->A = pixelSigma * pixelSigma * JtJ.inverse();
    return noise->A.allFinite();
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
