// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Synthetic forward-motion tracks (a video's regime: a camera moving forward along about one
// baseline, far points, little parallax), shared by bench_forward and the tests of the hard tail.
#ifndef FISHEYETRI_BENCH_FORWARD_TRACKS_HPP
#define FISHEYETRI_BENCH_FORWARD_TRACKS_HPP

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "rays.hpp"

namespace forward_tracks {

enum Lens { WIDE_ANGLE = 0, FISHEYE = 1 };

/** One track: world-frame centres and unit bearings (noisy), the true point and its figures. */
struct Track {
    std::vector<Eigen::Vector3d> centers, bearings;
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    int lens = WIDE_ANGLE;
    double parallaxDeg = 0.0;  //!< largest angle between two true bearings
    double noisePx = 0.0;      //!< the track's pixel noise (one observation in ten has three times it)
    double depth = 0.0;        //!< distance of the point from the first centre, in baselines
};

/** The track's centres and bearings as the per-point core's rays. */
inline cv::fisheyetri::detail::Rays raysOf(const Track& t) {
    cv::fisheyetri::detail::Rays rays;
    rays.centers = t.centers;
    rays.bearings = t.bearings;
    return rays;
}

struct Settings {
    int minViews = 10, maxViews = 40;
    double minParallaxDeg = 1.0, maxParallaxDeg = 6.0;
    double minNoisePx = 0.5, maxNoisePx = 2.0;
    double focal = 161.0;        //!< px
    double width = 802.0, height = 658.0;
    double outlierShare = 0.1;   //!< share of observations with three times the noise
    double outlierFactor = 3.0;
    double baseline = 1.0;       //!< path length of the camera
    double jitter = 0.002;       //!< lateral wobble of the path, in baselines (0.002: the hard tail; 0.02: certificate 1 proves all)
    double rotationJitterDeg = 2.0;
    double fisheyeMaxDeg = 95.0; //!< the fisheye images up to this angle from its axis
};

/** Pixel of a camera-frame direction d (z forward), false when outside the image. */
inline bool project(int lens, const Settings& s, const Eigen::Vector3d& d, Eigen::Vector2d* px) {
    const double rxy = std::hypot(d.x(), d.y());
    Eigen::Vector2d m;
    if (lens == WIDE_ANGLE) {
        if (!(d.z() > 1e-6)) return false;
        m = s.focal * Eigen::Vector2d(d.x() / d.z(), d.y() / d.z());
    } else {
        const double theta = std::atan2(rxy, d.z());
        if (theta > s.fisheyeMaxDeg * M_PI / 180.0) return false;
        m = rxy > 0 ? Eigen::Vector2d(s.focal * theta * d.x() / rxy, s.focal * theta * d.y() / rxy) : Eigen::Vector2d(0, 0);
    }
    if (std::abs(m.x()) > 0.5 * s.width || std::abs(m.y()) > 0.5 * s.height) return false;
    *px = m;
    return true;
}

/** Unit camera-frame direction of a pixel (inverse of project). */
inline Eigen::Vector3d lift(int lens, const Settings& s, const Eigen::Vector2d& m) {
    if (lens == WIDE_ANGLE) return Eigen::Vector3d(m.x() / s.focal, m.y() / s.focal, 1.0).normalized();
    const double r = m.norm(), theta = r / s.focal;
    if (!(r > 0)) return Eigen::Vector3d(0, 0, 1);
    return Eigen::Vector3d(std::sin(theta) * m.x() / r, std::sin(theta) * m.y() / r, std::cos(theta));
}

inline Eigen::Matrix3d smallRotation(std::mt19937_64& rng, double sigmaRad) {
    std::normal_distribution<double> g(0.0, sigmaRad);
    const Eigen::Vector3d a(g(rng), g(rng), g(rng));
    const double t = a.norm();
    if (!(t > 0)) return Eigen::Matrix3d::Identity();
    return Eigen::AngleAxisd(t, a / t).toRotationMatrix();
}

/** Track `index` of a seed: deterministic. Every view images the point. */
inline Track makeTrack(const Settings& s, int lens, uint64_t seed, uint64_t index) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + index * 0xBF58476D1CE4E5B9ull + static_cast<uint64_t>(lens));
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::normal_distribution<double> G(0.0, 1.0);
    const double maxAxisDeg = lens == WIDE_ANGLE ? 60.0 : 85.0;
    for (;;) {
        const int n = s.minViews + static_cast<int>(U(rng) * (s.maxViews - s.minViews + 1));
        const double parallax = (s.minParallaxDeg + U(rng) * (s.maxParallaxDeg - s.minParallaxDeg)) * M_PI / 180.0;
        const double phi = (8.0 + U(rng) * (maxAxisDeg - 8.0)) * M_PI / 180.0, az = 2.0 * M_PI * U(rng);
        const Eigen::Vector3d dir(std::sin(phi) * std::cos(az), std::sin(phi) * std::sin(az), std::cos(phi));
        // Parallax ~ baseline sin(phi) / depth over a path along z.
        const double depth = s.baseline * std::sin(phi) / parallax;
        Track t;
        t.lens = lens;
        t.noisePx = s.minNoisePx + U(rng) * (s.maxNoisePx - s.minNoisePx);
        t.point = Eigen::Vector3d(0, 0, 0.5 * s.baseline) + depth * dir;
        std::vector<Eigen::Vector3d> truth;
        bool ok = true;
        for (int k = 0; k < n && ok; ++k) {
            const Eigen::Vector3d c(s.jitter * G(rng), s.jitter * G(rng), s.baseline * k / (n - 1));
            const Eigen::Matrix3d R = smallRotation(rng, s.rotationJitterDeg * M_PI / 180.0);  // world from camera
            const Eigen::Vector3d dc = R.transpose() * (t.point - c);
            Eigen::Vector2d px;
            if (!project(lens, s, dc, &px)) {
                ok = false;
                break;
            }
            const double sigma = t.noisePx * (U(rng) < s.outlierShare ? s.outlierFactor : 1.0);
            px += sigma * Eigen::Vector2d(G(rng), G(rng));
            t.centers.push_back(c);
            t.bearings.push_back(R * lift(lens, s, px));
            truth.push_back((t.point - c).normalized());
        }
        if (!ok) continue;
        double pmax = 0.0;
        for (size_t i = 0; i < truth.size(); ++i)
            for (size_t j = i + 1; j < truth.size(); ++j)
                pmax = std::max(pmax, std::atan2(truth[i].cross(truth[j]).norm(), truth[i].dot(truth[j])));
        t.parallaxDeg = pmax * 180.0 / M_PI;
        t.depth = (t.point - t.centers[0]).norm() / s.baseline;
        return t;
    }
}

/** The tracks of a rays file (one line per track: n, then n times a world centre and bearing, 6
 * numbers; e.g. a real COLMAP model's tracks as lifted by fisheyetri) appended to *tracks; a
 * track cut short by the end of the file is left out. False when the file cannot be opened. */
inline bool readRaysFile(const std::string& path, std::vector<Track>* tracks) {
    FILE* f = std::fopen(path.c_str(), "r");
    if (!f) return false;
    int n = 0;
    while (std::fscanf(f, "%d", &n) == 1 && n > 0) {
        Track t;
        for (int i = 0; i < n; ++i) {
            Eigen::Vector3d c, w;
            if (std::fscanf(f, "%lf %lf %lf %lf %lf %lf", &c.x(), &c.y(), &c.z(), &w.x(), &w.y(), &w.z()) != 6) break;
            t.centers.push_back(c), t.bearings.push_back(w);
        }
        if (static_cast<int>(t.centers.size()) == n) tracks->push_back(t);
    }
    std::fclose(f);
    return true;
}

}  // namespace forward_tracks

#endif
