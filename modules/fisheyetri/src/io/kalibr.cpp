// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Kalibr camchain YAML (yaml-cpp): camera_model x distortion_model -> CameraModel, and the rig from
// T_cn_cnm1 (Kalibr's chain) or the per-camera IMU transforms T_cam_imu / T_imu_cam (OpenVINS),
// in camera 0's frame or the IMU's.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "file_checks.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"
#include "yaml_util.hpp"

namespace cv {
namespace fisheyetri {

namespace {

using io::fail;

// One Kalibr camera entry as written: its key, camera_model, intrinsics, distortion_model and
// distortion_coeffs (empty for 'none').
struct KalibrEntry {
    std::string key, model, dist;
    std::vector<double> in, d;
};

// The entry's keys, read and checked in the file's terms (a map without repeated keys, the required
// keys, a distortion model Kalibr has).
KalibrEntry readKalibrEntry(const YAML::Node& cam, const char* where, const std::string& path, const std::string& key) {
    if (!cam || !cam.IsMap()) fail(where, path, format("missing key '%s' (or it is not a map)", key.c_str()));
    io::yamlRequireUniqueKeys(cam, where, path, key);
    KalibrEntry e;
    e.key = key;
    e.model = io::yamlRequire(cam, where, path, key, "camera_model").as<std::string>();
    e.in = io::yamlNumbers(io::yamlRequire(cam, where, path, key, "intrinsics"), where, path, key + ".intrinsics");
    e.dist = io::yamlRequire(cam, where, path, key, "distortion_model").as<std::string>();
    if (e.dist != "none")
        e.d = io::yamlNumbers(io::yamlRequire(cam, where, path, key, "distortion_coeffs"), where, path,
                              key + ".distortion_coeffs");
    if (e.dist != "none" && e.dist != "radtan" && e.dist != "equidistant" && e.dist != "fov")
        fail(where, path,
             format("%s: distortion_model '%s' is not supported; Kalibr's are 'radtan', 'equidistant', 'fov' and 'none'",
                    key.c_str(), e.dist.c_str()),
             Error::StsNotImplemented);
    return e;
}

// Kalibr's intrinsics orders: pinhole [fu fv pu pv], omni [xi fu fv pu pv], ds [xi alpha fu fv pu pv],
// eucm [alpha beta fu fv pu pv]; distortion radtan [k1 k2 r1 r2], equidistant [k1 k2 k3 k4], fov [w].
// The valid pairs are Kalibr's own: pinhole-radtan/-equidistant/-fov/-none, omni-radtan/-none,
// ds-none, eucm-none. Sets the model and its parameter vector in our order.
void kalibrModel(const KalibrEntry& e, const char* where, const std::string& path, CameraModel* cm,
                 std::vector<double>* params) {
    const std::string& key = e.key;
    const std::string& model = e.model;
    const std::string& dist = e.dist;
    const std::vector<double>& in = e.in;
    const std::vector<double>& d = e.d;
    std::vector<double>& p = *params;
    const auto needIntrinsics = [&](size_t n, const char* layout) {
        if (in.size() != n)
            fail(where, path, format("%s.intrinsics: the '%s' model needs %s", key.c_str(), model.c_str(), layout));
    };
    const auto needCoeffs = [&](size_t n, const char* layout) {
        if (d.size() != n) fail(where, path, format("%s.distortion_coeffs: %s needs %s", key.c_str(), dist.c_str(), layout));
    };
    const auto unsupportedPair = [&]() {
        fail(where, path,
             format("%s: camera_model '%s' with distortion_model '%s' is not a Kalibr model (Kalibr has pinhole-radtan, "
                    "pinhole-equidistant, pinhole-fov, pinhole-none, omni-radtan, omni-none, ds-none, eucm-none)",
                    key.c_str(), model.c_str(), dist.c_str()),
             Error::StsNotImplemented);
    };
    *cm = MODEL_PINHOLE;
    if (model == "pinhole") {
        needIntrinsics(4, "[fu, fv, pu, pv]");
        p.assign(in.begin(), in.end());
        if (dist == "radtan") {
            needCoeffs(4, "[k1, k2, r1, r2]");
            *cm = MODEL_OPENCV;
        } else if (dist == "equidistant") {
            needCoeffs(4, "[k1, k2, k3, k4]");
            *cm = MODEL_OPENCV_FISHEYE;
        } else if (dist == "fov") {
            needCoeffs(1, "[w]");
            *cm = MODEL_FOV;
        }
        p.insert(p.end(), d.begin(), d.end());
    } else if (model == "omni") {
        needIntrinsics(5, "[xi, fu, fv, pu, pv]");
        if (dist != "radtan" && dist != "none") unsupportedPair();
        if (dist == "radtan") needCoeffs(4, "[k1, k2, r1, r2]");
        *cm = MODEL_UNIFIED;
        p = {in[1], in[2], in[3], in[4], in[0]};
        if (dist == "radtan") p.insert(p.end(), d.begin(), d.end());
        else p.insert(p.end(), {0.0, 0.0, 0.0, 0.0});
    } else if (model == "ds") {
        needIntrinsics(6, "[xi, alpha, fu, fv, pu, pv]");
        if (dist != "none") unsupportedPair();
        *cm = MODEL_DOUBLE_SPHERE;
        p = {in[2], in[3], in[4], in[5], in[0], in[1]};
    } else if (model == "eucm") {
        needIntrinsics(6, "[alpha, beta, fu, fv, pu, pv]");
        if (dist != "none") unsupportedPair();
        *cm = MODEL_EUCM;
        p = {in[2], in[3], in[4], in[5], in[0], in[1]};
    } else {
        fail(where, path,
             format("%s: camera_model '%s' is not supported; Kalibr's are 'pinhole', 'omni', 'ds' and 'eucm'", key.c_str(),
                    model.c_str()),
             Error::StsNotImplemented);
    }
}

// The entry's optional resolution [width, height] (Size() without one).
Size kalibrResolution(const YAML::Node& cam, const char* where, const std::string& path, const std::string& key) {
    Size size;
    if (const YAML::Node res = cam["resolution"]) {
        const std::vector<double> r = io::yamlNumbers(res, where, path, key + ".resolution");
        // Each side in [0, 1e6] pixels: a larger value would not fit an int (found by fuzzing: 9.7e105).
        if (r.size() != 2 || !(r[0] >= 0 && r[0] <= 1e6) || !(r[1] >= 0 && r[1] <= 1e6))
            fail(where, path, key + ".resolution must be [width, height], each in [0, 1e6] pixels");
        size = Size(static_cast<int>(r[0]), static_cast<int>(r[1]));
    }
    return size;
}

// The camera of one Kalibr entry, with the identity pose.
Camera kalibrIntrinsics(const YAML::Node& cam, const char* where, const std::string& path, const std::string& key) {
    const KalibrEntry entry = readKalibrEntry(cam, where, path, key);
    CameraModel cm = MODEL_PINHOLE;
    std::vector<double> p;
    kalibrModel(entry, where, path, &cm, &p);
    const Size size = kalibrResolution(cam, where, path, key);
    try {
        return Camera(cm, p, noArray(), noArray(), size);
    } catch (const cv::Exception& e) {
        fail(where, path, key + ": invalid camera: " + e.err, Error::StsBadArg);
    }
}

// A rigid transform (R, t): X_to = R X_from + t.
struct Rigid {
    Matx33d R = Matx33d::eye();
    Vec3d t = Vec3d(0, 0, 0);
    Rigid operator*(const Rigid& o) const { return {R * o.R, R * o.t + t}; }
    Rigid inv() const { return {R.t(), -(R.t() * t)}; }
};

// What a YAML node looks like, for messages ("a list of 3 items", "a string").
std::string looksLike(const YAML::Node& n) {
    if (n.IsSequence()) return format("a list of %d items", static_cast<int>(n.size()));
    if (n.IsMap()) return "a map";
    if (n.IsScalar()) return "a single value";
    return "an empty value";
}

// A 4x4 homogeneous transform: 4 rows of 4 numbers, or 16 numbers in one list (row-major, as
// hand-written camchains give it and OpenVINS reads it). The last row must be [0, 0, 0, 1].
Rigid kalibrTransform(const YAML::Node& T, const char* where, const std::string& path, const std::string& key) {
    const auto shape = [&]() {
        fail(where, path,
             key + " must be a 4x4 matrix (4 rows of 4 numbers, or 16 numbers row-major); it is " + looksLike(T));
    };
    Matx44d M;
    if (!T.IsSequence()) shape();
    if (T.size() == 16 && T[0].IsScalar()) {
        const std::vector<double> v = io::yamlNumbers(T, where, path, key);
        for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[i];
    } else {
        if (T.size() != 4) shape();
        for (int i = 0; i < 4; ++i) {
            if (!T[i].IsSequence()) shape();
            const std::vector<double> row = io::yamlNumbers(T[i], where, path, key);
            if (row.size() != 4) shape();
            for (int j = 0; j < 4; ++j) M(i, j) = row[j];
        }
    }
    if (std::abs(M(3, 0)) + std::abs(M(3, 1)) + std::abs(M(3, 2)) + std::abs(M(3, 3) - 1.0) > 1e-9)
        fail(where, path, key + ": the last row must be [0, 0, 0, 1]");
    return {io::checkedRotation(M.get_minor<3, 3>(0, 0), where, path, key), Vec3d(M(0, 3), M(1, 3), M(2, 3))};
}

// Two estimates of one transform agree to 1e-3 rad and 1 mm (+ 0.1% of the translation): files
// print their numbers to a few digits, a wrong or inverted transform is off by far more.
void requireAgreement(const Rigid& a, const Rigid& b, const char* where, const std::string& path,
                      const std::string& what) {
    const Matx33d dR = a.R * b.R.t();
    const double angle = std::acos(std::max(-1.0, std::min(1.0, (dR(0, 0) + dR(1, 1) + dR(2, 2) - 1.0) / 2.0)));
    const double dt = norm(a.t - b.t);
    if (angle > 1e-3 || dt > 1e-3 + 1e-3 * std::max(norm(a.t), norm(b.t)))
        fail(where, path,
             format("%s disagree by %.4g m and %.4g deg; fix or remove one of them (Kalibr writes T_cam_imu, "
                    "OpenVINS T_imu_cam = its inverse, both maps of the same calibration)",
                    what.c_str(), dt, angle * 180.0 / CV_PI));
}

// camN's IMU transform as camera-from-IMU: T_cam_imu, or T_imu_cam inverted; both given must agree.
bool camFromImu(const YAML::Node& cam, const char* where, const std::string& path, const std::string& key,
                Rigid* out) {
    const YAML::Node ci = cam["T_cam_imu"], ic = cam["T_imu_cam"];
    if (ci) *out = kalibrTransform(ci, where, path, key + ".T_cam_imu");
    if (ic) {
        const Rigid fromIc = kalibrTransform(ic, where, path, key + ".T_imu_cam").inv();
        if (ci) requireAgreement(*out, fromIc, where, path, key + ": T_cam_imu and the inverse of T_imu_cam");
        *out = fromIc;
    }
    return ci || ic;
}

std::vector<Camera> readKalibrCamchainImpl(const std::string& path, const std::string& worldFrame) {
    const char* where = "readKalibrCamchain";
    if (worldFrame != "cam0" && worldFrame != "imu")
        CV_Error(Error::StsBadArg,
                 format("%s: worldFrame '%s' is not 'cam0' or 'imu'", where, worldFrame.c_str()));
    const YAML::Node root = io::loadYaml(where, path);
    if (!root.IsMap()) fail(where, path, "not a camchain (the top level is not a map)");
    io::yamlRequireUniqueKeys(root, where, path, "");
    if (!root["cam0"]) fail(where, path, "missing key 'cam0' (a camchain starts with cam0)");
    std::vector<Camera> cams;
    // Poses in cam0's frame (cam_from_cam0); cam0's own IMU transform, if the file has one.
    std::vector<Rigid> pose;
    Rigid c0FromImu;
    bool imu0 = false;
    for (int n = 0;; ++n) {
        const std::string key = format("cam%d", n);
        const YAML::Node cam = root[key];
        if (!cam) break;
        Camera c = kalibrIntrinsics(cam, where, path, key);
        Rigid fromImu;
        const bool imu = camFromImu(cam, where, path, key, &fromImu);
        if (n == 0) {
            imu0 = imu;
            c0FromImu = fromImu;
            pose.push_back(Rigid());
        } else {
            // T_cn_cnm1 (Kalibr's camera chain) or the IMU transforms of camN and cam0 (OpenVINS);
            // both given must agree.
            const YAML::Node chain = cam["T_cn_cnm1"];
            const bool viaImu = imu && imu0;
            if (!chain && !viaImu)
                fail(where, path,
                     format("%s: missing key 'T_cn_cnm1' (%s's pose relative to cam%d); give T_cn_cnm1, or "
                            "T_cam_imu or T_imu_cam on both %s and cam0",
                            key.c_str(), key.c_str(), n - 1, key.c_str()));
            const Rigid direct = fromImu * c0FromImu.inv();
            if (chain) {
                const Rigid p = kalibrTransform(chain, where, path, key + ".T_cn_cnm1") * pose.back();
                if (viaImu)
                    requireAgreement(p, direct, where, path,
                                     key + ": T_cn_cnm1 and the IMU transforms (T_cam_imu / T_imu_cam) of " + key +
                                         " and cam0");
                pose.push_back(p);
            } else {
                pose.push_back(direct);
            }
        }
        cams.push_back(c);
    }
    if (worldFrame == "imu" && !imu0)
        fail(where, path,
             "worldFrame 'imu' needs cam0's T_cam_imu or T_imu_cam, and the file has neither; read it with the "
             "world frame 'cam0'",
             Error::StsBadArg);
    for (size_t n = 0; n < cams.size(); ++n) {
        const Rigid p = worldFrame == "imu" ? pose[n] * c0FromImu : pose[n];
        cams[n].R_cam_from_world = p.R;
        cams[n].t_cam_from_world = p.t;
    }
    return cams;
}

}  // namespace

Camera readKalibrCamera(const std::string& path, const std::string& key) {
    const YAML::Node root = io::loadYaml("readKalibrCamera", path);
    return io::yamlGuarded("readKalibrCamera", path, [&] {
        io::yamlRequireUniqueKeys(root, "readKalibrCamera", path, "");
        return kalibrIntrinsics(root[key], "readKalibrCamera", path, key);
    });
}

std::vector<Camera> readKalibrCamchain(const std::string& path) { return readKalibrCamchainInFrame(path, "cam0"); }

std::vector<Camera> readKalibrCamchainInFrame(const std::string& path, const String& worldFrame) {
    return io::yamlGuarded("readKalibrCamchain", path, [&] { return readKalibrCamchainImpl(path, worldFrame); });
}

}  // namespace fisheyetri
}  // namespace cv
