// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_CALIBRATION_IO_HPP
#define OPENCV_FISHEYETRI_CALIBRATION_IO_HPP

#include <map>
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

/** @brief Reads the calibration of cv::calibrateCamera or cv::fisheye::calibrate saved with
 * cv::FileStorage (OpenCV's calibration samples: `camera_matrix`, `distortion_coefficients`, optional
 * `fisheye_model` 0/1, `image_width`, `image_height`, per-view extrinsics as in
 * readOmnidirCalibration; `K` and `D` are accepted for camera_matrix and distortion_coefficients).
 *
 * The model follows the coefficient count (OpenCV's order k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4 [tauX tauY]]]]):
 * | distortion_coefficients | CameraModel |
 * |---|---|
 * | 4 (k1 k2 p1 p2), cv::calibrateCamera | MODEL_OPENCV |
 * | 5 (+ k3) or 8 (+ k4 k5 k6) | MODEL_FULL_OPENCV (the missing k4..k6 zero) |
 * | 12 or 14 with the thin-prism (s1..s4) and tilt (tauX, tauY) terms zero | MODEL_FULL_OPENCV |
 * | 4 (k1 k2 k3 k4), cv::fisheye | MODEL_OPENCV_FISHEYE |
 * A file with `xi` is a cv::omnidir calibration and reads as readOmnidirCalibration reads it.
 *
 * @param path the file (XML, YAML or JSON; parsed as readOmnidirCalibration parses).
 * @param lens "auto": `fisheye_model` decides when present, else the count (4 values without
 * fisheye_model are ambiguous and refused, naming both readings); "perspective": cv::calibrateCamera's
 * model; "fisheye": cv::fisheye's (4 values). A lens that contradicts the file's fisheye_model is refused.
 * @return one Camera per view, or one with the identity pose. Throws cv::Exception naming the file and
 * the key: nonzero thin-prism or tilt terms (named, e.g. "the thin-prism term s1 = 0.001"), another
 * count, a skew in K, a missing key.
 */
CV_EXPORTS std::vector<Camera> readOpenCVCalibration(const std::string& path, const String& lens = "auto");

/** @brief Writes cameras sharing one set of intrinsics in the layout readOmnidirCalibration reads.
 *
 * Writes `camera_matrix`, `distortion_coefficients` (1x4), `xi` (real), `image_width` and
 * `image_height` (when the image size is known), `nFrames` and `extrinsic_parameters` (N x 6, rvec
 * then tvec of every camera). The format follows the extension (.xml, .yml/.yaml, .json).
 * Throws cv::Exception when cameras is empty, when a camera is not MODEL_UNIFIED (the format holds
 * K, D and xi only), when the cameras do not share K, D, xi and image size, or when the file
 * cannot be written.
 */
CV_EXPORTS void writeOmnidirCalibration(const std::string& path, const std::vector<Camera>& cameras);

/** @brief Reads a Kalibr camchain YAML (`cam0`, `cam1`, ... in order) into cameras.
 *
 * Each `camN` needs `camera_model`, `intrinsics`, `distortion_model`, `distortion_coeffs` (unless
 * the distortion is `none`), optional `resolution: [width, height]`, and for N > 0 its pose: `T_cn_cnm1`
 * (maps points of camera N-1 to camera N; Kalibr's chain), or an IMU transform on both camN and cam0:
 * `T_cam_imu` (IMU -> camera, Kalibr's camchain-imucam) or `T_imu_cam` (camera -> IMU, OpenVINS's
 * `kalibr_imucam_chain.yaml`, often without T_cn_cnm1). Every transform is 4x4, given as 4 rows of 4
 * numbers or as 16 numbers in one list (row-major), with the last row [0, 0, 0, 1]. Transforms given
 * twice (T_cam_imu and T_imu_cam of one camera; T_cn_cnm1 and the IMU transforms) must agree to
 * 1e-3 rad and 1 mm + 0.1% of the translation, else a cv::Exception says by how much they differ.
 * Kalibr's pairs map exactly to these models (Kalibr's
 * intrinsics orders differ from ours):
 * | camera_model, intrinsics | distortion_model, distortion_coeffs | CameraModel |
 * |---|---|---|
 * | `pinhole` [fu fv pu pv] | `radtan` [k1 k2 r1 r2] | MODEL_OPENCV |
 * | `pinhole` | `equidistant` [k1 k2 k3 k4] | MODEL_OPENCV_FISHEYE |
 * | `pinhole` | `fov` [w] | MODEL_FOV |
 * | `pinhole` | `none` | MODEL_PINHOLE |
 * | `omni` [xi fu fv pu pv] | `radtan` or `none` | MODEL_UNIFIED |
 * | `ds` [xi alpha fu fv pu pv] | `none` | MODEL_DOUBLE_SPHERE |
 * | `eucm` [alpha beta fu fv pu pv] | `none` | MODEL_EUCM |
 *
 * The chain is composed so that camera 0 is the world frame: T_cN_world = T_cn_cnm1(N) * T_c(N-1)_world,
 * or T_cN_world = T_cN_imu * T_c0_imu^-1 from the IMU transforms (readKalibrCamchainInFrame gives the
 * IMU's frame instead). Other models or pairs, a missing file or key, and invalid values raise a
 * cv::Exception naming the file and the key. Parsed with yaml-cpp.
 */
CV_EXPORTS std::vector<Camera> readKalibrCamchain(const std::string& path);

/** @brief readKalibrCamchain with a choice of world frame.
 * @param path the camchain YAML.
 * @param worldFrame "cam0" (camera 0's frame: what readKalibrCamchain gives) or "imu" (the IMU's
 * frame, as basalt's and OpenVINS's poses are: T_cN_world = T_cN_imu; needs T_cam_imu or T_imu_cam on
 * cam0, the other cameras may chain from it by T_cn_cnm1).
 */
CV_EXPORTS std::vector<Camera> readKalibrCamchainInFrame(const std::string& path, const String& worldFrame);

/** @brief Reads the intrinsics of one Kalibr camera entry (any top-level key) with the identity
 * pose; the same model rules as readKalibrCamchain. For files that are not a complete chain. */
CV_EXPORTS Camera readKalibrCamera(const std::string& path, const std::string& key);

/** @brief Reads a basalt calibration JSON (`value0`) into cameras; the world frame is the IMU.
 *
 * `value0.intrinsics[k]` has `camera_type` and `intrinsics` (named parameters); `value0.T_imu_cam[k]`
 * is (px, py, pz, qx, qy, qz, qw), camera -> IMU (inverted to world -> camera here);
 * `value0.resolution[k]` is [width, height] (optional). The camera types:
 * `pinhole` (fx fy cx cy): MODEL_PINHOLE; `ucm` (+ alpha): MODEL_UCM; `eucm` (+ alpha beta): MODEL_EUCM;
 * `ds` (+ xi alpha): MODEL_DOUBLE_SPHERE; `kb4` (+ k1 k2 k3 k4): MODEL_OPENCV_FISHEYE; `fov` (+ w):
 * MODEL_FOV. Another type, a missing key or an invalid value raises a cv::Exception naming the file
 * and the key (e.g. "value0.intrinsics[0].intrinsics: missing key 'alpha'"). Parsed with nlohmann-json.
 */
CV_EXPORTS std::vector<Camera> readBasaltCalibration(const std::string& path);

/** @brief Reads COLMAP's `cameras.txt` (one camera per line, `CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]`,
 * `#` comments) or its binary `cameras.bin` (u64 count; per camera u32 CAMERA_ID, i32 MODEL_ID, u64
 * WIDTH, u64 HEIGHT, f64 PARAMS[]; little-endian), told apart by content: a file with NUL bytes is
 * read as cameras.bin when its count and records fill it exactly (or its name ends in `.bin`).
 *
 * COLMAP's models map exactly to ours: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV,
 * OPENCV_FISHEYE, FULL_OPENCV, FOV (omega = 0, COLMAP's pinhole limit, gives MODEL_PINHOLE), EUCM
 * (COLMAP id 16: fx fy cx cy alpha beta) and EQUIRECTANGULAR (w h) to the model of the same name;
 * SIMPLE_RADIAL_FISHEYE (f cx cy k), RADIAL_FISHEYE (f cx cy k1 k2), SIMPLE_FISHEYE (f cx cy) and
 * FISHEYE (fx fy cx cy) to MODEL_OPENCV_FISHEYE with the missing coefficients zero. THIN_PRISM_FISHEYE,
 * RAD_TAN_THIN_PRISM_FISHEYE, SIMPLE_DIVISION and DIVISION are refused (cv::Exception, StsNotImplemented).
 *
 * **Pixel convention.** COLMAP puts pixel centres at half-integers (the upper-left pixel's centre is
 * (0.5, 0.5)), fisheyetri and OpenCV at integers. The cameras returned have cx and cy moved by -0.5,
 * and COLMAP's observations (images.txt, the database's keypoints) must move the same way, by
 * colmapToOpenCVPixels; then projections agree with COLMAP's own. EQUIRECTANGULAR has the shift in
 * its formula (its params are unchanged). WIDTH x HEIGHT is the cameras' imageSize. The poses are
 * the identity (COLMAP keeps them per image, in images.txt).
 *
 * @return the cameras by COLMAP camera_id (ascending). Throws cv::Exception naming the file, the
 * line (cameras.bin: the record) and the field on a malformed line, a truncated or oversized binary, an unknown model, a wrong parameter count, a duplicate
 * CAMERA_ID or an invalid value, and when the file has no camera line.
 */
CV_EXPORTS std::map<int64, Camera> readColmapCameras(const std::string& path);

/** @brief readColmapCameras on the bytes of a `cameras.txt` or `cameras.bin` held in memory (no file is
 * read or written): the same rules, checks and messages, with `name` in the place of the path.
 * @param buffer the file's bytes (at most 16 MiB, as for a file).
 * @param name what the messages call the bytes, e.g. the path they were read from ("readColmapCameras:
 * <name>: line 4 ..."); a name ending in `.bin` reads bytes with NUL as cameras.bin as a path does.
 * @return the cameras by COLMAP camera_id (ascending), equal to readColmapCameras of a file with these bytes.
 */
CV_EXPORTS std::map<int64, Camera> readColmapCamerasFromBuffer(const std::string& buffer, const std::string& name);

/** @brief A COLMAP camera model (COLMAP's `src/colmap/sensor/models.h`) and the model it reads as here. */
struct CV_EXPORTS ColmapCameraModel {
    String name;    //!< COLMAP's MODEL name (cameras.txt), e.g. "OPENCV_FISHEYE"
    int id;         //!< COLMAP's MODEL_ID (cameras.bin)
    int numParams;  //!< the length of COLMAP's PARAMS[]
    int model;      //!< the CameraModel readColmapCameras gives it, or -1: no exact counterpart (refused)
};

/** @brief The table of COLMAP's camera models that readColmapCameras uses (one entry per MODEL_ID, 0 to
 * 17, ascending): names, ids, parameter counts, and the CameraModel of each (-1 for THIN_PRISM_FISHEYE,
 * RAD_TAN_THIN_PRISM_FISHEYE, SIMPLE_DIVISION and DIVISION, which are refused).
 */
CV_EXPORTS std::vector<ColmapCameraModel> colmapCameraModels();

/** @brief COLMAP pixels to fisheyetri's (OpenCV's) convention: subtracts 0.5 from both coordinates.
 * @param colmapPoints N pixels in COLMAP's convention: (N, 2) CV_32F/CV_64F, or N two-channel points
 * (e.g. std::vector<Point2d>).
 * @param imagePoints output, the same shape and type.
 */
CV_EXPORTS void colmapToOpenCVPixels(InputArray colmapPoints, OutputArray imagePoints);

/** @brief Reads a camodocal camera YAML (VINS-Mono, VINS-Fusion; written by cv::FileStorage, the
 * `%YAML:1.0` header is accepted) with the identity pose.
 *
 * `model_type` selects the model, `image_width` and `image_height` give the image size:
 * - `MEI`: `mirror_parameters` {xi}, `distortion_parameters` {k1 k2 p1 p2}, `projection_parameters`
 *   {gamma1 gamma2 u0 v0}: MODEL_UNIFIED (fx = gamma1, fy = gamma2, cx = u0, cy = v0);
 * - `KANNALA_BRANDT`: `projection_parameters` {k2 k3 k4 k5 mu mv u0 v0}: MODEL_OPENCV_FISHEYE with
 *   (fx fy cx cy k1 k2 k3 k4) = (mu mv u0 v0 k2 k3 k4 k5);
 * - `PINHOLE`: `distortion_parameters` {k1 k2 p1 p2}, `projection_parameters` {fx fy cx cy}: MODEL_OPENCV.
 * Another model_type (e.g. SCARAMUZZA), a missing file or key or an invalid value raises a
 * cv::Exception naming the file and the key. Parsed with yaml-cpp.
 */
CV_EXPORTS Camera readCamodocalCamera(const std::string& path);

/** @brief Reads a VINS-Fusion top-level config (e.g. its `euroc_stereo_imu_config.yaml`) into the rig.
 *
 * `camK_calib` (K = 0 .. num_of_cam - 1) names camera K's camodocal file (read by readCamodocalCamera),
 * relative to the config's folder (absolute names and '..' are refused); `body_T_camK` (a 4x4
 * opencv-matrix, camera K -> body/IMU) its pose, required when there are several cameras. The world
 * frame is camera 0's: T_cK_world = body_T_camK^-1 * body_T_cam0. `num_of_cam` is optional (else the
 * camK_calib keys are counted). Errors name the config, the key, and the camera file's own error.
 */
CV_EXPORTS std::vector<Camera> readVinsFusionConfig(const std::string& path);

/** @brief The calibration format of a file, from its content: "basalt", "omnidir", "opencv", "kalibr",
 * "camodocal", "vins" (a VINS-Fusion config) or "colmap". The rule, on the first 64 KiB:
 * 1. a name ending in `.gz`: "omnidir" (cv::FileStorage reads it); bytes that are a COLMAP
 *    cameras.bin (a u64 count, then that many records of known MODEL_IDs filling the file): "colmap";
 * 2. JSON (the first non-blank character is `{`): "basalt" if it has the key `"value0"`, else "omnidir"
 *    (or "opencv", below) when it has the key `"camera_matrix"` or `"K"`; a JSON file with none of these
 *    keys is no calibration the readers know: a cv::Exception says "not valid JSON (<the parser's
 *    reason>)" when it does not parse (comments allowed, as cv::FileStorage writes them), else "JSON
 *    without 'value0' (basalt) or 'camera_matrix' (cv::omnidir)";
 * 3. XML (`<?xml` or `<opencv_storage>`): "omnidir";
 * 4. a top-level key `model_type:` (at the start of a line): "camodocal"; `cam0_calib:`: "vins";
 *    `camera_matrix:`: "omnidir";
 *    `cam<digits>:`: "kalibr" (a camchain);
 *    in XML, JSON and YAML, an "omnidir" file without an `xi` key (or a YAML file with top-level `K:`
 *    and `D:`) is "opencv" (cv::calibrateCamera / cv::fisheye, readOpenCVCalibration);
 * 5. the first line that is not blank or a `#` comment starts with an integer and an upper-case
 *    word (`1 OPENCV_FISHEYE ...`): "colmap" (cameras.txt).
 * Otherwise a cv::Exception naming the file; the file checks of every reader apply.
 */
CV_EXPORTS String detectCalibrationFormat(const std::string& path);

/** @brief Reads the cameras of any calibration file: detectCalibrationFormat, then that format's
 * reader (readBasaltCalibration, readOmnidirCalibration, readOpenCVCalibration with lens "auto",
 * readKalibrCamchain, readCamodocalCamera, readVinsFusionConfig, or readColmapCameras with the
 * cameras in camera_id order). Errors are those of the reader. readCamerasWithFormat(path, "auto", f)
 * is the same reading and says which format it was.
 */
CV_EXPORTS std::vector<Camera> readCameras(const std::string& path);

/** @brief readCameras with the format named or detected, reporting the format the file was read as (the
 * one dispatcher: the Python CLI's --camera-format goes through it).
 * @param path the calibration file.
 * @param format "auto" (detectCalibrationFormat decides, then readCameras(path)'s reader, so the cameras
 * are readCameras(path)'s) or the format to read it as: "omnidir", "opencv" (readOpenCVCalibration with
 * lens "perspective": 4 coefficients are k1 k2 p1 p2), "opencv-fisheye" (lens "fisheye": cv::fisheye's
 * k1..k4), "kalibr", "basalt", "colmap", "camodocal" or "vins". Detected "opencv" reads with lens "auto".
 * @param formatRead output: the format read as (the detected one for "auto", else `format`). It is set
 * before the reader runs: when the reader throws, it names the format whose reader failed; when the
 * detection throws (no rule applies), it is empty.
 * @return the cameras (as readCameras). Throws cv::Exception (StsBadArg) naming the format when it is
 * none of these; otherwise errors are those of detectCalibrationFormat and of the reader.
 */
CV_EXPORTS std::vector<Camera> readCamerasWithFormat(const std::string& path, const String& format, CV_OUT String& formatRead);

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
