// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Shared pieces of the lens models: the affine pixel map and the validity weight w(alpha).
#ifndef FISHEYETRI_SRC_MODELS_PIXEL_HPP
#define FISHEYETRI_SRC_MODELS_PIXEL_HPP

#include <cmath>

#include <Eigen/Core>

namespace cv {
namespace fisheyetri {
namespace detail {

/** Focal lengths and principal point: normalized m <-> pixel u = f m + c (no skew). */
struct Focal {
    double fx, fy, cx, cy;
    Eigen::Vector2d toPixel(double mx, double my) const { return Eigen::Vector2d(fx * mx + cx, fy * my + cy); }
    Eigen::Vector2d toNormalized(const Eigen::Vector2d& pixel) const {
        return Eigen::Vector2d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
    }
};

/** d pixel / d X_cam of a model: 2 x 3. */
using ProjectionJacobian = Eigen::Matrix<double, 2, 3>;

/** d ((x, y) / D) / d X for a denominator D(X) > 0 with gradient gD: (e_x - m_x gD; e_y - m_y gD) / D,
 * m = (x, y) / D. The UCM / EUCM / DS / UNIFIED / perspective projections are of this form. */
inline ProjectionJacobian ratioJacobian(const Eigen::Vector3d& X, double D, const Eigen::Vector3d& gD) {
    const double inv = 1.0 / D, mx = X.x() * inv, my = X.y() * inv;
    ProjectionJacobian J;
    J << inv * (1.0 - mx * gD.x()), -inv * mx * gD.y(), -inv * mx * gD.z(),  //
        -inv * my * gD.x(), inv * (1.0 - my * gD.y()), -inv * my * gD.z();
    return J;
}

/** A ratioJacobian(X, D, gD) for a 2 x 2 A (the chain rule through a distortion), given
 * m = (x, y) / D and invD = 1 / D: invD (A [I 0] - (A m) gD^T), without forming ratioJacobian. */
inline ProjectionJacobian ratioJacobianTimes(const Eigen::Matrix2d& A, double mx, double my, double invD,
                                             const Eigen::Vector3d& gD) {
    const double a00 = invD * A(0, 0), a01 = invD * A(0, 1), a10 = invD * A(1, 0), a11 = invD * A(1, 1);
    const double v0 = a00 * mx + a01 * my, v1 = a10 * mx + a11 * my;
    ProjectionJacobian J;
    J << a00 - v0 * gD.x(), a01 - v0 * gD.y(), -v0 * gD.z(),  //
        a10 - v1 * gD.x(), a11 - v1 * gD.y(), -v1 * gD.z();
    return J;
}

/** d (scale (x, y)) / d X for scale(r, z), r = |(x, y)| > 0 given as invR = 1 / r, with partials ds/dr
 * and ds/dz: scale [I 0] + (x, y)^T (ds/dr (x, y, 0) / r + ds/dz e_z). The OPENCV_FISHEYE and FOV
 * projections are of this form. */
inline ProjectionJacobian radialScaleJacobian(const Eigen::Vector3d& X, double invR, double scale, double dsdr, double dsdz) {
    const double gr = dsdr * invR, gx = gr * X.x(), gy = gr * X.y();
    ProjectionJacobian J;
    J << scale + X.x() * gx, X.x() * gy, X.x() * dsdz,  //
        X.y() * gx, scale + X.y() * gy, X.y() * dsdz;
    return J;
}

/** Rows times (fx, fy): the normalized Jacobian to pixels (no skew). */
inline ProjectionJacobian toPixelJacobian(const Focal& f, const ProjectionJacobian& Jm) {
    ProjectionJacobian J;
    J.row(0) = f.fx * Jm.row(0);
    J.row(1) = f.fy * Jm.row(1);
    return J;
}

/** w(alpha) of the UCM / EUCM / DS valid regions (Usenko et al. 2018): alpha/(1-alpha)
 * for alpha <= 1/2, (1-alpha)/alpha above (where the projection folds). */
inline double alphaWeight(double alpha) { return alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha; }

/** The r in [0, rMax) with g(r) = rho, for g increasing there with g(0) = 0: bracketed Newton.
 * gOf(r, &dg) returns g(r) and sets dg = g'(r). The radial part of a distortion's inverse, a
 * start for the 2D Newton where md is far from m (wide angles, strong distortion). */
template <class G>
double radialInverse(G gOf, double rho, double rMax) {
    double lo = 0.0, hi = rho > 1.0 ? rho : 1.0, dg;
    while (hi < 1e300 && hi < rMax && gOf(hi, &dg) < rho) lo = hi, hi *= 2.0;
    if (!(hi < rMax)) hi = rMax;
    double r = 0.5 * (lo + hi);
    for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
        const double v = gOf(r, &dg) - rho;
        if (v == 0.0) break;
        (v < 0.0 ? lo : hi) = r;
        const double next = r - v / dg;
        r = next > lo && next < hi ? next : 0.5 * (lo + hi);
    }
    return r;
}

/** True when the tangential terms (p1, p2) at normalized radius r may rival the radial part r R
 * (more than 2% of it): there a distortion that is locally one to one (det J > 0) can still fold
 * globally, and the valid region asks the lift itself. */
inline bool tangentialSignificant(double p1, double p2, double r, double R) {
    return 3.0 * (std::abs(p1) + std::abs(p2)) * r > 0.02 * std::abs(R);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
