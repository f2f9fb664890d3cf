// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// triangulateTracks: observation rows in which one (point, camera) pair may repeat -> one row per
// camera, picked and checked at the point (see tracks_batch.hpp), each kept solve the batch core's.
#include "opencv2/fisheyetri/tracks_batch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "batch_core.hpp"
#include "gauss_newton.hpp"
#include "observations_store.hpp"
#include "parallel.hpp"

namespace cv {
namespace fisheyetri {

namespace {

// The rows in (point, camera, row) order: offsets (P + 1) into `order`, and the distinct point indices.
void sortRows(size_t M, const int64_t* pid, const int32_t* cid, int64_t maxId, int V, std::vector<int64_t>* order,
              std::vector<int64_t>* offsets, std::vector<int64_t>* ids) {
    order->resize(M);
    ids->clear();
    offsets->clear();
    if (maxId <= static_cast<int64_t>(2 * M + 1024)) {
        // Two stable counting sorts: by camera, then by point.
        std::vector<int64_t> byCamera(M), start(static_cast<size_t>(std::max(V, 1)) + 1, 0);
        for (size_t r = 0; r < M; ++r) ++start[static_cast<size_t>(cid[r]) + 1];
        for (int c = 0; c < V; ++c) start[c + 1] += start[c];
        for (size_t r = 0; r < M; ++r) byCamera[start[static_cast<size_t>(cid[r])]++] = static_cast<int64_t>(r);
        std::vector<int64_t> at(static_cast<size_t>(maxId) + 2, 0);
        for (size_t r = 0; r < M; ++r) ++at[static_cast<size_t>(pid[r]) + 1];
        for (int64_t id = 0; id <= maxId; ++id) {
            if (at[id + 1] > 0) {
                ids->push_back(id);
                offsets->push_back(at[id]);
            }
            at[id + 1] += at[id];
        }
        for (int64_t r : byCamera) (*order)[at[static_cast<size_t>(pid[r])]++] = r;
    } else {
        for (size_t r = 0; r < M; ++r) (*order)[r] = static_cast<int64_t>(r);
        std::sort(order->begin(), order->end(), [&](int64_t a, int64_t b) {
            return pid[a] < pid[b] || (pid[a] == pid[b] && (cid[a] < cid[b] || (cid[a] == cid[b] && a < b)));
        });
        for (size_t i = 0; i < M; ++i)
            if (i == 0 || pid[(*order)[i]] != pid[(*order)[i - 1]]) {
                ids->push_back(pid[(*order)[i]]);
                offsets->push_back(static_cast<int64_t>(i));
            }
    }
    offsets->push_back(static_cast<int64_t>(M));
}

// The angle (rad) between a camera-frame bearing and the direction to world point x in that camera.
double angleAt(const Camera& cam, const Vec3d& bearing, const Vec3d& x) {
    const Vec3d xc = cam.R_cam_from_world * x + cam.t_cam_from_world;
    return std::atan2(norm(bearing.cross(xc)), bearing.dot(xc));
}

bool finitePoint(const Vec3d& x) { return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]); }

// The MSAC score of a solve over its rows: sum of min(theta^2, tau^2) (tau = 0: theta^2, a
// non-finite angle then infinite; else it counts tau^2); infinite unless the solve is a valid
// estimate (OK or NOT_CERTIFIED, finite, at least two inliers).
double msacScore(const TriangulationResult& r, double tau) {
    const double inf = std::numeric_limits<double>::infinity();
    int inliers = 0;
    for (bool b : r.inliers) inliers += b ? 1 : 0;
    if (!(r.status == STATUS_OK || r.status == STATUS_NOT_CERTIFIED) || !finitePoint(r.point) || inliers < 2) return inf;
    double s = 0.0;
    for (double t : r.angularErrors) {
        if (tau > 0.0) s += std::isfinite(t) ? std::min(t * t, tau * tau) : tau * tau;
        else s += std::isfinite(t) ? t * t : inf;
    }
    return s;
}

// The probe of a swap that fits worse at X1 (see triangulateTracks): one Newton step from X1 on
// sum_i (1 - cos theta_i) over the rays within tau there (all rays when tau = 0), and the truncated
// score sum_i min(theta_i^2, tau^2) at the point it reaches, with sin^2 theta_i for theta_i^2 (below it
// by a factor 1 - theta^2 / 3: a probe, not a result; X1's score when the step fails). `rays` have
// unit bearings.
double probeScore(const detail::Rays& rays, const Vec3d& x1, double tau) {
    const Eigen::Vector3d x(x1[0], x1[1], x1[2]);
    const double cosTau = std::cos(tau);
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    int count = 0;
    for (int i = 0; i < rays.size(); ++i) {
        const detail::ViewModel m = detail::viewModel(rays.centers[i], rays.bearings[i], x);
        if (tau > 0.0 && !(m.cosine >= cosTau)) continue;
        H += m.H, g += m.g, ++count;
    }
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    if (count < 2 || !detail::newtonStep(H, g, &d) || !d.allFinite()) d.setZero();
    const Eigen::Vector3d y = x + d;
    double score = 0.0;
    for (int i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d u = y - rays.centers[i];
        const double r2 = u.squaredNorm(), c = rays.bearings[i].dot(u);
        const double sin2 = r2 > 0.0 ? rays.bearings[i].cross(u).squaredNorm() / r2 : 0.0;
        const double t2 = c > 0.0 ? sin2 : std::numeric_limits<double>::infinity();  // behind: beyond tau
        score += tau > 0.0 ? std::min(t2, tau * tau) : t2;
    }
    return score;
}

// Per thread: the point's rows, their lifts and picks, the two solves.
struct Scratch {
    std::vector<int> lift;        // per row of the point: LiftStatus, -1 not lifted here
    std::vector<Vec3d> bearing;   // per row of the point (rows of repeated cameras)
    std::vector<int> runStart;    // per repeated camera: its first row in the point, then the end
    std::vector<int> pick, pick2; // per repeated camera: its row (point-local) in the first / second solve
    std::vector<int> first;       // per repeated camera: its first lifting row
    std::vector<int64_t> rows1, rows2;
    detail::Rays rays, probeRays;
    bool lifted = false;                 // every row of the point lifted here (lift, bearing)
    std::vector<int> solveStatus;
    std::vector<Vec3d> solveBearings;
    TriangulationResult r1, r2;
};

class TrackSolver {
public:
    TrackSolver(const detail::PreparedCameras& pc, size_t M, const int64_t* pid, const int32_t* cid, const double* uv,
                const double* priors, size_t numPriors, int rule, const TriangulationParams& params,
                const detail::SolverOptions& options, const std::vector<int64_t>& order, const std::vector<int64_t>& offsets,
                TrackBatch* out)
        : pc_(pc), pid_(pid), cid_(cid), uv_(uv), priors_(priors), numPriors_(numPriors), rule_(rule), params_(params),
          options_(options), order_(order), offsets_(offsets), out_(out) {
        const size_t P = offsets.size() - 1;
        decided_.assign(P, 0), changed_.assign(P, 0), resolved_.assign(P, 0);
        local_.assign(rule == REPEATED_BEST ? M : 0, 0);
    }

    void run(int64_t begin, int64_t end) {
        const int threads = fisheyetri::getNumThreads();
        auto range = [&](const Range& rg) {
            thread_local Scratch s;
            for (int i = rg.start; i < rg.end; ++i) point(begin + i, &s);
        };
        const int n = static_cast<int>(end - begin);
        if (threads <= 1 || n < 64) range(Range(0, n));
        else detail::parallelFor(Range(0, n), range, static_cast<double>(threads) * 4.0);
    }

    void totals() {
        for (size_t p = 0; p < decided_.size(); ++p) {
            out_->repeatedDecided += decided_[p];
            out_->repeatedChanged += changed_[p];
            out_->repeatedResolved += resolved_[p];
        }
    }

private:
    Vec2d pixel(int64_t r) const { return Vec2d(uv_[2 * r], uv_[2 * r + 1]); }

    // The solve of `rows` (camera order); with s->lifted, their lifts are the point's (s->lift, s->bearing).
    void solve(const std::vector<int64_t>& rows, Scratch* s, TriangulationResult* r) const {
        const int64_t off[2] = {0, static_cast<int64_t>(rows.size())};
        detail::ObservationGroups one;
        one.cameraIndices = cid_, one.imagePoints = uv_, one.offsets = off, one.order = rows.data(), one.count = 1;
        if (!s->lifted) {
            detail::triangulateGroup(pc_, one, 0, params_, options_, "triangulateTracks", &s->rays, r);
            return;
        }
        s->solveStatus.clear(), s->solveBearings.clear();
        for (const int64_t row : rows) {
            const int j = local_[static_cast<size_t>(row)];
            s->solveStatus.push_back(s->lift[j]);
            s->solveBearings.push_back(s->bearing[j]);
        }
        detail::triangulateGroup(pc_, one, 0, params_, options_, "triangulateTracks", &s->rays, r, s->solveStatus.data(),
                                 s->solveBearings.data());
    }

    void point(int64_t g, Scratch* s) {
        const int64_t* rows = order_.data() + offsets_[g];
        const int k = static_cast<int>(offsets_[g + 1] - offsets_[g]);
        const double tau = params_.maxAngularError;
        const int64_t id = pid_[rows[0]];
        Vec3d prior(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
        if (priors_ && static_cast<size_t>(id) < numPriors_) prior = Vec3d(priors_ + 3 * id);
        const bool hasPrior = finitePoint(prior);
        s->lift.assign(k, -1);
        s->bearing.resize(k);
        s->runStart.clear(), s->pick.clear(), s->first.clear();
        s->rows1.clear();
        // With REPEATED_BEST, a point with a repeated camera has every row lifted once, here: the prior's
        // refinement, the picks and the solves use these lifts.
        s->lifted = false;
        if (rule_ == REPEATED_BEST)
            for (int j = 1; j < k && !s->lifted; ++j) s->lifted = cid_[rows[j]] == cid_[rows[j - 1]];
        if (s->lifted)
            for (int j = 0; j < k; ++j) {
                local_[static_cast<size_t>(rows[j])] = j;
                s->lift[j] = pc_.cameras[cid_[rows[j]]].liftPixel(pixel(rows[j]), s->bearing[j]);
            }
        // Rows of one camera are neighbours: a run of two or more is a repeated camera.
        for (int j = 0; j < k;) {
            int e = j + 1;
            while (e < k && cid_[rows[e]] == cid_[rows[j]]) ++e;
            if (e - j == 1) {
                s->rows1.push_back(rows[j]);
            } else {
                const Camera& cam = pc_.cameras[cid_[rows[j]]];
                int firstLift = -1, pick = -1;
                double best = std::numeric_limits<double>::infinity();
                for (int i = j; i < e; ++i) {
                    if (!s->lifted) s->lift[i] = cam.liftPixel(pixel(rows[i]), s->bearing[i]);
                    if (s->lift[i] != LIFT_OK) continue;
                    if (firstLift < 0) firstLift = i;
                    if (rule_ == REPEATED_BEST && hasPrior) {
                        const double a = angleAt(cam, s->bearing[i], prior);
                        if (a < best) best = a, pick = i;
                    }
                }
                if (pick < 0) pick = firstLift;
                if (pick >= 0) s->rows1.push_back(rows[pick]);
                int lifting = 0;
                for (int i = j; i < e; ++i) lifting += s->lift[i] == LIFT_OK ? 1 : 0;
                if (lifting >= 2) {
                    s->runStart.push_back(j);
                    s->pick.push_back(pick);
                    s->first.push_back(firstLift);
                }
            }
            j = e;
        }
        // Camera order is kept: runs are contiguous and give one row each. No row to solve (none lifts):
        // the point keeps the batch's defaults, never solved.
        if (s->rows1.empty()) {
            finishRows(rows, k, s);
            return;
        }
        solve(s->rows1, s, &s->r1);
        // A row seen once whose pixel does not lift leaves the point, which is solved without it.
        bool dark = false;
        for (size_t j = 0; j < s->rows1.size(); ++j) dark |= s->r1.viewStatus[j] != LIFT_OK;
        if (dark) {
            std::vector<int64_t>& kept = s->rows2;
            kept.clear();
            for (size_t j = 0; j < s->rows1.size(); ++j) {
                if (s->r1.viewStatus[j] == LIFT_OK) kept.push_back(s->rows1[j]);
                else out_->batch.viewStatus[static_cast<size_t>(s->rows1[j])] = s->r1.viewStatus[j];
            }
            s->rows1.swap(kept);
            if (s->rows1.empty()) {
                finishRows(rows, k, s);
                return;
            }
            solve(s->rows1, s, &s->r1);
        }
        const std::vector<int64_t>* finalRows = &s->rows1;
        const TriangulationResult* finalResult = &s->r1;
        const size_t runs = s->pick.size();
        if (rule_ == REPEATED_BEST && runs > 0 && finitePoint(s->r1.point)) {
            decided_[g] = static_cast<int32_t>(runs);
            bool swapped = false;
            s->rows2.assign(s->rows1.begin(), s->rows1.end());
            s->pick2.assign(s->pick.begin(), s->pick.end());
            for (size_t u = 0; u < runs; ++u) {
                const int j = s->runStart[u];
                const Camera& cam = pc_.cameras[cid_[rows[j]]];
                const int chosen = s->pick[u];
                const double atChosen = angleAt(cam, s->bearing[chosen], s->r1.point);
                int alt = -1;
                double best = std::numeric_limits<double>::infinity();
                for (int i = j; i < k && cid_[rows[i]] == cid_[rows[j]]; ++i) {
                    if (i == chosen || s->lift[i] != LIFT_OK) continue;
                    const double a = angleAt(cam, s->bearing[i], s->r1.point);
                    if (a < best) best = a, alt = i;
                }
                if (alt >= 0 && best < atChosen) {
                    std::replace(s->rows2.begin(), s->rows2.end(), rows[chosen], rows[alt]);
                    s->pick2[u] = alt;
                    swapped = true;
                }
            }
            if (!swapped) {
                // No alternative fits better at X1, which was solved with the picks and may have been pulled
                // toward them: the closest alternative (least margin) is probed from X1 (probeScore) and
                // solved for real only when the probe scores below X1.
                int bestRun = -1, bestAlt = -1;
                double bestMargin = std::numeric_limits<double>::infinity();
                for (size_t u = 0; u < runs; ++u) {
                    const int j = s->runStart[u];
                    const Camera& cam = pc_.cameras[cid_[rows[j]]];
                    const double atChosen = angleAt(cam, s->bearing[s->pick[u]], s->r1.point);
                    for (int i = j; i < k && cid_[rows[i]] == cid_[rows[j]]; ++i) {
                        if (i == s->pick[u] || s->lift[i] != LIFT_OK) continue;
                        const double margin = angleAt(cam, s->bearing[i], s->r1.point) - atChosen;
                        if (margin < bestMargin) bestMargin = margin, bestRun = static_cast<int>(u), bestAlt = i;
                    }
                }
                if (bestRun >= 0) {
                    // The first solve's world rays (the scratch holds them, rows1's in order), the swapped
                    // camera's ray replaced by the alternative's.
                    std::replace(s->rows2.begin(), s->rows2.end(), rows[s->pick[bestRun]], rows[bestAlt]);
                    s->probeRays.centers.assign(s->rays.centers.begin(), s->rays.centers.end());
                    s->probeRays.bearings.assign(s->rays.bearings.begin(), s->rays.bearings.end());
                    for (Eigen::Vector3d& b : s->probeRays.bearings) b.normalize();
                    const size_t at = static_cast<size_t>(
                        std::find(s->rows1.begin(), s->rows1.end(), rows[s->pick[bestRun]]) - s->rows1.begin());
                    const int c = cid_[rows[bestAlt]];
                    const Vec3d w = pc_.toWorld(c, s->bearing[bestAlt]);
                    if (at < s->probeRays.bearings.size()) s->probeRays.bearings[at] = Eigen::Vector3d(w[0], w[1], w[2]).normalized();
                    const double score1 = msacScore(s->r1, tau);
                    if (std::isfinite(score1) &&
                        probeScore(s->probeRays, s->r1.point, tau) < score1) {
                        s->pick2[bestRun] = bestAlt;
                        swapped = true;
                    }
                }
            }
            if (swapped) {
                resolved_[g] = 1;
                solve(s->rows2, s, &s->r2);
                if (msacScore(s->r2, tau) < msacScore(s->r1, tau)) finalRows = &s->rows2, finalResult = &s->r2;
            }
        }
        // Changed pairs: the kept row of a repeated camera is not its first lifting one.
        int changed = 0;
        for (size_t u = 0; u < runs; ++u) changed += (finalResult == &s->r2 ? s->pick2[u] : s->pick[u]) != s->first[u] ? 1 : 0;
        changed_[g] = changed;
        // The kept solve's record and rows; every row's lift status.
        const int64_t off[2] = {0, static_cast<int64_t>(finalRows->size())};
        detail::ObservationGroups one;
        one.cameraIndices = cid_, one.imagePoints = uv_, one.offsets = off, one.order = finalRows->data(), one.count = 1;
        detail::storeGroup(&out_->batch, static_cast<size_t>(g), one, 0, *finalResult);
        for (const int64_t r : *finalRows) out_->solved[static_cast<size_t>(r)] = 1;
        finishRows(rows, k, s);
    }

    // Every row's lift status (the rows lifted here).
    void finishRows(const int64_t* rows, int k, const Scratch* s) {
        for (int j = 0; j < k; ++j)
            if (s->lift[j] >= 0) out_->batch.viewStatus[static_cast<size_t>(rows[j])] = s->lift[j];
    }

    const detail::PreparedCameras& pc_;
    const int64_t* pid_;
    const int32_t* cid_;
    const double* uv_;
    const double* priors_;
    size_t numPriors_;
    int rule_;
    const TriangulationParams& params_;
    const detail::SolverOptions& options_;
    const std::vector<int64_t>& order_;
    const std::vector<int64_t>& offsets_;
    TrackBatch* out_;
    std::vector<int32_t> decided_, changed_, resolved_;
    std::vector<int> local_;  // per row, its index among its point's rows (REPEATED_BEST)
};

}  // namespace

bool triangulateTracks(const std::vector<Camera>& cameras, size_t M, const int64_t* pid, const int32_t* cid,
                       const double* uv, const double* priors, size_t numPriors, int rule,
                       const TriangulationParams& params, TrackBatch* out, const ObservationProgress& progress) {
    const char* where = "triangulateTracks";
    params.check(where);
    detail::checkCameras(cameras, where);
    if (!out) CV_Error(Error::StsBadArg, format("%s: out is null", where));
    if (M > 0 && (!pid || !cid || !uv)) CV_Error(Error::StsBadArg, format("%s: null input arrays for %zu rows", where, M));
    if (numPriors > 0 && !priors) CV_Error(Error::StsBadArg, format("%s: %zu priors but a null array", where, numPriors));
    if (rule != REPEATED_FIRST && rule != REPEATED_BEST)
        CV_Error(Error::StsBadArg, format("%s: rule %d is not a RepeatedImageRule (0 first, 1 best)", where, rule));
    const int V = static_cast<int>(cameras.size());
    const int64_t maxId = detail::checkObservationRows(where, M, pid, cid, V, nullptr);  // sorted below in any case
    std::vector<int64_t> order, offsets;
    sortRows(M, pid, cid, maxId, V, &order, &offsets, &out->batch.pointIndices);
    const int64_t P = static_cast<int64_t>(out->batch.pointIndices.size());
    detail::resetObservationBatch(static_cast<size_t>(P), M, params.method, &out->batch);
    out->batch.certificates.assign(params.exportCertificates ? static_cast<size_t>(P) : 0, Certificate());
    out->solved.assign(M, 0);
    out->repeatedDecided = out->repeatedChanged = out->repeatedResolved = 0;
    const detail::SolverOptions options = detail::solverOptionsOf(params);
    const detail::PreparedCameras prepared(cameras);
    TrackSolver solver(prepared, M, pid, cid, uv, priors, numPriors, rule, params, options, order, offsets, out);
    if (!progress) {
        solver.run(0, P);
        solver.totals();
        return true;
    }
    // Chunks of about 50 ms, progress after each (as triangulateObservations).
    int64_t chunk = std::max(1, fisheyetri::getNumThreads());
    for (int64_t first = 0; first < P;) {
        const int64_t last = std::min(P, first + chunk);
        const auto t0 = std::chrono::steady_clock::now();
        solver.run(first, last);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        first = last;
        if (!progress(first, P)) {
            solver.totals();
            return false;
        }
        const double scaled = seconds > 0.0 ? static_cast<double>(chunk) * (0.05 / seconds) : 4.0 * chunk;
        chunk = static_cast<int64_t>(std::max(1.0, std::min({262144.0, 4.0 * static_cast<double>(chunk), scaled})));
    }
    solver.totals();
    if (P == 0) return progress(0, 0);
    return true;
}

}  // namespace fisheyetri
}  // namespace cv
