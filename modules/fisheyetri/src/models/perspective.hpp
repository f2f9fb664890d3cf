// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Perspective family: PINHOLE, SIMPLE_PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV and FULL_OPENCV, all
// special cases of OpenCV's rational radial-tangential model (the model of cv::projectPoints with
// 8 coefficients; COLMAP's FULL_OPENCV):
//   m = (x, y)/z, r^2 = |m|^2, R = (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6),
//   md = m R + (2 p1 mx my + p2 (r^2 + 2 mx^2), p1 (r^2 + 2 my^2) + 2 p2 mx my), u = f md + c;
//   valid:   z > 0, r < r_max (the first stationary point of r R(r^2), or where the rational
//            denominator vanishes) and det d(md)/d(m) > 0 (no fold);
//   lift:    Newton on md(m) with damped steps and a convergence test, then the valid-region test.
// COLMAP's SIMPLE_RADIAL (f cx cy k) and RADIAL (f cx cy k1 k2) are k1 (k2) with fx = fy = f.
#ifndef FISHEYETRI_SRC_MODELS_PERSPECTIVE_HPP
#define FISHEYETRI_SRC_MODELS_PERSPECTIVE_HPP

#include <Eigen/Core>
#include <opencv2/core/cvdef.h>

#include "opencv2/fisheyetri/types.hpp"
#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace perspective {

/** The common form of the family, plus r_max from rMaxOf(). */
struct Params {
    Focal f;
    double k1, k2, p1, p2, k3, k4, k5, k6;
    double rMax;
    /** From the parameters of `model` (one of the family) in its own order. */
    static Params from(CameraModel model, const double* p, double rMax);
};

/** First r > 0 where d(r R(r^2))/dr <= 0 or the denominator of R is <= 0; +inf when there is
 * none up to r = 1e4 (89.994 degrees). */
double rMaxOf(const Params& p);

/** md(m) and, when J is non-null, its Jacobian. */
Eigen::Vector2d distort(const Params& p, const Eigen::Vector2d& m, Eigen::Matrix2d* J);

bool inValidRegion(const Params& p, const Eigen::Vector3d& X_cam);
int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel);
/** The Jacobian d pixel / d X_cam of project() at X_cam (2 x 3), closed form. X_cam must be in
 * the valid region (it is not tested: a bearing the lift returned, say); not finite where the
 * formula degenerates (EQUIRECTANGULAR's poles). */
ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam);
/** Whether projectionJacobianLanes() applies to p: a polynomial radial term (k4 = k5 = k6 = 0:
 * every model of the family but a rational FULL_OPENCV). */
inline bool polynomialRadial(const Params& p) { return p.k4 == 0.0 && p.k5 == 0.0 && p.k6 == 0.0; }
/** projectionJacobian() of polynomialRadial() parameters on several points at once, one per lane
 * of an Eigen-array-like type T (the covariance's lanes, lifted_lanes.cpp): each lane with its own
 * fx fy k1 k2 k3 p1 p2 and point (X, Y, Z); J[0..6) the rows' entries j0x j0y j0z j1x j1y j1z. The
 * same IEEE operations in the same order as projectionJacobian() (distort()'s and
 * ratioJacobianTimes()'s, the zero partials included): bit for bit its result on each lane. */
template <typename T>
CV_ALWAYS_INLINE void projectionJacobianLanes(const T& fx, const T& fy, const T& k1, const T& k2, const T& k3,
                                              const T& p1, const T& p2, const T& X, const T& Y, const T& Z, T* J) {
    const T invZ = Z.inverse(), x = X * invZ, y = Y * invZ;
    const T s = x * x + y * y;
    const T R = 1.0 + s * (k1 + s * (k2 + s * k3));
    const T dR = k1 + s * (2.0 * k2 + s * 3.0 * k3);
    const T j00 = R + 2.0 * dR * x * x + 2.0 * p1 * y + 6.0 * p2 * x;
    const T j01 = 2.0 * dR * x * y + 2.0 * p1 * x + 2.0 * p2 * y;
    const T j11 = R + 2.0 * dR * y * y + 6.0 * p1 * y + 2.0 * p2 * x;
    const T a00 = invZ * (fx * j00), a01 = invZ * (fx * j01), a10 = invZ * (fy * j01), a11 = invZ * (fy * j11);
    const T v0 = a00 * x + a01 * y, v1 = a10 * x + a11 * y;
    J[0] = a00 - v0 * 0.0, J[1] = a01 - v0 * 0.0, J[2] = -v0 * 1.0;
    J[3] = a10 - v1 * 0.0, J[4] = a11 - v1 * 0.0, J[5] = -v1 * 1.0;
}
/** project() with projectionJacobian() (set when LIFT_OK): the status and the pixel are
 * project()'s. */
int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J);
int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing);
/** atan(r_max), or pi/2 (a supremum) when the distortion is monotone everywhere. */
double maxRayAngle(const Params& p);

}  // namespace perspective
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
