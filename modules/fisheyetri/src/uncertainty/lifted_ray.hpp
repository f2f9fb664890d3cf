// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// One lifted inlier ray's terms of the covariance's sums (issue 27), inline in the batch loop.
#ifndef FISHEYETRI_SRC_UNCERTAINTY_LIFTED_RAY_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_LIFTED_RAY_HPP

#include <cmath>

#include <Eigen/Core>

#include "opencv2/fisheyetri/camera.hpp"

#include "../camera_access.hpp"
#include "../models/models.hpp"
#include "point_covariance.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** R w: the world bearing w in `camera`'s frame, of w's length. */
inline Eigen::Vector3d cameraBearing(const Camera& camera, const Eigen::Vector3d& w) {
    const Matx33d& R = camera.R_cam_from_world;
    return Eigen::Vector3d(R(0, 0) * w.x() + R(0, 1) * w.y() + R(0, 2) * w.z(),
                           R(1, 0) * w.x() + R(1, 1) * w.y() + R(1, 2) * w.z(),
                           R(2, 0) * w.x() + R(2, 1) * w.y() + R(2, 2) * w.z());
}

/** A lifted ray's projection Jacobian at R w (rows j0, j1) with its Gram entries and determinant:
 * the first half of addLiftedRay(), independent of the sums (views' halves can overlap). */
struct LiftedJacobian {
    Eigen::Vector3d j0, j1;
    double ga, gb, gc, det;
    const Matx33d* R;
};

CV_ALWAYS_INLINE void liftedJacobian(const Camera& camera, const Eigen::Vector3d& w, LiftedJacobian* J) {
    // b = R w, of w's length (the lift's bearing to round-off; any length would do: see below).
    const Eigen::Vector3d b = cameraBearing(camera, w);
    const ProjectionJacobian Jc = projectionJacobianWithModel(CameraAccess::model(camera), CameraAccess::params(camera),
                                                              CameraAccess::limit(camera), b);
    // liftFactor's Gram matrix here, so that its determinant shares add()'s division.
    J->j0 = Jc.row(0).transpose(), J->j1 = Jc.row(1).transpose();
    J->ga = J->j0.dot(J->j0), J->gb = J->j0.dot(J->j1), J->gc = J->j1.dot(J->j1);
    J->det = J->ga * J->gc - J->gb * J->gb;
    J->R = &camera.R_cam_from_world;
}

/** The second half: adds the ray (c, w) with its Jacobian J to the sums (false when J's Gram
 * matrix is singular or not finite: the noise unknown). */
CV_ALWAYS_INLINE bool addLiftedJacobian(const LiftedJacobian& J, const Eigen::Vector3d& c, const Eigen::Vector3d& w,
                                        CovarianceSum* sum) {
    const double det = J.det;
    if (!(det != 0.0) || !std::isfinite(det)) return false;
    const Matx33d& R = *J.R;
    return sum->add(c, w, det, [&](double /*t*/, double m, Eigen::Vector3d* g0, Eigen::Vector3d* g1) {
        // The projection's Jacobian at b is |w|^-1 times that at b / |w|, so the columns of
        // Jc^T (Jc Jc^T)^-1 are |w| times the unit bearing's G / pixelSigma; the sum wants
        // G / r = (t |w|) G: scale t, with m = t / det (pixelSigma^2 is applied once, by finish()).
        const double ma = m * J.ga, mb = m * J.gb, mc = m * J.gc;
        const Eigen::Vector3d h0 = mc * J.j0 - mb * J.j1, h1 = ma * J.j1 - mb * J.j0;
        // Camera -> world: R^T h.
        *g0 = Eigen::Vector3d(R(0, 0) * h0.x() + R(1, 0) * h0.y() + R(2, 0) * h0.z(),
                              R(0, 1) * h0.x() + R(1, 1) * h0.y() + R(2, 1) * h0.z(),
                              R(0, 2) * h0.x() + R(1, 2) * h0.y() + R(2, 2) * h0.z());
        *g1 = Eigen::Vector3d(R(0, 0) * h1.x() + R(1, 0) * h1.y() + R(2, 0) * h1.z(),
                              R(0, 1) * h1.x() + R(1, 1) * h1.y() + R(2, 1) * h1.z(),
                              R(0, 2) * h1.x() + R(1, 2) * h1.y() + R(2, 2) * h1.z());
        return true;
    });
}

/** Adds the inlier ray (c, w) lifted by `camera` to the sandwich's sums: its noise through the
 * pseudo-inverse of the projection's Jacobian at R w (liftedBearingNoise()'s G, not stored). False
 * when that Jacobian's Gram matrix is singular (the noise unknown). */
CV_ALWAYS_INLINE bool addLiftedRay(const Camera& camera, const Eigen::Vector3d& c, const Eigen::Vector3d& w,
                                   CovarianceSum* sum) {
    LiftedJacobian J;
    liftedJacobian(camera, w, &J);
    return addLiftedJacobian(J, c, w, sum);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
