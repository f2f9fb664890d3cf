// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// triangulateObservations: observation rows (point, camera, pixel) in any order -> per-point and
// per-row arrays. Checks once, groups the rows by point, then the batch core.
#include "opencv2/fisheyetri/observations_batch.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <utility>

#include "batch_core.hpp"
#include "input.hpp"
#include "observations_store.hpp"

namespace cv {
namespace fisheyetri {

namespace {

// The rows grouped by point, in ascending point index: offsets (P + 1), the rows in group order
// (empty when the input is already non-decreasing: identity) and the distinct indices.
struct Grouping {
    std::vector<int64_t> offsets;
    std::vector<int64_t> order;
};

void groupRows(size_t M, const int64_t* pid, bool sorted, int64_t maxId, Grouping* gr, std::vector<int64_t>* ids) {
    ids->clear();
    gr->offsets.clear();
    gr->order.clear();
    if (sorted) {
        for (size_t r = 0; r < M; ++r)
            if (r == 0 || pid[r] != pid[r - 1]) {
                ids->push_back(pid[r]);
                gr->offsets.push_back(static_cast<int64_t>(r));
            }
        gr->offsets.push_back(static_cast<int64_t>(M));
        return;
    }
    gr->order.resize(M);
    if (maxId <= static_cast<int64_t>(2 * M + 1024)) {
        // Dense indices: a stable counting sort, O(M + max index).
        std::vector<int64_t> start(static_cast<size_t>(maxId) + 2, 0);
        for (size_t r = 0; r < M; ++r) ++start[static_cast<size_t>(pid[r]) + 1];
        for (int64_t id = 0; id <= maxId; ++id) {
            if (start[id + 1] > 0) {
                ids->push_back(id);
                gr->offsets.push_back(start[id]);
            }
            start[id + 1] += start[id];
        }
        gr->offsets.push_back(static_cast<int64_t>(M));
        for (size_t r = 0; r < M; ++r) gr->order[start[static_cast<size_t>(pid[r])]++] = static_cast<int64_t>(r);
        return;
    }
    // Sparse indices: sort (index, row) pairs; the row breaks ties, so the sort is stable.
    std::vector<std::pair<int64_t, int64_t>> keys(M);
    for (size_t r = 0; r < M; ++r) keys[r] = {pid[r], static_cast<int64_t>(r)};
    std::sort(keys.begin(), keys.end());
    for (size_t i = 0; i < M; ++i) {
        if (i == 0 || keys[i].first != keys[i - 1].first) {
            ids->push_back(keys[i].first);
            gr->offsets.push_back(static_cast<int64_t>(i));
        }
        gr->order[i] = keys[i].second;
    }
    gr->offsets.push_back(static_cast<int64_t>(M));
}

// Each group's rows in ascending camera index, so that a point's result does not depend on the
// order of its rows (the solvers' sums run in that order) and equals triangulatePoints' (which
// lists the views in camera order). The same (point, camera) pair in two rows is misuse (two
// pixels for one ray), found as equal neighbours.
void orderByCamera(size_t M, const int32_t* cid, const std::vector<int64_t>& ids, Grouping* gr, const char* where) {
    const std::vector<int64_t>& off = gr->offsets;
    const size_t P = ids.size();
    auto rowAt = [&](int64_t i) { return gr->order.empty() ? i : gr->order[static_cast<size_t>(i)]; };
    bool ascending = true;
    for (size_t g = 0; g < P && ascending; ++g)
        for (int64_t i = off[g] + 1; i < off[g + 1]; ++i)
            if (!(cid[rowAt(i - 1)] < cid[rowAt(i)])) {
                ascending = false;
                break;
            }
    if (ascending) return;
    if (gr->order.empty()) {
        gr->order.resize(M);
        for (size_t r = 0; r < M; ++r) gr->order[r] = static_cast<int64_t>(r);
    }
    for (size_t g = 0; g < P; ++g) {
        const auto first = gr->order.begin() + off[g], last = gr->order.begin() + off[g + 1];
        std::sort(first, last, [&](int64_t a, int64_t b) { return cid[a] < cid[b] || (cid[a] == cid[b] && a < b); });
        for (auto it = first + 1; it < last; ++it)
            if (cid[*it] == cid[*(it - 1)])
                CV_Error(Error::StsBadArg, format("%s: rows %lld and %lld both observe point %lld from camera %d; each (point, "
                                                  "camera) pair may appear once", where, static_cast<long long>(*(it - 1)),
                                                  static_cast<long long>(*it), static_cast<long long>(ids[g]), cid[*it]));
    }
}

// Struct-of-arrays layout: the point's record at its slot, the per-row arrays at the input rows.
class ArraySink : public detail::GroupSink {
public:
    explicit ArraySink(ObservationBatch* out) : out_(out) {}
    void store(int64_t g, const detail::ObservationGroups& groups, TriangulationResult& seen) override {
        detail::storeGroup(out_, static_cast<size_t>(g), groups, g, seen);
    }

private:
    ObservationBatch* out_;
};

}  // namespace

namespace detail {

void storeGroup(ObservationBatch* out, size_t p, const ObservationGroups& groups, int64_t g, const TriangulationResult& seen) {
    ObservationBatch& o = *out;
    const int k = groups.size(g);
#define FT_STORE(Type, name, batchName, BatchType, init, doc) o.batchName[p] = static_cast<BatchType>(seen.name);
    CV_FISHEYETRI_POINT_FIELDS(FT_STORE)
#undef FT_STORE
#define FT_STORE(Type, name, batchName, BatchType, init, doc) o.batchName[p] = static_cast<BatchType>(seen.solver.name);
    CV_FISHEYETRI_SOLVER_FIELDS(FT_STORE)
#undef FT_STORE
    int kept = 0;
    for (int j = 0; j < k; ++j) {
        const size_t r = static_cast<size_t>(groups.row(g, j));
        // A point without an estimate has no angular / reprojection errors: its rows keep NaN.
#define FT_STORE(Type, name, BatchType, missing, doc) \
    if (static_cast<size_t>(j) < seen.name.size()) o.name[r] = static_cast<BatchType>(seen.name[j]);
        CV_FISHEYETRI_VIEW_FIELDS(FT_STORE)
#undef FT_STORE
        kept += o.inliers[r] ? 1 : 0;
    }
    o.numObservations[p] = k;
    o.numInliers[p] = kept;
    if (p < o.certificates.size()) o.certificates[p] = seen.certificate;  // exportCertificates
}

// Every array at its default: P points, M rows.
int64_t checkObservationRows(const char* where, size_t M, const int64_t* pid, const int32_t* cid, int V, bool* sorted) {
    int64_t maxId = -1;
    bool nonDecreasing = true;
    for (size_t r = 0; r < M; ++r) {
        if (pid[r] < 0)
            CV_Error(Error::StsBadArg, format("%s: row %zu has point index %lld; point indices must be >= 0", where, r,
                                              static_cast<long long>(pid[r])));
        if (cid[r] < 0 || cid[r] >= V)
            CV_Error(Error::StsBadArg, format("%s: row %zu has camera index %d; camera indices must be in [0, %d) (%d cameras)",
                                              where, r, static_cast<int>(cid[r]), V, V));
        if (r > 0 && pid[r] < pid[r - 1]) nonDecreasing = false;
        maxId = std::max(maxId, pid[r]);
    }
    if (sorted) *sorted = nonDecreasing;
    return maxId;
}

void resetObservationBatch(size_t P, size_t M, int method, ObservationBatch* o) {
    o->method = method;
#define FT_RESET(Type, name, batchName, BatchType, init, doc) o->batchName.assign(P, static_cast<BatchType>(init));
    CV_FISHEYETRI_POINT_FIELDS(FT_RESET)
    CV_FISHEYETRI_SOLVER_FIELDS(FT_RESET)
#undef FT_RESET
#define FT_RESET(name, doc) o->name.assign(P, 0);
    CV_FISHEYETRI_COUNT_FIELDS(FT_RESET)
#undef FT_RESET
#define FT_RESET(Type, name, BatchType, missing, doc) o->name.assign(M, static_cast<BatchType>(missing));
    CV_FISHEYETRI_VIEW_FIELDS(FT_RESET)
#undef FT_RESET
}

}  // namespace detail

bool triangulateObservations(const std::vector<Camera>& cameras, size_t M, const int64_t* pid, const int32_t* cid,
                             const double* uv, const TriangulationParams& params, ObservationBatch* out,
                             const ObservationProgress& progress) {
    const char* where = "triangulateObservations";
    params.check(where);
    detail::checkCameras(cameras, where);
    if (!out) CV_Error(Error::StsBadArg, format("%s: out is null", where));
    if (M > 0 && (!pid || !cid || !uv)) CV_Error(Error::StsBadArg, format("%s: null input arrays for %zu rows", where, M));
    const int V = static_cast<int>(cameras.size());
    bool sorted = true;
    const int64_t maxId = detail::checkObservationRows(where, M, pid, cid, V, &sorted);
    detail::ObservationGroups groups;
    Grouping grouping;
    groupRows(M, pid, sorted, maxId, &grouping, &out->pointIndices);
    orderByCamera(M, cid, out->pointIndices, &grouping, where);
    groups.cameraIndices = cid;
    groups.imagePoints = uv;
    groups.offsets = grouping.offsets.data();
    groups.order = grouping.order.empty() ? nullptr : grouping.order.data();
    groups.count = static_cast<int64_t>(out->pointIndices.size());
    const int64_t P = groups.count;
    detail::resetObservationBatch(static_cast<size_t>(P), M, params.method, out);
    out->certificates.assign(params.exportCertificates ? static_cast<size_t>(P) : 0, Certificate());
    const detail::SolverOptions options = detail::solverOptionsOf(params);
    const detail::PreparedCameras prepared(cameras);
    ArraySink sink(out);
    if (!progress) {
        detail::triangulateGroups(prepared, groups, 0, P, params, options, where, &sink);
        return true;
    }
    // Chunks of about 50 ms (one point per thread first, growing at most 4x a chunk: a slow
    // method, METHOD_SDP at ms per point, reports within one point's time), progress after each.
    int64_t chunk = std::max(1, fisheyetri::getNumThreads());
    for (int64_t first = 0; first < P;) {
        const int64_t last = std::min(P, first + chunk);
        const auto t0 = std::chrono::steady_clock::now();
        detail::triangulateGroups(prepared, groups, first, last, params, options, where, &sink);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        first = last;
        if (!progress(first, P)) return false;
        const double scaled = seconds > 0.0 ? static_cast<double>(chunk) * (0.05 / seconds) : 4.0 * chunk;
        chunk = static_cast<int64_t>(std::max(1.0, std::min({262144.0, 4.0 * static_cast<double>(chunk), scaled})));
    }
    if (P == 0) return progress(0, 0);
    return true;
}

ObservationBatch triangulateObservations(const std::vector<Camera>& cameras, const std::vector<int64_t>& pointIndices,
                                         const std::vector<int>& cameraIndices, InputArray imagePoints,
                                         const TriangulationParams& params) {
    const char* where = "triangulateObservations";
    if (cameraIndices.size() != pointIndices.size())
        CV_Error(Error::StsBadArg, format("%s: %zu point indices and %zu camera indices; need one of each per row", where,
                                          pointIndices.size(), cameraIndices.size()));
    std::vector<double> uv;
    if (!imagePoints.empty()) detail::readPoints(imagePoints, 2, where, "imagePoints", &uv);
    if (uv.size() != 2 * pointIndices.size())
        CV_Error(Error::StsBadArg, format("%s: imagePoints has %zu points for %zu rows; need one pixel per row", where,
                                          uv.size() / 2, pointIndices.size()));
    static_assert(sizeof(int) == sizeof(int32_t), "int is 32 bits");
    ObservationBatch out;
    triangulateObservations(cameras, pointIndices.size(), pointIndices.data(),
                            reinterpret_cast<const int32_t*>(cameraIndices.data()), uv.data(), params, &out);
    return out;
}

}  // namespace fisheyetri
}  // namespace cv
