// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// First-order covariance of the mean-cosine optimum (issue 27).
#ifndef FISHEYETRI_SRC_UNCERTAINTY_POINT_COVARIANCE_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_POINT_COVARIANCE_HPP

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/cvdef.h>

#include "../rays.hpp"
#include "bearing_noise.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** The sandwich's two sums H = sum_i H_i and M = sum_i P_i S_i P_i / r_i^2 (their six unique
 * entries 00 01 02 11 12 22), accumulated ray by ray in view order on d_i = x - c_i as they are
 * (no unit of length: every test of finish() is homogeneous in the scale of the scene, so none is
 * needed, and the first ray's square root and division are not on the sum's dependency chain),
 * then C = k H^-1 M H^-1 by finish() (k a common factor of every S_i, the noise's variance).
 * add() takes the ray's centre c, its bearing w (any length) and a functor giving the ray's
 * noise factor (S_i = G_i G_i^T, G_i = (g0 g1) up to the scale add() states). One square root and
 * one division per ray (t = 1 / (|d| |w|)); nothing allocated. */
class CovarianceSum {
public:
    explicit CovarianceSum(const Eigen::Vector3d& x) : x_(x) {}

    /** Adds ray (c, w). factor(t, t, &g0, &g1) sets g0, g1 (world frame) with
     * P S P / r^2 = P (g0 g0^T + g1 g1^T) P, given t = 1 / (r |w|) (r in units of s): for a
     * stored factor G of the unit bearing's noise, g = G / r = t |w| G. Returns false (the sum is then invalid) when x is on the centre or
     * factor() fails. */
    template <class Factor>
    bool add(const Eigen::Vector3d& c, const Eigen::Vector3d& w, Factor factor) {
        return add(c, w, 1.0, factor);
    }

    /** add() with one division for t and t / den together (den > 0 or < 0, finite): factor is
     * called as factor(t, t / den, &g0, &g1) (a lifted ray's den is its Gram determinant). */
    template <class Factor>
    CV_ALWAYS_INLINE bool add(const Eigen::Vector3d& c, const Eigen::Vector3d& w, double den, Factor factor) {
        ++n_;
        const Eigen::Vector3d d = x_ - c;
        const double r2 = d.squaredNorm();
        if (!(r2 > 0.0)) return false;
        // t = 1 / (|d| |w|), 1 / r^2 = t^2 |w|^2. With u = d / |d|, u.w = (d.w) / |d|,
        // P = I - d d^T / r^2, and H_i (linear in w: a bearing of length |w| is normalized by the
        // factor 1 / |w|) is H_i = (1 / (r^2 |d| |w|)) ((d.w) I + d q^T + q d^T),
        // q = w - 1.5 (d.w) d / r^2 (u v^T + v u^T - (u.w) u u^T = (d q^T + q d^T) / |d|, v = P w).
        const double ww = w.squaredNorm();
        const double inv = 1.0 / (std::sqrt(r2 * ww) * den);
        const double t = inv * den;
        const double invR2 = t * t * ww;
        const double hs = invR2 * t;
        const double dw = d.dot(w);
        const Eigen::Vector3d q = w - (1.5 * dw * invR2) * d;
        H_[0] += hs * (dw + 2.0 * d[0] * q[0]);
        H_[1] += hs * (d[0] * q[1] + q[0] * d[1]);
        H_[2] += hs * (d[0] * q[2] + q[0] * d[2]);
        H_[3] += hs * (dw + 2.0 * d[1] * q[1]);
        H_[4] += hs * (d[1] * q[2] + q[1] * d[2]);
        H_[5] += hs * (dw + 2.0 * d[2] * q[2]);
        // P S P / r^2 = p0 p0^T + p1 p1^T, p = P g (P g = g - d (d.g) / r^2).
        Eigen::Vector3d g0, g1;
        if (!factor(t, inv, &g0, &g1)) return false;
        const Eigen::Vector3d p0 = g0 - (invR2 * d.dot(g0)) * d, p1 = g1 - (invR2 * d.dot(g1)) * d;
        M_[0] += p0[0] * p0[0] + p1[0] * p1[0];
        M_[1] += p0[0] * p0[1] + p1[0] * p1[1];
        M_[2] += p0[0] * p0[2] + p1[0] * p1[2];
        M_[3] += p0[1] * p0[1] + p1[1] * p1[1];
        M_[4] += p0[1] * p0[2] + p1[1] * p1[2];
        M_[5] += p0[2] * p0[2] + p1[2] * p1[2];
        return true;
    }
    /** Adds the sums of n rays formed elsewhere (the lanes of lifted_ray.hpp's LiftedLanes):
     * H and M their six unique entries each, as add() accumulates them. */
    void addTerms(const double* H, const double* M, int n) {
        for (int e = 0; e < 6; ++e) H_[e] += H[e], M_[e] += M[e];
        n_ += n;
    }
    const Eigen::Vector3d& point() const { return x_; }
    int count() const { return n_; }
    /** C = k H^-1 M H^-1 (false, *C untouched, with fewer than two rays, x not finite, H not
     * positive definite to 1e-7 of its largest Cholesky pivot, or C not finite). */
    bool finish(double k, Eigen::Matrix3d* C) const { return finish(k, C->data()); }
    /** The same into the nine entries C[0..9) of a 3 x 3 matrix (symmetric: row- or column-major
     * alike, e.g. Matx33d::val), written only on success. */
    bool finish(double k, double* C) const;

private:
    Eigen::Vector3d x_;
    int n_ = 0;
    double H_[6] = {0, 0, 0, 0, 0, 0}, M_[6] = {0, 0, 0, 0, 0, 0};
};

/** The covariance (world frame) of the point x maximizing g(x) = mean_i w_i.u_i(x) over the rays,
 * to first order in the bearings' noise. x is an interior stationary point (no constraint
 * active: cheirality, eps and rho hold strictly there, so their multipliers are zero and the
 * optimality condition is grad f(x; w) = 0). The implicit-function theorem gives
 * dx = -H^-1 sum_i (d grad f / d w_i) dw_i with H = d2f/dx2 and d grad f / d w_i = -P_i / (n r_i),
 * P_i = I - u_i u_i^T, r_i = ||x - c_i||, so
 *     C = H^-1 (sum_i P_i S_i P_i / r_i^2) H^-1 / n^2,   S_i = G_i G_i^T,
 * (the n^-2 cancels with H's 1/n: H is used without it). Computed on x - c_i in units of
 * s = ||x - c_0||, then scaled back (C -> s^2 C). The bearings must be unit. Returns false (and
 * leaves *C alone) when x is not finite, a centre coincides with x, or H is not positive definite
 * (not a strict local minimum of f: the first-order covariance is not defined). */
bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const Eigen::Vector3d& x,
                     Eigen::Matrix3d* C);

/** The same on the subset index[0..count) of the rays (and of noise, indexed alike), read where
 * they are (nothing copied); those bearings need not be unit (each is normalized on the way, as
 * the caller would). pointCovariance(rays, noise, x, C) is this on every ray, unit bearings. */
bool pointCovariance(const Rays& rays, const std::vector<BearingNoise>& noise, const int* index, int count,
                     const Eigen::Vector3d& x, Eigen::Matrix3d* C);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
