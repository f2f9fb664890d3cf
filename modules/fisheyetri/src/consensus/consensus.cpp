// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Maximum consensus: pair hypotheses, local optimization, maximality proof (see consensus.hpp).
#include "consensus.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <Eigen/Geometry>

#include "../algebraic.hpp"
#include "angle_test.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

// The algebraic estimate's conditioning limit on a refined set (TriangulationParams::degenerateTol's
// default; below it the refine starts from its pair point).
constexpr double kSubsetDegenerateTol = 1e-12;

// FNV-1a over the rays' bits: the sampling seed depends on the track only (not on its index in a
// batch, the thread, or a global generator).
uint64_t seedOf(const Rays& rays) {
    uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const Eigen::Vector3d& v) {
        for (int k = 0; k < 3; ++k) {
            uint64_t bits;
            const double d = v(k);
            std::memcpy(&bits, &d, sizeof bits);
            for (int byte = 0; byte < 8; ++byte) h = (h ^ ((bits >> (8 * byte)) & 0xffu)) * 1099511628211ull;
        }
    };
    for (int i = 0; i < rays.size(); ++i) mix(rays.centers[i]), mix(rays.bearings[i]);
    return h;
}

// Midpoint of the common perpendicular of rays i and j, when both feet lie in front of their
// centres and the rays are not parallel.
bool pairPoint(const Rays& rays, int i, int j, Eigen::Vector3d* x) {
    const Eigen::Vector3d &wi = rays.bearings[i], &wj = rays.bearings[j];
    const Eigen::Vector3d r = rays.centers[j] - rays.centers[i];
    const double b = wi.dot(wj), denom = 1.0 - b * b;
    if (!(denom > 1e-12)) return false;
    const double si = (r.dot(wi) - b * r.dot(wj)) / denom;
    const double sj = (b * r.dot(wi) - r.dot(wj)) / denom;
    if (!(si > 0.0) || !(sj > 0.0)) return false;
    *x = 0.5 * (rays.centers[i] + si * wi + rays.centers[j] + sj * wj);
    return x->allFinite();
}

// The views within tau at x; returns their number.
int inliersAt(const Rays& rays, const Eigen::Vector3d& x, const AngleTest& test, std::vector<char>* mask) {
    int count = 0;
    mask->resize(rays.size());
    for (int i = 0; i < rays.size(); ++i) {
        (*mask)[i] = test.within(rays.centers[i], rays.bearings[i], x);
        count += (*mask)[i];
    }
    return count;
}

// inliersAt() when at least `need` views are within tau at x; else some number below need (the
// scan stops once the views left cannot make up need; *mask is then incomplete).
int inliersAtLeast(const Rays& rays, const Eigen::Vector3d& x, const AngleTest& test, int need, std::vector<char>* mask) {
    const int n = rays.size();
    int count = 0;
    mask->resize(n);
    for (int i = 0; i < n; ++i) {
        if (count + (n - i) < need) return count;
        (*mask)[i] = test.within(rays.centers[i], rays.bearings[i], x);
        count += (*mask)[i];
    }
    return count;
}

uint64_t bitsOf(const std::vector<char>& mask) {
    uint64_t bits = 0;
    for (size_t i = 0; i < mask.size() && i < 64; ++i)
        if (mask[i]) bits |= uint64_t(1) << i;
    return bits;
}

// The next larger integer with the same number of set bits (Gosper's hack).
uint64_t nextCombination(uint64_t v) {
    const uint64_t t = v | (v - 1);
    return (t + 1) | (((~t & (t + 1)) - 1) >> (__builtin_ctzll(v) + 1));
}

// The search's buffers, kept per thread across points (no allocation once warm).
struct SearchBuffers {
    PointProblem sub;
    std::vector<char> mask, next;
    std::vector<char> refined;  // the masks already refined (each once), n entries each
};

struct Search {
    const PointProblem& problem;
    const ConsensusOptions& options;
    const AngleTest test;
    PointProblem& sub;
    std::vector<char>&mask, &next, &refined;
    ConsensusOutcome best;
    double bestResidual = std::numeric_limits<double>::infinity();

    Search(const PointProblem& p, const ConsensusOptions& o, SearchBuffers* b)
        : problem(p), options(o), test(o.tau), sub(b->sub), mask(b->mask), next(b->next), refined(b->refined) {
        refined.clear();
    }

    // True when `mask` was refined before; else records it.
    bool seenBefore() {
        const size_t n = mask.size();
        for (size_t at = 0; at + n <= refined.size(); at += n)
            if (std::equal(mask.begin(), mask.end(), refined.begin() + at)) return true;
        refined.insert(refined.end(), mask.begin(), mask.end());
        return false;
    }

    // The local optimization of the inlier set of x (count views): the local optimum on the set,
    // whose inliers become the set while it grows; then the set against the best one.
    void refine(Eigen::Vector3d x, int count) {
        double res = std::numeric_limits<double>::infinity();
        for (int it = 0; it < 10; ++it) {
            if (seenBefore()) return;
            res = std::numeric_limits<double>::infinity();
            if (count < 2) break;
            // Every view: the set cannot grow, and no other set has its size (no tie for the
            // residual to break), so the local solve would change nothing but the witness, which
            // x already is (every view within tau). A clean track's first hypothesis ends here.
            if (count == problem.size()) break;
            subProblem(problem, mask, &sub);
            // From the set's algebraic estimate when it is feasible, else from x: a pair point is
            // far from the set's optimum in depth when the two views see the point with little
            // parallax (Gauss-Newton evaluations per solve on the forward-motion tracks of
            // bench_consensus_cost: 8.1 from x, 6.6 from the algebraic estimate). x stays the
            // witness of the set.
            AlgebraicStats alg;
            const Estimate a = solveAlgebraic(sub, kSubsetDegenerateTol, &alg);
            const Eigen::Vector3d& start = !alg.degenerate && sub.isFeasible(a.point) ? a.point : x;
            GaussNewtonStats st;
            const Estimate e = solveGaussNewton(sub, start, options.local, &st);
            if (!e.point.allFinite()) break;
            res = e.residual;
            const int c = inliersAt(problem.rays, e.point, test, &next);
            if (c <= count) break;
            mask.swap(next), count = c, x = e.point;
        }
        if (count > best.count || (count == best.count && res < bestResidual)) {
            best.inliers = mask, best.count = count, best.witness = x, bestResidual = res;
        }
    }

    void hypothesis(int i, int j) {
        Eigen::Vector3d x;
        ++best.hypotheses;
        if (!pairPoint(problem.rays, i, j, &x)) return;
        const int need = std::max(best.count, 2);
        const int count = inliersAtLeast(problem.rays, x, test, need, &mask);
        if (count >= need) refine(x, count);
    }
};

}  // namespace

void subProblem(const PointProblem& problem, const std::vector<char>& mask, PointProblem* sub) {
    sub->rays.centers.clear(), sub->rays.bearings.clear();
    for (int i = 0; i < problem.size(); ++i)
        if (mask[i]) sub->rays.centers.push_back(problem.rays.centers[i]), sub->rays.bearings.push_back(problem.rays.bearings[i]);
    sub->normalization = problem.normalization;
    sub->minDistance = problem.minDistance;
    sub->maxDistance = problem.maxDistance;
}

ConsensusOutcome findConsensus(const PointProblem& problem, const ConsensusOptions& options, ConeWorkspace* ws) {
    const int n = problem.size();
    thread_local SearchBuffers buffers;
    Search s(problem, options, &buffers);
    s.best.inliers.assign(n, 0);
    if (n > 0) {  // one view always agrees with itself: a point on its ray
        s.best.inliers[0] = 1, s.best.count = 1;
        s.best.witness = problem.rays.centers[0] + problem.rays.bearings[0];
    }
    // Once every view is in the set no hypothesis can change it: a set of n views is the only one
    // of its size, refine() refines each set once, and a later one ties with it only by being it.
    // Stopping there gives the same outcome (clean tracks of 10-40 views: the first hypotheses).
    if (n <= options.exhaustivePairViews) {
        for (int i = 0; i < n && s.best.count < n; ++i)
            for (int j = i + 1; j < n && s.best.count < n; ++j) s.hypothesis(i, j);
    } else {
        std::mt19937_64 gen(seedOf(problem.rays));
        const double logFail = std::log(1e-4);
        for (int trial = 0; trial < options.maxSampledPairs; ++trial) {
            const int i = static_cast<int>(gen() % static_cast<uint64_t>(n));
            int j = static_cast<int>(gen() % static_cast<uint64_t>(n - 1));
            if (j >= i) ++j;
            s.hypothesis(i, j);
            if (s.best.count == n) break;
            const double p = static_cast<double>(s.best.count) / n;
            const double needed = p >= 1.0 ? 0.0 : logFail / std::log(1.0 - p * p);
            if (trial >= 50 && trial >= needed) break;
        }
    }
    ConsensusOutcome& best = s.best;
    if (n > options.maxProofViews || n > 64) return best;

    // The proof: every set of |S| + 1 views infeasible.
    std::vector<uint64_t> infeasible;
    const uint64_t all = n == 64 ? ~uint64_t(0) : (uint64_t(1) << n) - 1;
    for (;;) {
        const int m = best.count;
        if (m == n) {
            best.proven = true;
            return best;
        }
        const uint64_t S = bitsOf(best.inliers);
        // S plus one view first: their cores are the likeliest to cover the other sets.
        std::vector<uint64_t> order;
        for (int j = 0; j < n; ++j)
            if (!(S >> j & 1u)) order.push_back(S | uint64_t(1) << j);
        // With two or more views outside S, most sets of |S| + 1 views other than S plus one view hold two of
        // them, and two outliers' cones rarely meet: the pairs outside S first (two-view solves,
        // the cheapest), each infeasible one a core of two views that prunes every set holding
        // both (a feasible pair tells nothing here). Cone solves per track on the protocol
        // (n = 8, 4 outliers): 25.7 without, 10.7 with.
        if (n - m >= 2 && m >= 2) {
            for (size_t a = 0; a < order.size(); ++a)
                for (size_t b = a + 1; b < order.size(); ++b) {
                    const uint64_t pair = (order[a] | order[b]) & ~S;
                    const ConeFeasibility f = coneFeasibility(problem.rays, pair, options.tau, ws, false);
                    ++best.coneSolves;
                    if (f.verdict == CONES_INFEASIBLE) infeasible.push_back(f.core);
                }
        }
        bool grown = false;
        uint64_t T = (uint64_t(1) << (m + 1)) - 1;
        size_t seeded = 0;
        for (;;) {
            uint64_t candidate;
            if (seeded < order.size()) candidate = order[seeded++];
            else if (T <= all && T != 0) candidate = T, T = (m + 1 == 64) ? 0 : nextCombination(T);
            else break;
            if (candidate & ~all) break;
            bool covered = false;
            for (uint64_t core : infeasible)
                if ((core & candidate) == core) {
                    covered = true;
                    break;
                }
            if (covered) continue;
            // Small cores pay off only when other sets are left to prune.
            const ConeFeasibility f = coneFeasibility(problem.rays, candidate, options.tau, ws, n - m >= 2);
            ++best.coneSolves;
            if (f.verdict == CONES_INFEASIBLE) {
                infeasible.push_back(f.core);
            } else if (f.verdict == CONES_FEASIBLE) {
                best.count = inliersAt(problem.rays, f.witness, s.test, &best.inliers);
                best.witness = f.witness;
                grown = true;
                break;
            } else {
                return best;  // undecided: not proven
            }
        }
        if (!grown) {
            best.proven = true;
            return best;
        }
    }
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
