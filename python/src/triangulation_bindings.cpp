// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Bindings of triangulation.hpp: TriangulationResult, TriangulationBatch, triangulate, triangulateRays,
// triangulatePoints; the result's attributes, batch arrays and pickle state come from one field table.
#include <algorithm>
#include <chrono>
#include <functional>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <limits>
#include <type_traits>
#include <utility>

#include "convert.hpp"
#include "params.hpp"

namespace fisheyetri_py {

namespace ft = cv::fisheyetri;
using ft::TriangulationParams;
using ft::TriangulationResult;

namespace {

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

/** The rows of TriangulationResult (its attributes and pickle state), from the point record's
 * lists (point_record.hpp): method, the point fields, the per-view fields, the solver's report. */
const std::vector<Field<R>>& resultFields() {
    static const std::vector<Field<R>> table = [] {
        std::vector<Field<R>> t = {{"method", &R::method, "the METHOD_* that produced the point"}};
#define FT_ROW(Type, name, batchName, BatchType, init, doc) t.push_back({#name, &R::name, doc});
        CV_FISHEYETRI_POINT_FIELDS(FT_ROW)
#undef FT_ROW
#define FT_ROW(Type, name, BatchType, missing, doc) t.push_back({#name, &R::name, doc});
        CV_FISHEYETRI_VIEW_FIELDS(FT_ROW)
#undef FT_ROW
        t.push_back({"solver", &R::solver, "the SDP solver's report (METHOD_SDP, or METHOD_AUTO's SDP step)"});
        // The pickle state's and the attributes' historical order; fields added since come after.
        static const char* const legacy[] = {"point", "status", "method", "cost", "residual", "bound",
                                             "residualLowerBound", "gap", "exact", "certifiedBy", "iterations",
                                             "angularErrors", "reprojectionErrors", "viewStatus", "solver", "inliers",
                                             "consensusProven"};
        auto rank = [](const Field<R>& f) {
            const auto it = std::find_if(std::begin(legacy), std::end(legacy),
                                         [&](const char* n) { return std::string(n) == f.name; });
            return static_cast<int>(it - std::begin(legacy));
        };
        std::stable_sort(t.begin(), t.end(), [&](const Field<R>& a, const Field<R>& b) { return rank(a) < rank(b); });
        return t;
    }();
    return table;
}

py::dict resultState(const R& r) {
    py::dict s = stateOf(r, resultFields());
    if (r.certificate.kind != 0) s["certificate"] = certificateState(r.certificate);  // beside the record's fields
    return s;
}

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
    const py::dict d = py::reinterpret_borrow<py::dict>(state);
    if (d.contains("certificate")) r.certificate = certificateFromState(d["certificate"], where);
    return r;
}

// (P, V) from a per-view vector of every result (`missing` where a result has none).
template <typename T, typename F>
std::vector<T> perView(const TriangulationBatch& b, F field, T missing) {
    const size_t V = static_cast<size_t>(b.numViews);
    std::vector<T> v(b.results.size() * V, missing);
    for (size_t p = 0; p < b.results.size(); ++p) {
        const auto& row = field(b.results[p]);
        for (size_t k = 0; k < V && k < row.size(); ++k) v[p * V + k] = static_cast<T>(row[k]);
    }
    return v;
}

// A numpy array of the given shape from doubles, ints or 0 / 1 bytes (bool).
template <typename T>
py::object typedArray(const std::vector<T>& v, const std::vector<py::ssize_t>& shape) {
    if constexpr (std::is_same_v<T, double>) return doubleArray(shape, v.data());
    else if constexpr (std::is_same_v<T, int>) return intArray(shape, v.data());
    else {
        py::array_t<bool> a(shape);
        if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size());
        return std::move(a);
    }
}

// (P, ...) from one value per result: float64, int32, bool, or (P, shape) float64 for Vec / Matx.
template <typename V, typename Get>
py::object perTrack(const TriangulationBatch& b, Get get) {
    const auto P = static_cast<py::ssize_t>(b.results.size());
    if constexpr (std::is_same_v<V, bool>) {
        py::array_t<bool> a(P);
        for (py::ssize_t i = 0; i < P; ++i) a.mutable_at(i) = get(b.results[static_cast<size_t>(i)]);
        return std::move(a);
    } else if constexpr (MatxShape<V>::value) {
        std::vector<double> v;
        v.reserve(MatxShape<V>::size * b.results.size());
        for (const auto& r : b.results) v.insert(v.end(), get(r).val, get(r).val + MatxShape<V>::size);
        std::vector<py::ssize_t> shape{P};
        for (py::ssize_t d : MatxShape<V>::shape()) shape.push_back(d);
        return doubleArray(shape, v.data());
    } else {
        std::vector<V> v;
        v.reserve(b.results.size());
        for (const auto& r : b.results) v.push_back(get(r));
        if constexpr (std::is_same_v<V, int>) return intArray({P}, v.data());
        else return doubleArray({P}, v.data());
    }
}

// The numpy type of a batch array of values V, for documentation.
template <typename V>
std::string arrayType(bool perView) {
    std::string shape = perView ? "(P, V" : "(P";
    if constexpr (MatxShape<V>::value)
        for (py::ssize_t d : MatxShape<V>::shape()) shape += ", " + std::to_string(d);
    shape += shape.find(',') == std::string::npos ? ",)" : ")";
    if constexpr (std::is_same_v<V, bool> || std::is_same_v<V, uchar>) return "ndarray " + shape + " bool";
    if constexpr (std::is_same_v<V, int>) return "ndarray " + shape + " int32";
    return "ndarray " + shape + " float64";
}

/** One array of TriangulationBatch: its name, type, documentation and value. */
struct BatchColumn {
    std::string name, type, doc;
    std::function<py::object(const TriangulationBatch&)> get;
};

/** The arrays of TriangulationBatch, from the point record's lists: per track (P,) the point
 * fields (points (P, 3)), method, the solver's scalars (solverStatus, ...), the counts; per view
 * (P, V) the view fields (NaN / LIFT_NOT_OBSERVED / False where a view does not see the track). */
const std::vector<BatchColumn>& batchColumns() {
    static const std::vector<BatchColumn> table = [] {
        std::vector<BatchColumn> t;
        t.push_back({"method", arrayType<int>(false), "the METHOD_* that produced the point",
                     [](const TriangulationBatch& b) { return perTrack<int>(b, [](const R& r) { return r.method; }); }});
#define FT_COL(Type, name, batchName, BatchType, init, doc)                                                        \
    t.push_back({#batchName, arrayType<Type>(false), doc, [](const TriangulationBatch& b) {                         \
                     return perTrack<Type>(b, [](const R& r) -> const Type& { return r.name; });                  \
                 }});
        CV_FISHEYETRI_POINT_FIELDS(FT_COL)
#undef FT_COL
#define FT_COL(Type, name, batchName, BatchType, init, doc)                                                        \
    t.push_back({#batchName, arrayType<Type>(false), doc, [](const TriangulationBatch& b) {                         \
                     return perTrack<Type>(b, [](const R& r) -> const Type& { return r.solver.name; });           \
                 }});
        CV_FISHEYETRI_SOLVER_FIELDS(FT_COL)
#undef FT_COL
        t.push_back({"numObservations", arrayType<int>(false), "the views that see the track",
                     [](const TriangulationBatch& b) {
                         return perTrack<int>(b, [](const R& r) {
                             return static_cast<int>(std::count_if(r.viewStatus.begin(), r.viewStatus.end(), [](int s) {
                                 return s != ft::LIFT_NOT_OBSERVED;
                             }));
                         });
                     }});
        t.push_back({"numInliers", arrayType<int>(false), "the views the estimate keeps", [](const TriangulationBatch& b) {
                         return perTrack<int>(
                             b, [](const R& r) { return static_cast<int>(std::count(r.inliers.begin(), r.inliers.end(), true)); });
                     }});
#define FT_COL(Type, name, BatchType, missing, doc)                                                                \
    t.push_back({#name, arrayType<BatchType>(true), doc, [](const TriangulationBatch& b) -> py::object {          \
                     const auto v = perView<BatchType>(b, [](const R& r) -> const std::vector<Type>& { return r.name; }, \
                                                       static_cast<BatchType>(missing));                         \
                     return typedArray(v, {static_cast<py::ssize_t>(b.results.size()), b.numViews});              \
                 }});
        CV_FISHEYETRI_VIEW_FIELDS(FT_COL)
#undef FT_COL
        return t;
    }();
    return table;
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

// numpy's name of the scalar type of a record field's values.
template <typename T>
const char* dtypeName() {
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, uchar>) return "bool";
    else if constexpr (std::is_same_v<T, int>) return "int32";
    else return "float64";
}

template <typename T>
py::tuple elementShape() {
    if constexpr (MatxShape<T>::value) return py::tuple(py::cast(MatxShape<T>::shape()));
    else return py::tuple();
}

// A record field's default as Python writes it (a tuple for Vec / Matx).
template <typename T>
py::object defaultOf(const T& v) {
    if constexpr (MatxShape<T>::value) {
        py::tuple t(MatxShape<T>::size);
        for (int i = 0; i < MatxShape<T>::size; ++i) t[i] = v.val[i];
        return std::move(t);
    } else {
        return py::cast(v);
    }
}

/** fisheyetri._core.RECORD_FIELDS: the point record in order, one (name, batchName, kind, dtype,
 * shape, doc, default) per field; kind "point" (a TriangulationResult attribute), "solver" (an attribute
 * of TriangulationResult.solver), "count" (ObservationBatch only, counted over the rows) or
 * "view" (per view / observation); batchName is the array of ObservationBatch and
 * TriangulationBatch; shape is one value's (() for scalars). */
py::tuple recordFields() {
    py::list t;
#define FT_ENTRY(Type, name, batchName, BatchType, init, doc) \
    t.append(py::make_tuple(#name, #batchName, KIND, dtypeName<Type>(), elementShape<Type>(), doc, \
                            defaultOf<Type>(init)));
#define KIND "point"
    CV_FISHEYETRI_POINT_FIELDS(FT_ENTRY)
#undef KIND
#define KIND "solver"
    CV_FISHEYETRI_SOLVER_FIELDS(FT_ENTRY)
#undef KIND
#undef FT_ENTRY
#define FT_ENTRY(name, doc) t.append(py::make_tuple(#name, #name, "count", "int32", py::tuple(), doc, 0));
    CV_FISHEYETRI_COUNT_FIELDS(FT_ENTRY)
#undef FT_ENTRY
#define FT_ENTRY(Type, name, BatchType, missing, doc) \
    t.append(py::make_tuple(#name, #name, "view", dtypeName<Type>(), py::tuple(), doc, defaultOf<Type>(missing)));
    CV_FISHEYETRI_VIEW_FIELDS(FT_ENTRY)
#undef FT_ENTRY
    return py::tuple(t);
}

// The uncertainty attributes of TriangulationResult (issue 27).
void bindResultUncertainty(py::class_<R>& result) {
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
}

// TriangulationResult: its attributes from the record, the uncertainty fields, repr, pickle.
void bindResultClass(py::module_& m) {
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
    bindResultUncertainty(result);
    result.def("__repr__", &resultRepr)
        .def(py::pickle([](const R& r) -> py::object { return resultState(r); },
                        [](const py::object& s) { return resultFromState(s); }));
}

// TriangulationBatch: its arrays from the record, the results as a sequence, repr, pickle.
void bindBatchClass(py::module_& m) {
    py::class_<TriangulationBatch> batch(
        m, "TriangulationBatch",
        "The results of triangulatePoints() for P tracks over V cameras, as arrays (read-only; picklable).\n\n"
        "points (P, 3), status, method, certifiedBy, iterations (P,) int32, cost, residual, bound,\n"
        "residualLowerBound, gap (P,) float64, exact (P,) bool; angularErrors, reprojectionErrors (P, V)\n"
        "float64, viewStatus (P, V) int32 (NaN / LIFT_NOT_OBSERVED for views that do not see the track),\n"
        "inliers (P, V) bool (False where unseen), consensusProven (P,) bool, numObservations, numInliers (P,)\n"
        "int32 and the SDP solver's report solverStatus, ..., solverSolveTime (P,) (fisheyetri.RECORD_FIELDS).\n"
        "len(batch) is P; batch[i] is the TriangulationResult of track i (per-view arrays of length V).");
    for (const BatchColumn& c : batchColumns()) {
        batch.def_property_readonly(
            c.name.c_str(), [get = c.get](const TriangulationBatch& b) { return get(b); },
            (c.name + " -> " + c.type + ": per track, " + c.doc + ".").c_str());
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
}

// TriangulationResult and TriangulationBatch: attributes, arrays and pickles from the record.
void bindResultClasses(py::module_& m) {
    bindResultClass(m);
    bindBatchClass(m);
}

// f() with the GIL released (the C++ call of an entry point; f touches no Python object).
template <class F>
auto withoutGil(F f) {
    py::gil_scoped_release release;
    return f();
}

// triangulatePoints' tracks: (P, V, 2) pixels for V cameras, checked, as P rows of 2V (one NaN row
// when P == 0, so that the C++ checks still run); *numTracks = P.
cv::Mat trackRows(py::handle imagePoints, int V, const char* where, int* numTracks) {
    checkBatchFitsInMemory(imagePoints, V, where);
    DoubleArray tracks = asDoubleArray(imagePoints, where, "imagePoints");
    if (tracks.ndim() != 3 || tracks.shape(2) != 2)
        fail(where, "imagePoints must have shape (P, V, 2), got shape " + shapeString(tracks));
    if (tracks.shape(1) != V)
        fail(where, "imagePoints has " + std::to_string(tracks.shape(1)) + " views per track for " +
                        std::to_string(V) + " cameras; need shape (P, " + std::to_string(V) + ", 2)");
    if (tracks.shape(0) > INT_MAX) fail(where, "imagePoints has too many tracks");
    const int P = static_cast<int>(tracks.shape(0));
    cv::Mat flat(std::max(P, 1), 2 * V, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
    if (P > 0) std::memcpy(flat.ptr<double>(), tracks.data(), sizeof(double) * static_cast<size_t>(P) * 2 * V);
    *numTracks = P;
    return flat;
}

// The rows triangulated in chunks without the GIL, Ctrl-C checked between them (tracks are
// independent, so the results are those of one call). The chunk adapts to ~50 ms of work (16 tracks
// first, then up to 4096): Ctrl-C then reaches Python within about 0.05 s plus one track's time, for
// fast and slow methods alike.
std::vector<R> triangulateInChunks(const std::vector<ft::Camera>& cams, const cv::Mat& rows,
                                   const TriangulationParams& params) {
    std::vector<R> results;
    results.reserve(static_cast<size_t>(rows.rows));
    int chunk = 16;
    for (int first = 0; first < rows.rows;) {
        const int last = std::min(first + chunk, rows.rows);
        const cv::Mat part = rows.rowRange(first, last);
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<R> solved = withoutGil([&] { return ft::triangulatePoints(cams, part, params); });
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        results.insert(results.end(), std::make_move_iterator(solved.begin()), std::make_move_iterator(solved.end()));
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        first = last;
        const double scaled = seconds > 0.0 ? chunk * (0.05 / seconds) : 4.0 * chunk;
        chunk = static_cast<int>(std::max(1.0, std::min(4096.0, std::min(4.0 * chunk, scaled))));
    }
    return results;
}

// triangulatePoints: the cameras, the tracks and the settings checked, the tracks triangulated.
TriangulationBatch triangulateTracks(py::handle cameras, py::handle imagePoints, const py::kwargs& kwargs) {
    const char* where = "triangulatePoints";
    const std::vector<ft::Camera> cams = camerasOf(cameras, where, "cameras");
    const int V = static_cast<int>(cams.size());
    if (V < 2) fail(where, "need at least two cameras (got " + std::to_string(V) + ")");
    int P = 0;
    const cv::Mat rows = trackRows(imagePoints, V, where, &P);
    const TriangulationParams params = paramsOf(kwargs, where);
    TriangulationBatch b;
    b.numViews = V;
    b.results = triangulateInChunks(cams, rows, params);
    b.results.resize(static_cast<size_t>(P));
    return b;
}

// triangulate and triangulateRays: one point from pixels or from rays.
void bindTriangulate(py::module_& m, const std::string& keywords) {
    m.def(
        "triangulate",
        [](py::handle cameras, py::handle imagePoints, const py::kwargs& kwargs) {
            const char* where = "triangulate";
            const std::vector<ft::Camera> cams = camerasOf(cameras, where, "cameras");
            const cv::Mat uv = pointsMat(imagePoints, 2, where, "imagePoints");
            const TriangulationParams params = paramsOf(kwargs, where);
            return withoutGil([&] { return ft::triangulate(cams, uv, params); });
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
            return withoutGil([&] { return ft::triangulateRays(c, w, params); });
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
}

// setNumThreads, getNumThreads: the threads of triangulatePoints.
void bindThreads(py::module_& m) {
    m.def("setNumThreads", [](int n) { ft::setNumThreads(n); }, py::arg("numThreads"),
          "setNumThreads(numThreads: int) -> None\n\nThreads used by triangulatePoints (< 1: one per CPU). "
          "Results do not depend on it.");
    m.def("getNumThreads", []() { return ft::getNumThreads(); }, "getNumThreads() -> int\n\nThe value set by setNumThreads (default 1).");
}

// triangulatePoints: P tracks over V cameras.
void bindTriangulatePoints(py::module_& m, const std::string& keywords) {
    m.def(
        "triangulatePoints",
        &triangulateTracks,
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

}  // namespace

void bindTriangulation(py::module_& m) {
    bindParams(m);
    m.attr("RECORD_FIELDS") = recordFields();
    bindResultClasses(m);
    const std::string keywords = paramsSignature();
    bindTriangulate(m, keywords);
    bindThreads(m);
    bindTriangulatePoints(m, keywords);
}

}  // namespace fisheyetri_py
