// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The maximum-consensus views, then the per-point solve on them (see robust_point.hpp).
#include "robust_point.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "../problem.hpp"
#include "../point_core.hpp"
#include "angle_test.hpp"
#include "consensus.hpp"
#include "restart_screen.hpp"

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

// AutoOptions::movesOn for the iteration's solves: the views within tau at the point (the angle
// test of the consensus search) are not the set being solved.
struct MoveOnGuess {
    const Rays* worldRays = nullptr;
    const std::vector<char>* mask = nullptr;
    AngleTest test{0.0};
    bool always = false;  // atPointMoveOnGuess() == 2
};

bool movesOnAt(const void* context, const Eigen::Vector3d& x) {
    const MoveOnGuess& g = *static_cast<const MoveOnGuess*>(context);
    const Rays& rays = *g.worldRays;
    if (g.always) {
        ++robustPointCounters().movedOnUncertified;
        return true;
    }
    for (int i = 0; i < rays.size(); ++i)
        if (g.test.within(rays.centers[i], rays.bearings[i], x) != ((*g.mask)[i] != 0)) {
            ++robustPointCounters().movedOnUncertified;
            return true;
        }
    return false;
}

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
    copyPointFields(from, to);
    to->angularErrors.assign(from.angularErrors.begin(), from.angularErrors.end());
}

// The INLIERS_AT_POINT iteration from the set `start` (count views): the set becomes the views
// within tau at the point of the solve on the current set, until it is stable. Returns the index
// in `trials` of the set it ends on (see InlierRule); *stable is true when that set is a fixed
// point (it ended because the set did not change).
// With `back` given, the iteration also ends (not stable) as soon as the next set is *back: the
// MSAC restarts from R minus a view pass R itself, whose fixed point they would only reach again.
int iterateFrom(const Rays& worldRays, const std::vector<char>& start, int startCount, const TriangulationParams& params,
                const SolverOptions& options, const char* where, std::vector<AtPointTrial>* trials, bool* stable,
                const std::vector<char>* back = nullptr) {
    thread_local std::vector<char> next, again, deferredTrial;
    const double tau = params.maxAngularError;
    // The sets on the way are solved by METHOD_AUTO without its expensive steps
    // (AutoOptions::deferExpensive: the inverse-depth certificate, certificate 2, the SDP step):
    // their solve only steers the iteration, and a set whose first solve fails every certificate
    // (an outlier in S) cost up to the inverse-depth certificate's whole box budget, ~4.5 ms at 20
    // views, before the iteration moved on. A deferred solve of the set the iteration ends on is
    // redone in full, and the iteration goes on from it with full solves (so a result that is not
    // deferred is the full solve's, bit for bit).
    bool deferredFlag = false;
    SolverOptions cheap = options;
    cheap.automatic.deferExpensive = true;
    cheap.deferred = &deferredFlag;
    bool cheapMode = params.method == METHOD_AUTO &&
                     (options.automatic.useInverseDepth || options.automatic.useConvexity || options.automatic.useSdp);
    // A set whose point does not keep it (the iteration moves on) skips its certificates too.
    MoveOnGuess guess;
    if (cheapMode && atPointMoveOnGuess() != 0) {
        guess.worldRays = &worldRays;
        guess.test = AngleTest(tau);
        guess.always = atPointMoveOnGuess() == 2;
        cheap.automatic.movesOn = &movesOnAt;
        cheap.automatic.movesOnContext = &guess;
    }
    deferredTrial.assign(trials->size(), 0);
    auto solveTrial = [&](int t, const std::vector<char>& mask, int count) {
        AtPointTrial& trial = (*trials)[t];
        trial.mask.assign(mask.begin(), mask.end());
        trial.count = count;
        resetResult(&trial.result);
        trial.result.method = params.method;
        deferredFlag = false;
        guess.mask = &trial.mask;
        solveOnViews(worldRays, mask, count, params, cheapMode ? cheap : options, where, &trial.result);
        deferredTrial[t] = cheapMode && deferredFlag;
        RobustPointCounters& counters = robustPointCounters();
        ++(options.automatic.useLagrangian || options.automatic.useSdp || params.method != METHOD_AUTO ? counters.fullSolves
                                                                                                        : counters.exploreSolves);
    };
    *stable = false;
    solveTrial(0, start, startCount);
    int cur = 0;
    while (!(*trials)[cur].result.angularErrors.empty()) {
        const int count = viewsWithin((*trials)[cur].result, tau, &next);
        int end = -1;
        bool fixed = false;
        if (next == (*trials)[cur].mask) {  // stable: a fixed point
            end = cur, fixed = true;
        } else if (count < 2 || (back && next == *back)) {
            end = cur;  // too few views within tau: keep the current set; or back to R (not a fixed point of its own)
        } else {
            int seen = -1;
            for (int t = 0; t < cur && seen < 0; ++t)
                if ((*trials)[t].mask == next) seen = t;
            if (seen >= 0) {  // a cycle trials[seen..cur]: more views, then the lower residual, then the earlier
                int chosen = seen;
                for (int t = seen + 1; t <= cur; ++t) {
                    const AtPointTrial &a = (*trials)[t], &b = (*trials)[chosen];
                    if (a.count > b.count || (a.count == b.count && a.result.residual < b.result.residual)) chosen = t;
                }
                end = chosen;
            } else if (cur + 1 == kMaxAtPointSolves) {
                end = cur;  // the cap: the last set
            }
        }
        if (end < 0) {
            solveTrial(cur + 1, next, count);
            if (!(*trials)[cur + 1].result.angularErrors.empty()) {
                ++cur;
                continue;
            }
            end = cur;  // no point on the new set: keep the current one
        }
        if (deferredTrial[end]) {  // solved without the expensive steps: in full, and on from there
            ++robustPointCounters().deferredRedone;
            cheapMode = false;
            again = (*trials)[end].mask;
            solveTrial(end, again, (*trials)[end].count);
            if ((*trials)[end].result.angularErrors.empty()) return end;
            cur = end;
            continue;
        }
        *stable = fixed;
        return end;
    }
    return 0;  // no point on `start`
}

// The truncated quadratic (MSAC) score of a point: sum over the views of min(theta_i^2, tau^2);
// infinite without a point.
double truncatedScore(const TriangulationResult& r, double tau) {
    if (r.angularErrors.empty()) return std::numeric_limits<double>::infinity();
    double score = 0.0;
    for (double t : r.angularErrors) score += std::isnan(t) ? tau * tau : std::min(t * t, tau * tau);
    return score;
}

// INLIERS_AT_POINT (and, with msac, INLIERS_AT_POINT_MSAC) from the maximum consensus c: the
// iteration from S to R; with msac, when R's inliers contribute more than tau^2 to its score,
// also from R minus each of its views in turn (without the SDP step), the fixed point of lowest
// truncatedScore (strictly lower: ties keep the earlier) being re-solved with the full method and
// kept when it is still a fixed point scoring below R. Writes the chosen set's solve, inliers and
// consensusProven into *out.
void iterateAtPoint(const Rays& worldRays, const PointProblem& all, const ConsensusOutcome& c, const TriangulationParams& params,
                    const SolverOptions& options, const char* where, bool msac, TriangulationResult* out) {
    thread_local std::vector<AtPointTrial> trials;  // kept across points: no allocation once warm
    thread_local AtPointTrial best;
    thread_local std::vector<char> start;
    const int n = worldRays.size();
    const double tau = params.maxAngularError;
    if (trials.size() < static_cast<size_t>(kMaxAtPointSolves)) trials.resize(kMaxAtPointSolves);
    bool stable = false;
    const int first = iterateFrom(worldRays, c.inliers, c.count, params, options, where, &trials, &stable);
    best = trials[first];
    // A fixed point F with fewer views than R scores at least (n - |R| + 1) tau^2, R scores
    // (n - |R|) tau^2 plus its inliers' part: F can win only when that part exceeds tau^2. A
    // fixed point with more views than R (at most |S|: it is feasible) can score lower whatever
    // that part: when the iteration dropped views of S, the restarts run too, and when R is too
    // small to restart from (two views), they start from S minus each of its views instead
    // (bench_consensus, seed 14, n = 5, k = 2: the iteration from S dropped an inlier, kept an
    // outlier, and the true set, one view more than R, was never tried).
    double inlierPart = 0.0;
    for (int i = 0; i < n && !best.result.angularErrors.empty(); ++i)
        if (best.mask[i]) inlierPart += std::min(best.result.angularErrors[i] * best.result.angularErrors[i], tau * tau);
    const bool droppedFromS = best.count < c.count;
    const bool restart = msac && !best.result.angularErrors.empty() &&
                         ((best.count > 2 && inlierPart > tau * tau) || droppedFromS);
    if (restart) {
        // The restarts explore without METHOD_AUTO's SDP step (a restart set that neither
        // certificate proves would cost ~20 ms); the winner is then re-solved, and iterated, with
        // the full method, and replaces R only as a fixed point that still scores lower.
        // METHOD_SDP explores with METHOD_AUTO's fast path for the same reason: up to |R| restarts
        // of an SDP each took 0.87 s CPU at n = 16 (bench_pathological, MSAC at 0.05 rad).
        // They also run without the certificates: only the points and their angular errors steer
        // the iteration, and METHOD_AUTO's point is the local optimum whether or not a
        // certificate proves it (up to the far point along the mean bearing, which an unproven
        // point is compared with: the winner's full solve settles that). At 40 views of forward
        // motion a certificate costs 8x the local solve (bench/bench_forward).
        SolverOptions explore = options;
        explore.automatic.useSdp = false;
        explore.automatic.useLagrangian = false;
        explore.automatic.useWeightedLagrangian = false;
        explore.automatic.useInverseDepth = false;
        explore.automatic.useConvexity = false;
        // Nor the local solve's NLopt fallback: on a point at infinity (the rays diverge in front of
        // the cameras) Gauss-Newton ends at the distance bound and the fallback crawls along the
        // flat criterion to the same place, ~0.5 ms per restart at n = 21 (bench_forward.py
        // --lens fisheye: a track of 21 views took 11 ms in its restarts, 0.7 ms without the
        // consensus). Gauss-Newton's end point steers the iteration as well; the winner's full
        // solve keeps the fallback.
        explore.automatic.local.fallbackToNlopt = false;
        TriangulationParams exploreParams = params;
        if (exploreParams.method == METHOD_SDP) exploreParams.method = METHOD_AUTO;
        const double scoreR = truncatedScore(best.result, tau);
        double bestScore = scoreR;
        thread_local std::vector<char> winner;
        int winnerCount = 0;
        // From R minus each view or, when R has two views (and S more), from S minus each view.
        const bool fromS = best.count < 3;
        const std::vector<char> from = fromS ? c.inliers : best.mask;
        const int fromCount = fromS ? c.count : best.count;
        // METHOD_AUTO's restarts from R first pass the screen (restart_screen.hpp): one that would
        // come straight back to R is not run.
        thread_local RestartScreen screen;
        const bool screened = !fromS && exploreParams.method == METHOD_AUTO && options.automatic.screenRestarts &&
                              screen.prepare(all, best.mask, best.result.point, tau, explore.automatic.local);
        for (int j = 0; j < n; ++j) {
            if (!from[j]) continue;
            if (screened && screen.comesBack(j)) {
                ++robustPointCounters().restartsScreened;
                continue;
            }
            ++robustPointCounters().restartsRun;
            start.assign(from.begin(), from.end());
            start[j] = 0;
            const int t = iterateFrom(worldRays, start, fromCount - 1, exploreParams, explore, where, &trials, &stable,
                                      fromS ? nullptr : &best.mask);
            if (!stable) continue;  // only fixed points compete
            const double score = truncatedScore(trials[t].result, tau);
            if (score < bestScore) winner = trials[t].mask, winnerCount = trials[t].count, bestScore = score;
        }
        if (winnerCount > 0) {
            const int t = iterateFrom(worldRays, winner, winnerCount, params, options, where, &trials, &stable);
            if (stable && truncatedScore(trials[t].result, tau) < scoreR) best = trials[t];
        }
    }
    copySolve(best.result, out);
    for (int i = 0; i < n; ++i) out->inliers[i] = best.mask[i] != 0;
    // A proven maximum consensus: S itself, or a set of |S| views that its point shows feasible.
    bool feasible = !best.result.angularErrors.empty();
    for (int i = 0; i < n && feasible; ++i)
        if (best.mask[i] && !(best.result.angularErrors[i] <= tau)) feasible = false;
    out->consensusProven = c.proven && (best.mask == c.inliers || (best.count == c.count && feasible));
}

}  // namespace

RobustPointCounters& robustPointCounters() {
    thread_local RobustPointCounters counters;
    return counters;
}

int& atPointMoveOnGuess() {
    thread_local int mode = 1;
    return mode;
}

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
    RobustPointCounters& counters = robustPointCounters();
    ++counters.points;
    counters.hypotheses += c.hypotheses;
    out->consensusProven = c.proven;
    if (c.count < 2) {  // no two views agree: no inlier, no point
        out->status = STATUS_NO_CONSENSUS;
        return;
    }
    if (params.inlierRule == INLIERS_AT_POINT || params.inlierRule == INLIERS_AT_POINT_MSAC) {
        iterateAtPoint(worldRays, problem, c, params, options, where, params.inlierRule == INLIERS_AT_POINT_MSAC, out);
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
