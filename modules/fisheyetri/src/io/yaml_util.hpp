// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// yaml-cpp helpers of the YAML readers (Kalibr, camodocal): loading within the file checks, unique
// keys, numbers that are finite, and errors that name the file and the key.
#ifndef FISHEYETRI_SRC_IO_YAML_UTIL_HPP
#define FISHEYETRI_SRC_IO_YAML_UTIL_HPP

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "file_checks.hpp"

namespace cv {
namespace fisheyetri {
namespace io {

/** Parses YAML text; a parser error fails naming the file ("YAML error: ..."). */
YAML::Node parseYaml(const std::string& text, const char* where, const std::string& path);

/** requireReadable, then parseYaml of the file. */
YAML::Node loadYaml(const char* where, const std::string& path);

/** The keys of a map are unique (not recursive: an alias bomb shares nodes, and a walk would
 * expand them). No-op for a node that is not a map. */
void yamlRequireUniqueKeys(const YAML::Node& map, const char* where, const std::string& path, const std::string& inside);

/** A sequence of finite numbers; fails naming `key` otherwise. */
std::vector<double> yamlNumbers(const YAML::Node& node, const char* where, const std::string& path, const std::string& key);

/** One finite number; fails naming `key` otherwise. */
double yamlNumber(const YAML::Node& node, const char* where, const std::string& path, const std::string& key);

/** A scalar string; fails naming `key` otherwise. */
std::string yamlString(const YAML::Node& node, const char* where, const std::string& path, const std::string& key);

/** f() with yaml-cpp's own exceptions (e.g. a list where a string is expected) as the readers' error
 * naming the file: "YAML error: <what>". */
template <class F>
auto yamlGuarded(const char* where, const std::string& path, F f) -> decltype(f()) {
    try {
        return f();
    } catch (const YAML::Exception& e) {
        fail(where, path, std::string("YAML error: ") + e.what());
    }
}

/** map[key], which must exist: fails with "<inside>: missing key '<key>'". */
YAML::Node yamlRequire(const YAML::Node& map, const char* where, const std::string& path, const std::string& inside,
                       const char* key);

}  // namespace io
}  // namespace fisheyetri
}  // namespace cv

#endif
