// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The soundness scenes: seeded random wide-lens rigs drawn from a distribution with strata (far
// and low-parallax points, outlier views, many views), shared by the soundness suites.
#ifndef FISHEYETRI_TEST_SOUNDNESS_SCENES_HPP
#define FISHEYETRI_TEST_SOUNDNESS_SCENES_HPP

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "opencv2/fisheyetri.hpp"

namespace fisheyetri_test {

/** The draws of a soundness scene. The defaults are the soundness distribution of
 * Properties.NoCertifiedPointIsBeatenByALocalMultiStart (its scenes, e.g. 8352 and 11669 of the
 * long run, are drawn bit for bit): wide lenses (xi in [0, 2.5], rays up to 0.95 of the model's
 * limit), centres in a ball of radius 10^U(logRadiusLo, logRadiusHi) about the origin, the point at
 * distance U(distanceLo, distanceHi) (low parallax for small balls), angular noise up to
 * 10^U(-4, -1) rad, with probability outlierProbability `outliers` views whose ray is off by up to
 * 60 degrees, n in [nLo, nHi]. */
struct SceneDistribution {
    const char* name = "base";
    int nLo = 2, nHi = 16;
    double logRadiusLo = 0.0, logRadiusHi = -3.0;
    double distanceLo = 1.0, distanceHi = 50.0;
    double outlierProbability = 0.25;
    int outliers = 1;  //!< views made outliers when the scene has outliers (> 1: drawn after the rest)
};

/** The strata of the soundness reference: the base distribution and the three where false
 * certificates were found or are most likely (the long run's two were n = 3, the point about 2.5e4
 * rig radii away, i.e. far and low parallax). */
inline std::vector<SceneDistribution> soundnessStrata() {
    SceneDistribution base;
    SceneDistribution far;
    far.name = "far, low parallax";
    far.nLo = 2, far.nHi = 5;
    far.logRadiusLo = -2.3, far.logRadiusHi = -3.0;
    far.distanceLo = 20.0, far.distanceHi = 50.0;
    SceneDistribution outliers;
    outliers.name = "outlier views";
    outliers.nLo = 3, outliers.nHi = 8;
    outliers.logRadiusLo = 0.0, outliers.logRadiusHi = -2.0;
    outliers.outlierProbability = 1.0;
    outliers.outliers = 2;
    SceneDistribution many;
    many.name = "many views";
    many.nLo = 12, many.nHi = 32;
    return {base, far, outliers, many};
}

/** A scene: the cameras and pixels a user would pass, and the generator's world centres and unit
 * world bearings (before projection: what the pixels encode, to the lens model's round-off). */
struct SoundnessScene {
    std::vector<cv::fisheyetri::Camera> cameras;
    std::vector<cv::Vec2d> pixels;
    std::vector<Eigen::Vector3d> centers, bearings;
};

inline Eigen::Vector3d sceneRandomUnit(std::mt19937_64& rng) {
    std::normal_distribution<double> N(0.0, 1.0);
    for (;;) {
        const Eigen::Vector3d v(N(rng), N(rng), N(rng));
        if (v.norm() > 1e-6) return v.normalized();
    }
}

inline Eigen::Vector3d sceneTilt(const Eigen::Vector3d& v, double angle, std::mt19937_64& rng) {
    const Eigen::Vector3d axis = v.cross(sceneRandomUnit(rng)).normalized();
    return (std::cos(angle) * v + std::sin(angle) * axis.cross(v)).normalized();
}

/** Scene `seed` of distribution d; false when a ray falls outside its lens (the caller skips it). */
inline bool makeSoundnessScene(uint64_t seed, const SceneDistribution& d, SoundnessScene* s) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 15);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const int n = d.nLo + static_cast<int>(U(rng) * (d.nHi - d.nLo + 1));
    const double xi = 2.5 * U(rng);
    const double radius = std::pow(10.0, d.logRadiusLo + (d.logRadiusHi - d.logRadiusLo) * U(rng));
    const double noise = std::pow(10.0, -4.0 + 3.0 * U(rng));
    std::vector<bool> outlier(n, false);
    if (U(rng) < d.outlierProbability) outlier[static_cast<int>(U(rng) * n)] = true;
    const Eigen::Vector3d X = sceneRandomUnit(rng) * (d.distanceLo + (d.distanceHi - d.distanceLo) * U(rng));
    for (int extra = 1; extra < d.outliers && extra < n; ++extra) outlier[static_cast<int>(U(rng) * n)] = true;
    const cv::Matx33d K(400, 0, 640, 0, 400, 480, 0, 0, 1);
    s->cameras.clear();
    s->pixels.clear();
    s->centers.clear();
    s->bearings.clear();
    for (int i = 0; i < n; ++i) {
        Eigen::Vector3d c = sceneRandomUnit(rng) * radius * std::cbrt(U(rng));
        Eigen::Vector3d w = sceneTilt((X - c).normalized(), noise * U(rng), rng);
        if (outlier[i]) w = sceneTilt(w, U(rng) * CV_PI / 3, rng);
        // The optical axis within 0.95 of the lens' limit of the ray (wide lenses see it far off
        // axis), a random roll about it; R maps the axis to e3 (world -> camera).
        const double limit = xi <= 1.0 ? std::acos(-xi) : std::acos(-1.0 / xi);
        const Eigen::Vector3d axis = sceneTilt(w, 0.95 * limit * U(rng), rng);
        const Eigen::Vector3d ex = axis.cross(sceneRandomUnit(rng)).normalized(), ey = axis.cross(ex);
        cv::Matx33d R;
        for (int j = 0; j < 3; ++j) R(0, j) = ex[j], R(1, j) = ey[j], R(2, j) = axis[j];
        const cv::fisheyetri::Camera cam(K, cv::noArray(), xi, R, -(R * cv::Vec3d(c.x(), c.y(), c.z())));
        const cv::Vec3d wc = R * cv::Vec3d(w.x(), w.y(), w.z());
        cv::Vec2d px;
        if (cam.projectCam(wc, px) != cv::fisheyetri::LIFT_OK) return false;
        s->cameras.push_back(cam);
        s->pixels.push_back(px);
        s->centers.push_back(c);
        s->bearings.push_back(w);
    }
    return true;
}

/** A forward-motion scene (issue 28's regime, for the inverse-depth certificate): n in [10, 40]
 * centres along one baseline on the z axis, off that line by 10^U(-4, -2) baselines (exactly on it
 * in one scene of four), the point at 8 to 60 degrees off the axis with 1 to 6 degrees of parallax,
 * angular noise 10^U(-3.7, -2) rad (0.04 to 0.6 degrees) and three times that on one view in ten;
 * the same wide lenses and camera orientations as makeSoundnessScene(). False when a ray falls
 * outside its lens (the caller skips it). */
inline bool makeForwardSoundnessScene(uint64_t seed, SoundnessScene* s) {
    std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ull + 28);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::normal_distribution<double> N(0.0, 1.0);
    const int n = 10 + static_cast<int>(U(rng) * 31);
    const double xi = 2.5 * U(rng);
    const double wobble = U(rng) < 0.25 ? 0.0 : std::pow(10.0, -4.0 + 2.0 * U(rng));
    const double noise = std::pow(10.0, -3.7 + 1.7 * U(rng));
    const double parallax = (1.0 + 5.0 * U(rng)) * CV_PI / 180.0;
    const double phi = (8.0 + 52.0 * U(rng)) * CV_PI / 180.0, az = 2.0 * CV_PI * U(rng);
    const Eigen::Vector3d dir(std::sin(phi) * std::cos(az), std::sin(phi) * std::sin(az), std::cos(phi));
    const Eigen::Vector3d X = Eigen::Vector3d(0.0, 0.0, 0.5) + dir * (std::sin(phi) / parallax);
    const cv::Matx33d K(400, 0, 640, 0, 400, 480, 0, 0, 1);
    s->cameras.clear();
    s->pixels.clear();
    s->centers.clear();
    s->bearings.clear();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d c(wobble * N(rng), wobble * N(rng), static_cast<double>(i) / (n - 1));
        const double sigma = noise * (U(rng) < 0.1 ? 3.0 : 1.0);
        const Eigen::Vector3d w = sceneTilt((X - c).normalized(), sigma * std::abs(N(rng)), rng);
        const double limit = xi <= 1.0 ? std::acos(-xi) : std::acos(-1.0 / xi);
        const Eigen::Vector3d axis = sceneTilt(w, 0.95 * limit * U(rng), rng);
        const Eigen::Vector3d ex = axis.cross(sceneRandomUnit(rng)).normalized(), ey = axis.cross(ex);
        cv::Matx33d R;
        for (int j = 0; j < 3; ++j) R(0, j) = ex[j], R(1, j) = ey[j], R(2, j) = axis[j];
        const cv::fisheyetri::Camera cam(K, cv::noArray(), xi, R, -(R * cv::Vec3d(c.x(), c.y(), c.z())));
        const cv::Vec3d wc = R * cv::Vec3d(w.x(), w.y(), w.z());
        cv::Vec2d px;
        if (cam.projectCam(wc, px) != cv::fisheyetri::LIFT_OK) return false;
        s->cameras.push_back(cam);
        s->pixels.push_back(px);
        s->centers.push_back(c);
        s->bearings.push_back(w);
    }
    return true;
}

}  // namespace fisheyetri_test

#endif
