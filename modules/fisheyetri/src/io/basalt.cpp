// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// basalt calibration JSON (nlohmann-json): value0.intrinsics (camera_type + named parameters),
// value0.T_imu_cam (camera -> IMU) and value0.resolution.
#include <cmath>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "file_checks.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"

namespace cv {
namespace fisheyetri {

namespace {

using io::fail;
constexpr const char* kWhere = "readBasaltCalibration";

double jsonNumber(const nlohmann::json& obj, const char* key, const std::string& path, const std::string& where) {
    if (!obj.is_object() || !obj.contains(key)) fail(kWhere, path, format("%s: missing key '%s'", where.c_str(), key));
    const nlohmann::json& v = obj.at(key);
    if (!v.is_number()) fail(kWhere, path, format("%s.%s is not a number", where.c_str(), key));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(kWhere, path, format("%s.%s is not finite", where.c_str(), key));
    return x;
}

// basalt's camera types and the names of their parameters after fx, fy, cx, cy (basalt-headers'
// serialization), in our CameraModel order.
struct BasaltType {
    const char* name;
    CameraModel model;
    std::vector<const char*> extra;
};
const BasaltType kTypes[] = {
    {"pinhole", MODEL_PINHOLE, {}},
    {"ucm", MODEL_UCM, {"alpha"}},
    {"eucm", MODEL_EUCM, {"alpha", "beta"}},
    {"ds", MODEL_DOUBLE_SPHERE, {"xi", "alpha"}},
    {"kb4", MODEL_OPENCV_FISHEYE, {"k1", "k2", "k3", "k4"}},
    {"fov", MODEL_FOV, {"w"}},
};

nlohmann::json parseRejectingDuplicates(const std::string& path) {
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
    nlohmann::json root;
    try {
        root = nlohmann::json::parse(f, cb);
    } catch (const nlohmann::json::exception& e) {
        fail(kWhere, path, std::string("JSON error: ") + e.what());
    }
    if (!duplicate.empty()) fail(kWhere, path, format("duplicate key '%s'", duplicate.c_str()));
    return root;
}

}  // namespace

std::vector<Camera> readBasaltCalibration(const std::string& path) {
    io::requireReadable(kWhere, path);
    const nlohmann::json root = parseRejectingDuplicates(path);
    if (!root.is_object() || !root.contains("value0")) fail(kWhere, path, "missing key 'value0'");
    const nlohmann::json& v0 = root["value0"];
    if (!v0.is_object() || !v0.contains("intrinsics") || !v0["intrinsics"].is_array())
        fail(kWhere, path, "missing key 'value0.intrinsics' (an array)");
    if (!v0.contains("T_imu_cam") || !v0["T_imu_cam"].is_array())
        fail(kWhere, path, "missing key 'value0.T_imu_cam' (an array)");
    const nlohmann::json& intr = v0["intrinsics"];
    const nlohmann::json& poses = v0["T_imu_cam"];
    if (intr.size() != poses.size())
        fail(kWhere, path, format("value0.intrinsics has %d cameras but value0.T_imu_cam has %d",
                                  static_cast<int>(intr.size()), static_cast<int>(poses.size())));
    const bool hasRes = v0.contains("resolution") && v0["resolution"].is_array();
    std::vector<Camera> cams;
    for (size_t k = 0; k < intr.size(); ++k) {
        const int ki = static_cast<int>(k);
        const std::string ck = format("value0.intrinsics[%d]", ki);
        const nlohmann::json& cj = intr[k];
        if (!cj.is_object() || !cj.contains("camera_type") || !cj["camera_type"].is_string())
            fail(kWhere, path, ck + ": missing key 'camera_type'");
        if (!cj.contains("intrinsics")) fail(kWhere, path, ck + ": missing key 'intrinsics'");
        const std::string type = cj["camera_type"].get<std::string>();
        const BasaltType* bt = nullptr;
        for (const BasaltType& t : kTypes)
            if (type == t.name) bt = &t;
        if (!bt)
            fail(kWhere, path,
                 format("%s.camera_type: camera %d is '%s'; basalt's models read here are pinhole, ucm, eucm, ds, kb4 "
                        "and fov", ck.c_str(), ki, type.c_str()),
                 Error::StsNotImplemented);
        const nlohmann::json& p = cj["intrinsics"];
        const std::string pk = ck + ".intrinsics";
        std::vector<double> params;
        for (const char* name : {"fx", "fy", "cx", "cy"}) params.push_back(jsonNumber(p, name, path, pk));
        for (const char* name : bt->extra) params.push_back(jsonNumber(p, name, path, pk));

        const nlohmann::json& T = poses[k];
        const std::string tk = format("value0.T_imu_cam[%d]", ki);
        const Vec3d pos(jsonNumber(T, "px", path, tk), jsonNumber(T, "py", path, tk), jsonNumber(T, "pz", path, tk));
        const Matx33d R_imu_cam =
            io::checkedQuaternionRotation(jsonNumber(T, "qx", path, tk), jsonNumber(T, "qy", path, tk),
                                          jsonNumber(T, "qz", path, tk), jsonNumber(T, "qw", path, tk), kWhere, path, tk);
        Size size;
        if (hasRes && k < v0["resolution"].size()) {
            const nlohmann::json& r = v0["resolution"][k];
            if (!r.is_array() || r.size() != 2 || !r[0].is_number_integer() || !r[1].is_number_integer())
                fail(kWhere, path, format("value0.resolution[%d] must be [width, height]", ki));
            const long long w = r[0].get<long long>(), h = r[1].get<long long>();
            if (w < 0 || h < 0 || w > 1000000 || h > 1000000)
                fail(kWhere, path, format("value0.resolution[%d] must be [width, height], each in [0, 1e6] pixels", ki));
            size = Size(static_cast<int>(w), static_cast<int>(h));
        }
        // p_imu = R p_cam + pos  =>  p_cam = R^T p_imu - R^T pos
        const Matx33d R = R_imu_cam.t();
        try {
            cams.emplace_back(bt->model, params, R, -(R * pos), size);
        } catch (const cv::Exception& e) {
            fail(kWhere, path, format("camera %d ('%s'): invalid camera: ", ki, type.c_str()) + e.err, Error::StsBadArg);
        }
    }
    return cams;
}

}  // namespace fisheyetri
}  // namespace cv
