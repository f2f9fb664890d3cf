// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Bindings of synthetic.hpp: SyntheticInstance, makeSyntheticInstance and perturbCalibration (the papers' protocol).
#include <cstdio>
#include <cstring>

#include "convert.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::SyntheticInstance;
using ft::SyntheticSettings;

namespace {

py::array_t<double> pixelsArray(const std::vector<cv::Vec2d>& pixels) {
    std::vector<double> flat;
    for (const auto& p : pixels) flat.insert(flat.end(), p.val, p.val + 2);
    return doubleArray({static_cast<py::ssize_t>(pixels.size()), 2}, flat.data());
}

std::vector<cv::Vec2d> pixelsOf(py::handle obj, const char* where, const char* name) {
    const cv::Mat m = pointsMat(obj, 2, where, name);
    std::vector<cv::Vec2d> out;
    for (int i = 0; i < m.rows; ++i) out.emplace_back(m.at<double>(i, 0), m.at<double>(i, 1));
    return out;
}

// makeSyntheticInstance's K: a 3x3 matrix with a Camera's checks (their message without "Camera: ").
cv::Matx33d sharedKOf(py::handle K, const char* where) {
    DoubleArray a = asDoubleArray(K, where, "K");
    if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
        fail(where, "K must be a 3x3 matrix, got shape " + shapeString(a));
    cv::Matx33d Km;
    std::memcpy(Km.val, a.data(), 9 * sizeof(double));
    try {  // the same checks as a Camera's K
        ft::Camera(Km, cv::noArray(), 0.0);
    } catch (const cv::Exception& e) {
        const std::string err = e.err.rfind("Camera: ", 0) == 0 ? e.err.substr(8) : e.err;
        fail(where, err);
    }
    return Km;
}

// makeSyntheticInstance's settings, each checked (in the order of the signature).
SyntheticSettings syntheticSettingsOf(py::handle numCameras, py::handle imageNoise, py::handle calibrationError,
                                      py::handle outlier, py::handle outlierNoise, py::handle sceneRadius, py::handle xi,
                                      py::handle K, py::handle maxRayAngleDeg, py::handle rotationPerturbation,
                                      py::handle seed) {
    const char* where = "makeSyntheticInstance";
    SyntheticSettings s;
    s.numCameras = asInt(numCameras, where, "numCameras");
    s.imageNoise = asDouble(imageNoise, where, "imageNoise");
    s.calibrationError = asDouble(calibrationError, where, "calibrationError");
    s.outlier = asBool(outlier, where, "outlier");
    s.outlierNoise = asDouble(outlierNoise, where, "outlierNoise");
    s.sceneRadius = asDouble(sceneRadius, where, "sceneRadius");
    s.xi = asDouble(xi, where, "xi");
    if (!K.is_none()) s.K = sharedKOf(K, where);
    s.maxRayAngleDeg = asDouble(maxRayAngleDeg, where, "maxRayAngleDeg");
    s.rotationPerturbation = asInt(rotationPerturbation, where, "rotationPerturbation");
    s.seed = asUInt64(seed, where, "seed");
    return s;
}

// SyntheticInstance: read-only attributes, repr, pickling.
void bindSyntheticInstance(py::module_& m) {
    py::class_<SyntheticInstance> cls(
        m, "SyntheticInstance",
        "One vision system of the synthetic protocol (Chesi 2014 Sec. IV-A): the truth and what an\n"
        "estimator is given (read-only; picklable).\n\n"
        "point (3,): the true scene point; cameras: the estimated (calibration-corrupted) cameras;\n"
        "trueCameras: the true ones; imagePoints (n, 2): the noisy pixels given to the estimator;\n"
        "trueImagePoints (n, 2): the exact projections through the true cameras.");
    cls.def_property_readonly("point", [](const SyntheticInstance& s) { return vec3Array(s.point); },
                              "point -> ndarray (3,) float64: the true scene point (world).")
        .def_property_readonly("cameras", [](const SyntheticInstance& s) { return py::cast(s.cameras); },
                               "cameras -> list[Camera]: the estimated (calibration-corrupted) cameras.")
        .def_property_readonly("trueCameras", [](const SyntheticInstance& s) { return py::cast(s.trueCameras); },
                               "trueCameras -> list[Camera]: the true cameras.")
        .def_property_readonly("imagePoints", [](const SyntheticInstance& s) { return pixelsArray(s.imagePoints); },
                               "imagePoints -> ndarray (n, 2) float64: the noisy pixels given to the estimator.")
        .def_property_readonly("trueImagePoints", [](const SyntheticInstance& s) { return pixelsArray(s.trueImagePoints); },
                               "trueImagePoints -> ndarray (n, 2) float64: exact projections through the true cameras.")
        .def("__repr__",
             [](const SyntheticInstance& s) {
                 char buf[96];
                 std::snprintf(buf, sizeof(buf), "[%.10g, %.10g, %.10g]", s.point[0], s.point[1], s.point[2]);
                 return "fisheyetri.SyntheticInstance(point=" + std::string(buf) +
                        ", cameras=" + std::to_string(s.cameras.size()) + ")";
             })
        .def(py::pickle(
            [](const SyntheticInstance& s) {
                return py::make_tuple(vec3Array(s.point), py::cast(s.trueCameras), py::cast(s.cameras),
                                      pixelsArray(s.trueImagePoints), pixelsArray(s.imagePoints));
            },
            [](const py::tuple& t) {
                const char* where = "SyntheticInstance.__setstate__";
                if (t.size() != 5) fail(where, "state must be a 5-tuple");
                SyntheticInstance s;
                const std::vector<double> p = vectorOf(t[0], 3, where, "point");
                s.point = cv::Vec3d(p[0], p[1], p[2]);
                s.trueCameras = camerasOf(t[1], where, "trueCameras");
                s.cameras = camerasOf(t[2], where, "cameras");
                s.trueImagePoints = pixelsOf(t[3], where, "trueImagePoints");
                s.imagePoints = pixelsOf(t[4], where, "imagePoints");
                return s;
            }));
}

// makeSyntheticInstance: instance `index` of the protocol.
void bindMakeSyntheticInstance(py::module_& m) {
    const SyntheticSettings d;
    m.def(
        "makeSyntheticInstance",
        [](py::handle numCameras, py::handle imageNoise, py::handle calibrationError, py::handle outlier,
           py::handle outlierNoise, py::handle sceneRadius, py::handle xi, py::handle K, py::handle maxRayAngleDeg,
           py::handle rotationPerturbation, py::handle seed, py::handle index) {
            const char* where = "makeSyntheticInstance";
            const SyntheticSettings s = syntheticSettingsOf(numCameras, imageNoise, calibrationError, outlier, outlierNoise,
                                                            sceneRadius, xi, K, maxRayAngleDeg, rotationPerturbation, seed);
            const uint64_t k = asUInt64(index, where, "index");
            SyntheticInstance inst;
            {
                py::gil_scoped_release release;
                inst = ft::makeSyntheticInstance(s, k);
            }
            return inst;
        },
        py::kw_only(), py::arg("numCameras") = d.numCameras, py::arg("imageNoise") = d.imageNoise,
        py::arg("calibrationError") = d.calibrationError, py::arg("outlier") = d.outlier,
        py::arg("outlierNoise") = d.outlierNoise, py::arg("sceneRadius") = d.sceneRadius, py::arg("xi") = d.xi,
        py::arg("K") = py::none(), py::arg("maxRayAngleDeg") = d.maxRayAngleDeg,
        py::arg("rotationPerturbation") = d.rotationPerturbation, py::arg("seed") = d.seed, py::arg("index") = 0,
        "makeSyntheticInstance(*, numCameras: int = 4, imageNoise: float = 0.0, calibrationError: float = 0.0,\n"
        "    outlier: bool = False, outlierNoise: float = 100.0, sceneRadius: float = 100.0, xi: float = 0.5,\n"
        "    K: ArrayLike | None = None, maxRayAngleDeg: float = 90.0,\n"
        "    rotationPerturbation: int = ROTATION_ENTRIES_REORTHONORMALIZED, seed: int = 2014, index: int = 0)\n"
        "    -> SyntheticInstance\n\n"
        "Instance number `index` of the synthetic protocol of Chesi (TAC 2014 Sec. IV-A, MVA 2013 Sec. 3.1),\n"
        "deterministic in (settings, index) on every platform.\n\n"
        "numCameras: n >= 2 cameras. imageNoise: eta_IN, uniform pixel noise in [-eta, eta] per coordinate.\n"
        "calibrationError: eta_CE in percent, in [0, 100): multiplies xi, fx, fy, cx, cy, the centres and the\n"
        "orientations by factors in [1 - eta_CE/100, 1 + eta_CE/100]. outlier: camera 0 gets outlierNoise\n"
        "instead. sceneRadius: radius of the ball of points and centres. xi, K: shared intrinsics (K None:\n"
        "[[300, 0, 600], [0, 200, 400], [0, 0, 1]]). maxRayAngleDeg: the point lies within this angle of\n"
        "every optical axis. rotationPerturbation: ROTATION_ENTRIES_REORTHONORMALIZED (TAC 2014) or\n"
        "ROTATION_ANGLES (MVA 2013). seed: base seed (0 <= seed < 2**64). index: the instance number.\n\n"
        "Raises fisheyetri.error on bad settings.");
}

// perturbCalibration: the protocol's calibration error applied to a given rig.
void bindPerturbCalibration(py::module_& m) {
    const SyntheticSettings d;
    m.def(
        "perturbCalibration",
        [](py::handle cameras, py::handle calibrationError, py::handle rotationPerturbation, py::handle seed,
           py::handle index, py::handle perturbSkew) {
            const char* where = "perturbCalibration";
            const std::vector<ft::Camera> cams = camerasOf(cameras, where, "cameras");
            const double e = asDouble(calibrationError, where, "calibrationError");
            const int rot = asInt(rotationPerturbation, where, "rotationPerturbation");
            const uint64_t s = asUInt64(seed, where, "seed"), k = asUInt64(index, where, "index");
            const bool skew = asBool(perturbSkew, where, "perturbSkew");
            std::vector<ft::Camera> out;
            {
                py::gil_scoped_release release;
                out = ft::perturbCalibration(cams, e, rot, s, k, skew);
            }
            return out;
        },
        py::arg("cameras"), py::arg("calibrationError"), py::kw_only(),
        py::arg("rotationPerturbation") = static_cast<int>(ft::ROTATION_ENTRIES_REORTHONORMALIZED),
        py::arg("seed") = d.seed, py::arg("index") = 0, py::arg("perturbSkew") = false,
        "perturbCalibration(cameras: Sequence[Camera], calibrationError: float, *,\n"
        "    rotationPerturbation: int = ROTATION_ENTRIES_REORTHONORMALIZED, seed: int = 2014, index: int = 0,\n"
        "    perturbSkew: bool = False) -> list[Camera]\n\n"
        "The synthetic protocol's calibration error applied to a rig (Chesi TAC 2014 Sec. IV-A, MVA 2013\n"
        "Sec. 3.1), deterministic in (cameras, settings, seed, index) on every platform.\n\n"
        "cameras: n >= 1 true cameras. calibrationError: eta_CE in percent, in [0, 100): fx, fy, cx, cy (and the\n"
        "skew K[0, 1] when perturbSkew), xi, each centre entry and the orientation are multiplied by independent\n"
        "factors uniform in [1 - eta_CE/100, 1 + eta_CE/100]. rotationPerturbation: ROTATION_ENTRIES_REORTHONORMALIZED\n"
        "(every entry, then the nearest rotation; TAC 2014) or ROTATION_ANGLES (the rotation vector; MVA 2013).\n"
        "seed, index: the random stream (0 <= both < 2**64). D and imageSize are kept.\n\n"
        "Returns the n perturbed cameras in order. Raises fisheyetri.error on bad arguments.");
}

}  // namespace

void bindSynthetic(py::module_& m) {
    bindSyntheticInstance(m);
    bindMakeSyntheticInstance(m);
    bindPerturbCalibration(m);
}

}  // namespace fisheyetri_py
