// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// VINS-Fusion's top-level config (yaml-cpp): camK_calib names a camodocal camera file beside the
// config, body_T_camK (an opencv-matrix, camera -> body/IMU) its pose; the rig in camera 0's frame.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "file_checks.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"
#include "yaml_util.hpp"

namespace cv {
namespace fisheyetri {

namespace {

using io::fail;
constexpr const char* kWhere = "readVinsFusionConfig";

// A 4x4 opencv-matrix (rows, cols, dt, data of 16 numbers) as camera -> body (R, t).
void bodyFromCamera(const YAML::Node& n, const std::string& key, const std::string& path, Matx33d* R, Vec3d* t) {
    if (!n.IsMap() || !n["rows"] || !n["cols"] || !n["data"])
        fail(kWhere, path, key + " must be an opencv-matrix (rows: 4, cols: 4, data: 16 numbers)");
    const double rows = io::yamlNumber(n["rows"], kWhere, path, key + ".rows");
    const double cols = io::yamlNumber(n["cols"], kWhere, path, key + ".cols");
    const std::vector<double> d = io::yamlNumbers(n["data"], kWhere, path, key + ".data");
    if (rows != 4 || cols != 4 || d.size() != 16)
        fail(kWhere, path,
             format("%s must be 4x4 with 16 numbers; it is %gx%g with %d numbers", key.c_str(), rows, cols,
                    static_cast<int>(d.size())));
    if (std::abs(d[12]) + std::abs(d[13]) + std::abs(d[14]) + std::abs(d[15] - 1.0) > 1e-9)
        fail(kWhere, path, key + ": the last row must be [0, 0, 0, 1]");
    *R = io::checkedRotation(Matx33d(d[0], d[1], d[2], d[4], d[5], d[6], d[8], d[9], d[10]), kWhere, path, key);
    *t = Vec3d(d[3], d[7], d[11]);
}

std::vector<Camera> readVinsFusionConfigImpl(const std::string& path) {
    std::string text = io::readSmallFile(kWhere, path);
    if (text.compare(0, 6, "%YAML:") == 0) {  // cv::FileStorage's directive, not YAML syntax
        const size_t eol = text.find('\n');
        text.erase(0, eol == std::string::npos ? text.size() : eol + 1);
    }
    const YAML::Node root = io::parseYaml(text, kWhere, path);
    if (!root.IsMap()) fail(kWhere, path, "not a VINS-Fusion config (the top level is not a map)");
    io::yamlRequireUniqueKeys(root, kWhere, path, "");
    if (!root["cam0_calib"])
        fail(kWhere, path, "not a VINS-Fusion config: missing key 'cam0_calib' (the name of camera 0's camodocal file)");
    int n = 0;
    if (root["num_of_cam"]) {
        const double v = io::yamlNumber(root["num_of_cam"], kWhere, path, "num_of_cam");
        if (!(v >= 1 && v <= 16) || v != std::floor(v)) fail(kWhere, path, "num_of_cam must be an integer in [1, 16]");
        n = static_cast<int>(v);
    } else {
        while (n < 16 && root[format("cam%d_calib", n)]) ++n;
    }
    const std::filesystem::path folder = std::filesystem::path(path).parent_path();
    std::vector<Camera> cams;
    Matx33d R0;
    Vec3d t0;
    for (int k = 0; k < n; ++k) {
        const std::string key = format("cam%d_calib", k);
        const std::string name =
            io::yamlString(io::yamlRequire(root, kWhere, path, "the config", key.c_str()), kWhere, path, key);
        const std::filesystem::path rel(name);
        // Only names inside the config's folder: a config read from elsewhere must not reach other files.
        bool up = false;
        for (const auto& part : rel) up = up || part == "..";
        if (name.empty() || rel.is_absolute() || up)
            fail(kWhere, path,
                 format("%s '%s' must name a camera file inside the config's folder (a relative path without '..')",
                        key.c_str(), name.c_str()));
        const std::string camPath = (folder / rel).string();
        Camera c;
        try {
            c = readCamodocalCamera(camPath);
        } catch (const cv::Exception& e) {
            fail(kWhere, path, format("%s '%s': %s", key.c_str(), name.c_str(), e.err.c_str()), e.code);
        }
        const std::string poseKey = format("body_T_cam%d", k);
        Matx33d R = Matx33d::eye();
        Vec3d t(0, 0, 0);
        if (root[poseKey]) {
            bodyFromCamera(root[poseKey], poseKey, path, &R, &t);
        } else if (n > 1) {
            fail(kWhere, path, format("missing key '%s' (the pose of camera %d in the body frame)", poseKey.c_str(), k));
        }
        if (k == 0) R0 = R, t0 = t;
        // X_body = R X_camk + t;  X_camk = R^T (R0 X_cam0 + t0 - t): the pose in camera 0's frame.
        c.R_cam_from_world = R.t() * R0;
        c.t_cam_from_world = R.t() * (t0 - t);
        cams.push_back(c);
    }
    return cams;
}

}  // namespace

std::vector<Camera> readVinsFusionConfig(const std::string& path) {
    return io::yamlGuarded(kWhere, path, [&] { return readVinsFusionConfigImpl(path); });
}

}  // namespace fisheyetri
}  // namespace cv
