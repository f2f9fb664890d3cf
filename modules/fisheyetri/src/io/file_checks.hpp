// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Checks every calibration reader runs before and while parsing an untrusted file: the path is
// a regular file of at most 16 MiB, keys are unique, errors name the reader, the file and the key.
#ifndef FISHEYETRI_SRC_IO_FILE_CHECKS_HPP
#define FISHEYETRI_SRC_IO_FILE_CHECKS_HPP

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cv {
namespace fisheyetri {
namespace io {

/** Calibration files are a few KB; anything beyond this is refused before it is parsed (a
 * parser's memory grows with its input, and a wrong path can name a multi-GB log or image). */
constexpr std::uintmax_t kMaxCalibrationFileBytes = 16u << 20;

/** Throws cv::Exception(code) with the message "<where>: <path>: <what>". */
[[noreturn]] void fail(const char* where, const std::string& path, const std::string& what,
                       int code = Error::StsParseError);

/** A regular, readable file of at most kMaxCalibrationFileBytes; a directory, a FIFO or a device
 * (which could block the reader) is refused with a message saying what the path is. */
void requireReadable(const char* where, const std::string& path);

/** requireReadable, then the whole file as bytes. */
std::string readSmallFile(const char* where, const std::string& path);

/** A key that occurs twice in one map is ambiguous (parsers keep the first or the last one):
 * fails with "duplicate key 'k' in <inside>". */
void requireUniqueKeys(const std::vector<std::string>& keys, const char* where, const std::string& path,
                       const std::string& inside);

/** Nearest rotation of M (SVD polar factor); fails naming `key` when M is far from a rotation. */
Matx33d checkedRotation(const Matx33d& M, const char* where, const std::string& path, const std::string& key);

/** Rotation of the quaternion (qx, qy, qz, qw), normalized; fails naming `key` unless it is unit
 * to 1e-3. */
Matx33d checkedQuaternionRotation(double qx, double qy, double qz, double qw, const char* where,
                                  const std::string& path, const std::string& key);

/** An image side read from a file: an integer-valued number in [0, 1e6] (a larger one would not
 * fit an int; found by fuzzing: 9.7e105); fails naming `key` otherwise. */
int checkedImageSide(double v, const char* where, const std::string& path, const std::string& key);

}  // namespace io
}  // namespace fisheyetri
}  // namespace cv

#endif
