// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// COLMAP's binary cameras.bin, recognised by content (readColmapCameras and detectCalibrationFormat).
#ifndef FISHEYETRI_SRC_IO_COLMAP_BINARY_HPP
#define FISHEYETRI_SRC_IO_COLMAP_BINARY_HPP

#include <string>

namespace cv {
namespace fisheyetri {
namespace io {

/** The bytes are a COLMAP cameras.bin: a u64 count > 0, then that many records (u32 CAMERA_ID, i32
 * MODEL_ID of a COLMAP model, u64 WIDTH, u64 HEIGHT, the model's f64 PARAMS) ending at the last byte. */
bool looksLikeColmapCamerasBin(const std::string& bytes);

}  // namespace io
}  // namespace fisheyetri
}  // namespace cv

#endif
