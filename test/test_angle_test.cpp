// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// consensus/angle_test.hpp: the consensus's inlier test decides every case as
// angularError(c, w, x) <= tau does, at the threshold and off it, at every scale, for
// non-unit bearings and for degenerate and non-finite input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "consensus/angle_test.hpp"
#include "rays.hpp"

namespace {

namespace detail = cv::fisheyetri::detail;

// A unit vector at angle a from the unit vector w (about a random axis orthogonal to it).
Eigen::Vector3d atAngle(const Eigen::Vector3d& w, double a, std::mt19937_64& rng) {
    std::normal_distribution<double> N(0.0, 1.0);
    const Eigen::Vector3d axis = w.cross(Eigen::Vector3d(N(rng), N(rng), N(rng))).normalized();
    return Eigen::AngleAxisd(a, axis) * w;
}

}  // namespace

TEST(AngleTest, DecidesEveryCaseAsAngularErrorDoes) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> N(0.0, 1.0);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    long cases = 0, nearInside = 0, nearOutside = 0;
    for (double tau : {1e-6, 0.5 * M_PI / 180.0, 2.0 * M_PI / 180.0, 10.0 * M_PI / 180.0, 1.0, 1.4, 1.5, 2.0}) {
        const detail::AngleTest test(tau);
        for (int k = 0; k < 4000; ++k) {
            const Eigen::Vector3d c(N(rng), N(rng), N(rng));
            const Eigen::Vector3d unit = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized();
            // Half the bearings not unit (angularError is scale invariant in w).
            const Eigen::Vector3d w = k % 2 ? unit : (0.25 + 4.0 * U(rng)) * unit;
            double a;
            switch (k % 8) {
            case 0: a = U(rng) * M_PI; break;                                   // anywhere
            case 1: a = tau; break;                                             // at the threshold
            case 2: a = tau * (1.0 + std::ldexp(U(rng) - 0.5, -30)); break;     // within ~5e-10 of it
            case 3: a = tau * (1.0 + std::ldexp(U(rng) - 0.5, -45)); break;     // within ~1.5e-14
            case 4: a = tau * (1.0 + std::ldexp(U(rng) - 0.5, -52)); break;     // a few ulps
            case 5: a = tau * (1.0 + std::ldexp(U(rng) - 0.5, -20)); break;     // within ~5e-7
            case 6: a = M_PI / 2 + (U(rng) - 0.5) * 1e-6; break;                // at the right angle
            default: a = U(rng) < 0.5 ? 0.0 : M_PI; break;                      // on the ray, behind
            }
            const double r = std::pow(10.0, std::floor(U(rng) * 7.0) * 50.0 - 150.0);  // 1e-150 ... 1e150
            const Eigen::Vector3d x = c + r * atAngle(unit, a, rng);
            const bool exact = detail::angularError(c, w, x) <= tau;
            ASSERT_EQ(test.within(c, w, x), exact) << "tau " << tau << " case " << k << " angle " << a << " r " << r;
            ++cases;
            if (k % 8 >= 2 && k % 8 <= 4) (exact ? nearInside : nearOutside)++;
        }
        // Degenerate and non-finite input.
        const Eigen::Vector3d c(0.3, -0.2, 0.1), w(0.0, 0.0, 1.0);
        const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& x : {c, Eigen::Vector3d(nan, 0.0, 1.0), Eigen::Vector3d(0.0, 0.0, inf),
                                         Eigen::Vector3d(inf, 0.0, 1.0), Eigen::Vector3d(0.0, 0.0, -inf),
                                         Eigen::Vector3d(c + Eigen::Vector3d(0.0, 0.0, 1e-310))}) {
            EXPECT_EQ(test.within(c, w, x), detail::angularError(c, w, x) <= tau) << "tau " << tau << " x " << x.transpose();
            EXPECT_EQ(test.within(c, Eigen::Vector3d(nan, 0.0, 1.0), x), false);
        }
    }
    // The restart screen's tests of a point known within mu: angle + moved <= tau (views of R),
    // angle - moved > tau (the others), at the moved thresholds and off them.
    long movedCases = 0, movedBoth[2][2] = {{0, 0}, {0, 0}};
    for (double tau : {1e-9, 1e-6, 0.5 * M_PI / 180.0, 2.0 * M_PI / 180.0, 10.0 * M_PI / 180.0, 1.0}) {
        const detail::AngleTest test(tau);
        for (int k = 0; k < 4000; ++k) {
            const Eigen::Vector3d c(N(rng), N(rng), N(rng));
            const Eigen::Vector3d unit = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized();
            const Eigen::Vector3d w = k % 2 ? unit : (0.25 + 4.0 * U(rng)) * unit;
            const double moved = k % 5 == 0 ? 0.0 : k % 5 == 1 ? tau * 1e-12 * U(rng) : k % 5 == 2 ? tau * U(rng)
                                                 : k % 5 == 3 ? tau * (1.0 + U(rng)) : 1e-3 * tau * U(rng);
            const bool inside = k % 3 != 0;  // near tau - moved, or near tau + moved
            const double at = inside ? tau - moved : tau + moved;
            const double a = std::max(0.0, at * (1.0 + std::ldexp(U(rng) - 0.5, -20 - static_cast<int>(U(rng) * 33))));
            const double r = std::pow(10.0, std::floor(U(rng) * 7.0) * 50.0 - 150.0);
            const Eigen::Vector3d x = c + r * atAngle(unit, a, rng);
            const double dist = (x - c).norm();
            const bool within = detail::angularError(c, w, x) + moved <= tau;
            const bool beyond = detail::angularError(c, w, x) - moved > tau;
            ASSERT_EQ(test.withinBy(c, w, x, moved), within) << "tau " << tau << " moved " << moved << " angle " << a;
            ASSERT_EQ(test.beyondBy(c, w, x, moved, dist), beyond) << "tau " << tau << " moved " << moved << " angle " << a;
            ++movedBoth[0][within], ++movedBoth[1][beyond], ++movedCases;
        }
    }
    EXPECT_EQ(movedCases, 6 * 4000);
    for (int q = 0; q < 2; ++q) EXPECT_GT(std::min(movedBoth[q][0], movedBoth[q][1]), 1000) << q;
    // The threshold cases reach both sides (the test is not decided one way by construction).
    EXPECT_GT(nearInside, 1000);
    EXPECT_GT(nearOutside, 1000);
    EXPECT_EQ(cases, 8 * 4000);
}
