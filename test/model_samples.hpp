// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Random calibrations of every lens model in the ranges people fit, and rays over the sphere:
// the generators of the LiftDomain and ProjectionJacobian property tests.
#ifndef FISHEYETRI_TEST_MODEL_SAMPLES_HPP
#define FISHEYETRI_TEST_MODEL_SAMPLES_HPP

#include <random>
#include <vector>

#include "opencv2/fisheyetri.hpp"

namespace model_samples {

namespace ft = cv::fisheyetri;

// Parameters drawn from the ranges people calibrate (fx, fy in [250, 900], the principal point
// near the centre of a 1280 x 960 image, distortion of the size cv::omnidir, cv::fisheye,
// COLMAP, Kalibr and basalt report on real lenses, from mild to strong).
inline std::vector<double> drawParams(ft::CameraModel model, std::mt19937& rng) {
    auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    const double fx = U(250, 900), fy = fx * U(0.98, 1.02), cx = U(600, 680), cy = U(440, 520);
    switch (model) {
        case ft::MODEL_UNIFIED:
            return {fx, fy, cx, cy, U(0.0, 2.0), U(-0.45, 0.15), U(-0.1, 0.3), U(-2e-3, 2e-3), U(-2e-3, 2e-3)};
        case ft::MODEL_UCM: return {fx, fy, cx, cy, U(0.0, 1.0)};
        case ft::MODEL_EUCM: return {fx, fy, cx, cy, U(0.3, 0.9), U(0.5, 2.0)};
        case ft::MODEL_DOUBLE_SPHERE: return {fx, fy, cx, cy, U(-0.3, 0.3), U(0.4, 0.75)};
        case ft::MODEL_OPENCV_FISHEYE:
            return {fx, fy, cx, cy, U(-0.1, 0.1), U(-0.05, 0.05), U(-0.02, 0.02), U(-0.01, 0.01)};
        case ft::MODEL_FOV: return {fx, fy, cx, cy, U(0.3, 1.5)};
        case ft::MODEL_PINHOLE: return {fx, fy, cx, cy};
        case ft::MODEL_SIMPLE_PINHOLE: return {fx, cx, cy};
        case ft::MODEL_SIMPLE_RADIAL: return {fx, cx, cy, U(-0.3, 0.3)};
        case ft::MODEL_RADIAL: return {fx, cx, cy, U(-0.3, 0.3), U(-0.1, 0.1)};
        case ft::MODEL_OPENCV:
            return {fx, fy, cx, cy, U(-0.4, 0.2), U(-0.1, 0.2), U(-2e-3, 2e-3), U(-2e-3, 2e-3)};
        case ft::MODEL_FULL_OPENCV:
            return {fx, fy, cx, cy, U(-0.4, 0.4), U(-0.2, 0.2), U(-2e-3, 2e-3), U(-2e-3, 2e-3),
                    U(-0.05, 0.05), U(-0.2, 0.4), U(-0.1, 0.1), U(-0.05, 0.05)};
        case ft::MODEL_EQUIRECTANGULAR: {
            const double w = U(1000, 4000);
            return {w, 0.5 * w};
        }
    }
    return {};
}

inline cv::Vec3d uniformRay(std::mt19937& rng) {
    std::normal_distribution<double> N(0.0, 1.0);
    for (;;) {
        const cv::Vec3d v(N(rng), N(rng), N(rng));
        const double n = cv::norm(v);
        if (n > 1e-6) return v / n;
    }
}

}  // namespace model_samples

#endif
