// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Checks shared by the calibration readers: see file_checks.hpp.
#include "file_checks.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

namespace cv {
namespace fisheyetri {
namespace io {

void fail(const char* where, const std::string& path, const std::string& what, int code) {
    CV_Error(code, format("%s: %s: %s", where, path.c_str(), what.c_str()));
}

void requireReadable(const char* where, const std::string& path) {
    std::error_code ec;
    const std::filesystem::file_status st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) fail(where, path, "cannot open the file", Error::StsObjectNotFound);
    if (std::filesystem::is_directory(st)) fail(where, path, "is a directory, not a calibration file", Error::StsBadArg);
    if (!std::filesystem::is_regular_file(st)) fail(where, path, "is not a regular file", Error::StsBadArg);
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (!ec && bytes > kMaxCalibrationFileBytes)
        fail(where, path, format("is %llu bytes; calibration files are limited to %llu bytes (16 MiB)",
                                 static_cast<unsigned long long>(bytes),
                                 static_cast<unsigned long long>(kMaxCalibrationFileBytes)),
             Error::StsOutOfRange);
    std::ifstream f(path);
    if (!f.good()) fail(where, path, "cannot open the file", Error::StsObjectNotFound);
}

std::string readSmallFile(const char* where, const std::string& path) {
    requireReadable(where, path);
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The file may have grown between the size check and the read.
    if (bytes.size() > kMaxCalibrationFileBytes)
        fail(where, path, "grew beyond 16 MiB while being read", Error::StsOutOfRange);
    return bytes;
}

void requireUniqueKeys(const std::vector<std::string>& keys, const char* where, const std::string& path,
                       const std::string& inside) {
    std::set<std::string> seen;
    for (const std::string& k : keys)
        if (!seen.insert(k).second)
            fail(where, path, format("duplicate key '%s'%s", k.c_str(), inside.empty() ? "" : (" in " + inside).c_str()));
}

Matx33d checkedRotation(const Matx33d& M, const char* where, const std::string& path, const std::string& key) {
    SVD svd(Mat(M), SVD::FULL_UV);
    Mat R = svd.u * svd.vt;
    const Matx33d Rm(reinterpret_cast<const double*>(R.data));
    if (determinant(Rm) < 0.0 || norm(Rm - M, NORM_INF) > 1e-4)
        fail(where, path, key + " is not a rotation (R^T R != I or det R < 0)");
    return Rm;
}

Matx33d checkedQuaternionRotation(double qx, double qy, double qz, double qw, const char* where,
                                  const std::string& path, const std::string& key) {
    const double qn = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (!(std::abs(qn - 1.0) < 1e-3)) fail(where, path, key + ": the quaternion is not unit");
    qx /= qn, qy /= qn, qz /= qn, qw /= qn;
    return Matx33d(1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw),
                   2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw),
                   2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy));
}

int checkedImageSide(double v, const char* where, const std::string& path, const std::string& key) {
    if (!(v >= 0.0 && v <= 1e6) || v != std::floor(v))
        fail(where, path, key + " must be an integer in [0, 1e6] pixels");
    return static_cast<int>(v);
}

}  // namespace io
}  // namespace fisheyetri
}  // namespace cv
