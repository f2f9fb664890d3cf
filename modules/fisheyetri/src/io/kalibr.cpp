// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Kalibr camchain YAML (yaml-cpp): camera_model x distortion_model -> CameraModel, and the chain of
// T_cn_cnm1 composed so that camera 0 is the world frame.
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

// Kalibr's intrinsics orders: pinhole [fu fv pu pv], omni [xi fu fv pu pv], ds [xi alpha fu fv pu pv],
// eucm [alpha beta fu fv pu pv]; distortion radtan [k1 k2 r1 r2], equidistant [k1 k2 k3 k4], fov [w].
// The valid pairs are Kalibr's own: pinhole-radtan/-equidistant/-fov/-none, omni-radtan/-none,
// ds-none, eucm-none.
Camera kalibrIntrinsics(const YAML::Node& cam, const char* where, const std::string& path, const std::string& key) {
    if (!cam || !cam.IsMap()) fail(where, path, format("missing key '%s' (or it is not a map)", key.c_str()));
    io::yamlRequireUniqueKeys(cam, where, path, key);
    const std::string model = io::yamlRequire(cam, where, path, key, "camera_model").as<std::string>();
    const std::vector<double> in =
        io::yamlNumbers(io::yamlRequire(cam, where, path, key, "intrinsics"), where, path, key + ".intrinsics");
    const std::string dist = io::yamlRequire(cam, where, path, key, "distortion_model").as<std::string>();
    std::vector<double> d;
    if (dist != "none")
        d = io::yamlNumbers(io::yamlRequire(cam, where, path, key, "distortion_coeffs"), where, path,
                            key + ".distortion_coeffs");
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
    if (dist != "none" && dist != "radtan" && dist != "equidistant" && dist != "fov")
        fail(where, path,
             format("%s: distortion_model '%s' is not supported; Kalibr's are 'radtan', 'equidistant', 'fov' and 'none'",
                    key.c_str(), dist.c_str()),
             Error::StsNotImplemented);

    CameraModel cm = MODEL_PINHOLE;
    std::vector<double> p;
    if (model == "pinhole") {
        needIntrinsics(4, "[fu, fv, pu, pv]");
        p.assign(in.begin(), in.end());
        if (dist == "radtan") {
            needCoeffs(4, "[k1, k2, r1, r2]");
            cm = MODEL_OPENCV;
        } else if (dist == "equidistant") {
            needCoeffs(4, "[k1, k2, k3, k4]");
            cm = MODEL_OPENCV_FISHEYE;
        } else if (dist == "fov") {
            needCoeffs(1, "[w]");
            cm = MODEL_FOV;
        }
        p.insert(p.end(), d.begin(), d.end());
    } else if (model == "omni") {
        needIntrinsics(5, "[xi, fu, fv, pu, pv]");
        if (dist != "radtan" && dist != "none") unsupportedPair();
        if (dist == "radtan") needCoeffs(4, "[k1, k2, r1, r2]");
        cm = MODEL_UNIFIED;
        p = {in[1], in[2], in[3], in[4], in[0]};
        if (dist == "radtan") p.insert(p.end(), d.begin(), d.end());
        else p.insert(p.end(), {0.0, 0.0, 0.0, 0.0});
    } else if (model == "ds") {
        needIntrinsics(6, "[xi, alpha, fu, fv, pu, pv]");
        if (dist != "none") unsupportedPair();
        cm = MODEL_DOUBLE_SPHERE;
        p = {in[2], in[3], in[4], in[5], in[0], in[1]};
    } else if (model == "eucm") {
        needIntrinsics(6, "[alpha, beta, fu, fv, pu, pv]");
        if (dist != "none") unsupportedPair();
        cm = MODEL_EUCM;
        p = {in[2], in[3], in[4], in[5], in[0], in[1]};
    } else {
        fail(where, path,
             format("%s: camera_model '%s' is not supported; Kalibr's are 'pinhole', 'omni', 'ds' and 'eucm'", key.c_str(),
                    model.c_str()),
             Error::StsNotImplemented);
    }
    Size size;
    if (const YAML::Node res = cam["resolution"]) {
        const std::vector<double> r = io::yamlNumbers(res, where, path, key + ".resolution");
        // Each side in [0, 1e6] pixels: a larger value would not fit an int (found by fuzzing: 9.7e105).
        if (r.size() != 2 || !(r[0] >= 0 && r[0] <= 1e6) || !(r[1] >= 0 && r[1] <= 1e6))
            fail(where, path, key + ".resolution must be [width, height], each in [0, 1e6] pixels");
        size = Size(static_cast<int>(r[0]), static_cast<int>(r[1]));
    }
    try {
        return Camera(cm, p, noArray(), noArray(), size);
    } catch (const cv::Exception& e) {
        fail(where, path, key + ": invalid camera: " + e.err, Error::StsBadArg);
    }
}

std::vector<Camera> readKalibrCamchainImpl(const std::string& path) {
    const char* where = "readKalibrCamchain";
    const YAML::Node root = io::loadYaml(where, path);
    if (!root.IsMap()) fail(where, path, "not a camchain (the top level is not a map)");
    io::yamlRequireUniqueKeys(root, where, path, "");
    if (!root["cam0"]) fail(where, path, "missing key 'cam0' (a camchain starts with cam0)");
    std::vector<Camera> cams;
    Matx33d R = Matx33d::eye();  // camera n-1 from world
    Vec3d t(0, 0, 0);
    for (int n = 0;; ++n) {
        const std::string key = format("cam%d", n);
        const YAML::Node cam = root[key];
        if (!cam) break;
        Camera c = kalibrIntrinsics(cam, where, path, key);
        if (n > 0) {
            const YAML::Node T = io::yamlRequire(cam, where, path, key, "T_cn_cnm1");
            if (!T.IsSequence() || T.size() != 4) fail(where, path, key + ".T_cn_cnm1 must be a 4x4 matrix");
            Matx44d M;
            for (int i = 0; i < 4; ++i) {
                const std::vector<double> row = io::yamlNumbers(T[i], where, path, key + ".T_cn_cnm1");
                if (row.size() != 4) fail(where, path, key + ".T_cn_cnm1 must be a 4x4 matrix");
                for (int j = 0; j < 4; ++j) M(i, j) = row[j];
            }
            if (std::abs(M(3, 0)) + std::abs(M(3, 1)) + std::abs(M(3, 2)) + std::abs(M(3, 3) - 1.0) > 1e-9)
                fail(where, path, key + ".T_cn_cnm1: the last row must be [0, 0, 0, 1]");
            const Matx33d Rn = io::checkedRotation(M.get_minor<3, 3>(0, 0), where, path, key + ".T_cn_cnm1");
            const Vec3d tn(M(0, 3), M(1, 3), M(2, 3));
            // X_cn = Rn X_cnm1 + tn, X_cnm1 = R X_w + t  =>  X_cn = (Rn R) X_w + (Rn t + tn)
            t = Rn * t + tn;
            R = Rn * R;
        }
        c.R_cam_from_world = R;
        c.t_cam_from_world = t;
        cams.push_back(c);
    }
    return cams;
}

}  // namespace

Camera readKalibrCamera(const std::string& path, const std::string& key) {
    const YAML::Node root = io::loadYaml("readKalibrCamera", path);
    try {
        io::yamlRequireUniqueKeys(root, "readKalibrCamera", path, "");
        return kalibrIntrinsics(root[key], "readKalibrCamera", path, key);
    } catch (const YAML::Exception& e) {  // e.g. a list where a string is expected
        fail("readKalibrCamera", path, std::string("YAML error: ") + e.what());
    }
}

std::vector<Camera> readKalibrCamchain(const std::string& path) {
    try {
        return readKalibrCamchainImpl(path);
    } catch (const YAML::Exception& e) {  // e.g. a list where a string is expected
        fail("readKalibrCamchain", path, std::string("YAML error: ") + e.what());
    }
}

}  // namespace fisheyetri
}  // namespace cv
