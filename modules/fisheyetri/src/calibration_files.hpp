// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// What every calibration reader does with its path before parsing: errors that name the file,
// the regular-file and size checks, duplicate keys.
#ifndef FISHEYETRI_SRC_CALIBRATION_FILES_HPP
#define FISHEYETRI_SRC_CALIBRATION_FILES_HPP

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cv {
namespace fisheyetri {
namespace detail {

// Calibration files are a few KB; anything beyond this is refused before it is parsed (a
// parser's memory grows with its input, and a wrong path can name a multi-GB log or image).
constexpr std::uintmax_t kMaxCalibrationFileBytes = 16u << 20;

/** Throws cv::Exception(code) with "where: path: what". */
[[noreturn]] void failFile(const char* where, const std::string& path, const std::string& what,
                           int code = Error::StsParseError);

/** A regular, readable file of at most kMaxCalibrationFileBytes; a directory, a FIFO or a device
 * (which could block the reader) is refused with a message saying what the path is. */
void requireReadable(const char* where, const std::string& path);

/** The whole file (after requireReadable). */
std::string readCalibrationBytes(const char* where, const std::string& path);

/** A key that occurs twice in one map is ambiguous (parsers keep the first or the last one). */
void requireUniqueKeys(const std::vector<std::string>& keys, const char* where, const std::string& path,
                       const std::string& inside);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
