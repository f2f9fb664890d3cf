// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Calibration file readers: Kalibr camchain (yaml-cpp), basalt (nlohmann-json); cv::omnidir is omnidir_io.cpp.
#include "opencv2/fisheyetri/calibration_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <yaml-cpp/yaml.h>

#include "calibration_files.hpp"

namespace cv {
namespace fisheyetri {

namespace {

[[noreturn]] void fail(const char* where, const std::string& path, const std::string& what,
                       int code = Error::StsParseError) {
    detail::failFile(where, path, what, code);
}

using detail::requireReadable;
using detail::requireUniqueKeys;

// Nearest rotation (SVD polar factor); throws when M is far from a rotation.
Matx33d checkedRotation(const Matx33d& M, const char* where, const std::string& path, const std::string& key) {
    SVD svd(Mat(M), SVD::FULL_UV);
    Mat R = svd.u * svd.vt;
    const Matx33d Rm(reinterpret_cast<const double*>(R.data));
    if (determinant(Rm) < 0.0 || norm(Rm - M, NORM_INF) > 1e-4)
        fail(where, path, key + " is not a rotation (R^T R != I or det R < 0)");
    return Rm;
}

}  // namespace

// ---------------------------------------------------------------- Kalibr camchain (yaml-cpp)

namespace {

YAML::Node loadYaml(const char* where, const std::string& path) {
    requireReadable(where, path);
    try {
        return YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
        fail(where, path, std::string("YAML error: ") + e.what());
    }
}

// The keys of a map (not recursive: an alias bomb shares nodes, and a walk would expand them).
void yamlRequireUniqueKeys(const YAML::Node& map, const char* where, const std::string& path, const std::string& inside) {
    if (!map.IsMap()) return;
    std::vector<std::string> keys;
    for (const auto& kv : map)
        if (kv.first.IsScalar()) keys.push_back(kv.first.Scalar());
    requireUniqueKeys(keys, where, path, inside);
}

std::vector<double> yamlNumbers(const YAML::Node& node, const char* where, const std::string& path,
                                const std::string& key) {
    if (!node.IsSequence()) fail(where, path, key + " must be a list of numbers");
    std::vector<double> v;
    try {
        for (const YAML::Node& e : node) v.push_back(e.as<double>());
    } catch (const YAML::Exception&) {
        fail(where, path, key + " must be a list of numbers");
    }
    for (double x : v)
        if (!std::isfinite(x)) fail(where, path, key + " has non-finite entries");
    return v;
}

YAML::Node yamlRequire(const YAML::Node& cam, const char* where, const std::string& path, const std::string& camKey,
                       const char* key) {
    const YAML::Node n = cam[key];
    if (!n) fail(where, path, format("%s: missing key '%s'", camKey.c_str(), key));
    return n;
}

Camera kalibrIntrinsics(const YAML::Node& cam, const char* where, const std::string& path, const std::string& key) {
    if (!cam || !cam.IsMap()) fail(where, path, format("missing key '%s' (or it is not a map)", key.c_str()));
    yamlRequireUniqueKeys(cam, where, path, key);
    const std::string model = yamlRequire(cam, where, path, key, "camera_model").as<std::string>();
    const std::vector<double> in =
        yamlNumbers(yamlRequire(cam, where, path, key, "intrinsics"), where, path, key + ".intrinsics");
    double xi = 0.0, fu, fv, pu, pv;
    if (model == "omni") {
        if (in.size() != 5) fail(where, path, key + ".intrinsics: the 'omni' model needs [xi, fu, fv, pu, pv]");
        xi = in[0], fu = in[1], fv = in[2], pu = in[3], pv = in[4];
    } else if (model == "pinhole") {
        if (in.size() != 4) fail(where, path, key + ".intrinsics: the 'pinhole' model needs [fu, fv, pu, pv]");
        fu = in[0], fv = in[1], pu = in[2], pv = in[3];
    } else {
        fail(where, path, format("%s: camera_model '%s' is not supported; only 'omni' (the unified model) and "
                                 "'pinhole' (xi = 0) map exactly to cv::omnidir's model",
                                 key.c_str(), model.c_str()),
             Error::StsNotImplemented);
    }
    const std::string dist = yamlRequire(cam, where, path, key, "distortion_model").as<std::string>();
    Vec4d D(0, 0, 0, 0);
    if (dist == "radtan") {
        const std::vector<double> d =
            yamlNumbers(yamlRequire(cam, where, path, key, "distortion_coeffs"), where, path, key + ".distortion_coeffs");
        if (d.size() != 4) fail(where, path, key + ".distortion_coeffs: radtan needs [k1, k2, r1, r2]");
        D = Vec4d(d[0], d[1], d[2], d[3]);
    } else if (dist != "none") {
        fail(where, path, format("%s: distortion_model '%s' is not supported; only 'radtan' (= cv::omnidir's k1, k2, "
                                 "p1, p2) and 'none' map exactly",
                                 key.c_str(), dist.c_str()),
             Error::StsNotImplemented);
    }
    Size size;
    if (const YAML::Node res = cam["resolution"]) {
        const std::vector<double> r = yamlNumbers(res, where, path, key + ".resolution");
        // Each side in [0, 1e6] pixels: a larger value would not fit an int (found by fuzzing: 9.7e105).
        if (r.size() != 2 || !(r[0] >= 0 && r[0] <= 1e6) || !(r[1] >= 0 && r[1] <= 1e6))
            fail(where, path, key + ".resolution must be [width, height], each in [0, 1e6] pixels");
        size = Size(static_cast<int>(r[0]), static_cast<int>(r[1]));
    }
    try {
        return Camera(Matx33d(fu, 0, pu, 0, fv, pv, 0, 0, 1), D, xi, noArray(), noArray(), size);
    } catch (const cv::Exception& e) {
        fail(where, path, key + ": invalid camera: " + e.err, Error::StsBadArg);
    }
}

}  // namespace

Camera readKalibrCamera(const std::string& path, const std::string& key) {
    const YAML::Node root = loadYaml("readKalibrCamera", path);
    try {
        yamlRequireUniqueKeys(root, "readKalibrCamera", path, "");
        return kalibrIntrinsics(root[key], "readKalibrCamera", path, key);
    } catch (const YAML::Exception& e) {  // e.g. a list where a string is expected
        fail("readKalibrCamera", path, std::string("YAML error: ") + e.what());
    }
}

namespace {
std::vector<Camera> readKalibrCamchainImpl(const std::string& path);
}

std::vector<Camera> readKalibrCamchain(const std::string& path) {
    try {
        return readKalibrCamchainImpl(path);
    } catch (const YAML::Exception& e) {  // e.g. a list where a string is expected
        fail("readKalibrCamchain", path, std::string("YAML error: ") + e.what());
    }
}

namespace {
std::vector<Camera> readKalibrCamchainImpl(const std::string& path) {
    const char* where = "readKalibrCamchain";
    const YAML::Node root = loadYaml(where, path);
    if (!root.IsMap()) fail(where, path, "not a camchain (the top level is not a map)");
    yamlRequireUniqueKeys(root, where, path, "");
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
            const YAML::Node T = yamlRequire(cam, where, path, key, "T_cn_cnm1");
            if (!T.IsSequence() || T.size() != 4) fail(where, path, key + ".T_cn_cnm1 must be a 4x4 matrix");
            Matx44d M;
            for (int i = 0; i < 4; ++i) {
                const std::vector<double> row = yamlNumbers(T[i], where, path, key + ".T_cn_cnm1");
                if (row.size() != 4) fail(where, path, key + ".T_cn_cnm1 must be a 4x4 matrix");
                for (int j = 0; j < 4; ++j) M(i, j) = row[j];
            }
            if (std::abs(M(3, 0)) + std::abs(M(3, 1)) + std::abs(M(3, 2)) + std::abs(M(3, 3) - 1.0) > 1e-9)
                fail(where, path, key + ".T_cn_cnm1: the last row must be [0, 0, 0, 1]");
            const Matx33d Rn = checkedRotation(M.get_minor<3, 3>(0, 0), where, path, key + ".T_cn_cnm1");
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

// ---------------------------------------------------------------- basalt (nlohmann-json)

namespace {

double jsonNumber(const nlohmann::json& obj, const char* key, const std::string& path, const std::string& where) {
    if (!obj.is_object() || !obj.contains(key))
        fail("readBasaltCalibration", path, format("%s: missing key '%s'", where.c_str(), key));
    const nlohmann::json& v = obj.at(key);
    if (!v.is_number()) fail("readBasaltCalibration", path, format("%s.%s is not a number", where.c_str(), key));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail("readBasaltCalibration", path, format("%s.%s is not finite", where.c_str(), key));
    return x;
}

}  // namespace

std::vector<Camera> readBasaltCalibration(const std::string& path) {
    const char* where = "readBasaltCalibration";
    requireReadable(where, path);
    nlohmann::json root;
    try {
        std::ifstream f(path);
        // Duplicate keys: nlohmann keeps the last one silently; track the keys of every open object.
        std::vector<std::set<std::string>> open;
        std::string duplicate;
        const nlohmann::json::parser_callback_t cb = [&](int, nlohmann::json::parse_event_t ev, nlohmann::json& v) {
            using E = nlohmann::json::parse_event_t;
            if (ev == E::object_start) open.emplace_back();
            else if (ev == E::object_end && !open.empty()) open.pop_back();
            else if (ev == E::key && !open.empty() && !open.back().insert(v.get<std::string>()).second && duplicate.empty())
                duplicate = v.get<std::string>();
            return true;
        };
        root = nlohmann::json::parse(f, cb);
        if (!duplicate.empty()) fail(where, path, format("duplicate key '%s'", duplicate.c_str()));
    } catch (const nlohmann::json::exception& e) {
        fail(where, path, std::string("JSON error: ") + e.what());
    }
    if (!root.is_object() || !root.contains("value0")) fail(where, path, "missing key 'value0'");
    const nlohmann::json& v0 = root["value0"];
    if (!v0.contains("intrinsics") || !v0["intrinsics"].is_array()) fail(where, path, "missing key 'value0.intrinsics' (an array)");
    if (!v0.contains("T_imu_cam") || !v0["T_imu_cam"].is_array()) fail(where, path, "missing key 'value0.T_imu_cam' (an array)");
    const nlohmann::json& intr = v0["intrinsics"];
    const nlohmann::json& poses = v0["T_imu_cam"];
    if (intr.size() != poses.size())
        fail(where, path, format("value0.intrinsics has %d cameras but value0.T_imu_cam has %d",
                                 static_cast<int>(intr.size()), static_cast<int>(poses.size())));
    const bool hasRes = v0.contains("resolution") && v0["resolution"].is_array();
    std::vector<Camera> cams;
    for (size_t k = 0; k < intr.size(); ++k) {
        const std::string ck = format("value0.intrinsics[%d]", static_cast<int>(k));
        const nlohmann::json& cj = intr[k];
        if (!cj.is_object() || !cj.contains("camera_type") || !cj["camera_type"].is_string())
            fail(where, path, ck + ": missing key 'camera_type'");
        if (!cj.contains("intrinsics")) fail(where, path, ck + ": missing key 'intrinsics'");
        const std::string type = cj["camera_type"].get<std::string>();
        const nlohmann::json& p = cj["intrinsics"];
        const std::string pk = ck + ".intrinsics";
        double fx = jsonNumber(p, "fx", path, pk), fy = jsonNumber(p, "fy", path, pk);
        const double cx = jsonNumber(p, "cx", path, pk), cy = jsonNumber(p, "cy", path, pk);
        double xi = 0.0;
        const int ki = static_cast<int>(k);
        if (type == "ucm" || type == "eucm") {
            const double alpha = jsonNumber(p, "alpha", path, pk);
            if (type == "eucm") {
                const double beta = jsonNumber(p, "beta", path, pk);
                if (beta != 1.0)
                    fail(where, path, format("camera %d is 'eucm' with beta = %g; only beta = 1 maps exactly to the "
                                             "unified model", ki, beta), Error::StsNotImplemented);
            }
            if (!(alpha >= 0.0 && alpha < 1.0))
                fail(where, path, format("camera %d is '%s' with alpha = %g; need 0 <= alpha < 1", ki, type.c_str(), alpha),
                     Error::StsNotImplemented);
            // f x / (alpha d + (1 - alpha) z) = f/(1-alpha) * x / (z + alpha/(1-alpha) d)
            xi = alpha / (1.0 - alpha);
            fx /= (1.0 - alpha);
            fy /= (1.0 - alpha);
        } else if (type == "ds") {
            const double alpha = jsonNumber(p, "alpha", path, pk), dsXi = jsonNumber(p, "xi", path, pk);
            if (alpha != 0.0)
                fail(where, path, format("camera %d is 'ds' with alpha = %g; only alpha = 0 maps exactly to the "
                                         "unified model", ki, alpha), Error::StsNotImplemented);
            if (dsXi < 0.0)
                fail(where, path, format("camera %d is 'ds' with alpha = 0 and xi = %g; the unified model needs xi >= 0",
                                         ki, dsXi), Error::StsNotImplemented);
            // alpha = 0: f x / (xi d1 + z), the unified model with the same xi and f
            xi = dsXi;
        } else if (type != "pinhole") {
            fail(where, path, format("camera %d is '%s'; only 'ucm', 'eucm' (beta = 1), 'ds' (alpha = 0) and 'pinhole' "
                                     "map exactly to the unified model", ki, type.c_str()),
                 Error::StsNotImplemented);
        }
        const nlohmann::json& T = poses[k];
        const std::string tk = format("value0.T_imu_cam[%d]", ki);
        const Vec3d pos(jsonNumber(T, "px", path, tk), jsonNumber(T, "py", path, tk), jsonNumber(T, "pz", path, tk));
        double qx = jsonNumber(T, "qx", path, tk), qy = jsonNumber(T, "qy", path, tk), qz = jsonNumber(T, "qz", path, tk),
               qw = jsonNumber(T, "qw", path, tk);
        const double qn = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
        if (!(std::abs(qn - 1.0) < 1e-3)) fail(where, path, tk + ": the quaternion is not unit");
        qx /= qn, qy /= qn, qz /= qn, qw /= qn;
        const Matx33d R_imu_cam(1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw),
                                2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
                                2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy));
        Size size;
        if (hasRes && k < v0["resolution"].size()) {
            const nlohmann::json& r = v0["resolution"][k];
            if (!r.is_array() || r.size() != 2 || !r[0].is_number_integer() || !r[1].is_number_integer())
                fail(where, path, format("value0.resolution[%d] must be [width, height]", ki));
            size = Size(r[0].get<int>(), r[1].get<int>());
        }
        // p_imu = R p_cam + pos  =>  p_cam = R^T p_imu - R^T pos
        const Matx33d R = R_imu_cam.t();
        try {
            cams.emplace_back(Matx33d(fx, 0, cx, 0, fy, cy, 0, 0, 1), noArray(), xi, R, -(R * pos), size);
        } catch (const cv::Exception& e) {
            fail(where, path, format("camera %d: invalid camera: ", ki) + e.err, Error::StsBadArg);
        }
    }
    return cams;
}

}  // namespace fisheyetri
}  // namespace cv
