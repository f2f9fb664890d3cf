// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The synthetic protocol of Chesi (TAC 2014 Sec. IV-A; MVA 2013 Sec. 3.1), seeded and portable.
#include "opencv2/fisheyetri/synthetic.hpp"

#include <cmath>
#include <random>
#include <string>

#include "rotation.hpp"

namespace cv {
namespace fisheyetri {

SyntheticRandom::SyntheticRandom(uint64_t seed, uint64_t index) {
    std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                      static_cast<uint32_t>(index), static_cast<uint32_t>(index >> 32), 0x5eedu};
    gen_.seed(seq);
}

double SyntheticRandom::uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }

double SyntheticRandom::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

double SyntheticRandom::factor(double percent) { return 1.0 + percent / 100.0 * (2.0 * uniform() - 1.0); }

namespace {

Vec3d uniformInBall(SyntheticRandom& u, double radius) {
    for (;;) {
        // Each vector below is drawn last entry first: one fixed order on every compiler.
        const double z = u.uniform(-1, 1), y = u.uniform(-1, 1), x = u.uniform(-1, 1);
        const Vec3d p(x, y, z);
        if (p.dot(p) <= 1.0) return radius * p;
    }
}

// Uniform random rotation (Shoemake 1992, from a uniform unit quaternion).
Matx33d uniformRotation(SyntheticRandom& u) {
    const double u1 = u.uniform(), u2 = 2.0 * CV_PI * u.uniform(), u3 = 2.0 * CV_PI * u.uniform();
    const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
    const double x = a * std::sin(u2), y = a * std::cos(u2), z = b * std::sin(u3), w = b * std::cos(u3);
    return Matx33d(1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
                   2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
                   2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y));
}

// Nearest rotation in the Frobenius norm (polar factor by SVD).
Matx33d nearestRotation(const Matx33d& M) {
    SVD svd(Mat(M), SVD::FULL_UV);
    Mat R = svd.u * svd.vt;
    if (determinant(R) < 0) {
        Mat D = Mat::eye(3, 3, CV_64F);
        D.at<double>(2, 2) = -1;
        R = svd.u * D * svd.vt;
    }
    return Matx33d(reinterpret_cast<const double*>(R.data));
}

Camera makeCamera(const Matx33d& K, const Vec4d& D, double xi, const Matx33d& O_world_from_cam, const Vec3d& center,
                  Size imageSize) {
    const Matx33d R = O_world_from_cam.t();
    return Camera(K, D, xi, R, -(R * center), imageSize);
}

void checkPerturbation(const char* where, double calibrationError, int rotationPerturbation) {
    if (!(calibrationError >= 0) || !(calibrationError < 100))
        CV_Error(Error::StsBadArg, format("%s: calibrationError = %g; it must be in [0, 100) (percent)", where,
                                          calibrationError));
    if (rotationPerturbation != ROTATION_ENTRIES_REORTHONORMALIZED && rotationPerturbation != ROTATION_ANGLES)
        CV_Error(Error::StsBadArg, format("%s: rotationPerturbation = %d; it must be ROTATION_ENTRIES_REORTHONORMALIZED "
                                          "or ROTATION_ANGLES", where, rotationPerturbation));
}

// The calibration error of the protocol (TAC 2014 Sec. IV-A; MVA 2013 Sec. 3.1) on one camera given
// by its parts; the draw order is the one documented at perturbCalibration.
Camera perturbParts(Matx33d K, const Vec4d& D, double xi, const Matx33d& O_world_from_cam, const Vec3d& center,
                    Size imageSize, double e, int rotationPerturbation, bool perturbSkew, SyntheticRandom& u) {
    K(0, 0) *= u.factor(e);
    K(1, 1) *= u.factor(e);
    K(0, 2) *= u.factor(e);
    K(1, 2) *= u.factor(e);
    if (perturbSkew) K(0, 1) *= u.factor(e);
    const double xiHat = xi * u.factor(e);
    const double fz = u.factor(e), fy = u.factor(e), fx = u.factor(e);
    const Vec3d cHat(center[0] * fx, center[1] * fy, center[2] * fz);
    Matx33d OHat;
    if (rotationPerturbation == ROTATION_ENTRIES_REORTHONORMALIZED) {
        for (int k = 0; k < 9; ++k) OHat.val[k] = O_world_from_cam.val[k] * u.factor(e);
        OHat = nearestRotation(OHat);
    } else {
        Vec3d r = detail::vectorFromRotation(O_world_from_cam);
        for (int k = 0; k < 3; ++k) r[k] *= u.factor(e);
        OHat = detail::rotationFromVector(r);
    }
    return makeCamera(K, D, xiHat, OHat, cHat, imageSize);
}

}  // namespace

SyntheticInstance makeSyntheticInstance(const SyntheticSettings& s, uint64_t index) {
    if (s.numCameras < 2) CV_Error(Error::StsBadArg, "makeSyntheticInstance: numCameras must be >= 2");
    if (!(s.imageNoise >= 0) || !(s.calibrationError >= 0) || !(s.calibrationError < 100) || !(s.outlierNoise >= 0))
        CV_Error(Error::StsBadArg, "makeSyntheticInstance: need imageNoise >= 0, outlierNoise >= 0, 0 <= calibrationError < 100");
    if (!(s.sceneRadius > 0) || !(s.maxRayAngleDeg > 0) || !(s.maxRayAngleDeg <= 180) || !(s.xi >= 0))
        CV_Error(Error::StsBadArg, "makeSyntheticInstance: need sceneRadius > 0, 0 < maxRayAngleDeg <= 180, xi >= 0");
    const double limitDeg = (s.xi <= 1.0 ? std::acos(-s.xi) : std::acos(-1.0 / s.xi)) * 180.0 / CV_PI;
    if (!(s.maxRayAngleDeg <= limitDeg))  // orientations are drawn with the ray strictly inside
        CV_Error(Error::StsBadArg, format("makeSyntheticInstance: maxRayAngleDeg = %g is beyond what a camera with xi = %g "
                                          "images (%g degrees)", s.maxRayAngleDeg, s.xi, limitDeg));
    if (!(s.maxRayAngleDeg >= 5.0))
        CV_Error(Error::StsBadArg, "makeSyntheticInstance: maxRayAngleDeg must be >= 5 (orientations are drawn by rejection)");
    checkPerturbation("makeSyntheticInstance", s.calibrationError, s.rotationPerturbation);

    SyntheticRandom u(s.seed, index);
    SyntheticInstance inst;
    inst.point = uniformInBall(u, s.sceneRadius);
    const double cosMax = std::cos(s.maxRayAngleDeg * CV_PI / 180.0);
    const double e = s.calibrationError;
    for (int i = 0; i < s.numCameras; ++i) {
        const Vec3d c = uniformInBall(u, s.sceneRadius);
        const Vec3d ray = normalize(inst.point - c);
        Matx33d O;
        do {
            O = uniformRotation(u);
        } while (!(Vec3d(O(0, 2), O(1, 2), O(2, 2)).dot(ray) > cosMax));
        const Camera truth = makeCamera(s.K, Vec4d(), s.xi, O, c, Size());
        Vec2d pixel;
        if (truth.projectCam(truth.R_cam_from_world * inst.point + truth.t_cam_from_world, pixel) != LIFT_OK)
            CV_Error(Error::StsInternal, "makeSyntheticInstance: a true point could not be projected");
        inst.trueCameras.push_back(truth);
        inst.trueImagePoints.push_back(pixel);

        const double eta = (s.outlier && i == 0) ? s.outlierNoise : s.imageNoise;
        const double dv = u.uniform(-eta, eta), du = u.uniform(-eta, eta);
        inst.imagePoints.push_back(pixel + Vec2d(du, dv));

        inst.cameras.push_back(perturbParts(s.K, Vec4d(), s.xi, O, c, Size(), e, s.rotationPerturbation, false, u));
    }
    return inst;
}

Camera perturbCalibration(const Camera& camera, double calibrationError, int rotationPerturbation, SyntheticRandom& rng,
                          bool perturbSkew) {
    checkPerturbation("perturbCalibration", calibrationError, rotationPerturbation);
    camera.validate("perturbCalibration");
    return perturbParts(camera.K(), camera.D(), camera.xi(), camera.R_world_from_cam(), camera.center(), camera.imageSize,
                        calibrationError, rotationPerturbation, perturbSkew, rng);
}

std::vector<Camera> perturbCalibration(const std::vector<Camera>& cameras, double calibrationError,
                                       int rotationPerturbation, uint64_t seed, uint64_t index, bool perturbSkew) {
    if (cameras.empty()) CV_Error(Error::StsBadArg, "perturbCalibration: cameras is empty; pass at least one camera");
    checkPerturbation("perturbCalibration", calibrationError, rotationPerturbation);
    for (size_t i = 0; i < cameras.size(); ++i)
        cameras[i].validate(format("perturbCalibration: camera %d", static_cast<int>(i)).c_str());
    SyntheticRandom rng(seed, index);
    std::vector<Camera> out;
    out.reserve(cameras.size());
    for (const Camera& c : cameras) out.push_back(perturbCalibration(c, calibrationError, rotationPerturbation, rng, perturbSkew));
    return out;
}

std::vector<SyntheticInstance> makeSyntheticProtocol(const SyntheticSettings& settings, int count) {
    if (count < 0) CV_Error(Error::StsBadArg, "makeSyntheticProtocol: count must be >= 0");
    std::vector<SyntheticInstance> out;
    out.reserve(static_cast<size_t>(count));
    for (int k = 0; k < count; ++k) out.push_back(makeSyntheticInstance(settings, static_cast<uint64_t>(k)));
    return out;
}

}  // namespace fisheyetri
}  // namespace cv
