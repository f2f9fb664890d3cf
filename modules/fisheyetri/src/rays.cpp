// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The criterion of Chesi (MVA 2013 eq. 11, TAC 2014 eq. 9) written as a residual.
#include "rays.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace cv {
namespace fisheyetri {
namespace detail {

Normalization normalizationOf(const Rays& rays) {
    Normalization nrm;
    const int n = rays.size();
    for (const auto& c : rays.centers) nrm.origin += c;
    nrm.origin /= std::max(n, 1);
    double scale = 0.0;
    for (const auto& c : rays.centers) scale = std::max(scale, (c - nrm.origin).norm());
    nrm.scale = scale;
    return nrm;
}

Rays normalized(const Rays& rays, const Normalization& nrm) {
    Rays out = rays;
    for (auto& c : out.centers) c = (c - nrm.origin) / nrm.scale;
    return out;
}

void normalizeInPlace(Rays* rays, const Normalization& nrm) {
    for (auto& c : rays->centers) c = (c - nrm.origin) / nrm.scale;
}

double residual(const Rays& rays, const Eigen::Vector3d& x, Eigen::Vector3d* gradient) {
    const int n = rays.size();
    double f = 0.0;
    if (gradient) gradient->setZero();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r = d.norm();
        if (!(r > 0.0)) return std::numeric_limits<double>::infinity();
        const Eigen::Vector3d u = d / r;
        const Eigen::Vector3d& w = rays.bearings[i];
        f += 0.5 * (u - w).squaredNorm();
        if (gradient) *gradient -= (w - u.dot(w) * u) / r;
    }
    if (gradient) *gradient /= n;
    return f / n;
}

Eigen::Matrix3d residualHessian(const Rays& rays, const Eigen::Vector3d& x) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (int i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r2 = d.squaredNorm();
        const Eigen::Vector3d u = d / std::sqrt(r2);
        const Eigen::Vector3d& w = rays.bearings[i];
        const double a = u.dot(w);
        const Eigen::Vector3d v = w - a * u;
        const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u * u.transpose();
        H += (u * v.transpose() + v * u.transpose() + a * P) / r2;
    }
    return H / rays.size();
}

double minCosine(const Rays& rays, const Eigen::Vector3d& x) {
    double m = std::numeric_limits<double>::infinity();
    for (int i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r = d.norm();
        m = std::min(m, r > 0.0 ? rays.bearings[i].dot(d) / r : -1.0);
    }
    return m;
}

bool isFeasible(const Rays& rays, const Eigen::Vector3d& x, double minDistance, double maxDistance) {
    if (!x.allFinite() || x.norm() > maxDistance) return false;
    for (int i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        if (d.norm() < minDistance || rays.bearings[i].dot(d) < 0.0) return false;
    }
    return true;
}

double angularError(const Eigen::Vector3d& center, const Eigen::Vector3d& bearing, const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = x - center;
    const double s = d.cross(bearing).norm(), c = d.dot(bearing);
    // Small angles (the common case): the Taylor series of atan(t), t = tan(theta) <= 0.1, to
    // t^17; the first omitted term is below 6e-20 of the result. About ten times cheaper than
    // libm's correctly rounded atan2, which handles everything else.
    if (c > 0.0 && s <= 0.1 * c) {
        const double t = s / c, t2 = t * t;
        const double series =
            1.0 - t2 * (1.0 / 3 - t2 * (1.0 / 5 - t2 * (1.0 / 7 - t2 * (1.0 / 9 - t2 * (1.0 / 11 - t2 * (1.0 / 13 -
            t2 * (1.0 / 15 - t2 * (1.0 / 17))))))));
        return t * series;
    }
    return std::atan2(s, c);
}

Eigen::Matrix3d centreScatter(const Rays& rays, Eigen::Vector3d* mean) {
    const int n = rays.size();
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& c : rays.centers) m += c;
    m /= n;
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& c : rays.centers) S.noalias() += (c - m) * (c - m).transpose();
    if (mean) *mean = m;
    return S;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
