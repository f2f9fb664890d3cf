// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Path checks shared by the calibration readers (see calibration_files.hpp).
#include "calibration_files.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

namespace cv {
namespace fisheyetri {
namespace detail {

void failFile(const char* where, const std::string& path, const std::string& what, int code) {
    CV_Error(code, format("%s: %s: %s", where, path.c_str(), what.c_str()));
}

void requireReadable(const char* where, const std::string& path) {
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) failFile(where, path, "cannot open the file", Error::StsObjectNotFound);
    if (std::filesystem::is_directory(st)) failFile(where, path, "is a directory, not a calibration file", Error::StsBadArg);
    if (!std::filesystem::is_regular_file(st)) failFile(where, path, "is not a regular file", Error::StsBadArg);
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (!ec && bytes > kMaxCalibrationFileBytes)
        failFile(where, path,
                 format("is %llu bytes; calibration files are limited to %llu bytes (16 MiB)",
                        static_cast<unsigned long long>(bytes), static_cast<unsigned long long>(kMaxCalibrationFileBytes)),
                 Error::StsOutOfRange);
    std::ifstream f(path);
    if (!f.good()) failFile(where, path, "cannot open the file", Error::StsObjectNotFound);
}

std::string readCalibrationBytes(const char* where, const std::string& path) {
    requireReadable(where, path);
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The file may have grown between the size check and the read.
    if (bytes.size() > kMaxCalibrationFileBytes)
        failFile(where, path, "is larger than the 16 MiB limit of calibration files", Error::StsOutOfRange);
    return bytes;
}

void requireUniqueKeys(const std::vector<std::string>& keys, const char* where, const std::string& path,
                       const std::string& inside) {
    std::set<std::string> seen;
    for (const std::string& k : keys)
        if (!seen.insert(k).second)
            failFile(where, path, format("duplicate key '%s'%s", k.c_str(), inside.empty() ? "" : (" in " + inside).c_str()));
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
