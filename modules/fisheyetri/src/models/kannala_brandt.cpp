// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Kannala-Brandt (KB4) model: see kannala_brandt.hpp.
#include "kannala_brandt.hpp"

#include <algorithm>
#include <cmath>

#include "opencv2/fisheyetri/types.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace kannala_brandt {

namespace {

double distortedAngle(const double* k, double theta) {
    const double t2 = theta * theta;
    return theta * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

double slope(const double* k, double theta) {
    const double t2 = theta * theta;
    return 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
}

}  // namespace

double thetaMaxOf(const double* k) {
    // d'(0) = 1: scan for the first sign change of d' (a grid fine enough for any root of a degree-4
    // polynomial in theta^2 that is not a double root), then bisect it to machine precision.
    const int steps = 4096;
    double prev = 0.0;
    for (int i = 1; i <= steps; ++i) {
        const double theta = CV_PI * i / steps;
        if (!(slope(k, theta) > 0.0)) {
            double lo = prev, hi = theta;
            for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
                const double mid = 0.5 * (lo + hi);
                (slope(k, mid) > 0.0 ? lo : hi) = mid;
            }
            return lo;
        }
        prev = theta;
    }
    return CV_PI;
}

bool inValidRegion(const Params& p, const Eigen::Vector3d& X_cam) {
    const double r = std::sqrt(X_cam.x() * X_cam.x() + X_cam.y() * X_cam.y());
    if (!std::isfinite(r) || !std::isfinite(X_cam.z()) || (r == 0.0 && !(X_cam.z() > 0.0))) return false;
    return std::atan2(r, X_cam.z()) < p.thetaMax;
}

int project(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel) {
    // inValidRegion's test, keeping its theta for the projection: one atan2 per point, not two
    // (the atan2 is most of a projection's time; METHOD_AUTO projects every view once).
    const double r = std::sqrt(X_cam.x() * X_cam.x() + X_cam.y() * X_cam.y());
    if (!std::isfinite(r) || !std::isfinite(X_cam.z()) || (r == 0.0 && !(X_cam.z() > 0.0))) return LIFT_OUTSIDE_MODEL;
    const double theta = std::atan2(r, X_cam.z());
    if (!(theta < p.thetaMax)) return LIFT_OUTSIDE_MODEL;
    if (r == 0.0) {
        *pixel = p.f.toPixel(0.0, 0.0);
        return LIFT_OK;
    }
    const double k[4] = {p.k1, p.k2, p.k3, p.k4};
    const double scale = distortedAngle(k, theta) / r;
    *pixel = p.f.toPixel(scale * X_cam.x(), scale * X_cam.y());
    return LIFT_OK;
}

ProjectionJacobian projectionJacobian(const Params& p, const Eigen::Vector3d& X_cam) {
    // scale(r, z) = d(theta) / r, theta = atan2(r, z).
    const double z = X_cam.z();
    const double r = std::sqrt(X_cam.x() * X_cam.x() + X_cam.y() * X_cam.y());
    ProjectionJacobian Jm;
    if (r == 0.0) {
        // On the axis (z > 0): d(theta) ~ theta ~ r / z, so scale = 1 / z and ds/dz (x, y) = 0.
        Jm << 1.0 / z, 0.0, 0.0, 0.0, 1.0 / z, 0.0;
    } else {
        const double k[4] = {p.k1, p.k2, p.k3, p.k4};
        // Two divisions: 1 / r and 1 / q (d theta / dr = z / q, d theta / dz = -r / q).
        const double theta = std::atan2(r, z), invQ = 1.0 / (r * r + z * z), invR = 1.0 / r;
        const double dist = distortedAngle(k, theta), dd = slope(k, theta);
        const double scale = dist * invR;
        const double dsdr = invR * (dd * z * invQ - scale);  // (d'(theta) z r / q - d(theta)) / r^2
        const double dsdz = -dd * invQ;
        Jm = radialScaleJacobian(X_cam, invR, scale, dsdr, dsdz);
    }
    return toPixelJacobian(p.f, Jm);
}

int projectJacobian(const Params& p, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel, ProjectionJacobian* J) {
    const int status = project(p, X_cam, pixel);
    if (status == LIFT_OK) *J = projectionJacobian(p, X_cam);
    return status;
}

int lift(const Params& p, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing) {
    const Eigen::Vector2d m = p.f.toNormalized(pixel);
    const double rho = m.norm();
    if (rho == 0.0) {
        *bearing = Eigen::Vector3d(0.0, 0.0, 1.0);
        return LIFT_OK;
    }
    const double k[4] = {p.k1, p.k2, p.k3, p.k4};
    if (!(rho < distortedAngle(k, p.thetaMax))) return LIFT_OUTSIDE_MODEL;
    // d(theta) - rho is increasing on [lo, hi] = [0, theta_max], negative at lo, positive at hi.
    double lo = 0.0, hi = p.thetaMax, theta = rho < p.thetaMax ? rho : 0.5 * p.thetaMax;
    const double tol = 1e-14 * (1.0 + rho);
    bool converged = false;
    for (int it = 0; it < 100; ++it) {
        const double residual = distortedAngle(k, theta) - rho;
        if (std::abs(residual) <= tol) {
            converged = true;
            break;
        }
        (residual < 0.0 ? lo : hi) = theta;
        double next = theta - residual / slope(k, theta);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
        if (next == theta) {
            converged = true;
            break;
        }
        theta = next;
    }
    if (!converged) return LIFT_NOT_CONVERGED;
    const double s = std::sin(theta) / rho;
    *bearing = Eigen::Vector3d(s * m.x(), s * m.y(), std::cos(theta));
    return LIFT_OK;
}

double maxRayAngle(const Params& p) { return p.thetaMax; }

}  // namespace kannala_brandt
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
