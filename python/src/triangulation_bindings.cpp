// Bindings of triangulation.hpp: TriangulationResult, triangulate, triangulatePoints.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>

#include "convert.hpp"
#include "params.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::TriangulationParams;
using ft::TriangulationResult;

namespace {

/** The results of triangulatePoints(), P tracks over V cameras, seen as arrays. */
struct TriangulationBatch {
    std::vector<TriangulationResult> results;
    int numViews = 0;
};

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.10g", v);
    return buf;
}

std::string resultRepr(const TriangulationResult& r) {
    std::string s = std::string("fisheyetri.TriangulationResult(status=") + ft::statusToString(r.status) +
                    ", method=" + ft::methodToString(r.method) + ", point=[" + num(r.point[0]) + ", " +
                    num(r.point[1]) + ", " + num(r.point[2]) + "], cost=" + num(r.cost) + ", residual=" + num(r.residual);
    if (!std::isnan(r.bound)) s += ", bound=" + num(r.bound) + ", gap=" + num(r.gap);
    s += std::string(", exact=") + (r.exact ? "True" : "False") + ", iterations=" + std::to_string(r.iterations) +
         ", views=" + std::to_string(r.viewStatus.size()) + ")";
    return s;
}

py::tuple resultState(const TriangulationResult& r) {
    return py::make_tuple(py::make_tuple(r.point[0], r.point[1], r.point[2]), r.status, r.method, r.cost, r.residual,
                          r.bound, r.residualLowerBound, r.gap, r.exact, r.iterations, py::cast(r.angularErrors),
                          py::cast(r.reprojectionErrors), py::cast(r.viewStatus), solverState(r), r.certifiedBy);
}

std::vector<double> doublesOf(py::handle seq) {
    std::vector<double> out;
    for (py::handle v : seq) out.push_back(asDouble(v, "TriangulationResult.__setstate__", "state"));
    return out;
}

TriangulationResult resultFromState(const py::tuple& s) {
    const char* where = "TriangulationResult.__setstate__";
    if (s.size() < 13 || s.size() > 15) fail(where, "state must be a 13- to 15-tuple");
    TriangulationResult r;
    const std::vector<double> p = vectorOf(s[0], 3, where, "point");
    r.point = cv::Vec3d(p[0], p[1], p[2]);
    r.status = asInt(s[1], where, "status");
    r.method = asInt(s[2], where, "method");
    r.cost = asDouble(s[3], where, "cost");
    r.residual = asDouble(s[4], where, "residual");
    r.bound = asDouble(s[5], where, "bound");
    r.residualLowerBound = asDouble(s[6], where, "residualLowerBound");
    r.gap = asDouble(s[7], where, "gap");
    r.exact = asBool(s[8], where, "exact");
    r.iterations = asInt(s[9], where, "iterations");
    r.angularErrors = doublesOf(s[10]);
    r.reprojectionErrors = doublesOf(s[11]);
    for (py::handle v : s[12]) r.viewStatus.push_back(asInt(v, where, "viewStatus"));
    if (s.size() >= 14) restoreSolver(r, s[13]);
    if (s.size() == 15) r.certifiedBy = asInt(s[14], where, "certifiedBy");
    return r;
}

template <typename F>
py::array_t<double> perTrack(const TriangulationBatch& b, F field) {
    std::vector<double> v;
    v.reserve(b.results.size());
    for (const auto& r : b.results) v.push_back(field(r));
    return doubleArray({static_cast<py::ssize_t>(v.size())}, v.data());
}

template <typename F>
py::array_t<int32_t> perTrackInt(const TriangulationBatch& b, F field) {
    std::vector<int> v;
    v.reserve(b.results.size());
    for (const auto& r : b.results) v.push_back(field(r));
    return intArray({static_cast<py::ssize_t>(v.size())}, v.data());
}

// (P, V) from a per-view vector of every result (NaN / LIFT_NOT_OBSERVED where a result has none).
template <typename T, typename F>
std::vector<T> perView(const TriangulationBatch& b, F field, T missing) {
    const size_t V = static_cast<size_t>(b.numViews);
    std::vector<T> v(b.results.size() * V, missing);
    for (size_t p = 0; p < b.results.size(); ++p) {
        const std::vector<T>& row = field(b.results[p]);
        for (size_t k = 0; k < V && k < row.size(); ++k) v[p * V + k] = row[k];
    }
    return v;
}

}  // namespace

void bindTriangulation(py::module_& m) {
    py::class_<TriangulationResult> result(
        m, "TriangulationResult",
        "Everything triangulate() knows about one point (read-only; picklable).\n\n"
        "point (3,), status (STATUS_*), method (METHOD_*), cost g = mean cos(theta_i) (maximized),\n"
        "residual f = 1 - g (computed without cancellation), bound (certified upper bound on g, NaN\n"
        "without one), residualLowerBound, gap, exact (proven globally optimal), iterations, and the\n"
        "per-view arrays angularErrors (radians), reprojectionErrors (pixels) and viewStatus (LIFT_*).");
    result
        .def_property_readonly("point", [](const TriangulationResult& r) { return vec3Array(r.point); },
                               "point -> ndarray (3,) float64: the world point (NaN when none is known).")
        .def_readonly("status", &TriangulationResult::status, "status -> int: a STATUS_* code.")
        .def_readonly("method", &TriangulationResult::method, "method -> int: the METHOD_* that produced the point.")
        .def_readonly("cost", &TriangulationResult::cost, "cost -> float: g(x) = mean_i cos(theta_i); NaN when no point.")
        .def_readonly("residual", &TriangulationResult::residual, "residual -> float: f(x) = 1 - g(x).")
        .def_readonly("bound", &TriangulationResult::bound,
                      "bound -> float: certified upper bound q* >= g* (METHOD_SDP); NaN otherwise.")
        .def_readonly("residualLowerBound", &TriangulationResult::residualLowerBound,
                      "residualLowerBound -> float: certified lower bound 1 - q* on f; NaN without a bound.")
        .def_readonly("gap", &TriangulationResult::gap,
                      "gap -> float: residual - residualLowerBound; NaN without a bound.")
        .def_readonly("exact", &TriangulationResult::exact, "exact -> bool: the point is proven globally optimal.")
        .def_readonly("iterations", &TriangulationResult::iterations,
                      "iterations -> int: solver iterations (0 for METHOD_ALGEBRAIC).")
        .def_readonly("certifiedBy", &TriangulationResult::certifiedBy,
                      "certifiedBy -> int: METHOD_AUTO's certifying step: 0 none, 1 Lagrangian certificate, "
                      "2 convexity region, 3 SDP.")
        .def_property_readonly(
            "angularErrors",
            [](const TriangulationResult& r) {
                return doubleArray({static_cast<py::ssize_t>(r.angularErrors.size())}, r.angularErrors.data());
            },
            "angularErrors -> ndarray (n,) float64: angle between each measured ray and the point, radians.")
        .def_property_readonly(
            "reprojectionErrors",
            [](const TriangulationResult& r) {
                return doubleArray({static_cast<py::ssize_t>(r.reprojectionErrors.size())}, r.reprojectionErrors.data());
            },
            "reprojectionErrors -> ndarray (n,) float64: pixels; NaN where the point cannot be imaged.")
        .def_property_readonly(
            "viewStatus",
            [](const TriangulationResult& r) {
                return intArray({static_cast<py::ssize_t>(r.viewStatus.size())}, r.viewStatus.data());
            },
            "viewStatus -> ndarray (n,) int32: the LIFT_* status of each view's pixel.")
        .def("__repr__", &resultRepr)
        .def(py::pickle(&resultState, &resultFromState));
    bindSolverInfo(m, result);

    py::class_<TriangulationBatch> batch(
        m, "TriangulationBatch",
        "The results of triangulatePoints() for P tracks over V cameras, as arrays (read-only; picklable).\n\n"
        "points (P, 3), status, method, iterations (P,) int32, cost, residual, bound, residualLowerBound,\n"
        "gap (P,) float64, exact (P,) bool; angularErrors, reprojectionErrors (P, V) float64 and\n"
        "viewStatus (P, V) int32 (NaN / LIFT_NOT_OBSERVED for views that do not see the track).\n"
        "len(batch) is P; batch[i] is the TriangulationResult of track i (per-view arrays of length V).");
    batch
        .def_property_readonly(
            "points",
            [](const TriangulationBatch& b) {
                std::vector<double> v;
                for (const auto& r : b.results) v.insert(v.end(), r.point.val, r.point.val + 3);
                return doubleArray({static_cast<py::ssize_t>(b.results.size()), 3}, v.data());
            },
            "points -> ndarray (P, 3) float64: the world points (NaN rows where none is known).")
        .def_property_readonly(
            "status", [](const TriangulationBatch& b) { return perTrackInt(b, [](const TriangulationResult& r) { return r.status; }); },
            "status -> ndarray (P,) int32: STATUS_* per track.")
        .def_property_readonly(
            "method", [](const TriangulationBatch& b) { return perTrackInt(b, [](const TriangulationResult& r) { return r.method; }); },
            "method -> ndarray (P,) int32: METHOD_* per track.")
        .def_property_readonly(
            "iterations",
            [](const TriangulationBatch& b) { return perTrackInt(b, [](const TriangulationResult& r) { return r.iterations; }); },
            "iterations -> ndarray (P,) int32.")
        .def_property_readonly(
            "cost", [](const TriangulationBatch& b) { return perTrack(b, [](const TriangulationResult& r) { return r.cost; }); },
            "cost -> ndarray (P,) float64: g per track.")
        .def_property_readonly(
            "residual", [](const TriangulationBatch& b) { return perTrack(b, [](const TriangulationResult& r) { return r.residual; }); },
            "residual -> ndarray (P,) float64: 1 - g per track.")
        .def_property_readonly(
            "bound", [](const TriangulationBatch& b) { return perTrack(b, [](const TriangulationResult& r) { return r.bound; }); },
            "bound -> ndarray (P,) float64: certified upper bounds on g (NaN without one).")
        .def_property_readonly(
            "residualLowerBound",
            [](const TriangulationBatch& b) {
                return perTrack(b, [](const TriangulationResult& r) { return r.residualLowerBound; });
            },
            "residualLowerBound -> ndarray (P,) float64.")
        .def_property_readonly(
            "gap", [](const TriangulationBatch& b) { return perTrack(b, [](const TriangulationResult& r) { return r.gap; }); },
            "gap -> ndarray (P,) float64.")
        .def_property_readonly(
            "exact",
            [](const TriangulationBatch& b) {
                py::array_t<bool> a(static_cast<py::ssize_t>(b.results.size()));
                for (size_t i = 0; i < b.results.size(); ++i) a.mutable_at(i) = b.results[i].exact;
                return a;
            },
            "exact -> ndarray (P,) bool.")
        .def_property_readonly(
            "angularErrors",
            [](const TriangulationBatch& b) {
                const auto v = perView<double>(b, [](const TriangulationResult& r) -> const std::vector<double>& { return r.angularErrors; },
                                               std::numeric_limits<double>::quiet_NaN());
                return doubleArray({static_cast<py::ssize_t>(b.results.size()), b.numViews}, v.data());
            },
            "angularErrors -> ndarray (P, V) float64, radians.")
        .def_property_readonly(
            "reprojectionErrors",
            [](const TriangulationBatch& b) {
                const auto v = perView<double>(b, [](const TriangulationResult& r) -> const std::vector<double>& { return r.reprojectionErrors; },
                                               std::numeric_limits<double>::quiet_NaN());
                return doubleArray({static_cast<py::ssize_t>(b.results.size()), b.numViews}, v.data());
            },
            "reprojectionErrors -> ndarray (P, V) float64, pixels.")
        .def_property_readonly(
            "viewStatus",
            [](const TriangulationBatch& b) {
                const auto v = perView<int>(b, [](const TriangulationResult& r) -> const std::vector<int>& { return r.viewStatus; },
                                            static_cast<int>(ft::LIFT_NOT_OBSERVED));
                return intArray({static_cast<py::ssize_t>(b.results.size()), b.numViews}, v.data());
            },
            "viewStatus -> ndarray (P, V) int32: LIFT_* per view.")
        .def_property_readonly("results", [](const TriangulationBatch& b) { return py::cast(b.results); },
                               "results -> list[TriangulationResult]: one per track.")
        .def("__len__", [](const TriangulationBatch& b) { return b.results.size(); })
        .def("__iter__", [](const TriangulationBatch& b) { return py::iter(py::cast(b.results)); })
        .def("__getitem__",
             [](const TriangulationBatch& b, py::handle index) {
                 const long long P = static_cast<long long>(b.results.size());
                 long long i = asInt(index, "TriangulationBatch.__getitem__", "index");
                 if (i < 0) i += P;
                 if (i < 0 || i >= P) throw py::index_error("TriangulationBatch index out of range");
                 return b.results[static_cast<size_t>(i)];
             })
        .def("__repr__",
             [](const TriangulationBatch& b) {
                 size_t ok = 0;
                 for (const auto& r : b.results) ok += r.status == ft::STATUS_OK;
                 return "fisheyetri.TriangulationBatch(tracks=" + std::to_string(b.results.size()) +
                        ", views=" + std::to_string(b.numViews) + ", ok=" + std::to_string(ok) + ")";
             })
        .def(py::pickle(
            [](const TriangulationBatch& b) {
                py::list states;
                for (const auto& r : b.results) states.append(resultState(r));
                return py::make_tuple(b.numViews, states);
            },
            [](const py::tuple& s) {
                if (s.size() != 2) fail("TriangulationBatch.__setstate__", "state must be a 2-tuple");
                TriangulationBatch b;
                b.numViews = asInt(s[0], "TriangulationBatch.__setstate__", "numViews");
                if (b.numViews < 0) fail("TriangulationBatch.__setstate__", "numViews must be >= 0");
                for (py::handle r : s[1]) b.results.push_back(resultFromState(r.cast<py::tuple>()));
                return b;
            }));

    const std::string keywords = paramsSignature();
    m.def(
        "triangulate",
        [](py::handle cameras, py::handle imagePoints, const py::kwargs& kwargs) {
            const char* where = "triangulate";
            const std::vector<ft::Camera> cams = camerasOf(cameras, where, "cameras");
            const cv::Mat uv = pointsMat(imagePoints, 2, where, "imagePoints");
            const TriangulationParams params = paramsOf(kwargs, where);
            TriangulationResult r;
            {
                py::gil_scoped_release release;
                r = ft::triangulate(cams, uv, params);
            }
            return r;
        },
        py::arg("cameras"), py::arg("imagePoints"),
        ("triangulate(cameras, imagePoints, *, " + keywords + ") -> TriangulationResult\n\n"
         "Triangulates one scene point from its images in n >= 2 cameras, maximizing the mean cosine\n"
         "between measured and predicted bearings (Chesi 2013, 2014) under cheirality.\n\n"
         "cameras: a sequence of n >= 2 fisheyetri.Camera.\n"
         "imagePoints: (n, 2) or (n, 1, 2) finite pixels, one per camera, float32 or float64.\n"
         "Keywords: the fields of the C++ TriangulationParams:\n" +
         paramsDoc() +
         "\nReturns a TriangulationResult; numerical outcomes (degenerate rays, a pixel outside its camera's\n"
         "valid region, ...) are its status. Raises fisheyetri.error on misuse: fewer than two cameras, a\n"
         "count mismatch, wrong shapes, non-finite pixels, bad or unknown settings.")
            .c_str());

    m.def("setNumThreads", [](int n) { ft::setNumThreads(n); }, py::arg("numThreads"),
          "setNumThreads(numThreads: int) -> None\n\nThreads used by triangulatePoints (< 1: one per CPU). "
          "Results do not depend on it.");
    m.def("getNumThreads", []() { return ft::getNumThreads(); }, "getNumThreads() -> int\n\nThe value set by setNumThreads (default 1).");

    m.def(
        "triangulatePoints",
        [](py::handle cameras, py::handle imagePoints, const py::kwargs& kwargs) {
            const char* where = "triangulatePoints";
            const std::vector<ft::Camera> cams = camerasOf(cameras, where, "cameras");
            const int V = static_cast<int>(cams.size());
            if (V < 2) fail(where, "need at least two cameras (got " + std::to_string(V) + ")");
            DoubleArray tracks = asDoubleArray(imagePoints, where, "imagePoints");
            if (tracks.ndim() != 3 || tracks.shape(2) != 2)
                fail(where, "imagePoints must have shape (P, V, 2), got shape " + shapeString(tracks));
            if (tracks.shape(1) != V)
                fail(where, "imagePoints has " + std::to_string(tracks.shape(1)) + " views per track for " +
                                std::to_string(V) + " cameras; need shape (P, " + std::to_string(V) + ", 2)");
            if (tracks.shape(0) > INT_MAX) fail(where, "imagePoints has too many tracks");
            const int P = static_cast<int>(tracks.shape(0));
            const TriangulationParams params = paramsOf(kwargs, where);
            cv::Mat flat(std::max(P, 1), 2 * V, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
            if (P > 0) std::memcpy(flat.ptr<double>(), tracks.data(), sizeof(double) * static_cast<size_t>(P) * 2 * V);
            TriangulationBatch b;
            b.numViews = V;
            b.results.reserve(static_cast<size_t>(P));
            // Chunks of tracks without the GIL, Ctrl-C checked between them (tracks are independent,
            // so the results are those of one call). P == 0 still runs the C++ checks on one NaN row.
            const int chunk = 4096;  // Ctrl-C is checked between chunks; threads work inside one
            for (int first = 0; first < std::max(P, 1); first += chunk) {
                const cv::Mat rows = flat.rowRange(first, std::min(first + chunk, std::max(P, 1)));
                std::vector<TriangulationResult> part;
                {
                    py::gil_scoped_release release;
                    part = ft::triangulatePoints(cams, rows, params);
                }
                b.results.insert(b.results.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            }
            b.results.resize(static_cast<size_t>(P));
            return b;
        },
        py::arg("cameras"), py::arg("imagePoints"),
        (std::string("triangulatePoints(cameras, imagePoints, *, ") + keywords + ") -> TriangulationBatch\n\n" +
                     "Triangulates P tracks seen by V cameras; per track the same as triangulate() on the views\n"
                     "that see it, and never an exception per track.\n\n"
                     "cameras: a sequence of V >= 2 fisheyetri.Camera.\n"
                     "imagePoints: (P, V, 2) pixels, NaN where a camera does not see the track.\n"
                     "Keywords: the settings of triangulate().\n" +
         "\nReturns a TriangulationBatch; a track seen in fewer than two views has STATUS_DEGENERATE and a NaN\n"
         "point. Raises fisheyetri.error on misuse (shapes, fewer than two cameras, bad or unknown settings).")
            .c_str());
}

}  // namespace fisheyetri_py
