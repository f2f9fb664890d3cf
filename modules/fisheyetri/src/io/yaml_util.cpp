// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// yaml-cpp helpers: see yaml_util.hpp.
#include "yaml_util.hpp"

#include <cmath>

#include "file_checks.hpp"

namespace cv {
namespace fisheyetri {
namespace io {

YAML::Node parseYaml(const std::string& text, const char* where, const std::string& path) {
    try {
        return YAML::Load(text);
    } catch (const YAML::Exception& e) {
        fail(where, path, std::string("YAML error: ") + e.what());
    }
}

YAML::Node loadYaml(const char* where, const std::string& path) {
    return parseYaml(readSmallFile(where, path), where, path);
}

void yamlRequireUniqueKeys(const YAML::Node& map, const char* where, const std::string& path, const std::string& inside) {
    if (!map.IsMap()) return;
    std::vector<std::string> keys;
    for (const auto& kv : map)
        if (kv.first.IsScalar()) keys.push_back(kv.first.Scalar());
    requireUniqueKeys(keys, where, path, inside);
}

std::vector<double> yamlNumbers(const YAML::Node& node, const char* where, const std::string& path, const std::string& key) {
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

double yamlNumber(const YAML::Node& node, const char* where, const std::string& path, const std::string& key) {
    double x = 0.0;
    if (!node.IsScalar()) fail(where, path, key + " must be a number");
    try {
        x = node.as<double>();
    } catch (const YAML::Exception&) {
        fail(where, path, key + " must be a number");
    }
    if (!std::isfinite(x)) fail(where, path, key + " is not finite");
    return x;
}

std::string yamlString(const YAML::Node& node, const char* where, const std::string& path, const std::string& key) {
    if (!node.IsScalar()) fail(where, path, key + " must be a string");
    return node.Scalar();
}

YAML::Node yamlRequire(const YAML::Node& map, const char* where, const std::string& path, const std::string& inside,
                       const char* key) {
    const YAML::Node n = map[key];
    if (!n) fail(where, path, format("%s: missing key '%s'", inside.c_str(), key));
    return n;
}

}  // namespace io
}  // namespace fisheyetri
}  // namespace cv
