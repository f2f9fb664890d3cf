// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// camodocal camera YAML (VINS-Mono, VINS-Fusion), as written by cv::FileStorage: model_type MEI
// (the unified model), KANNALA_BRANDT (KB4) or PINHOLE (radtan), parsed with yaml-cpp.
#include <string>
#include <vector>

#include "file_checks.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"
#include "yaml_util.hpp"

namespace cv {
namespace fisheyetri {

namespace {

using io::fail;
constexpr const char* kWhere = "readCamodocalCamera";

// The named numbers of one block (e.g. projection_parameters: gamma1 gamma2 u0 v0), in order.
std::vector<double> block(const YAML::Node& root, const char* name, std::initializer_list<const char*> keys,
                          const std::string& path) {
    const YAML::Node b = io::yamlRequire(root, kWhere, path, "the camera", name);
    if (!b.IsMap()) fail(kWhere, path, std::string(name) + " must be a map of named parameters");
    io::yamlRequireUniqueKeys(b, kWhere, path, name);
    std::vector<double> v;
    for (const char* k : keys)
        v.push_back(io::yamlNumber(io::yamlRequire(b, kWhere, path, name, k), kWhere, path, std::string(name) + "." + k));
    return v;
}

Camera readCamodocalCameraImpl(const std::string& path) {
    std::string text = io::readSmallFile(kWhere, path);
    // cv::FileStorage writes the directive "%YAML:1.0", which is not YAML syntax: drop that line.
    if (text.compare(0, 6, "%YAML:") == 0) {
        const size_t eol = text.find('\n');
        text.erase(0, eol == std::string::npos ? text.size() : eol + 1);
    }
    const YAML::Node root = io::parseYaml(text, kWhere, path);
    if (!root.IsMap()) fail(kWhere, path, "not a camodocal camera (the top level is not a map)");
    io::yamlRequireUniqueKeys(root, kWhere, path, "");
    if (!root["model_type"] && root["cam0_calib"])
        fail(kWhere, path,
             "is a VINS-Fusion config (it names its camera files: cam0_calib '" +
                 io::yamlString(root["cam0_calib"], kWhere, path, "cam0_calib") +
                 "'), not a camera file: read the rig with readVinsFusionConfig or readCameras, or pass that camera file");
    const std::string type =
        io::yamlString(io::yamlRequire(root, kWhere, path, "the camera", "model_type"), kWhere, path, "model_type");
    Size size;
    if (root["image_width"] || root["image_height"]) {
        const int w = io::checkedImageSide(
            io::yamlNumber(io::yamlRequire(root, kWhere, path, "the camera", "image_width"), kWhere, path, "image_width"),
            kWhere, path, "image_width");
        const int h = io::checkedImageSide(
            io::yamlNumber(io::yamlRequire(root, kWhere, path, "the camera", "image_height"), kWhere, path, "image_height"),
            kWhere, path, "image_height");
        size = Size(w, h);
    }
    CameraModel model;
    std::vector<double> p;
    if (type == "MEI") {
        const std::vector<double> xi = block(root, "mirror_parameters", {"xi"}, path);
        const std::vector<double> d = block(root, "distortion_parameters", {"k1", "k2", "p1", "p2"}, path);
        p = block(root, "projection_parameters", {"gamma1", "gamma2", "u0", "v0"}, path);
        p.push_back(xi[0]);
        p.insert(p.end(), d.begin(), d.end());
        model = MODEL_UNIFIED;
    } else if (type == "KANNALA_BRANDT") {
        // theta_d = theta + k2 theta^3 + k3 theta^5 + k4 theta^7 + k5 theta^9: our k1..k4 are its k2..k5.
        const std::vector<double> q =
            block(root, "projection_parameters", {"k2", "k3", "k4", "k5", "mu", "mv", "u0", "v0"}, path);
        p = {q[4], q[5], q[6], q[7], q[0], q[1], q[2], q[3]};
        model = MODEL_OPENCV_FISHEYE;
    } else if (type == "PINHOLE") {
        const std::vector<double> d = block(root, "distortion_parameters", {"k1", "k2", "p1", "p2"}, path);
        p = block(root, "projection_parameters", {"fx", "fy", "cx", "cy"}, path);
        p.insert(p.end(), d.begin(), d.end());
        model = MODEL_OPENCV;
    } else {
        fail(kWhere, path,
             "model_type '" + type + "' is not supported; camodocal's MEI, KANNALA_BRANDT and PINHOLE are",
             Error::StsNotImplemented);
    }
    try {
        return Camera(model, p, noArray(), noArray(), size);
    } catch (const cv::Exception& e) {
        fail(kWhere, path, "invalid camera: " + e.err, Error::StsBadArg);
    }
}

}  // namespace

Camera readCamodocalCamera(const std::string& path) {
    return io::yamlGuarded(kWhere, path, [&] { return readCamodocalCameraImpl(path); });
}

}  // namespace fisheyetri
}  // namespace cv
