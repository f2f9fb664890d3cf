// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The maximum-consensus views, then the per-point solve on them (see robust_point.hpp).
#include "robust_point.hpp"

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "../problem.hpp"
#include "../solve_point.hpp"
#include "consensus.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

// solveAllViews() on the views of `mask` (count of them; every view when count == n, exactly the
// solve without outlier handling), then every view's angular error at the point: the inliers' as
// the solve computed them, the others' from their world rays. No point: angularErrors empty.
void solveOnViews(const Rays& worldRays, const std::vector<char>& mask, int count, const TriangulationParams& params,
                  const SolverOptions& options, const char* where, TriangulationResult* out) {
    thread_local Rays inlierRays;
    const int n = worldRays.size();
    if (count == n) {
        solveAllViews(worldRays, params, options, where, out);
        return;
    }
    inlierRays.centers.clear(), inlierRays.bearings.clear();
    for (int i = 0; i < n; ++i)
        if (mask[i]) inlierRays.centers.push_back(worldRays.centers[i]), inlierRays.bearings.push_back(worldRays.bearings[i]);
    solveAllViews(inlierRays, params, options, where, out);
    if (out->angularErrors.empty()) return;  // no point (degenerate inlier rays)
    thread_local std::vector<double> inlierErrors;
    inlierErrors.swap(out->angularErrors);
    out->angularErrors.resize(n);
    const Eigen::Vector3d x(out->point[0], out->point[1], out->point[2]);
    for (int i = 0, k = 0; i < n; ++i)
        out->angularErrors[i] = mask[i] ? inlierErrors[k++] : angularError(worldRays.centers[i], worldRays.bearings[i], x);
}

// One set of the INLIERS_AT_POINT iteration and the solve on it.
struct AtPointTrial {
    std::vector<char> mask;
    int count = 0;
    TriangulationResult result;
};

// Caps the INLIERS_AT_POINT iteration: solves per point, the first (on S) included.
constexpr int kMaxAtPointSolves = 8;

// The views within tau at the point of r (a NaN error, no ray, is not); returns their number.
int viewsWithin(const TriangulationResult& r, double tau, std::vector<char>* mask) {
    const int n = static_cast<int>(r.angularErrors.size());
    int count = 0;
    mask->resize(n);
    for (int i = 0; i < n; ++i) count += (*mask)[i] = r.angularErrors[i] <= tau;
    return count;
}

// Every field solveAllViews() writes, from `from` (per-view vectors copied into *to's capacity).
void copySolve(const TriangulationResult& from, TriangulationResult* to) {
    to->point = from.point;
    to->status = from.status;
    to->method = from.method;
    to->cost = from.cost;
    to->residual = from.residual;
    to->bound = from.bound;
    to->residualLowerBound = from.residualLowerBound;
    to->gap = from.gap;
    to->exact = from.exact;
    to->certifiedBy = from.certifiedBy;
    to->iterations = from.iterations;
    to->solver = from.solver;
    to->angularErrors.assign(from.angularErrors.begin(), from.angularErrors.end());
}

// INLIERS_AT_POINT from the maximum consensus c: the set becomes the views within tau at the
// point of the solve on the current set, until it is stable (see InlierRule). Writes the chosen
// set's solve, inliers and consensusProven into *out.
void iterateAtPoint(const Rays& worldRays, const ConsensusOutcome& c, const TriangulationParams& params,
                    const SolverOptions& options, const char* where, TriangulationResult* out) {
    thread_local std::vector<AtPointTrial> trials;  // kept across points: no allocation once warm
    thread_local std::vector<char> next;
    const int n = worldRays.size();
    const double tau = params.maxAngularError;
    if (trials.size() < static_cast<size_t>(kMaxAtPointSolves)) trials.resize(kMaxAtPointSolves);
    auto solveTrial = [&](int t, const std::vector<char>& mask, int count) {
        AtPointTrial& trial = trials[t];
        trial.mask.assign(mask.begin(), mask.end());
        trial.count = count;
        resetResult(&trial.result);
        trial.result.method = params.method;
        solveOnViews(worldRays, mask, count, params, options, where, &trial.result);
    };
    solveTrial(0, c.inliers, c.count);
    int chosen = 0;
    for (int cur = 0; !trials[cur].result.angularErrors.empty();) {
        const int count = viewsWithin(trials[cur].result, tau, &next);
        if (next == trials[cur].mask || count < 2) {  // stable, or too few views: keep the current set
            chosen = cur;
            break;
        }
        int seen = -1;
        for (int t = 0; t < cur && seen < 0; ++t)
            if (trials[t].mask == next) seen = t;
        if (seen >= 0) {  // a cycle trials[seen..cur]: more views, then the lower residual, then the earlier
            chosen = seen;
            for (int t = seen + 1; t <= cur; ++t) {
                const AtPointTrial &a = trials[t], &b = trials[chosen];
                if (a.count > b.count || (a.count == b.count && a.result.residual < b.result.residual)) chosen = t;
            }
            break;
        }
        chosen = cur;
        if (cur + 1 == kMaxAtPointSolves) break;  // the cap: the last set
        solveTrial(cur + 1, next, count);
        if (trials[cur + 1].result.angularErrors.empty()) break;  // no point on the new set: keep the current one
        ++cur;
        chosen = cur;
    }
    const AtPointTrial& best = trials[chosen];
    copySolve(best.result, out);
    for (int i = 0; i < n; ++i) out->inliers[i] = best.mask[i] != 0;
    // A proven maximum consensus: S itself, or a set of |S| views that its point shows feasible.
    bool feasible = !best.result.angularErrors.empty();
    for (int i = 0; i < n && feasible; ++i)
        if (best.mask[i] && !(best.result.angularErrors[i] <= tau)) feasible = false;
    out->consensusProven = c.proven && (chosen == 0 || (best.count == c.count && feasible));
}

}  // namespace

void solveRobustPoint(const Rays& worldRays, const TriangulationParams& params, const SolverOptions& options,
                      const char* where, TriangulationResult* out) {
    thread_local PointProblem problem;
    thread_local ConeWorkspace cones;
    const int n = worldRays.size();
    out->method = params.method;
    out->inliers.assign(n, false);
    if (!makeProblem(worldRays, params.minDistanceRel, params.maxDistanceRel, &problem)) {
        out->status = STATUS_DEGENERATE;  // zero baseline: depth is not observable
        return;
    }
    ConsensusOptions co;
    co.tau = params.maxAngularError;
    co.maxProofViews = params.consensusMaxProofViews;
    co.local = options.automatic.local;
    const ConsensusOutcome c = findConsensus(problem, co, &cones);
    out->consensusProven = c.proven;
    if (c.count < 2) {  // no two views agree: no inlier, no point
        out->status = STATUS_NO_CONSENSUS;
        return;
    }
    if (params.inlierRule == INLIERS_AT_POINT) {
        iterateAtPoint(worldRays, c, params, options, where, out);
        return;
    }
    for (int i = 0; i < n; ++i) out->inliers[i] = c.inliers[i] != 0;
    solveOnViews(worldRays, c.inliers, c.count, params, options, where, out);
}

void applyMinTriangulationAngle(const Rays& worldRays, double minAngle, TriangulationResult* out) {
    if (out->status != STATUS_OK) return;
    const Eigen::Vector3d x(out->point[0], out->point[1], out->point[2]);
    double largest = 0.0;
    for (int i = 0; i < worldRays.size(); ++i) {
        if (!out->inliers[i]) continue;
        const Eigen::Vector3d ui = x - worldRays.centers[i];
        for (int j = 0; j < i; ++j) {
            if (!out->inliers[j]) continue;
            const Eigen::Vector3d uj = x - worldRays.centers[j];
            largest = std::max(largest, std::atan2(ui.cross(uj).norm(), ui.dot(uj)));
        }
    }
    if (largest < minAngle) out->status = STATUS_LOW_PARALLAX;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
