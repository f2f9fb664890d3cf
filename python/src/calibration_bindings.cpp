// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Bindings of calibration_io.hpp: the cv::omnidir FileStorage reader and writer, the Kalibr,
// basalt, COLMAP (from a path or from bytes, and its model table) and camodocal readers, and the
// dispatcher readCameras (which reports the format it read). Paths are str or os.PathLike; the C++ readers'
// cv::Exception (missing file, missing key, a model that does not map exactly) becomes
// fisheyetri.error with the C++ message unchanged.
#include <map>

#include "convert.hpp"

#include "opencv2/fisheyetri/calibration_io.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;

namespace {

// str, bytes or os.PathLike -> a file system path (os.fsdecode, the same rule as open()).
std::string pathOf(py::handle obj, const char* where, const char* name) {
    if (!PyUnicode_Check(obj.ptr()) && !PyBytes_Check(obj.ptr()) && !py::hasattr(obj, "__fspath__"))
        fail(where, std::string(name) + " must be a str or os.PathLike, got " + typeName(obj));
    return py::module_::import("os").attr("fsdecode")(obj).cast<std::string>();
}

// A str argument; `hint` (e.g. " ('cam0' or 'imu')") follows "must be a str" in the refusal.
std::string strOf(py::handle obj, const char* where, const char* name, const char* hint = "") {
    if (!PyUnicode_Check(obj.ptr())) fail(where, std::string(name) + " must be a str" + hint + ", got " + typeName(obj));
    return obj.cast<std::string>();
}

// A COLMAP reader's cameras by CAMERA_ID as a dict (ascending CAMERA_ID, the map's order).
py::dict camerasById(const std::map<int64, ft::Camera>& cams) {
    py::dict out;
    for (const auto& kv : cams) out[py::int_(kv.first)] = py::cast(kv.second);
    return out;
}

// cv::FileStorage files: the cv::omnidir reader and writer, the cv::calibrateCamera / cv::fisheye reader.
void bindFileStorage(py::module_& m) {
    m.def(
        "readOmnidirCalibration",
        [](py::handle path) {
            const std::string p = pathOf(path, "readOmnidirCalibration", "path");
            py::gil_scoped_release release;
            return ft::readOmnidirCalibration(p);
        },
        py::arg("path"),
        "readOmnidirCalibration(path: PathLike) -> list[Camera]\n\n"
        "Reads a cv::omnidir calibration written with cv::FileStorage (.xml, .yml/.yaml or .json):\n"
        "camera_matrix, distortion_coefficients (k1, k2, p1, p2) and xi (required), image_width and\n"
        "image_height (optional), and the per-view extrinsics (board/world -> camera), either\n"
        "extrinsic_parameters (N x 6: rvec then tvec) or rvecs and tvecs.\n\n"
        "Returns one Camera per view (sharing K, D, xi), or one Camera with the identity pose when the\n"
        "file has no extrinsics. Raises fisheyetri.error naming the file and key on a missing file, a\n"
        "missing required key or a malformed value.");

    m.def(
        "readOpenCVCalibration",
        [](py::handle path, py::handle lens) {
            const std::string p = pathOf(path, "readOpenCVCalibration", "path");
            const std::string l = strOf(lens, "readOpenCVCalibration", "key");
            py::gil_scoped_release release;
            return ft::readOpenCVCalibration(p, l);
        },
        py::arg("path"), py::arg("lens") = "auto",
        "readOpenCVCalibration(path: PathLike, lens: str = 'auto') -> list[Camera]\n\n"
        "Reads a cv::calibrateCamera or cv::fisheye::calibrate calibration saved with cv::FileStorage\n"
        "(camera_matrix or K, distortion_coefficients or D, optional fisheye_model, image_width,\n"
        "image_height, extrinsics). 4 coefficients: MODEL_OPENCV (k1 k2 p1 p2) or, as cv::fisheye's,\n"
        "MODEL_OPENCV_FISHEYE; 5 or 8: MODEL_FULL_OPENCV; 12 or 14 only with zero thin-prism and tilt\n"
        "terms. lens: 'auto' (fisheye_model decides; 4 values without it are refused as ambiguous),\n"
        "'perspective' or 'fisheye'. A file with xi reads as readOmnidirCalibration.\n\n"
        "Raises fisheyetri.error naming the file, the key and the term at fault.");

    m.def(
        "writeOmnidirCalibration",
        [](py::handle path, py::handle cameras) {
            const std::string p = pathOf(path, "writeOmnidirCalibration", "path");
            const std::vector<ft::Camera> cams = camerasOf(cameras, "writeOmnidirCalibration", "cameras");
            py::gil_scoped_release release;
            ft::writeOmnidirCalibration(p, cams);
        },
        py::arg("path"), py::arg("cameras"),
        "writeOmnidirCalibration(path: PathLike, cameras: Sequence[Camera]) -> None\n\n"
        "Writes cameras sharing one set of intrinsics (K, D, xi, image size) in the layout\n"
        "readOmnidirCalibration reads: camera_matrix, distortion_coefficients, xi, image_width and\n"
        "image_height (when known), nFrames and extrinsic_parameters (rvec, tvec of every camera).\n"
        "The format follows the extension (.xml, .yml/.yaml, .json).\n\n"
        "Raises fisheyetri.error when cameras is empty, when they do not share their intrinsics, or\n"
        "when the file cannot be written.");
}

// Kalibr camchains and camera entries, basalt calibration JSON.
void bindKalibrAndBasalt(py::module_& m) {
    m.def(
        "readKalibrCamchain",
        [](py::handle path, py::handle worldFrame) {
            const std::string p = pathOf(path, "readKalibrCamchain", "path");
            const std::string w = strOf(worldFrame, "readKalibrCamchain", "worldFrame", " ('cam0' or 'imu')");
            py::gil_scoped_release release;
            return ft::readKalibrCamchainInFrame(p, w);
        },
        py::arg("path"), py::arg("worldFrame") = "cam0",
        "readKalibrCamchain(path: PathLike, worldFrame: str = 'cam0') -> list[Camera]\n\n"
        "Reads a Kalibr camchain YAML (cam0, cam1, ... in order). Kalibr's models: pinhole-radtan\n"
        "(MODEL_OPENCV), pinhole-equidistant (MODEL_OPENCV_FISHEYE), pinhole-fov (MODEL_FOV), pinhole-none\n"
        "(MODEL_PINHOLE), omni-radtan and omni-none (MODEL_UNIFIED), ds-none (MODEL_DOUBLE_SPHERE),\n"
        "eucm-none (MODEL_EUCM), with Kalibr's intrinsics orders (ds: [xi, alpha, fu, fv, pu, pv], eucm:\n"
        "[alpha, beta, fu, fv, pu, pv], omni: [xi, fu, fv, pu, pv]); optional resolution [width, height];\n"
        "for N > 0 T_cn_cnm1 (maps points of camera N-1 to camera N), or T_cam_imu / T_imu_cam on camN\n"
        "and cam0 (OpenVINS); 4 rows of 4 numbers or 16 numbers row-major; transforms given twice must\n"
        "agree. worldFrame: 'cam0' (camera 0 is the world frame) or 'imu' (the IMU's frame, T_cN_world =\n"
        "T_cN_imu; needs cam0's T_cam_imu or T_imu_cam).\n\n"
        "Raises fisheyetri.error naming the file, the camera and the key on a missing file or key, and\n"
        "on another camera or distortion model.");

    m.def(
        "readKalibrCamera",
        [](py::handle path, py::handle key) {
            const std::string p = pathOf(path, "readKalibrCamera", "path");
            const std::string k = strOf(key, "readKalibrCamera", "key");
            py::gil_scoped_release release;
            return ft::readKalibrCamera(p, k);
        },
        py::arg("path"), py::arg("key"),
        "readKalibrCamera(path: PathLike, key: str) -> Camera\n\n"
        "Reads the intrinsics of one Kalibr camera entry (any top-level key, e.g. 'cam1') with the\n"
        "identity pose; the same model rules as readKalibrCamchain. Raises fisheyetri.error.");

    m.def(
        "readBasaltCalibration",
        [](py::handle path) {
            const std::string p = pathOf(path, "readBasaltCalibration", "path");
            py::gil_scoped_release release;
            return ft::readBasaltCalibration(p);
        },
        py::arg("path"),
        "readBasaltCalibration(path: PathLike) -> list[Camera]\n\n"
        "Reads a basalt calibration JSON (value0.intrinsics, value0.T_imu_cam, value0.resolution);\n"
        "the world frame is the IMU. camera_type 'pinhole', 'ucm', 'eucm', 'ds', 'kb4' (MODEL_OPENCV_FISHEYE)\n"
        "and 'fov' read as their models.\n\n"
        "Raises fisheyetri.error naming the file and the key on another type, a missing file or key, or\n"
        "an invalid parameter.");
}

// COLMAP's cameras.txt / cameras.bin by path, and its pixel convention.
void bindColmapFile(py::module_& m) {
    m.def(
        "readColmapCameras",
        [](py::handle path) {
            const std::string p = pathOf(path, "readColmapCameras", "path");
            std::map<int64, ft::Camera> cams;
            {
                py::gil_scoped_release release;
                cams = ft::readColmapCameras(p);
            }
            return camerasById(cams);
        },
        py::arg("path"),
        "readColmapCameras(path: PathLike) -> dict[int, Camera]\n\n"
        "Reads COLMAP's cameras.txt (CAMERA_ID MODEL WIDTH HEIGHT PARAMS[] per line): the cameras by\n"
        "camera_id, in ascending order, with the identity pose. Every COLMAP model with an exact\n"
        "counterpart (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, OPENCV_FISHEYE, FULL_OPENCV,\n"
        "FOV, SIMPLE_RADIAL_FISHEYE, RADIAL_FISHEYE, SIMPLE_FISHEYE, FISHEYE, EUCM, EQUIRECTANGULAR).\n"
        "COLMAP's pixel centres sit at half-integers: cx and cy are moved by -0.5, and COLMAP's\n"
        "observations must move the same way (colmapToOpenCVPixels).\n\n"
        "Raises fisheyetri.error naming the file, the line and the field.");

    m.def(
        "colmapToOpenCVPixels",
        [](py::handle points) {
            const cv::Mat uv = pointsMat(points, 2, "colmapToOpenCVPixels", "colmapPoints");
            cv::Mat out;
            ft::colmapToOpenCVPixels(uv, out);
            return doubleArray({uv.rows, 2}, uv.rows > 0 ? out.ptr<double>() : nullptr);
        },
        py::arg("colmapPoints"),
        "colmapToOpenCVPixels(colmapPoints: ArrayLike) -> NDArray[float64]\n\n"
        "COLMAP pixels (centres at half-integers) in fisheyetri's convention (centres at integers):\n"
        "colmapPoints - 0.5, as an (N, 2) float64 array. colmapPoints: (N, 2) or (N, 1, 2).");
}

// camodocal camera YAML and VINS-Fusion configs.
void bindCamodocal(py::module_& m) {
    m.def(
        "readCamodocalCamera",
        [](py::handle path) {
            const std::string p = pathOf(path, "readCamodocalCamera", "path");
            py::gil_scoped_release release;
            return ft::readCamodocalCamera(p);
        },
        py::arg("path"),
        "readCamodocalCamera(path: PathLike) -> Camera\n\n"
        "Reads a camodocal camera YAML (VINS-Mono, VINS-Fusion) with the identity pose: model_type MEI\n"
        "(MODEL_UNIFIED: gamma1 gamma2 u0 v0, xi, k1 k2 p1 p2), KANNALA_BRANDT (MODEL_OPENCV_FISHEYE: mu mv\n"
        "u0 v0, k2 k3 k4 k5) or PINHOLE (MODEL_OPENCV). Raises fisheyetri.error naming the file and the key.");

    m.def(
        "readVinsFusionConfig",
        [](py::handle path) {
            const std::string p = pathOf(path, "readVinsFusionConfig", "path");
            py::gil_scoped_release release;
            return ft::readVinsFusionConfig(p);
        },
        py::arg("path"),
        "readVinsFusionConfig(path: PathLike) -> list[Camera]\n\n"
        "Reads a VINS-Fusion top-level config: camK_calib names camera K's camodocal file (relative to\n"
        "the config's folder), body_T_camK its pose (camera -> body). Camera 0 is the world frame.\n"
        "Raises fisheyetri.error naming the config, the key and the camera file's own error.");
}

// The format detection and the one dispatcher readCameras.
void bindDispatcher(py::module_& m) {
    m.def(
        "detectCalibrationFormat",
        [](py::handle path) {
            const std::string p = pathOf(path, "detectCalibrationFormat", "path");
            py::gil_scoped_release release;
            return std::string(ft::detectCalibrationFormat(p));
        },
        py::arg("path"),
        "detectCalibrationFormat(path: PathLike) -> str\n\n"
        "The format of a calibration file from its content: 'basalt', 'omnidir', 'kalibr', 'camodocal' or\n"
        "'colmap' (the rule: calibration_io.hpp). Raises fisheyetri.error when no rule applies.");

    m.def(
        "readCameras",
        [](py::handle path, py::handle format, bool returnFormat) -> py::object {
            const std::string p = pathOf(path, "readCameras", "path");
            const std::string f = strOf(format, "readCameras", "format", " ('auto', 'omnidir', 'opencv', ...)");
            cv::String read;
            std::vector<ft::Camera> cams;
            try {
                py::gil_scoped_release release;
                cams = ft::readCamerasWithFormat(p, f, read);
            } catch (const cv::Exception& e) {
                raiseError(e);  // fisheyetri.error, plus the format whose reader failed ("" : none detected)
                py::error_already_set err;
                err.value().attr("format") = py::str(read);
                throw err;
            }
            if (!returnFormat) return py::cast(cams);
            return py::make_tuple(cams, py::str(read));
        },
        py::arg("path"), py::arg("format") = "auto", py::arg("return_format") = false,
        "readCameras(path: PathLike, format: str = 'auto', return_format: Literal[False] = False) -> list[Camera]\n"
        "readCameras(path: PathLike, format: str = 'auto', *, return_format: Literal[True]) -> tuple[list[Camera], str]\n"
        "readCameras(path: PathLike, format: str, return_format: Literal[True]) -> tuple[list[Camera], str]\n"
        "readCameras(path: PathLike, format: str = 'auto', return_format: bool = False) -> list[Camera] | "
        "tuple[list[Camera], str]\n\n"
        "Reads the cameras of any calibration file: detectCalibrationFormat, then that format's reader\n"
        "(a COLMAP cameras.txt gives its cameras in camera_id order). format: 'auto' (detected) or the\n"
        "format to read it as: 'omnidir', 'opencv' (readOpenCVCalibration with lens 'perspective'),\n"
        "'opencv-fisheye' (lens 'fisheye'), 'kalibr', 'basalt', 'colmap', 'camodocal' or 'vins'; a detected\n"
        "'opencv' reads with lens 'auto'. return_format=True: returns (cameras, the format read as).\n\n"
        "Raises fisheyetri.error; its attribute format names the format whose reader failed ('' when no\n"
        "format was detected).");
}

// COLMAP cameras from bytes in memory, and COLMAP's model table.
void bindColmapMemory(py::module_& m) {
    m.def(
        "readColmapCamerasFromBuffer",
        [](py::handle buffer, py::handle name) {
            if (!PyBytes_Check(buffer.ptr()) && !PyByteArray_Check(buffer.ptr()) && !PyMemoryView_Check(buffer.ptr()))
                fail("readColmapCamerasFromBuffer", "buffer must be bytes, bytearray or memoryview, got " + typeName(buffer));
            const std::string n = pathOf(name, "readColmapCamerasFromBuffer", "name");
            const py::object raw = PyBytes_Check(buffer.ptr()) ? py::reinterpret_borrow<py::object>(buffer)
                                                                : py::module_::import("builtins").attr("bytes")(buffer);
            const std::string bytes = raw.cast<std::string>();
            std::map<int64, ft::Camera> cams;
            {
                py::gil_scoped_release release;
                cams = ft::readColmapCamerasFromBuffer(bytes, n);
            }
            return camerasById(cams);
        },
        py::arg("buffer"), py::arg("name") = "<buffer>",
        "readColmapCamerasFromBuffer(buffer: bytes | bytearray | memoryview, name: PathLike = '<buffer>') -> dict[int, Camera]\n\n"
        "readColmapCameras on the bytes of a cameras.txt or cameras.bin held in memory (no file is read or\n"
        "written): the same cameras, checks and messages, with name where the path would be (a name\n"
        "ending in .bin reads bytes with NUL as cameras.bin, as a path does). At most 16 MiB.\n\n"
        "Raises fisheyetri.error naming name, the line (record) and the field.");

    m.def(
        "colmapCameraModels",
        []() {
            py::list out;
            for (const ft::ColmapCameraModel& c : ft::colmapCameraModels())
                out.append(py::make_tuple(c.id, c.name, c.numParams,
                                          c.model < 0 ? py::object(py::none())
                                                      : py::object(py::str(ft::modelToString(
                                                            static_cast<ft::CameraModel>(c.model))))));
            return out;
        },
        "colmapCameraModels() -> list[tuple[int, str, int, str | None]]\n\n"
        "COLMAP's camera models as readColmapCameras reads them, by MODEL_ID (0 to 17, ascending): tuples\n"
        "(MODEL_ID, MODEL name, parameter count, the fisheyetri model it reads as, or None for the models\n"
        "without an exact counterpart, which are refused).");
}

}  // namespace

void bindCalibration(py::module_& m) {
    bindFileStorage(m);
    bindKalibrAndBasalt(m);
    bindColmapFile(m);
    bindCamodocal(m);
    bindDispatcher(m);
    bindColmapMemory(m);
}

}  // namespace fisheyetri_py
