// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The criterion's building blocks on rays (rays.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "rays.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

// theta in long double from the same vectors: the reference for angularError.
long double referenceAngle(const Eigen::Vector3d& c, const Eigen::Vector3d& w, const Eigen::Vector3d& x) {
    const long double d[3] = {static_cast<long double>(x[0]) - c[0], static_cast<long double>(x[1]) - c[1],
                              static_cast<long double>(x[2]) - c[2]};
    const long double cr[3] = {d[1] * w[2] - d[2] * w[1], d[2] * w[0] - d[0] * w[2], d[0] * w[1] - d[1] * w[0]};
    const long double s = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    return std::atan2(s, d[0] * w[0] + d[1] * w[1] + d[2] * w[2]);
}

}  // namespace

TEST(Rays, AngularErrorMatchesLongDoubleAtan2FromTinyAnglesToBehindTheCamera) {
    std::mt19937 rng(11);
    std::normal_distribution<double> N;
    std::uniform_real_distribution<double> U(-9.0, std::log10(3.14));
    double worst = 0.0;
    for (int k = 0; k < 20000; ++k) {
        const Eigen::Vector3d c(N(rng), N(rng), N(rng));
        const Eigen::Vector3d w = Eigen::Vector3d(N(rng), N(rng), N(rng)).normalized();
        // A point at angle 10^U from w (1e-9 rad to pi, both sides of the series' switch at atan 0.1).
        const double angle = std::pow(10.0, U(rng));
        const Eigen::Vector3d axis = w.cross(Eigen::Vector3d(N(rng), N(rng), N(rng))).normalized();
        const Eigen::Vector3d x = c + (0.1 + 10.0 * std::abs(N(rng))) * (Eigen::AngleAxisd(angle, axis) * w);
        const long double ref = referenceAngle(c, w, x);
        const double got = detail::angularError(c, w, x);
        ASSERT_GE(got, 0.0);
        // The double cross product loses ~eps absolute to cancellation at tiny angles (as atan2 on
        // it would); beyond that, the series and atan2 branches must be accurate to a few ulps.
        // Error in units of (1e-14 relative + 1e-15 rad absolute).
        worst = std::max(worst, static_cast<double>(std::abs(got - ref) / (1e-14L * ref + 1e-15L)));
    }
    EXPECT_LT(worst, 1.0);
}

TEST(Rays, AngularErrorIsZeroOnTheRayAndPiBehindIt) {
    const Eigen::Vector3d c(1.0, 2.0, 3.0), w(0.0, 0.0, 1.0);
    EXPECT_EQ(0.0, detail::angularError(c, w, c + 5.0 * w));
    EXPECT_NEAR(M_PI, detail::angularError(c, w, c - 5.0 * w), 1e-15);
}
