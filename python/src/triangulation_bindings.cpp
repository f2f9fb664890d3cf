// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Bindings of triangulation.hpp: TriangulationResult, TriangulationBatch, triangulate, triangulateRays,
// triangulatePoints; the result's attributes, batch arrays and pickle state come from one field table.
#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <type_traits>
#include <utility>

#include <sys/resource.h>
#include <unistd.h>

#include "convert.hpp"
#include "params.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::TriangulationParams;
using ft::TriangulationResult;

namespace {

// The memory a process may use: the physical memory, or the address-space limit when lower.
double memoryBudgetBytes() {
    double budget = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
    struct rlimit limit;
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
        budget = std::min(budget, static_cast<double>(limit.rlim_cur));
    return budget;
}

// A batch whose copies and results cannot fit is a MemoryError before anything is allocated: two
// float64 copies of the (P, V, 2) input, and per track a result with three per-view arrays.
void checkBatchFitsInMemory(py::handle imagePoints, int V, const char* where) {
    py::array any = py::array::ensure(imagePoints);
    if (!any || any.ndim() != 3) {
        PyErr_Clear();
        return;  // the shape checks that follow give the error
    }
    const double P = static_cast<double>(any.shape(0));
    const double perTrack = 2.0 * (2.0 * V * sizeof(double)) + sizeof(ft::TriangulationResult) + V * (2.0 * sizeof(double) + sizeof(int));
    const double need = P * perTrack, budget = memoryBudgetBytes();
    if (need > budget) {
        const std::string msg = std::string(where) + ": imagePoints has " + std::to_string(any.shape(0)) +
                                " tracks; their copies and results need about " + std::to_string(need / 1e9) +
                                " GB, more than the " + std::to_string(budget / 1e9) + " GB this process may use";
        PyErr_SetString(PyExc_MemoryError, msg.c_str());
        throw py::error_already_set();
    }
}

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

using R = TriangulationResult;

/** The rows of TriangulationResult: its attributes, the TriangulationBatch arrays and the pickle
 * state. */
const std::vector<Field<R>>& resultFields() {
    static const std::vector<Field<R>> table = {
        {"point", &R::point, "the world point (NaN when none is known)"},
        {"status", &R::status, "a STATUS_* code"},
        {"method", &R::method, "the METHOD_* that produced the point"},
        {"cost", &R::cost, "g(x) = mean_i cos(theta_i); NaN when no point"},
        {"residual", &R::residual, "f(x) = 1 - g(x), computed without cancellation"},
        {"bound", &R::bound, "certified upper bound q* >= g* (METHOD_SDP, METHOD_AUTO); NaN without one"},
        {"residualLowerBound", &R::residualLowerBound, "certified lower bound 1 - q* on f; NaN without a bound"},
        {"gap", &R::gap, "residual - residualLowerBound; NaN without a bound"},
        {"exact", &R::exact, "the point is proven globally optimal"},
        {"certifiedBy", &R::certifiedBy,
         "METHOD_AUTO's certifying step: 0 none, 1 Lagrangian certificate, 2 convexity region, 3 SDP"},
        {"iterations", &R::iterations, "solver iterations (0 for METHOD_ALGEBRAIC)"},
        {"angularErrors", &R::angularErrors, "angle between each measured ray and the point, radians"},
        {"reprojectionErrors", &R::reprojectionErrors,
         "pixels; NaN where the point cannot be imaged (always NaN from triangulateRays)"},
        {"viewStatus", &R::viewStatus, "the LIFT_* status of each view's pixel (LIFT_OK for rays)"},
        {"solver", &R::solver, "the SDP solver's report (METHOD_SDP, or METHOD_AUTO's SDP step)"},
        {"inliers", &R::inliers,
         "the views the point is estimated from: with maxAngularError > 0 the views within maxAngularError at the "
         "point (inlierRule INLIERS_AT_POINT_MSAC, the default, or INLIERS_AT_POINT) or the maximum consensus "
         "(INLIERS_MAX_CONSENSUS), else every view"},
        {"consensusProven", &R::consensusProven,
         "maxAngularError > 0: the inlier set is proven a maximum consensus (every larger set infeasible; "
         "INLIERS_AT_POINT_MSAC, the default, and INLIERS_AT_POINT: false when the rule dropped a view of the "
         "maximum consensus)"},
    };
    return table;
}

py::dict resultState(const R& r) { return stateOf(r, resultFields()); }

std::vector<double> doublesOf(py::handle seq, const char* where) {
    std::vector<double> out;
    for (py::handle v : seq) out.push_back(asDouble(v, where, "state"));
    return out;
}

// Version 1: the positional tuple (point, status, method, cost, residual, bound, residualLowerBound,
// gap, exact, iterations, angularErrors, reprojectionErrors, viewStatus[, solver 9-tuple[, certifiedBy]]).
R resultFromLegacyTuple(const py::tuple& s, const char* where) {
    if (s.size() < 13 || s.size() > 15) fail(where, "a version-1 state must be a 13- to 15-tuple");
    R r;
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
    r.angularErrors = doublesOf(s[10], where);
    r.reprojectionErrors = doublesOf(s[11], where);
    for (py::handle v : s[12]) r.viewStatus.push_back(asInt(v, where, "viewStatus"));
    if (s.size() >= 14 && !s[13].is_none()) {
        const py::tuple t = s[13].cast<py::tuple>();
        if (t.size() != solverFields().size()) fail(where, "a version-1 solver state must be a 9-tuple");
        // Its order (status, statusName, iterations, primalObjective, ..., solveTime) is the table's.
        for (size_t k = 0; k < t.size(); ++k) setField(r.solver, solverFields()[k], t[k], where);
    }
    if (s.size() == 15) r.certifiedBy = asInt(s[14], where, "certifiedBy");
    return r;
}

R resultFromState(py::handle state) {
    const char* where = "TriangulationResult.__setstate__";
    if (py::isinstance<py::tuple>(state)) return resultFromLegacyTuple(state.cast<py::tuple>(), where);
    if (!py::isinstance<py::dict>(state)) fail(where, "state must be a dict");
    R r;
    restoreFields(r, resultFields(), py::reinterpret_borrow<py::dict>(state), where);
    return r;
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

/** The batch array of a result field: (P,) per track, (P, 3) points, (P, V) per view (NaN /
 * LIFT_NOT_OBSERVED where a view does not see the track); None for fields without one. */
py::object batchField(const TriangulationBatch& b, const Field<R>& f) {
    const auto P = static_cast<py::ssize_t>(b.results.size());
    return std::visit(
        [&](auto member) -> py::object {
            using V = std::decay_t<decltype(std::declval<R&>().*member)>;
            if constexpr (std::is_same_v<V, double>) {
                std::vector<double> v;
                v.reserve(b.results.size());
                for (const auto& r : b.results) v.push_back(r.*member);
                return doubleArray({P}, v.data());
            } else if constexpr (std::is_same_v<V, int>) {
                std::vector<int> v;
                v.reserve(b.results.size());
                for (const auto& r : b.results) v.push_back(r.*member);
                return intArray({P}, v.data());
            } else if constexpr (std::is_same_v<V, bool>) {
                py::array_t<bool> a(P);
                for (py::ssize_t i = 0; i < P; ++i) a.mutable_at(i) = b.results[static_cast<size_t>(i)].*member;
                return a;
            } else if constexpr (std::is_same_v<V, cv::Vec3d>) {
                std::vector<double> v;
                v.reserve(3 * b.results.size());
                for (const auto& r : b.results) v.insert(v.end(), (r.*member).val, (r.*member).val + 3);
                return doubleArray({P, 3}, v.data());
            } else if constexpr (std::is_same_v<V, std::vector<double>>) {
                const auto v = perView<double>(b, [&](const R& r) -> const V& { return r.*member; },
                                               std::numeric_limits<double>::quiet_NaN());
                return doubleArray({P, b.numViews}, v.data());
            } else if constexpr (std::is_same_v<V, std::vector<int>>) {
                const auto v = perView<int>(b, [&](const R& r) -> const V& { return r.*member; },
                                            static_cast<int>(ft::LIFT_NOT_OBSERVED));
                return intArray({P, b.numViews}, v.data());
            } else if constexpr (std::is_same_v<V, std::vector<bool>>) {
                py::array_t<bool> a({P, static_cast<py::ssize_t>(b.numViews)});
                auto acc = a.mutable_unchecked<2>();
                for (py::ssize_t p = 0; p < P; ++p) {
                    const V& row = b.results[static_cast<size_t>(p)].*member;
                    for (py::ssize_t k = 0; k < b.numViews; ++k)
                        acc(p, k) = static_cast<size_t>(k) < row.size() && row[static_cast<size_t>(k)];
                }
                return a;
            } else {
                return py::none();
            }
        },
        f.member);
}

/** The batch's type of a result field, for documentation ("" when the batch has none). */
std::string batchTypeName(const Field<R>& f) {
    return std::visit(
        [](auto member) -> std::string {
            using V = std::decay_t<decltype(std::declval<R&>().*member)>;
            if constexpr (std::is_same_v<V, int>) return "ndarray (P,) int32";
            if constexpr (std::is_same_v<V, double>) return "ndarray (P,) float64";
            if constexpr (std::is_same_v<V, bool>) return "ndarray (P,) bool";
            if constexpr (std::is_same_v<V, cv::Vec3d>) return "ndarray (P, 3) float64";
            if constexpr (std::is_same_v<V, std::vector<double>>) return "ndarray (P, V) float64";
            if constexpr (std::is_same_v<V, std::vector<int>>) return "ndarray (P, V) int32";
            if constexpr (std::is_same_v<V, std::vector<bool>>) return "ndarray (P, V) bool";
            return "";
        },
        f.member);
}

TriangulationBatch batchFromState(py::handle state) {
    const char* where = "TriangulationBatch.__setstate__";
    TriangulationBatch b;
    py::handle results;
    if (py::isinstance<py::tuple>(state)) {  // version 1: (numViews, [result states])
        const py::tuple t = state.cast<py::tuple>();
        if (t.size() != 2) fail(where, "a version-1 state must be a 2-tuple");
        b.numViews = asInt(t[0], where, "numViews");
        results = t[1];
    } else {
        if (!py::isinstance<py::dict>(state)) fail(where, "state must be a dict");
        const py::dict d = py::reinterpret_borrow<py::dict>(state);
        if (!d.contains("version") || !d.contains("numViews") || !d.contains("results"))
            fail(where, "state must be a dict with the keys 'version', 'numViews' and 'results'");
        const int version = asInt(d["version"], where, "version");
        if (version != kStateVersion)
            fail(where, "state version " + std::to_string(version) + " is not supported (this fisheyetri reads version " +
                            std::to_string(kStateVersion) + ")");
        b.numViews = asInt(d["numViews"], where, "numViews");
        results = d["results"];
    }
    if (b.numViews < 0) fail(where, "numViews must be >= 0");
    for (py::handle r : results) b.results.push_back(resultFromState(r));
    return b;
}

/** Shared tail of the entry points' docstrings. */
std::string settingsDoc() {
    return "Settings: params= a TriangulationParams (None: the defaults), and any of its fields as a keyword,\n"
           "which overrides that field of params:\n" +
           paramsDoc();
}

}  // namespace

void bindTriangulation(py::module_& m) {
    bindParams(m);

    py::class_<R> result(
        m, "TriangulationResult",
        "Everything triangulate() knows about one point (read-only; picklable).\n\n"
        "point (3,), status (STATUS_*), method (METHOD_*), cost g = mean cos(theta_i) (maximized),\n"
        "residual f = 1 - g (computed without cancellation), bound (certified upper bound on g, NaN\n"
        "without one), residualLowerBound, gap, exact (proven globally optimal), certifiedBy, iterations,\n"
        "the per-view arrays angularErrors (radians), reprojectionErrors (pixels) and viewStatus (LIFT_*),\n"
        "solver (the SDP solver's report), inliers (n,) bool (the views the point is estimated from) and\n"
        "consensusProven (maxAngularError > 0: the inlier set is proven a maximum consensus).");
    for (const auto& f : resultFields())
        result.def_property_readonly(
            f.name, [f](const R& r) { return getField(r, f); },
            (std::string(f.name) + " -> " + typeName(f.member) + ": " + f.doc + ".").c_str());
    // Issue 27's uncertainty fields (not in resultFields() yet: the record's field list carries
    // scalars, vectors and Vec3d; a pickled result comes back with them NaN).
    result.def_property_readonly(
        "covariance", [](const R& r) { return matx33Array(r.covariance); },
        "covariance -> ndarray (3, 3) float64: first-order covariance of point (world frame) for the mean-cosine "
        "optimum on the inlier views, from pixelSigma (angularSigma for rays); NaN where undefined.");
    result.def_property_readonly(
        "distanceInterval",
        [](const R& r) {
            py::array_t<double> a(2);
            a.mutable_at(0) = r.distanceInterval[0];
            a.mutable_at(1) = r.distanceInterval[1];
            return a;
        },
        "distanceInterval -> ndarray (2,) float64: (lo, hi) bounds on the distance from the inlier centres' "
        "centroid over the confidence region of level params.confidence; hi = inf when it reaches infinity.");
    result.def_property_readonly(
        "direction", [](const R& r) { return vec3Array(r.direction); },
        "direction -> ndarray (3,) float64: unit vector from the inlier centres' centroid to the point (for "
        "STATUS_AT_INFINITY, the direction at infinity); NaN without a point.");
    result.def("__repr__", &resultRepr)
        .def(py::pickle([](const R& r) -> py::object { return resultState(r); },
                        [](const py::object& s) { return resultFromState(s); }));

    py::class_<TriangulationBatch> batch(
        m, "TriangulationBatch",
        "The results of triangulatePoints() for P tracks over V cameras, as arrays (read-only; picklable).\n\n"
        "points (P, 3), status, method, certifiedBy, iterations (P,) int32, cost, residual, bound,\n"
        "residualLowerBound, gap (P,) float64, exact (P,) bool; angularErrors, reprojectionErrors (P, V)\n"
        "float64, viewStatus (P, V) int32 (NaN / LIFT_NOT_OBSERVED for views that do not see the track),\n"
        "inliers (P, V) bool (False where unseen) and consensusProven (P,) bool.\n"
        "len(batch) is P; batch[i] is the TriangulationResult of track i (per-view arrays of length V).");
    for (const auto& f : resultFields()) {
        const std::string type = batchTypeName(f);
        if (type.empty()) continue;
        const std::string name = std::string(f.name) == "point" ? "points" : f.name;
        batch.def_property_readonly(
            name.c_str(), [f](const TriangulationBatch& b) { return batchField(b, f); },
            (name + " -> " + type + ": per track, " + f.doc + ".").c_str());
    }
    batch
        .def_property_readonly("results", [](const TriangulationBatch& b) { return py::cast(b.results); },
                               "results -> list[TriangulationResult]: one per track.")
        .def("__len__", [](const TriangulationBatch& b) { return b.results.size(); }, "__len__(self) -> int")
        .def("__iter__", [](const TriangulationBatch& b) { return py::iter(py::cast(b.results)); },
             "__iter__(self) -> Iterator[TriangulationResult]")
        .def(
            "__getitem__",
            [](const TriangulationBatch& b, py::handle index) {
                const long long P = static_cast<long long>(b.results.size());
                long long i = asInt(index, "TriangulationBatch.__getitem__", "index");
                if (i < 0) i += P;
                if (i < 0 || i >= P) throw py::index_error("TriangulationBatch index out of range");
                return b.results[static_cast<size_t>(i)];
            },
            "__getitem__(self, index: int) -> TriangulationResult")
        .def("__repr__",
             [](const TriangulationBatch& b) {
                 size_t ok = 0;
                 for (const auto& r : b.results) ok += r.status == ft::STATUS_OK;
                 return "fisheyetri.TriangulationBatch(tracks=" + std::to_string(b.results.size()) +
                        ", views=" + std::to_string(b.numViews) + ", ok=" + std::to_string(ok) + ")";
             })
        .def(py::pickle(
            [](const TriangulationBatch& b) -> py::object {
                py::list states;
                for (const auto& r : b.results) states.append(resultState(r));
                py::dict state;
                state["version"] = kStateVersion;
                state["numViews"] = b.numViews;
                state["results"] = states;
                return std::move(state);
            },
            [](const py::object& s) { return batchFromState(s); }));

    const std::string keywords = paramsSignature();
    m.def(
        "triangulate",
        [](py::handle cameras, py::handle imagePoints, const py::kwargs& kwargs) {
            const char* where = "triangulate";
            const std::vector<ft::Camera> cams = camerasOf(cameras, where, "cameras");
            const cv::Mat uv = pointsMat(imagePoints, 2, where, "imagePoints");
            const TriangulationParams params = paramsOf(kwargs, where);
            R r;
            {
                py::gil_scoped_release release;
                r = ft::triangulate(cams, uv, params);
            }
            return r;
        },
        py::arg("cameras"), py::arg("imagePoints"),
        ("triangulate(cameras: Sequence[Camera], imagePoints: ArrayLike, *, " + keywords + ") -> TriangulationResult\n\n"
         "Triangulates one scene point from its images in n >= 2 cameras, maximizing the mean cosine\n"
         "between measured and predicted bearings (Chesi 2013, 2014) under cheirality.\n\n"
         "cameras: a sequence of n >= 2 fisheyetri.Camera.\n"
         "imagePoints: (n, 2) or (n, 1, 2) finite pixels, one per camera, float32 or float64.\n" +
         settingsDoc() +
         "\nReturns a TriangulationResult; numerical outcomes (degenerate rays, a pixel outside its camera's\n"
         "valid region, ...) are its status. Raises fisheyetri.error on misuse: fewer than two cameras, a\n"
         "count mismatch, wrong shapes, non-finite pixels, bad or unknown settings.")
            .c_str());

    m.def(
        "triangulateRays",
        [](py::handle centers, py::handle bearings, const py::kwargs& kwargs) {
            const char* where = "triangulateRays";
            const cv::Mat c = pointsMat(centers, 3, where, "centers");
            const cv::Mat w = pointsMat(bearings, 3, where, "bearings");
            const TriangulationParams params = paramsOf(kwargs, where);
            R r;
            {
                py::gil_scoped_release release;
                r = ft::triangulateRays(c, w, params);
            }
            return r;
        },
        py::arg("centers"), py::arg("bearings"),
        ("triangulateRays(centers: ArrayLike, bearings: ArrayLike, *, " + keywords + ") -> TriangulationResult\n\n"
         "Triangulates one scene point from n >= 2 world-frame rays, for rays lifted with any camera model:\n"
         "the ray-level core of triangulate(), which is \"lift every pixel, rotate to the world frame\n"
         "(w = R.T @ b, c = -R.T @ t), then triangulateRays\" and gives the same result bit for bit.\n\n"
         "centers: (n, 3) or (n, 1, 3) finite ray origins c_i, world frame, float32 or float64.\n"
         "bearings: (n, 3) or (n, 1, 3) finite, non-zero directions w_i, world frame (normalized here).\n" +
         settingsDoc() +
         "\nReturns a TriangulationResult with viewStatus LIFT_OK and reprojectionErrors NaN (no cameras).\n"
         "Raises fisheyetri.error on misuse: fewer than two rays, a count mismatch, wrong shapes,\n"
         "non-finite or zero vectors, bad or unknown settings.")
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
            checkBatchFitsInMemory(imagePoints, V, where);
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
            // The chunk adapts to ~50 ms of work (16 tracks first, then up to 4096): Ctrl-C then
            // reaches Python within about 0.05 s plus one track's time, for fast and slow methods alike.
            int chunk = 16;
            for (int first = 0; first < std::max(P, 1);) {
                const int last = std::min(first + chunk, std::max(P, 1));
                const cv::Mat rows = flat.rowRange(first, last);
                std::vector<R> part;
                const auto t0 = std::chrono::steady_clock::now();
                {
                    py::gil_scoped_release release;
                    part = ft::triangulatePoints(cams, rows, params);
                }
                const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                b.results.insert(b.results.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                first = last;
                const double scaled = seconds > 0.0 ? chunk * (0.05 / seconds) : 4.0 * chunk;
                chunk = static_cast<int>(std::max(1.0, std::min(4096.0, std::min(4.0 * chunk, scaled))));
            }
            b.results.resize(static_cast<size_t>(P));
            return b;
        },
        py::arg("cameras"), py::arg("imagePoints"),
        ("triangulatePoints(cameras: Sequence[Camera], imagePoints: ArrayLike, *, " + keywords +
         ") -> TriangulationBatch\n\n"
         "Triangulates P tracks seen by V cameras; per track the same as triangulate() on the views\n"
         "that see it, and never an exception per track.\n\n"
         "cameras: a sequence of V >= 2 fisheyetri.Camera.\n"
         "imagePoints: (P, V, 2) pixels, NaN where a camera does not see the track.\n" +
         settingsDoc() +
         "\nReturns a TriangulationBatch; a track seen in fewer than two views has STATUS_DEGENERATE and a NaN\n"
         "point. Raises fisheyetri.error on misuse (shapes, fewer than two cameras, bad or unknown settings).")
            .c_str());
}

}  // namespace fisheyetri_py
