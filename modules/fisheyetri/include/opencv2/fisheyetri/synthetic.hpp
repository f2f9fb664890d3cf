// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_SYNTHETIC_HPP
#define OPENCV_FISHEYETRI_SYNTHETIC_HPP

#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>

#include "opencv2/fisheyetri/camera.hpp"

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief How calibration errors perturb a camera's orientation. */
enum RotationPerturbation {
    /** TAC 2014: every entry of O_i multiplied by a factor in [1 - e, 1 + e], then projected
     * back to the nearest rotation (SVD polar factor), since the camera model needs a rotation. */
    ROTATION_ENTRIES_REORTHONORMALIZED = 0,
    /** MVA 2013: "the angles of the rotation matrices" multiplied: each component of the
     * rotation vector (axis * angle) of O_i multiplied by its own factor in [1 - e, 1 + e]. */
    ROTATION_ANGLES = 1
};

/** @brief The synthetic protocol of @cite Chesi2014 Sec. IV-A (and @cite Chesi2013 Sec. 3.1).
 *
 * A vision system is a scene point and n cameras, point and centres uniform in a ball of
 * radius sceneRadius about the origin, orientations uniformly random under the constraint
 * that the point lies within maxRayAngleDeg of the optical axis (90 = a 180-degree field of
 * view), all cameras sharing xi and K. Corruption: image noise uniform in [-eta, eta] px per
 * coordinate; calibration errors multiply xi, fx, fy, cx, cy, the entries of every centre and
 * the orientation (see RotationPerturbation) by independent factors uniform in
 * [1 - eta_CE/100, 1 + eta_CE/100].
 */
struct CV_EXPORTS SyntheticSettings {
    int numCameras = 4;                   //!< n (>= 2). Default 4.
    double imageNoise = 0.0;              //!< eta_IN, pixels. Default 0.
    double calibrationError = 0.0;        //!< eta_CE, percent. Default 0.
    /** One camera (index 0) gets image noise outlierNoise instead (TAC Tables V-VI). Default false. */
    bool outlier = false;
    double outlierNoise = 100.0;          //!< eta_IN of the outlier camera, pixels. Default 100.
    double sceneRadius = 100.0;           //!< radius of the ball of points and centres. Default 100.
    double xi = 0.5;                      //!< shared xi. Default 0.5.
    Matx33d K = Matx33d(300, 0, 600, 0, 200, 400, 0, 0, 1);  //!< shared K. Default the papers'.
    double maxRayAngleDeg = 90.0;         //!< field of view half-angle. Default 90.
    int rotationPerturbation = ROTATION_ENTRIES_REORTHONORMALIZED;  //!< a RotationPerturbation.
    uint64_t seed = 2014;                 //!< base seed; instance k uses (seed, k). Default 2014.
};

/** @brief One vision system: the truth and what an estimator is given. */
struct CV_EXPORTS SyntheticInstance {
    Vec3d point;                          //!< true scene point (world)
    std::vector<Camera> trueCameras;      //!< true cameras
    std::vector<Camera> cameras;          //!< estimated (calibration-corrupted) cameras
    std::vector<Vec2d> trueImagePoints;   //!< exact projections through the true cameras
    std::vector<Vec2d> imagePoints;       //!< noisy pixels given to the estimator
};

/** @brief The protocol's seeded uniform stream: doubles from raw std::mt19937_64 bits, the same on
 * every platform (the std distributions differ across standard libraries).
 *
 * Stream (seed, index) is the one makeSyntheticInstance(settings, index) draws from when
 * settings.seed = seed; a sample or test that corrupts its own cameras uses its own stream.
 */
class CV_EXPORTS SyntheticRandom {
public:
    SyntheticRandom(uint64_t seed, uint64_t index);
    double uniform();                             //!< uniform in [0, 1), 53 random bits
    double uniform(double lo, double hi);         //!< uniform in [lo, hi)
    /** A calibration-error factor: uniform in [1 - percent/100, 1 + percent/100). */
    double factor(double percent);

private:
    std::mt19937_64 gen_;
};

/** @brief The protocol's calibration error applied to one camera, drawing from `rng`.
 *
 * Multiplies, by independent factors rng.factor(calibrationError) drawn in this order: fx, fy,
 * cx, cy, the skew K(0, 1) when perturbSkew, xi, the entries z, y, x of the centre (world frame),
 * then the orientation O = R_world_from_cam as rotationPerturbation says (9 factors for
 * ROTATION_ENTRIES_REORTHONORMALIZED, 3 for ROTATION_ANGLES). D and imageSize are kept.
 *
 * @param camera the true camera.
 * @param calibrationError eta_CE in percent, in [0, 100).
 * @param rotationPerturbation a RotationPerturbation.
 * @param rng the stream to draw from; it advances by 4 + perturbSkew + 1 + 3 + (9 or 3) draws.
 * @param perturbSkew also multiply the skew (the papers perturb fx, fy, cx, cy only).
 * @return the estimated (calibration-corrupted) camera.
 *
 * Throws cv::Exception when calibrationError is out of range or not finite, when
 * rotationPerturbation is unknown, or when the camera does not validate.
 */
CV_EXPORTS Camera perturbCalibration(const Camera& camera, double calibrationError, int rotationPerturbation,
                                     SyntheticRandom& rng, bool perturbSkew = false);

/** @brief The protocol's calibration error applied to a rig, seeded.
 *
 * @param cameras n >= 1 true cameras.
 * @param calibrationError eta_CE in percent, in [0, 100).
 * @param rotationPerturbation a RotationPerturbation.
 * @param seed, index the stream SyntheticRandom(seed, index); camera i is perturbed after cameras
 *        0..i-1, so the result is deterministic in (cameras, settings, seed, index).
 * @param perturbSkew also multiply each camera's skew K(0, 1).
 * @return n perturbed cameras, in the order of `cameras`.
 *
 * Throws cv::Exception on an empty rig and as the one-camera overload does, naming the camera.
 */
CV_EXPORTS std::vector<Camera> perturbCalibration(const std::vector<Camera>& cameras, double calibrationError,
                                                  int rotationPerturbation = ROTATION_ENTRIES_REORTHONORMALIZED,
                                                  uint64_t seed = 2014, uint64_t index = 0, bool perturbSkew = false);

/** @brief Instance number `index` of the protocol: deterministic in (settings, index), the same
 * on every platform (drawn from SyntheticRandom(settings.seed, index)). Throws on bad settings. */
CV_EXPORTS SyntheticInstance makeSyntheticInstance(const SyntheticSettings& settings, uint64_t index);

/** @brief Instances 0..count-1 (the papers use count = 500). */
CV_EXPORTS std::vector<SyntheticInstance> makeSyntheticProtocol(const SyntheticSettings& settings,
                                                                int count = 500);

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
