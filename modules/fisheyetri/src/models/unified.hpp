// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Unified (Mei) model of cv::omnidir (Mei & Rives 2007; Chesi 2014 for the inverse):
//   project: Xs = X/|X|, m = (Xs_x, Xs_y) / (Xs_z + xi),
//            md = m (1 + k1 r^2 + k2 r^4) + (2 p1 mx my + p2 (r^2 + 2 mx^2), p1 (r^2 + 2 my^2) + 2 p2 mx my),
//            u = (fx md_x + s md_y + cx, fy md_y + cy);
//   valid:   Xs_z + xi > 0 and, for xi > 1, 1 + xi Xs_z > 0 (rays up to arccos(-1/xi)), and
//            |m| < r_fold, the first stationary point of r (1 + k1 r^2 + k2 r^4) (beyond it the
//            radial distortion folds back: a pixel has two rays), and det d(md)/d(m) > 0;
//   lift:    Newton on md(m) inside the disc |m| < r_fold (damped steps, a convergence test),
//            then the valid-region test and the closed-form inverse of Chesi 2014 (eqs. 12-15).
#ifndef FISHEYETRI_SRC_MODELS_UNIFIED_HPP
#define FISHEYETRI_SRC_MODELS_UNIFIED_HPP

#include <Eigen/Core>
#include <opencv2/core/cvdef.h>

#include "pixel.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace unified {

/** Where a UNIFIED camera keeps its skew K(0, 1) in its parameter array, after the nine
 * parameters of the CameraModel table (the classic constructor takes a K with a skew). */
constexpr int kSkewSlot = 9;

/** A view of a camera's parameter array (fx fy cx cy xi k1 k2 p1 p2, the skew at kSkewSlot) and
 * r_fold: the prepared form is the array itself, nothing is copied per lift. */
struct Params {
    const double* v;
    double rFold;
    double fx() const { return v[0]; }
    double fy() const { return v[1]; }
    double cx() const { return v[2]; }
    double cy() const { return v[3]; }
    double xi() const { return v[4]; }
    double k1() const { return v[5]; }
    double k2() const { return v[6]; }
    double p1() const { return v[7]; }
    double p2() const { return v[8]; }
    double skew() const { return v[kSkewSlot]; }
    static Params from(const double* p, double rFold) { return Params{p, rFold}; }
};

/** The first r > 0 where d(r (1 + k1 r^2 + k2 r^4))/dr = 1 + 3 k1 r^2 + 5 k2 r^4 vanishes; +inf
 * when it stays positive. */
double rFoldOf(double k1, double k2);

/** Radial-tangential distortion (Mei 2007 eq. 6): undistorted normalized point m -> distorted
 * md, with its 2x2 Jacobian d(md)/d(m) when J is non-null. */
Eigen::Vector2d distort(const Params& p, const Eigen::Vector2d& m, Eigen::Matrix2d* J);

bool inValidRegion(const Params& p, const Eigen::Vector3d& X_cam);
int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel);
/** The Jacobian d pixel / d X_cam of project() at X_cam (2 x 3), closed form. X_cam must be in
 * the valid region (it is not tested: a bearing the lift returned, say); not finite where the
 * formula degenerates (EQUIRECTANGULAR's poles). */
ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam);
/** projectionJacobian() on several points at once, one per lane of an Eigen array type T (the
 * covariance's LiftedLanes): the same formula, each lane with its own parameters
 * (fx fy skew xi k1 k2 p1 p2) and point (X, Y, Z) of squared length XX (given: the caller's
 * X = R w has w's); J[0..6) the rows' entries j0x j0y j0z j1x j1y j1z. The covariance path's:
 * SIMD packets instead of one view at a time, and one division for 1 / D and xi / |X| (q =
 * 1 / (D |X|)), the scalar form's two (equal to round-off). */
template <typename T>
CV_ALWAYS_INLINE void projectionJacobianLanes(const T& fx, const T& fy, const T& skew, const T& xi, const T& k1, const T& k2,
                                    const T& p1, const T& p2, const T& X, const T& Y, const T& Z, const T& XX, T* J) {
    const T norm = XX.sqrt();
    const T D = Z + xi * norm;
    const T q = (D * norm).inverse();
    const T invD = q * norm;
    const T s = xi * (q * D);
    const T gx = s * X, gy = s * Y, gz = s * Z + 1.0;
    const T x = X * invD, y = Y * invD;
    const T r2 = x * x + y * y;
    const T radial = 1.0 + k1 * r2 + k2 * r2 * r2;
    const T dradial = 2.0 * k1 + 4.0 * k2 * r2;
    const T j00 = radial + dradial * x * x + 2.0 * p1 * y + 6.0 * p2 * x;
    const T j01 = dradial * x * y + 2.0 * p1 * x + 2.0 * p2 * y;
    const T j11 = radial + dradial * y * y + 6.0 * p1 * y + 2.0 * p2 * x;
    // A = K2 Jd, then ratioJacobianTimes(A, x, y, invD, gD).
    const T a00 = invD * (fx * j00 + skew * j01), a01 = invD * (fx * j01 + skew * j11), a10 = invD * (fy * j01),
            a11 = invD * (fy * j11);
    const T v0 = a00 * x + a01 * y, v1 = a10 * x + a11 * y;
    J[0] = a00 - v0 * gx, J[1] = a01 - v0 * gy, J[2] = -(v0 * gz);
    J[3] = a10 - v1 * gx, J[4] = a11 - v1 * gy, J[5] = -(v1 * gz);
}

/** project() with projectionJacobian() (set when LIFT_OK): the status and the pixel are
 * project()'s. */
int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J);
/** Pixel -> unit bearing (camera frame); returns a LiftStatus (without the image-size test). */
int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing);
/** arccos(-xi) for xi <= 1, arccos(-1/xi) for xi > 1, or the angle of the ray at r_fold when
 * that is smaller. */
double maxRayAngle(const Params& p);

}  // namespace unified
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
