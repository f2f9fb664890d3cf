// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Bindings of camera.hpp: Camera, projectPoints, liftPoints.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "convert.hpp"
#include "fields.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::Camera;

namespace {

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.6g", v);
    return buf;
}

template <int N>
std::string listOf(const double* v) {
    std::string s = "[";
    for (int i = 0; i < N; ++i) s += (i ? ", " : "") + fmt(v[i]);
    return s + "]";
}

// A model given as a name (case-insensitive) or a MODEL_* constant.
ft::CameraModel modelOf(py::handle model, const char* where) {
    if (PyUnicode_Check(model.ptr())) return ft::modelFromString(model.cast<std::string>());
    if (PyBool_Check(model.ptr()) || !PyLong_Check(model.ptr()))
        fail(where, "model must be a model name (str) or a MODEL_* constant (int), got " + typeName(model));
    const int code = asInt(model, where, "model");
    if (code < 0 || code > ft::MODEL_EQUIRECTANGULAR)
        fail(where, "model " + std::to_string(code) + " is not a MODEL_* constant (0.." +
                        std::to_string(static_cast<int>(ft::MODEL_EQUIRECTANGULAR)) + ")");
    return static_cast<ft::CameraModel>(code);
}

cv::Size sizeOf(py::handle imageSize, const char* where) {
    cv::Size size;
    if (!imageSize.is_none()) {
        if (!py::isinstance<py::sequence>(imageSize) || PyUnicode_Check(imageSize.ptr()) || py::len(imageSize) != 2)
            fail(where, "imageSize must be (width, height)");
        py::sequence s = py::reinterpret_borrow<py::sequence>(imageSize);
        size = cv::Size(asInt(s[0], where, "imageSize[0] (width)"), asInt(s[1], where, "imageSize[1] (height)"));
    }
    return size;
}

cv::Mat rotationOf(py::handle R, const char* where) {
    cv::Mat Rm;
    if (!R.is_none()) {
        DoubleArray a = asDoubleArray(R, where, "R");
        if (a.ndim() == 2 && a.shape(0) == 3 && a.shape(1) == 3) {
            Rm = cv::Mat(3, 3, CV_64F);
            std::memcpy(Rm.ptr<double>(), a.data(), 9 * sizeof(double));
        } else {
            Rm = cv::Mat(vectorOf(a, 3, where, "R (a 3x3 rotation or a Rodrigues vector)"), true);
        }
    }
    return Rm;
}

// t (3,) or None (zero).
cv::Mat translationOf(py::handle t, const char* where) {
    cv::Mat tm;
    if (!t.is_none()) tm = cv::Mat(vectorOf(t, 3, where, "t"), true);
    return tm;
}

Camera makeModelCamera(py::handle model, py::handle params, py::handle R, py::handle t, py::handle imageSize) {
    const char* where = "Camera";
    const ft::CameraModel m = modelOf(model, where);
    if (params.is_none()) fail(where, "params is required with model (the " + std::string(ft::modelToString(m)) + " parameters)");
    DoubleArray a = asDoubleArray(params, where, "params");
    int nonUnit = 0;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) nonUnit += a.shape(d) != 1;
    if (nonUnit > 1) fail(where, "params must be a vector, got shape " + shapeString(a));
    const std::vector<double> p(a.data(), a.data() + a.size());
    const cv::Mat tm = translationOf(t, where);
    return Camera(m, p, rotationOf(R, where), tm, sizeOf(imageSize, where));
}

Camera makeCamera(py::handle K, py::handle D, py::handle xi, py::handle R, py::handle t, py::handle imageSize,
                  py::handle model, py::handle params) {
    const char* where = "Camera";
    if (!model.is_none()) {
        const bool xiGiven = !(PyFloat_Check(xi.ptr()) && PyFloat_AsDouble(xi.ptr()) == 0.0);
        if (!K.is_none() || !D.is_none() || xiGiven)
            fail(where, "give either K, D, xi (the unified model) or model and params, not both");
        return makeModelCamera(model, params, R, t, imageSize);
    }
    if (!params.is_none()) fail(where, "params needs model (a model name or MODEL_* constant)");
    cv::Mat Km = cv::Mat::eye(3, 3, CV_64F);
    if (!K.is_none()) {
        DoubleArray a = asDoubleArray(K, where, "K");
        if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
            fail(where, "K must be a 3x3 matrix, got shape " + shapeString(a));
        std::memcpy(Km.ptr<double>(), a.data(), 9 * sizeof(double));
    }
    cv::Mat Dm;
    if (!D.is_none()) {
        DoubleArray a = asDoubleArray(D, where, "D");
        if (a.size() != 0) {
            const std::vector<double> d = vectorOf(a, 4, where, "D (k1, k2, p1, p2)");
            Dm = cv::Mat(d, true);
        }
    }
    const double xiValue = asDouble(xi, where, "xi");
    const cv::Mat tm = translationOf(t, where);
    return Camera(Km, Dm, xiValue, rotationOf(R, where), tm, sizeOf(imageSize, where));
}

py::list pyList(const double* v, int n) {
    py::list l;
    for (int i = 0; i < n; ++i) l.append(v[i]);
    return l;
}

// Version 3 (kCameraStateVersion): {"version": 3, "fields": {model, params, R, t, imageSize}},
// every model alike: params is the camera's parameter vector as Camera(model, params) takes it
// (a UNIFIED camera's skew of K follows its nine parameters).
constexpr int kCameraStateVersion = 3;

py::object cameraState(const Camera& c) {
    py::dict fields;
    std::vector<double> p = c.params();
    if (c.K()(0, 1) != 0.0) p.push_back(c.K()(0, 1));  // the skew: only UNIFIED cameras have one
    fields["model"] = std::string(ft::modelToString(c.model()));
    fields["params"] = pyList(p.data(), static_cast<int>(p.size()));
    fields["R"] = pyList(c.R_cam_from_world.val, 9);
    fields["t"] = pyList(c.t_cam_from_world.val, 3);
    fields["imageSize"] = py::make_tuple(c.imageSize.width, c.imageSize.height);
    py::dict state;
    state["version"] = kCameraStateVersion;
    state["fields"] = fields;
    return std::move(state);
}

cv::Mat rowMajor3x3(const std::vector<double>& v) { return cv::Mat(3, 3, CV_64F, const_cast<double*>(v.data())).clone(); }

// Version 1 (fisheyetri <= the lens-models issue): the 6-tuple (K, D, xi, R, t, imageSize) of a
// unified camera. Restored bit for bit (R as the stored matrix, no Rodrigues round trip) through
// the (K, D, xi) constructor, which validates.
Camera cameraFromTupleState(const py::tuple& s) {
    const char* where = "Camera.__setstate__";
    if (s.size() != 6) fail(where, "a version-1 state must be a 6-tuple");
    const std::vector<double> K = vectorOf(s[0], 9, where, "K");
    const std::vector<double> D = vectorOf(s[1], 4, where, "D");
    const std::vector<double> R = vectorOf(s[3], 9, where, "R");
    const std::vector<double> t = vectorOf(s[4], 3, where, "t");
    const double xi = asDouble(s[2], where, "xi");
    py::tuple size = s[5].cast<py::tuple>();
    if (size.size() != 2) fail(where, "imageSize must be a pair");
    const cv::Size imageSize(asInt(size[0], where, "imageSize"), asInt(size[1], where, "imageSize"));
    return Camera(rowMajor3x3(K), cv::Mat(D, true), xi, rowMajor3x3(R), cv::Mat(t, true), imageSize);
}

Camera cameraFromState(const py::object& state) {
    const char* where = "Camera.__setstate__";
    if (py::isinstance<py::tuple>(state)) return cameraFromTupleState(state.cast<py::tuple>());
    if (!py::isinstance<py::dict>(state)) fail(where, "state must be a dict (versions 2, 3) or a 6-tuple (version 1)");
    const py::dict d = state.cast<py::dict>();
    if (!d.contains("version") || !d.contains("fields")) fail(where, "state must have the keys 'version' and 'fields'");
    const int version = asInt(d["version"], where, "version");
    if (version != 2 && version != kCameraStateVersion)
        fail(where, "state version " + std::to_string(version) + " is not supported (this fisheyetri reads versions 1 to " +
                        std::to_string(kCameraStateVersion) + ")");
    if (!py::isinstance<py::dict>(d["fields"])) fail(where, "state['fields'] must be a dict");
    const py::dict f = d["fields"].cast<py::dict>();
    for (const char* key : {"model", "params", "skew", "R", "t", "imageSize"})
        if (!f.contains(key) && (version == 2 || std::string(key) != "skew"))
            fail(where, std::string("state['fields'] has no '") + key + "'");
    const ft::CameraModel model = modelOf(f["model"], where);
    const std::vector<double> R = vectorOf(f["R"], 9, where, "R");
    const std::vector<double> t = vectorOf(f["t"], 3, where, "t");
    const cv::Size size = sizeOf(f["imageSize"], where);
    const DoubleArray pa = asDoubleArray(f["params"], where, "params");
    std::vector<double> p(pa.data(), pa.data() + pa.size());
    // Version 2 kept a UNIFIED camera's skew in a field of its own (0 for the other models).
    const double skew = version == 2 ? asDouble(f["skew"], where, "skew") : 0.0;
    if (skew != 0.0) p.push_back(skew);
    return Camera(model, p, rowMajor3x3(R), cv::Mat(t, true), size);
}

bool sameCamera(const Camera& a, const Camera& b) {
    return a.model() == b.model() && a.params() == b.params() && a.K() == b.K() && a.D() == b.D() && a.xi() == b.xi() && a.R_cam_from_world == b.R_cam_from_world &&
           a.t_cam_from_world == b.t_cam_from_world && a.imageSize == b.imageSize;
}

// ", imageSize=(w, h)" when the size is known, else "".
std::string sizeSuffix(const Camera& c) {
    if (c.imageSize.area() <= 0) return "";
    return ", imageSize=(" + std::to_string(c.imageSize.width) + ", " + std::to_string(c.imageSize.height) + ")";
}

std::string cameraRepr(const Camera& c) {
    const cv::Vec3d center = c.center();
    if (c.model() != ft::MODEL_UNIFIED) {
        const std::vector<double> p = c.params();
        std::string s = "fisheyetri.Camera(model='" + std::string(ft::modelToString(c.model())) + "', params=[";
        for (size_t i = 0; i < p.size(); ++i) s += (i ? ", " : "") + fmt(p[i]);
        s += "], rvec=" + listOf<3>(c.rvec().val) + ", t=" + listOf<3>(c.t_cam_from_world.val) + ", center=" + listOf<3>(center.val);
        return s + sizeSuffix(c) + ")";
    }
    const cv::Matx33d K = c.K();
    std::string s = "fisheyetri.Camera(fx=" + fmt(K(0, 0)) + ", fy=" + fmt(K(1, 1)) + ", skew=" + fmt(K(0, 1)) +
                    ", cx=" + fmt(K(0, 2)) + ", cy=" + fmt(K(1, 2)) + ", D=" + listOf<4>(c.D().val) +
                    ", xi=" + fmt(c.xi()) + ", rvec=" + listOf<3>(c.rvec().val) + ", t=" + listOf<3>(c.t_cam_from_world.val) +
                    ", center=" + listOf<3>(center.val);
    return s + sizeSuffix(c) + ")";
}

// (N, 2) pixels (or (N, 3) bearings) from the (N, 1) 2- or 3-channel Mat the C++ functions return.
py::array_t<double> rowsOf(const cv::Mat& m, py::ssize_t n, int dims) {
    CV_Assert(m.empty() || (m.isContinuous() && m.depth() == CV_64F && static_cast<py::ssize_t>(m.total()) == n));
    return doubleArray({n, dims}, n > 0 ? m.ptr<double>() : nullptr);
}

py::object pointsOut(const cv::Mat& values, const cv::Mat& status, py::ssize_t n, int dims, bool returnStatus) {
    py::array_t<double> out = rowsOf(values, n, dims);
    if (!returnStatus) return std::move(out);
    return py::make_tuple(out, intArray({n}, n > 0 ? status.ptr<int>() : nullptr));
}

// projectPoints and liftPoints: the camera and the (N, inDims) points checked, fn(points, camera,
// out, status) without the GIL, the (N, outDims) result (and the status when asked).
template <class Fn>
py::object mapPoints(py::handle points, py::handle camera, py::handle returnStatus, const char* where,
                     const char* pointsName, int inDims, int outDims, Fn fn) {
    if (!py::isinstance<Camera>(camera)) fail(where, "camera must be a fisheyetri.Camera");
    const Camera cam = camera.cast<Camera>();
    const cv::Mat in = pointsMat(points, inDims, where, pointsName);
    const bool wantStatus = asBool(returnStatus, where, "return_status");
    cv::Mat out, status;
    {
        py::gil_scoped_release release;
        fn(in, cam, out, status);
    }
    return pointsOut(out, status, in.rows, outDims, wantStatus);
}

// Camera: the class and its constructor (the (K, D, xi) and the (model, params) forms).
py::class_<Camera> bindCameraClass(py::module_& m) {
    py::class_<Camera> cls(m, "Camera",
                       "A calibrated central camera: a lens model (the unified (Mei) model of cv::omnidir by default,\n"
                       "or any MODEL_*: Camera(model=..., params=...)), its parameters and its pose.\n\n"
                       "A world point X goes to the camera frame, X_cam = R @ X + t, to the unit sphere, to the\n"
                       "normalized plane from a centre shifted by xi along the axis, through radial (k1, k2) and\n"
                       "tangential (p1, p2) distortion, and to pixels by K = [[fx, s, cx], [0, fy, cy], [0, 0, 1]].\n"
                       "xi = 0 is a perspective camera; xi > 1 sees rays beyond 90 degrees off axis. For the other\n"
                       "models K, D and xi are a read-only summary (fx, fy, cx, cy in K; D = 0; xi = 0); params defines them.\n\n"
                       "Cameras are immutable value objects: the attributes return fresh numpy copies.\n"
                       "They compare equal field by field, pickle and copy.");
    cls.def(py::init(&makeCamera), py::arg("K") = py::none(), py::arg("D") = py::none(), py::arg("xi") = 0.0,
             py::arg("R") = py::none(), py::arg("t") = py::none(), py::arg("imageSize") = py::none(), py::kw_only(),
             py::arg("model") = py::none(), py::arg("params") = py::none(),
             "Camera(K: ArrayLike | None = None, D: ArrayLike | None = None, xi: float = 0.0, R: ArrayLike | None = None,\n"
             "       t: ArrayLike | None = None, imageSize: tuple[int, int] | None = None, *, model: str | int | None = None,\n"
             "       params: ArrayLike | None = None)\n\n"
             "Builds and validates a camera: the unified model from K, D, xi (argument order as in the C++ API),\n"
             "or any lens model from model and params, e.g. Camera(model=\"DOUBLE_SPHERE\", params=[fx, fy, cx, cy, xi, alpha]).\n\n"
             "K: 3x3 camera matrix [[fx, s, cx], [0, fy, cy], [0, 0, 1]] with fx, fy > 0; None for identity.\n"
             "D: distortion (k1, k2, p1, p2), 4 numbers; None or empty for none.\n"
             "xi: the unified-model mirror parameter, finite and >= 0 (0: perspective).\n"
             "R: rotation world -> camera, a 3x3 rotation matrix or a Rodrigues vector (3,); None for identity.\n"
             "t: translation world -> camera (3,), X_cam = R @ X + t; None for zero.\n"
             "imageSize: (width, height); pixels outside it lift to LIFT_OUTSIDE_IMAGE. None: unknown.\n"
             "model: a model name, case-insensitive ('DOUBLE_SPHERE', 'opencv_fisheye', ...), or a MODEL_* constant;\n"
             "    with model, give params and leave K, D, xi unset.\n"
             "params: the model's parameters in its order (modelParamNames(model); the README's table).\n\n"
             "Raises fisheyetri.error on wrong shapes, non-finite values, xi < 0, fx or fy <= 0, a bottom\n"
             "row of K other than (0, 0, 1), an R that is not a rotation, an unknown model, or a parameter\n"
             "count or value the model refuses (the message names the parameter).");
    return cls;
}

// Camera's read-only attributes: fresh numpy copies of its fields.
void bindCameraAttributes(py::class_<Camera>& cls) {
    cls
        .def_property_readonly("K", [](const Camera& c) { return matx33Array(c.K()); },
                               "K -> ndarray (3, 3) float64: the camera matrix (a copy).")
        .def_property_readonly("D", [](const Camera& c) { return doubleArray({4}, c.D().val); },
                               "D -> ndarray (4,) float64: distortion (k1, k2, p1, p2) (a copy).")
        .def_property_readonly("xi", [](const Camera& c) { return c.xi(); }, "xi -> float: the mirror parameter.")
        .def_property_readonly("R", [](const Camera& c) { return matx33Array(c.R_cam_from_world); },
                               "R -> ndarray (3, 3) float64: rotation world -> camera (a copy).")
        .def_property_readonly("t", [](const Camera& c) { return vec3Array(c.t_cam_from_world); },
                               "t -> ndarray (3,) float64: translation world -> camera (a copy).")
        .def_property_readonly("rvec", [](const Camera& c) { return vec3Array(c.rvec()); },
                               "rvec -> ndarray (3,) float64: R as a Rodrigues vector.")
        .def_property_readonly("center", [](const Camera& c) { return vec3Array(c.center()); },
                               "center -> ndarray (3,) float64: optical centre in world coordinates, -R.T @ t.")
        .def_property_readonly(
            "imageSize", [](const Camera& c) { return py::make_tuple(c.imageSize.width, c.imageSize.height); },
            "imageSize -> tuple[int, int]: (width, height), (0, 0) when unknown.")
        .def_property_readonly(
            "model", [](const Camera& c) { return std::string(ft::modelToString(c.model())); },
            "model -> str: the lens model's name ('UNIFIED', 'DOUBLE_SPHERE', ...).")
        .def_property_readonly(
            "params",
            [](const Camera& c) {
                const std::vector<double> p = c.params();
                return doubleArray({static_cast<py::ssize_t>(p.size())}, p.data());
            },
            "params -> ndarray (n,) float64: the model's parameters in its order (UNIFIED: fx fy cx cy xi\n"
            "k1 k2 p1 p2; a skew in K is not among them) (a copy).");
}

// Camera as a value: the model's ray limit, repr, equality field by field, pickling, no hash.
void bindCameraValue(py::class_<Camera>& cls) {
    cls
        .def("maxRayAngle", &Camera::maxRayAngle,
             "maxRayAngle(self) -> float\n\n"
             "Largest angle (radians) between the optical axis and a ray the model can image (UNIFIED:\n"
             "arccos(-xi) for xi <= 1, arccos(-1/xi) for xi > 1, or the ray at the radial distortion's fold\n"
             "when that comes first; the other models: the README's table).")
        .def("__repr__", &cameraRepr)
        .def(
            "__eq__",
            [](const Camera& a, py::handle b) {
                return py::isinstance<Camera>(b) && sameCamera(a, b.cast<const Camera&>());
            },
            py::is_operator(), "__eq__(self, other: object) -> bool")
        .def("__ne__",
             [](const Camera& a, py::handle b) {
                 return !(py::isinstance<Camera>(b) && sameCamera(a, b.cast<const Camera&>()));
             },
             py::is_operator(), "__ne__(self, other: object) -> bool")
        .def(py::pickle(&cameraState, &cameraFromState));
    cls.attr("__hash__") = py::none();
}

// The MODEL_* constants and the model-name functions.
void bindModelNames(py::module_& m) {
    for (int i = 0; i <= ft::MODEL_EQUIRECTANGULAR; ++i)
        m.attr(("MODEL_" + std::string(ft::modelToString(static_cast<ft::CameraModel>(i)))).c_str()) = i;
    m.def(
        "modelToString",
        [](py::handle model) { return std::string(ft::modelToString(modelOf(model, "modelToString"))); },
        py::arg("model"),
        "modelToString(model: int | str) -> str\n\n"
        "The name of a MODEL_* constant ('DOUBLE_SPHERE'); a name is returned in its canonical form.\n"
        "Raises fisheyetri.error for an unknown model.");
    m.def(
        "modelFromString",
        [](py::handle name) {
            if (!PyUnicode_Check(name.ptr())) fail("modelFromString", "name must be a str");
            return static_cast<int>(ft::modelFromString(name.cast<std::string>()));
        },
        py::arg("name"),
        "modelFromString(name: str) -> int\n\n"
        "The MODEL_* constant of a model name, case-insensitive. Raises fisheyetri.error listing the known\n"
        "names otherwise.");
    m.def(
        "modelParamNames",
        [](py::handle model) {
            std::vector<std::string> names;
            for (const cv::String& n : ft::modelParamNames(modelOf(model, "modelParamNames"))) names.emplace_back(n);
            return names;
        },
        py::arg("model"),
        "modelParamNames(model: int | str) -> list[str]\n\n"
        "The names of the model's parameters, in order (['fx', 'fy', 'cx', 'cy', 'xi', 'alpha'] for\n"
        "DOUBLE_SPHERE).");
}

// projectPoints and liftPoints.
void bindProjection(py::module_& m) {
    m.def(
        "projectPoints",
        [](py::handle objectPoints, py::handle camera, py::handle returnStatus) {
            return mapPoints(objectPoints, camera, returnStatus, "projectPoints", "objectPoints", 3, 2,
                             [](const cv::Mat& X, const Camera& cam, cv::Mat& uv, cv::Mat& status) {
                                 ft::projectPoints(X, uv, cam, status);
                             });
        },
        py::arg("objectPoints"), py::arg("camera"), py::arg("return_status") = false,
        "projectPoints(objectPoints: ArrayLike, camera: Camera, return_status: Literal[False] = False) -> NDArray[float64]\n"
        "projectPoints(objectPoints: ArrayLike, camera: Camera, return_status: Literal[True]) -> tuple[NDArray[float64], NDArray[int32]]\n"
        "projectPoints(objectPoints: ArrayLike, camera: Camera, return_status: bool) -> NDArray[float64] | tuple[NDArray[float64], NDArray[int32]]\n\n"
        "Projects world points to pixels; agrees with cv2.omnidir.projectPoints wherever the model can\n"
        "image the point.\n\n"
        "objectPoints: (N, 3) or (N, 1, 3) world points, float32 or float64, any memory order.\n"
        "camera: a fisheyetri.Camera.\n"
        "return_status: also return the per-point LIFT_* status (LIFT_OK, LIFT_OUTSIDE_MODEL, LIFT_NOT_FINITE).\n\n"
        "Returns uv, an (N, 2) float64 array with NaN rows where the point cannot be imaged, and with\n"
        "return_status=True also status, an (N,) int32 array.");

    m.def(
        "liftPoints",
        [](py::handle imagePoints, py::handle camera, py::handle returnStatus) {
            return mapPoints(imagePoints, camera, returnStatus, "liftPoints", "imagePoints", 2, 3,
                             [](const cv::Mat& uv, const Camera& cam, cv::Mat& bearings, cv::Mat& status) {
                                 ft::liftPoints(uv, cam, bearings, status);
                             });
        },
        py::arg("imagePoints"), py::arg("camera"), py::arg("return_status") = false,
        "liftPoints(imagePoints: ArrayLike, camera: Camera, return_status: Literal[False] = False) -> NDArray[float64]\n"
        "liftPoints(imagePoints: ArrayLike, camera: Camera, return_status: Literal[True]) -> tuple[NDArray[float64], NDArray[int32]]\n"
        "liftPoints(imagePoints: ArrayLike, camera: Camera, return_status: bool) -> NDArray[float64] | tuple[NDArray[float64], NDArray[int32]]\n\n"
        "Lifts pixels to unit bearings in the camera frame: the exact inverse of projectPoints, including\n"
        "the back hemisphere for xi > 1.\n\n"
        "imagePoints: (N, 2) or (N, 1, 2) pixels, float32 or float64, any memory order.\n"
        "camera: a fisheyetri.Camera.\n"
        "return_status: also return the per-pixel LIFT_* status.\n\n"
        "Returns bearings, an (N, 3) float64 array of unit vectors with NaN rows where a pixel lies outside\n"
        "the valid region (never an exception), and with return_status=True also status, (N,) int32.");
}

}  // namespace

void bindCamera(py::module_& m) {
    py::class_<Camera> cls = bindCameraClass(m);
    bindCameraAttributes(cls);
    bindCameraValue(cls);
    bindModelNames(m);
    bindProjection(m);
}

}  // namespace fisheyetri_py
