// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Bindings of observations_batch.hpp: ObservationBatch (numpy views of its arrays, no copies;
// picklable) and triangulateObservations (GIL released, Ctrl-C between chunks, MemoryError
// before a batch that cannot fit).
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "opencv2/fisheyetri/tracks_batch.hpp"

#include "convert.hpp"
#include "params.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::ObservationBatch;

namespace {

static_assert(sizeof(cv::Vec3d) == 3 * sizeof(double), "Vec3d is three packed doubles");
static_assert(sizeof(bool) == sizeof(uchar), "numpy bool is one byte");

// One array of the batch: its name, what it is, and how to view / restore it.
struct BatchArray {
    const char* name;
    const char* doc;
    py::dtype (*dtype)();
    std::vector<py::ssize_t> inner;  // the shape of one element: () scalars, (3,) points, (3, 3) ...
    bool perRow;                     // M (per observation) instead of P (per point)
    void* (*data)(ObservationBatch&);
    size_t (*size)(const ObservationBatch&);  // elements (rows of the array)
    void (*resize)(ObservationBatch&, size_t);
    void (*fill)(ObservationBatch&, size_t);  // n copies of the field's default
};

// The numpy scalar type and element shape of a batch array's C++ element.
template <typename T>
struct ElementOf {
    using Scalar = std::conditional_t<std::is_same_v<T, uchar>, bool, std::conditional_t<std::is_same_v<T, int>, int32_t, T>>;
    static std::vector<py::ssize_t> shape() { return {}; }
};
template <int n>
struct ElementOf<cv::Vec<double, n>> {
    using Scalar = double;
    static std::vector<py::ssize_t> shape() { return {n}; }
};
template <int m, int n>
struct ElementOf<cv::Matx<double, m, n>> {
    using Scalar = double;
    static std::vector<py::ssize_t> shape() { return {m, n}; }
};

template <typename T>
py::dtype dtypeOf() {
    return py::dtype::of<typename ElementOf<T>::Scalar>();
}

#define FT_ARRAY(field, T, init, perRow, doc)                                                                         \
    BatchArray {                                                                                                     \
        #field, doc, &dtypeOf<T>, ElementOf<T>::shape(), perRow,                                                     \
            [](ObservationBatch& b) -> void* { return b.field.data(); },                                             \
            [](const ObservationBatch& b) { return b.field.size(); }, [](ObservationBatch& b, size_t n) { b.field.resize(n); }, \
            [](ObservationBatch& b, size_t n) { b.field.assign(n, static_cast<T>(init)); }                           \
    }

// The arrays, from the point record's lists (point_record.hpp): pointIndices, the point fields,
// the solver's scalars, the counts, then the per-observation fields.
const std::vector<BatchArray>& batchArrays() {
    static const std::vector<BatchArray> table = [] {
        std::vector<BatchArray> t = {FT_ARRAY(pointIndices, int64_t, 0, false, "the distinct point indices, ascending")};
#define FT_ROW(Type, name, batchName, BatchType, init, doc) t.push_back(FT_ARRAY(batchName, BatchType, init, false, doc));
        CV_FISHEYETRI_POINT_FIELDS(FT_ROW)
        CV_FISHEYETRI_SOLVER_FIELDS(FT_ROW)
#undef FT_ROW
#define FT_ROW(name, doc) t.push_back(FT_ARRAY(name, int, 0, false, doc));
        CV_FISHEYETRI_COUNT_FIELDS(FT_ROW)
#undef FT_ROW
#define FT_ROW(Type, name, BatchType, missing, doc) t.push_back(FT_ARRAY(name, BatchType, missing, true, "per observation: " doc));
        CV_FISHEYETRI_VIEW_FIELDS(FT_ROW)
#undef FT_ROW
        return t;
    }();
    return table;
}
#undef FT_ARRAY

// A read-only numpy view of one array; `owner` (the Python batch) stays alive as its base.
py::array viewOf(ObservationBatch& b, const BatchArray& a, py::handle owner) {
    const py::dtype dt = a.dtype();
    const py::ssize_t n = static_cast<py::ssize_t>(a.size(b)), item = dt.itemsize();
    std::vector<py::ssize_t> shape{n}, strides;
    shape.insert(shape.end(), a.inner.begin(), a.inner.end());
    strides.assign(shape.size(), item);
    for (size_t d = shape.size() - 1; d > 0; --d) strides[d - 1] = strides[d] * shape[d];
    static double empty[9];
    py::array arr(dt, shape, strides, n ? a.data(b) : static_cast<void*>(empty), owner);
    arr.attr("setflags")(py::arg("write") = false);
    return arr;
}

// Per row: the converted inputs (28 bytes), the per-row results (21), the grouping (up to 24)
// and, P <= M, the per-point results (86, and 52 for the solver's report).
void checkFitsInMemory(size_t M, const char* where) {
    const double need = static_cast<double>(M) * 212.0, budget = memoryBudgetBytes();
    if (need > budget) {
        const std::string msg = std::string(where) + ": " + std::to_string(M) + " observations need about " +
                                std::to_string(need / 1e9) + " GB, more than the " + std::to_string(budget / 1e9) +
                                " GB this process may use";
        PyErr_SetString(PyExc_MemoryError, msg.c_str());
        throw py::error_already_set();
    }
}

// A 1-D integer array (any integer dtype; not bool, float or object).
py::array integerArray(py::handle obj, const char* where, const char* name) {
    if (obj.is_none()) fail(where, std::string(name) + " must be an integer array, not None");
    py::array a = py::array::ensure(obj);
    if (!a) {
        PyErr_Clear();
        fail(where, std::string(name) + " must be an integer array (ragged or non-numeric input)");
    }
    const char kind = a.dtype().kind();
    if (kind != 'i' && kind != 'u')
        fail(where, std::string(name) + " must have an integer dtype, got dtype " + std::string(py::str(a.dtype())));
    if (a.ndim() != 1) fail(where, std::string(name) + " must be 1-D (M,), got shape " + shapeString(a));
    return a;
}

// The first row whose value lies outside [lo, hi], or -1 (numpy, without a copy when in range).
long long firstOutside(const py::array& a, long long lo, double hi) {
    py::module_ np = py::module_::import("numpy");
    py::object bad = np.attr("flatnonzero")(np.attr("logical_or")(np.attr("less")(a, lo), np.attr("greater")(a, hi)));
    return py::len(bad) ? bad.attr("__getitem__")(0).cast<long long>() : -1;
}

py::object batchState(const ObservationBatch& b) {
    py::dict arrays;
    ObservationBatch& m = const_cast<ObservationBatch&>(b);
    for (const BatchArray& a : batchArrays()) arrays[a.name] = viewOf(m, a, py::none()).attr("copy")();
    py::dict state;
    state["version"] = 2;
    state["method"] = b.method;
    state["arrays"] = arrays;
    if (!b.certificates.empty()) {  // exportCertificates: per point, None where none
        py::list certificates;
        for (const ft::Certificate& c : b.certificates) certificates.append(c.kind ? certificateState(c) : py::none());
        state["certificates"] = certificates;
    }
    return std::move(state);
}

ObservationBatch batchFromState(const py::object& s) {
    const char* where = "ObservationBatch.__setstate__";
    if (!py::isinstance<py::dict>(s)) fail(where, "state must be a dict");
    const py::dict d = py::reinterpret_borrow<py::dict>(s);
    if (!d.contains("version") || !d.contains("method") || !d.contains("arrays"))
        fail(where, "state must be a dict with the keys 'version', 'method' and 'arrays'");
    if (asInt(d["version"], where, "version") != 2) fail(where, "state version is not supported (this fisheyetri reads version 2)");
    ObservationBatch b;
    b.method = asInt(d["method"], where, "method");
    const py::dict arrays = d["arrays"].cast<py::dict>();
    long long P = -1, M = -1;
    for (const BatchArray& a : batchArrays()) {
        // A state pickled before the array was added to the record: its default for every point.
        if (!arrays.contains(a.name)) continue;
        py::array in = py::module_::import("numpy").attr("ascontiguousarray")(arrays[a.name]);
        bool shapeOk = in.dtype().equal(a.dtype()) && in.ndim() == static_cast<py::ssize_t>(1 + a.inner.size());
        for (size_t d = 0; shapeOk && d < a.inner.size(); ++d) shapeOk = in.shape(1 + d) == a.inner[d];
        if (!shapeOk) fail(where, std::string("state array '") + a.name + "' has the wrong dtype or shape");
        long long& count = a.perRow ? M : P;
        if (count >= 0 && in.shape(0) != count) fail(where, std::string("state array '") + a.name + "' has the wrong length");
        count = in.shape(0);
        a.resize(b, static_cast<size_t>(count));
        if (in.nbytes() > 0) std::memcpy(a.data(b), in.data(), static_cast<size_t>(in.nbytes()));
    }
    if (P < 0 || M < 0) fail(where, "state lacks the per-point or the per-observation arrays");
    for (const BatchArray& a : batchArrays())
        if (!arrays.contains(a.name)) a.fill(b, static_cast<size_t>(a.perRow ? M : P));
    if (d.contains("certificates")) {
        for (py::handle c : d["certificates"]) b.certificates.push_back(c.is_none() ? ft::Certificate() : certificateFromState(c, where));
        if (b.certificates.size() != static_cast<size_t>(P)) fail(where, "state 'certificates' has the wrong length");
    }
    return b;
}

// ObservationBatch: read-only numpy views of the record's arrays, len, repr, pickle.
void bindObservationBatch(py::module_& m) {
    py::class_<ObservationBatch> batch(
        m, "ObservationBatch",
        "The results of triangulateObservations() (read-only numpy views, no copies; picklable).\n\n"
        "Per point, P entries over the distinct point indices in ascending order: pointIndices (P,) int64,\n"
        "points (P, 3), status, certifiedBy, iterations, numObservations, numInliers (P,) int32, cost,\n"
        "residual, bound, residualLowerBound, gap (P,) float64, exact, consensusProven (P,) bool, the SDP\n"
        "solver's report solverStatus, solverIterations (P,) int32, solverPrimalObjective, ..., solverSolveTime\n"
        "(P,) float64 (fisheyetri.RECORD_FIELDS lists them all). Per observation, M entries\n"
        "aligned with the input rows: angularErrors, reprojectionErrors (M,) float64, viewStatus (M,) int32,\n"
        "inliers (M,) bool. len(batch) is P; method is the METHOD_* of every point.");
    for (const BatchArray& a : batchArrays()) {
        std::string shape = a.perRow ? "(M" : "(P";
        for (py::ssize_t d : a.inner) shape += ", " + std::to_string(d);
        shape += a.inner.empty() ? ",)" : ")";
        const std::string type = "ndarray " + shape + " " + std::string(py::str(a.dtype()));
        batch.def_property_readonly(
            a.name, [a](py::object self) { return viewOf(self.cast<ObservationBatch&>(), a, self); },
            (std::string(a.name) + " -> " + type + ": " + a.doc + ".").c_str());
    }
    batch.def_property_readonly("method", [](const ObservationBatch& b) { return b.method; },
                                "method -> int: the METHOD_* that produced every point.")
        .def("__len__", [](const ObservationBatch& b) { return b.numPoints(); }, "__len__(self) -> int")
        .def("__repr__",
             [](const ObservationBatch& b) {
                 size_t ok = 0, exact = 0;
                 for (int s : b.status) ok += s == ft::STATUS_OK;
                 for (uchar e : b.exact) exact += e;
                 return "fisheyetri.ObservationBatch(points=" + std::to_string(b.numPoints()) + ", observations=" +
                        std::to_string(b.numRows()) + ", ok=" + std::to_string(ok) + ", exact=" + std::to_string(exact) + ")";
             })
        .def(py::pickle([](const ObservationBatch& b) { return batchState(b); },
                        [](const py::object& s) { return batchFromState(s); }));

}

using I64 = py::array_t<int64_t, py::array::c_style | py::array::forcecast>;
using I32 = py::array_t<int32_t, py::array::c_style | py::array::forcecast>;

// triangulateObservations' arguments, checked and converted to the C++ types.
struct ObservationInput {
    std::vector<ft::Camera> cameras;
    size_t numRows = 0;
    I64 pointIndices;
    I32 cameraIndices;
    DoubleArray uv;
    ft::TriangulationParams params;
};

// The checks of triangulateObservations, in its order: cameras, the index arrays and their lengths,
// the memory, the pixels, the settings, then the values that would not survive the cast to the C++
// types (said here rather than by the C++ call).
ObservationInput observationInputOf(py::handle cameras, py::handle pointIndices, py::handle cameraIndices,
                                    py::handle imagePoints, const py::kwargs& kwargs,
                                    const char* where = "triangulateObservations") {
    ObservationInput in;
    in.cameras = camerasOf(cameras, where, "cameras");
    const std::vector<ft::Camera>& cams = in.cameras;
    const py::array pidIn = integerArray(pointIndices, where, "pointIndices");
    const py::array cidIn = integerArray(cameraIndices, where, "cameraIndices");
    const size_t M = in.numRows = static_cast<size_t>(pidIn.shape(0));
    if (static_cast<size_t>(cidIn.shape(0)) != M)
        fail(where, std::to_string(M) + " point indices and " + std::to_string(cidIn.shape(0)) +
                        " camera indices; need one of each per row");
    checkFitsInMemory(M, where);
    in.uv = asDoubleArray(imagePoints, where, "imagePoints");
    const DoubleArray& uv = in.uv;
    const bool flat = uv.ndim() == 2 && uv.shape(1) == 2, nested = uv.ndim() == 3 && uv.shape(1) == 1 && uv.shape(2) == 2;
    if (!flat && !nested) fail(where, "imagePoints must have shape (M, 2) or (M, 1, 2), got shape " + shapeString(uv));
    if (static_cast<size_t>(uv.shape(0)) != M)
        fail(where, "imagePoints has " + std::to_string(uv.shape(0)) + " points for " + std::to_string(M) +
                        " rows; need one pixel per row");
    in.params = paramsOf(kwargs, where);
    // Values that do not survive the cast to the C++ types are the C++ call's errors, said here.
    if (pidIn.dtype().kind() == 'u' && M > 0) {
        const long long r = firstOutside(pidIn, 0, 9.2e18);
        if (r >= 0) fail(where, "row " + std::to_string(r) + " has a point index beyond int64");
    }
    if (M > 0 && !(cidIn.dtype().kind() == 'i' && cidIn.dtype().itemsize() == 4)) {
        const long long r = firstOutside(cidIn, 0, static_cast<double>(cams.size()) - 1.0);
        if (r >= 0)
            fail(where, "row " + std::to_string(r) + " has camera index " +
                            std::string(py::str(cidIn.attr("__getitem__")(r))) + "; camera indices must be in [0, " +
                            std::to_string(cams.size()) + ") (" + std::to_string(cams.size()) + " cameras)");
    }
    in.pointIndices = I64::ensure(pidIn);
    in.cameraIndices = I32::ensure(cidIn);
    if (!in.pointIndices || !in.cameraIndices) throw py::error_already_set();
    return in;
}

// progress must be None or a callable.
void checkProgress(const char* where, const py::object& progress) {
    if (!progress.is_none() && !PyCallable_Check(progress.ptr())) fail(where, "progress must be a callable or None");
}

// The check the C++ call makes between chunks (about 50 ms), without the GIL: Ctrl-C, and the
// caller's progress(done, total); either stops the call (false) with the Python error pending and
// *interrupted set. It holds `progress` by reference: it must not outlive it.
ft::ObservationProgress interruptibleProgress(const py::object& progress, bool* interrupted) {
    const py::object* callback = progress.is_none() ? nullptr : &progress;
    return [callback, interrupted](int64_t d, int64_t total) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) return !(*interrupted = true);
        if (callback) {
            try {
                (*callback)(d, total);
            } catch (py::error_already_set& e) {
                e.restore();
                return !(*interrupted = true);
            }
        }
        return true;
    };
}

// The C++ call without the GIL; between chunks (about 50 ms) Ctrl-C and the caller's
// progress(done, total), either of which stops it with the Python error.
ObservationBatch triangulateObservationRows(const ObservationInput& in, py::object progress) {
    const char* where = "triangulateObservations";
    checkProgress(where, progress);
    ObservationBatch out;
    bool interrupted = false, done = false;
    const ft::ObservationProgress check = interruptibleProgress(progress, &interrupted);
    {
        py::gil_scoped_release release;
        done = ft::triangulateObservations(in.cameras, in.numRows, in.pointIndices.data(), in.cameraIndices.data(),
                                          in.uv.data(), in.params, &out, check);
    }
    if (interrupted || !done) throw py::error_already_set();
    return out;
}

// triangulateObservations: an observation list's points.
void bindTriangulateObservations(py::module_& m) {
    const std::string keywords = paramsSignature();
    m.def(
        "triangulateObservations",
        [](py::handle cameras, py::handle pointIndices, py::handle cameraIndices, py::handle imagePoints, py::object progress,
           const py::kwargs& kwargs) {
            return triangulateObservationRows(
                observationInputOf(cameras, pointIndices, cameraIndices, imagePoints, kwargs), progress);
        },
        py::arg("cameras"), py::arg("pointIndices"), py::arg("cameraIndices"), py::arg("imagePoints"),
        py::arg("progress") = py::none(),
        ("triangulateObservations(cameras: Sequence[Camera], pointIndices: ArrayLike, cameraIndices: ArrayLike, "
         "imagePoints: ArrayLike, progress: Callable[[int, int], object] | None = None, *, " +
         keywords + ") -> ObservationBatch\n\n"
         "Triangulates every point of an observation list: row r says camera cameraIndices[r] sees point\n"
         "pointIndices[r] at pixel imagePoints[r], rows in any order. Per point the same as triangulatePoints()\n"
         "on the views that see it, bit for bit; memory O(M + P), independent of the number of cameras.\n\n"
         "cameras: a sequence of V fisheyetri.Camera.\n"
         "pointIndices: (M,) integers >= 0 (any order, any gaps).\n"
         "cameraIndices: (M,) integers in [0, V).\n"
         "imagePoints: (M, 2) or (M, 1, 2) pixels, float32 or float64 (NaN / Inf: that point's status).\n"
         "progress: called as progress(done, total) points between chunks of about 50 ms; an exception\n"
         "it raises stops the call and propagates (as does Ctrl-C).\n" +
         settingsDoc() +
         "\nReturns an ObservationBatch. Raises fisheyetri.error on misuse (lengths, shapes, a negative point\n"
         "index, a camera index outside [0, V), a (point, camera) pair twice, bad settings), MemoryError when\n"
         "the batch cannot fit in memory.")
            .c_str());
}

// triangulateTracks: the rows of SfM tracks, an image possibly twice in a track; returns the batch, the
// solved rows and the repeated-image counts.
py::tuple triangulateTrackRows(py::handle cameras, py::handle pointIndices, py::handle cameraIndices, py::handle imagePoints,
                               py::handle priorPoints, const std::string& repeatedImages, py::object progress,
                               const py::kwargs& kwargs) {
    const char* where = "triangulateTracks";
    const ObservationInput in = observationInputOf(cameras, pointIndices, cameraIndices, imagePoints, kwargs, where);
    int rule = ft::REPEATED_BEST;
    if (repeatedImages == "first") rule = ft::REPEATED_FIRST;
    else if (repeatedImages != "best") fail(where, "repeatedImages must be 'best' or 'first', got '" + repeatedImages + "'");
    DoubleArray priors;
    size_t numPriors = 0;
    if (!priorPoints.is_none()) {
        priors = asDoubleArray(priorPoints, where, "priorPoints");
        if (priors.ndim() != 2 || priors.shape(1) != 3)
            fail(where, "priorPoints must have shape (Q, 3), got shape " + shapeString(priors));
        numPriors = static_cast<size_t>(priors.shape(0));
    }
    checkProgress(where, progress);
    ft::TrackBatch out;
    bool interrupted = false, done = false;
    const ft::ObservationProgress check = interruptibleProgress(progress, &interrupted);
    {
        py::gil_scoped_release release;
        done = ft::triangulateTracks(in.cameras, in.numRows, in.pointIndices.data(), in.cameraIndices.data(), in.uv.data(),
                                     numPriors ? priors.data() : nullptr, numPriors, rule, in.params, &out, check);
    }
    if (interrupted || !done) throw py::error_already_set();
    const py::ssize_t M = static_cast<py::ssize_t>(in.numRows);
    py::array_t<bool> solved(M);
    if (M) std::memcpy(solved.mutable_data(), out.solved.data(), static_cast<size_t>(M));
    const py::tuple counts = py::make_tuple(out.repeatedDecided, out.repeatedChanged, out.repeatedResolved);
    return py::make_tuple(py::cast(std::move(out.batch)), solved, counts);
}

void bindTriangulateTracks(py::module_& m) {
    const std::string keywords = paramsSignature();
    m.def("triangulateTracks", &triangulateTrackRows, py::arg("cameras"), py::arg("pointIndices"), py::arg("cameraIndices"),
          py::arg("imagePoints"), py::arg("priorPoints") = py::none(), py::arg("repeatedImages") = "best",
          py::arg("progress") = py::none(),
          ("triangulateTracks(cameras: Sequence[Camera], pointIndices: ArrayLike, cameraIndices: ArrayLike, "
           "imagePoints: ArrayLike, priorPoints: ArrayLike | None = None, repeatedImages: str = 'best', "
           "progress: Callable[[int, int], object] | None = None, *, " +
           keywords + ") -> tuple[ObservationBatch, NDArray[bool], tuple[int, int, int]]\n\n"
           "triangulateObservations for SfM tracks in which one image may hold a point twice: per point one row\n"
           "per camera goes into the solve. repeatedImages 'first': the first row whose pixel lifts; 'best' (the\n"
           "default): the row of lowest angular error at the point's prior (priorPoints[pointIndex], e.g. the\n"
           "input model's point; the first lifting row without a finite prior), then checked at the solved point\n"
           "X1: where another row of a repeated camera fits better there, the point is solved again with those\n"
           "rows (where none does, the closest one is probed by a Newton step from X1 and solved when the probe\n"
           "scores lower), and the new solve is kept when its MSAC score (sum of min(theta^2, tau^2) over its\n"
           "rows) is lower.\n"
           "A row seen once whose pixel does not lift leaves its point, which is solved without it.\n\n"
           "priorPoints: None or (Q, 3) float64, row i the prior of point index i (none beyond Q or non-finite).\n"
           "Returns (batch, solved, (decided, changed, resolved)): batch an ObservationBatch\n"
           "over every input row (the rows of each point's kept solve carry its errors and inliers, the others the\n"
           "defaults; viewStatus every row's lift), solved (M,) bool the rows of the kept solves, and the (point,\n"
           "camera) pairs with two or more lifting rows checked at a finite X1, those whose kept row is not their\n"
           "first lifting one, and the points solved twice. Settings and errors as triangulateObservations.")
              .c_str());
}

}  // namespace

void bindObservations(py::module_& m) {
    bindObservationBatch(m);
    bindTriangulateObservations(m);
    bindTriangulateTracks(m);
}

}  // namespace fisheyetri_py
