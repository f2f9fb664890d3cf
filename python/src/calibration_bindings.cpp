// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Bindings of calibration_io.hpp: the cv::omnidir FileStorage reader and writer, the Kalibr
// camchain readers and the basalt JSON reader. Paths are str or os.PathLike; the C++ readers'
// cv::Exception (missing file, missing key, a model that does not map exactly) becomes
// fisheyetri.error with the C++ message unchanged.
#include "convert.hpp"

#include "opencv2/fisheyetri/calibration_io.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;

namespace {

// str, bytes or os.PathLike -> a file system path (os.fsdecode, the same rule as open()).
std::string pathOf(py::handle obj, const char* where, const char* name) {
    if (!PyUnicode_Check(obj.ptr()) && !PyBytes_Check(obj.ptr()) && !py::hasattr(obj, "__fspath__"))
        fail(where, std::string(name) + " must be a str or os.PathLike, got " +
                        std::string(py::str(py::type::of(obj).attr("__name__"))));
    return py::module_::import("os").attr("fsdecode")(obj).cast<std::string>();
}

std::string keyOf(py::handle obj, const char* where) {
    if (!PyUnicode_Check(obj.ptr()))
        fail(where, "key must be a str, got " + std::string(py::str(py::type::of(obj).attr("__name__"))));
    return obj.cast<std::string>();
}

}  // namespace

void bindCalibration(py::module_& m) {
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

    m.def(
        "readKalibrCamchain",
        [](py::handle path) {
            const std::string p = pathOf(path, "readKalibrCamchain", "path");
            py::gil_scoped_release release;
            return ft::readKalibrCamchain(p);
        },
        py::arg("path"),
        "readKalibrCamchain(path: PathLike) -> list[Camera]\n\n"
        "Reads a Kalibr camchain YAML (cam0, cam1, ... in order). camera_model 'omni'\n"
        "(intrinsics [xi, fu, fv, pu, pv]) or 'pinhole' ([fu, fv, pu, pv], xi = 0); distortion_model\n"
        "'radtan' ([k1, k2, r1, r2]) or 'none'; optional resolution [width, height]; T_cn_cnm1 for\n"
        "N > 0 (maps points of camera N-1 to camera N). Camera 0 is the world frame.\n\n"
        "Raises fisheyetri.error naming the file, the camera and the key on a missing file or key, and\n"
        "on a camera or distortion model that does not map exactly to the unified model.");

    m.def(
        "readKalibrCamera",
        [](py::handle path, py::handle key) {
            const std::string p = pathOf(path, "readKalibrCamera", "path");
            const std::string k = keyOf(key, "readKalibrCamera");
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
        "the world frame is the IMU. Only models that map exactly to the unified model are accepted:\n"
        "'ucm', 'eucm' with beta = 1, 'ds' with alpha = 0, 'pinhole'.\n\n"
        "Raises fisheyetri.error naming the camera, the model and the offending parameter otherwise,\n"
        "and on a missing file or key.");
}

}  // namespace fisheyetri_py
