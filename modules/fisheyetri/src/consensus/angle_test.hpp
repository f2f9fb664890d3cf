// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The inlier test of the consensus, angle(w, x - c) <= tau, decided as angularError() decides it
// but mostly without its square root, division and series.
#ifndef FISHEYETRI_SRC_CONSENSUS_ANGLE_TEST_HPP
#define FISHEYETRI_SRC_CONSENSUS_ANGLE_TEST_HPP

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "../rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** within(c, w, x) == (angularError(c, w, x) <= tau) for every input, bit for bit.
 *
 * With d = x - c, s2 = ||d x w||^2 and k = d.w (the floating-point values angularError() takes
 * its square root and arctangent of), the angle is atan(sqrt(s2) / k) when k > 0 and at least
 * pi/2 > tau when k < 0. For k > 0 the test compares s2 with tan(tau)^2 k^2, which decides it
 * away from the threshold: s2 <= (1 - 1e-9) tan(tau)^2 k^2 puts the angle below tau by a relative
 * ~1e-10, s2 >= (1 + 1e-9) tan(tau)^2 k^2 above it, far beyond angularError()'s rounding (a few
 * ulps). Near the threshold (between the two), at k = 0, where s2 or k^2 could underflow or
 * overflow, or for a NaN, it is angularError() itself. tau in (0, 1.5) (else always the
 * exact path). */
class AngleTest {
public:
    explicit AngleTest(double tau) : tau_(tau), fast_(tau > 0.0 && tau < 1.5) {
        const double t = std::tan(tau);
        inside_ = fast_ ? t * t * (1.0 - 1e-9) : 0.0;
        outside_ = fast_ ? t * t * (1.0 + 1e-9) : 0.0;
    }

    double tau() const { return tau_; }

    bool within(const Eigen::Vector3d& c, const Eigen::Vector3d& w, const Eigen::Vector3d& x) const {
        if (fast_) {
            const Eigen::Vector3d d = x - c;
            const double k = d.dot(w);
            if (k < 0.0) return false;  // beyond pi/2 (angularError's atan2(s, k) >= pi/2 for any s but NaN, also false)
            const double s2 = d.cross(w).squaredNorm(), k2 = k * k;
            if (k2 > 1e-280 && k2 < 1e280 && s2 < 1e280) {
                if (s2 <= inside_ * k2) return true;
                if (s2 >= outside_ * k2) return false;
            }
        }
        return angularError(c, w, x) <= tau_;
    }

    /** (angularError(c, w, x) + moved <= tau), bit for bit, for moved >= 0 (the restart screen's
     * test of a view of R at a point known within mu: moved = mu / (r - mu)). Decided first by
     * theta <= tan(theta) = sqrt(s2) / k (k > 0) against tau (1 - 1e-9) - moved; else exactly. */
    bool withinBy(const Eigen::Vector3d& c, const Eigen::Vector3d& w, const Eigen::Vector3d& x, double moved) const {
        const Eigen::Vector3d d = x - c;
        const double k = d.dot(w), limit = tau_ * (1.0 - 1e-9) - moved;
        if (k > 0.0 && limit > 0.0 && k < 1e140) {
            const double s2 = d.cross(w).squaredNorm();
            if (s2 <= (limit * k) * (limit * k) && std::isfinite(s2)) return true;
        }
        return angularError(c, w, x) + moved <= tau_;
    }

    /** (angularError(c, w, x) - moved > tau), bit for bit, for moved >= 0, dist = (x - c).norm()
     * (the screen's test of a view outside R). Decided first by theta >= sin(theta) =
     * sqrt(s2 / (dist^2 ||w||^2)) (s2 + k^2 = dist^2 ||w||^2 to a few ulps) against
     * (tau + moved)(1 + 1e-9); else exactly. */
    bool beyondBy(const Eigen::Vector3d& c, const Eigen::Vector3d& w, const Eigen::Vector3d& x, double moved,
                  double dist) const {
        if (dist > 1e-100 && dist < 1e100) {
            const Eigen::Vector3d d = x - c;
            const double s2 = d.cross(w).squaredNorm(), scale = (tau_ + moved) * (1.0 + 1e-9) * dist;
            if (s2 >= scale * scale * w.squaredNorm() && std::isfinite(s2)) return true;
        }
        return angularError(c, w, x) - moved > tau_;
    }

private:
    double tau_, inside_ = 0.0, outside_ = 0.0;
    bool fast_;
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
