// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_CALIBRATION_IO_HPP
#define OPENCV_FISHEYETRI_CALIBRATION_IO_HPP

#include <string>
#include <vector>

#include "opencv2/fisheyetri/camera.hpp"

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief Reads a cv::omnidir calibration written with cv::FileStorage (XML, YAML or JSON).
 *
 * Keys (those of OpenCV's calibration samples):
 * - `camera_matrix` (3x3, required), `distortion_coefficients` (4 elements k1 k2 p1 p2, required),
 *   `xi` (a real or a 1x1 matrix, required);
 * - `image_width`, `image_height` (optional integers; the cameras' imageSize);
 * - the per-view extrinsics (board/world -> camera), optional, either `extrinsic_parameters`
 *   (N x 6, one row rvec then tvec per view, as OpenCV's calibration sample writes) or `rvecs` and
 *   `tvecs` (N x 3 each, or N x 1 three-channel); `extrinsic_parameters` wins when both exist.
 *
 * The format is picked from the file's start as cv::FileStorage picks it (`%YAML`, `{`, `<?xml`),
 * but the bytes are parsed by yaml-cpp, nlohmann-json and tinyxml2, never by cv::FileStorage
 * (whose OpenCV 4.6 parsers crash on some malformed files). Matrices are `!!opencv-matrix` /
 * `type_id="opencv-matrix"` maps of `rows`, `cols`, `dt` and `data` (checked against each other).
 * Compressed (.gz) files are not read. Limits: 16 MiB, 64 levels of nesting, 2^20 values.
 *
 * @return one Camera per view (sharing K, D, xi), or a single Camera with the identity pose when
 * the file has no extrinsics. Throws cv::Exception naming the file and the key on a missing file,
 * a missing required key, or a malformed value.
 */
CV_EXPORTS std::vector<Camera> readOmnidirCalibration(const std::string& path);

/** @brief Writes cameras sharing one set of intrinsics in the layout readOmnidirCalibration reads.
 *
 * Writes `camera_matrix`, `distortion_coefficients` (1x4), `xi` (real), `image_width` and
 * `image_height` (when the image size is known), `nFrames` and `extrinsic_parameters` (N x 6, rvec
 * then tvec of every camera). The format follows the extension (.xml, .yml/.yaml, .json).
 * Throws cv::Exception when cameras is empty, when the cameras do not share K, D, xi and image
 * size, or when the file cannot be written.
 */
CV_EXPORTS void writeOmnidirCalibration(const std::string& path, const std::vector<Camera>& cameras);

/** @brief Reads a Kalibr camchain YAML (`cam0`, `cam1`, ... in order) into cameras.
 *
 * Each `camN` needs `camera_model` (`omni`: `intrinsics: [xi, fu, fv, pu, pv]`; `pinhole`:
 * `[fu, fv, pu, pv]`, i.e. xi = 0, which is the same model exactly), `distortion_model`
 * (`radtan`: `distortion_coeffs: [k1, k2, r1, r2]` = cv::omnidir's (k1, k2, p1, p2); or `none`),
 * optional `resolution: [width, height]`, and for N > 0 `T_cn_cnm1` (4x4, maps points of camera
 * N-1 to camera N). The chain is composed so that camera 0 is the world frame:
 * T_cN_world = T_cn_cnm1(N) * T_c(N-1)_world. Other camera or distortion models (e.g. `eucm`,
 * `ds`, `equidistant`, `fov`) raise a cv::Exception saying so; so do a missing file or key.
 * Parsed with yaml-cpp.
 */
CV_EXPORTS std::vector<Camera> readKalibrCamchain(const std::string& path);

/** @brief Reads the intrinsics of one Kalibr camera entry (any top-level key) with the identity
 * pose; the same model rules as readKalibrCamchain. For files that are not a complete chain. */
CV_EXPORTS Camera readKalibrCamera(const std::string& path, const std::string& key);

/** @brief Reads a basalt calibration JSON (`value0`) into cameras; the world frame is the IMU.
 *
 * `value0.intrinsics[k]` has `camera_type` and `intrinsics`; `value0.T_imu_cam[k]` is
 * (px, py, pz, qx, qy, qz, qw), camera -> IMU (inverted to world -> camera here);
 * `value0.resolution[k]` is [width, height] (optional). Only models that map exactly to the unified
 * model are accepted:
 * - `ucm` (fx, fy, cx, cy, alpha), 0 <= alpha < 1: xi = alpha / (1 - alpha), f_unified = f / (1 - alpha);
 * - `eucm` with beta = 1 (the same as ucm);
 * - `ds` with alpha = 0 and xi >= 0: xi = the DS xi, same fx, fy;
 * - `pinhole` (fx, fy, cx, cy): xi = 0.
 * Anything else raises a cv::Exception naming the camera, model and offending parameter (e.g.
 * "camera 0 is 'ds' with alpha = 0.567; only alpha = 0 maps exactly to the unified model").
 * Parsed with nlohmann-json.
 */
CV_EXPORTS std::vector<Camera> readBasaltCalibration(const std::string& path);

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
