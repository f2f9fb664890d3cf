// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Outlier views (maxAngularError > 0): the maximum-consensus inlier set against a brute force
// that decides every subset's feasibility with NLopt, the cone-feasibility SDP against NLopt,
// the statuses and settings of outlier handling.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlopt.h>
#include <Eigen/Geometry>

#include "opencv2/fisheyetri.hpp"
#include "consensus/cone_barrier.hpp"
#include "consensus/cone_feasibility.hpp"
#include "consensus/consensus.hpp"
#include "consensus/restart_screen.hpp"
#include "consensus/robust_point.hpp"
#include "algebraic.hpp"
#include "auto_method.hpp"
#include "point_core.hpp"
#include "forward_tracks.hpp"
#include "params.hpp"
#include "rays.hpp"
#include "test_util.hpp"

namespace ft = cv::fisheyetri;
using fisheyetri_test::expectThrowMentioning;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kTau = 2.0 * kDeg;  // COLMAP's default threshold; inliers (1 px) stay below ~0.6 deg

// One track of the protocol (1 px image noise, no calibration error) with k outlier views: the
// pixels of k views (the first k of a seeded shuffle) moved by 40-300 px in a random direction,
// redrawn until they lift. World-frame rays; isOutlier marks the moved views.
struct Track {
    cv::Mat centers, bearings;
    std::vector<bool> isOutlier;
    cv::Vec3d truth;
};

bool makeTrack(int n, int k, int index, Track* t) {
    ft::SyntheticSettings s;
    s.numCameras = n;
    s.imageNoise = 1.0;
    s.seed = 1300 + 97 * n + k;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, index);
    ft::SyntheticRandom rng(s.seed + 1, index);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    for (int i = n - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(rng.uniform() * (i + 1))]);
    t->isOutlier.assign(n, false);
    for (int j = 0; j < k; ++j) t->isOutlier[order[j]] = true;
    t->centers = cv::Mat(n, 3, CV_64F);
    t->bearings = cv::Mat(n, 3, CV_64F);
    t->truth = inst.point;
    for (int i = 0; i < n; ++i) {
        cv::Vec3d b;
        bool lifted = false;
        for (int attempt = 0; attempt < 50 && !lifted; ++attempt) {
            cv::Vec2d uv = inst.imagePoints[i];
            if (t->isOutlier[i]) {
                const double r = rng.uniform(40.0, 300.0), a = rng.uniform(0.0, 2.0 * M_PI);
                uv += cv::Vec2d(r * std::cos(a), r * std::sin(a));
            }
            lifted = inst.cameras[i].liftPixel(uv, b) == ft::LIFT_OK;
        }
        if (!lifted) return false;
        const cv::Vec3d w = inst.cameras[i].R_world_from_cam() * b, c = inst.cameras[i].center();
        for (int q = 0; q < 3; ++q) t->centers.at<double>(i, q) = c[q], t->bearings.at<double>(i, q) = w[q];
    }
    return true;
}

// The rays of a track in a normalized frame (centres' mean at 0, largest distance 1).
cv::fisheyetri::detail::Rays raysOf(const Track& t) {
    cv::fisheyetri::detail::Rays r;
    const int n = t.centers.rows;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) mean += Eigen::Vector3d(t.centers.ptr<double>(i));
    mean /= n;
    double scale = 0.0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, (Eigen::Vector3d(t.centers.ptr<double>(i)) - mean).norm());
    for (int i = 0; i < n; ++i) {
        r.centers.push_back((Eigen::Vector3d(t.centers.ptr<double>(i)) - mean) / scale);
        r.bearings.push_back(Eigen::Vector3d(t.bearings.ptr<double>(i)).normalized());
    }
    return r;
}

// NLopt's decision, independent of the library's solvers: max over (x, s) of s subject to
// cos(theta_i(x)) >= s for i in the subset (SLSQP, from the subset's every pair midpoint);
// feasible when the best s reaches cos(tau).
struct NloptSubset {
    const cv::fisheyetri::detail::Rays* rays;
    std::vector<int> views;
    int index;
};

double nloptObjective(unsigned, const double* v, double* grad, void*) {
    if (grad) grad[0] = grad[1] = grad[2] = 0.0, grad[3] = 1.0;
    return v[3];
}

// theta_i(x) - t <= 0, theta_i by atan2 (its gradient -(w - cos(theta) u) / (r sin(theta))).
double nloptConstraint(unsigned, const double* v, double* grad, void* data) {
    const NloptSubset* s = static_cast<const NloptSubset*>(data);
    const Eigen::Vector3d x(v[0], v[1], v[2]);
    const Eigen::Vector3d& c = s->rays->centers[s->index];
    const Eigen::Vector3d& w = s->rays->bearings[s->index];
    const Eigen::Vector3d d = x - c;
    const double r = std::max(d.norm(), 1e-300);
    const Eigen::Vector3d u = d / r;
    const double sinT = u.cross(w).norm(), cosT = u.dot(w);
    const double theta = std::atan2(sinT, cosT);
    if (grad) {
        const Eigen::Vector3d g = sinT > 1e-300 ? Eigen::Vector3d(-(w - cosT * u) / (r * sinT)) : Eigen::Vector3d::Zero();
        grad[0] = g.x(), grad[1] = g.y(), grad[2] = g.z(), grad[3] = -1.0;
    }
    return theta - v[3];
}

// The smallest max_i theta_i(x) NLopt finds (SLSQP on the epigraph, min t s.t. theta_i(x) <= t),
// from the midpoints of the subset's first pairs.
double bestMaxAngle(const cv::fisheyetri::detail::Rays& rays, const std::vector<int>& views) {
    const int m = static_cast<int>(views.size());
    std::vector<NloptSubset> data(m);
    double best = M_PI;
    int starts = 0;
    for (int a = 0; a < m && starts < 4; ++a)
        for (int b = a + 1; b < m && starts < 4; ++b, ++starts) {
            const Eigen::Vector3d &wa = rays.bearings[views[a]], &wb = rays.bearings[views[b]];
            const Eigen::Vector3d r = rays.centers[views[b]] - rays.centers[views[a]];
            const double c = wa.dot(wb), den = std::max(1.0 - c * c, 1e-12);
            const double sa = std::max((r.dot(wa) - c * r.dot(wb)) / den, 1e-3);
            const double sb = std::max((c * r.dot(wa) - r.dot(wb)) / den, 1e-3);
            const Eigen::Vector3d x0 = 0.5 * (rays.centers[views[a]] + sa * wa + rays.centers[views[b]] + sb * wb);
            double t0 = 0.0;
            for (int i : views) t0 = std::max(t0, cv::fisheyetri::detail::angularError(rays.centers[i], rays.bearings[i], x0));
            double v[4] = {x0.x(), x0.y(), x0.z(), t0 + 1e-3};
            nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 4);
            nlopt_set_min_objective(opt, nloptObjective, nullptr);
            for (int i = 0; i < m; ++i) {
                data[i] = {&rays, views, views[i]};
                nlopt_add_inequality_constraint(opt, nloptConstraint, &data[i], 1e-12);
            }
            nlopt_set_xtol_rel(opt, 1e-10);
            nlopt_set_maxeval(opt, 2000);
            double f = 0.0;
            nlopt_optimize(opt, v, &f);
            nlopt_destroy(opt);
            const Eigen::Vector3d x(v[0], v[1], v[2]);
            double worst = 0.0;
            for (int i : views) worst = std::max(worst, cv::fisheyetri::detail::angularError(rays.centers[i], rays.bearings[i], x));
            if (std::isfinite(worst)) best = std::min(best, worst);
            if (best <= kTau) return best;  // decided: feasible
        }
    return best;
}

bool nloptFeasible(const cv::fisheyetri::detail::Rays& rays, uint64_t mask) {
    std::vector<int> views;
    for (int i = 0; i < rays.size(); ++i)
        if (mask >> i & 1u) views.push_back(i);
    if (views.size() < 2) return true;
    return bestMaxAngle(rays, views) <= kTau;
}

uint64_t maskOf(const std::vector<bool>& v) {
    uint64_t m = 0;
    for (size_t i = 0; i < v.size(); ++i)
        if (v[i]) m |= uint64_t(1) << i;
    return m;
}

int popcount(uint64_t m) { return __builtin_popcountll(m); }

// Outlier handling at tau with the proof-first rule, the maximum consensus (set explicitly: the
// default rule is INLIERS_AT_POINT_MSAC), which the tests of the search and the proof are about.
ft::TriangulationParams robust() {
    ft::TriangulationParams p;
    p.maxAngularError = kTau;
    p.inlierRule = ft::INLIERS_MAX_CONSENSUS;
    return p;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

}  // namespace

// The acceptance test: on the protocol with k outlier views (n = 4..12, k = 1..n-3), the
// returned S (the maximum-consensus rule) is a maximum consensus by the brute force (S feasible
// and every set of |S| + 1 views infeasible, each decided by NLopt alone) in every track, and
// every one is consensusProven: what the documentation claims, asserted exactly (270 of 270).
TEST(Consensus, InlierSetIsABruteForceMaximumConsensusOnTheOutlierProtocol) {
    const int perCell = 6;
    int tracks = 0, exactMax = 0, proven = 0, provenWrong = 0, truthSets = 0;
    for (int n = 4; n <= 12; ++n)
        for (int k = 1; k <= n - 3; ++k)
            for (int index = 0; index < perCell; ++index) {
                Track t;
                if (!makeTrack(n, k, index, &t)) continue;
                const ft::TriangulationResult r = ft::triangulateRays(t.centers, t.bearings, robust());
                ASSERT_EQ(static_cast<int>(r.inliers.size()), n);
                const auto rays = raysOf(t);
                const uint64_t S = maskOf(r.inliers);
                const int m = popcount(S);
                bool isMax = m >= 2 && nloptFeasible(rays, S);
                const uint64_t all = (uint64_t(1) << n) - 1;
                for (uint64_t T = (uint64_t(1) << (m + 1)) - 1; isMax && m < n && T <= all;) {
                    if (nloptFeasible(rays, T)) isMax = false;
                    const uint64_t c = T | (T - 1);
                    T = (c + 1) | (((~c & (c + 1)) - 1) >> (__builtin_ctzll(T) + 1));
                }
                ++tracks;
                exactMax += isMax;
                proven += r.consensusProven;
                if (r.consensusProven && !isMax) {
                    ++provenWrong;
                    ADD_FAILURE() << "n = " << n << ", k = " << k << ", index " << index << ": proven but not maximum";
                }
                std::vector<bool> truth(n);
                for (int i = 0; i < n; ++i) truth[i] = !t.isOutlier[i];
                truthSets += r.inliers == truth;
            }
    std::printf("[ consensus ] %d tracks: %d brute-force maximum, %d proven (%d wrongly), %d equal to the true inliers\n",
                tracks, exactMax, proven, provenWrong, truthSets);
    ASSERT_EQ(tracks, 270);  // every track of the protocol is drawn (a change of the generator shows here)
    EXPECT_EQ(exactMax, tracks);
    EXPECT_EQ(provenWrong, 0);
    EXPECT_EQ(proven, tracks);
}

// The cone-feasibility SDP against NLopt on subsets of outlier tracks: a FEASIBLE witness has
// every angle within tau (checked by the SDP code; re-checked here), and no INFEASIBLE set is one
// NLopt finds a point for; few UNKNOWN.
TEST(Consensus, ConeFeasibilityAgreesWithNlopt) {
    cv::fisheyetri::detail::ConeWorkspace ws;
    int decided = 0, unknown = 0, feasible = 0, infeasible = 0;
    for (int n = 5; n <= 8; ++n)
        for (int index = 0; index < 8; ++index) {
            Track t;
            if (!makeTrack(n, 2, index, &t)) continue;
            const auto rays = raysOf(t);
            ft::SyntheticRandom rng(77, 100 * n + index);
            for (int trial = 0; trial < 12; ++trial) {
                uint64_t mask = 0;
                while (popcount(mask) < 2)
                    mask = static_cast<uint64_t>(rng.uniform() * static_cast<double>(uint64_t(1) << n));
                const auto f = cv::fisheyetri::detail::coneFeasibility(rays, mask, kTau, &ws);
                if (f.verdict == cv::fisheyetri::detail::CONES_UNKNOWN) {
                    ++unknown;
                    continue;
                }
                ++decided;
                const bool nl = nloptFeasible(rays, mask);
                if (f.verdict == cv::fisheyetri::detail::CONES_FEASIBLE) {
                    ++feasible;
                    for (int i = 0; i < n; ++i)
                        if (mask >> i & 1u)
                            EXPECT_LE(cv::fisheyetri::detail::angularError(rays.centers[i], rays.bearings[i], f.witness), kTau);
                    EXPECT_TRUE(nl) << "n " << n << " index " << index << " mask " << mask << ": SDP witness, NLopt none";
                } else {
                    ++infeasible;
                    EXPECT_FALSE(nl) << "n " << n << " index " << index << " mask " << mask << ": certified infeasible, NLopt feasible";
                    EXPECT_EQ(f.core & ~mask, 0u);
                    EXPECT_FALSE(nloptFeasible(rays, f.core)) << "the certificate's core must be infeasible alone";
                }
            }
        }
    std::printf("[ consensus ] cone SDP: %d decided (%d feasible, %d infeasible), %d unknown\n", decided, feasible,
                infeasible, unknown);
    EXPECT_GT(feasible, 20);
    EXPECT_GT(infeasible, 20);
    EXPECT_LE(unknown, decided / 50);
}

// The dedicated barrier solver against the SDP path and NLopt, on subsets of outlier tracks
// (mostly infeasible or comfortably feasible at 2 degrees) and at thresholds next to each set's
// own minimax angle theta (NLopt's, an upper bound of the true one: near-tangent cones at
// theta (1 -+ 1e-2, 1e-4, 1e-7)). Zero disagreements among decided cases: a barrier witness is
// re-checked here, a barrier certificate never meets a point NLopt finds within tau (at any
// margin), the barrier and the SDP never decide a set differently, and at 2 degrees away from
// tangency (|theta - tau| > 1e-2 tau) the barrier decides as NLopt does. (Below theta, NLopt's
// upper bound, a barrier witness is no disagreement: SLSQP stops short on wide sets.)
TEST(Consensus, ConeBarrierAgreesWithSdpAndNlopt) {
    namespace d = cv::fisheyetri::detail;
    d::ConeWorkspace ws;
    int decided = 0, unknown = 0, feasible = 0, infeasible = 0, againstSdp = 0, sdpDecided = 0, nearTangent = 0;
    double barrierSeconds = 0.0, sdpSeconds = 0.0;
    int timed = 0;
    auto check = [&](const d::Rays& rays, uint64_t mask, double tau, double nloptTheta, bool clearOfTangency,
                     const std::string& what) {
        const auto t0 = std::chrono::steady_clock::now();
        const d::ConeFeasibility f = d::coneFeasibilityBarrier(rays, mask, tau);
        const auto t1 = std::chrono::steady_clock::now();
        const d::ConeFeasibility g = d::coneFeasibilitySdp(rays, mask, tau, &ws);
        const auto t2 = std::chrono::steady_clock::now();
        if (tau == kTau) {  // the timing: the 2-degree sets only (near-tangent ones are slower)
            barrierSeconds += std::chrono::duration<double>(t1 - t0).count();
            sdpSeconds += std::chrono::duration<double>(t2 - t1).count();
            ++timed;
        }
        if (f.verdict == d::CONES_UNKNOWN) {
            ++unknown;
            return;
        }
        ++decided;
        if (f.verdict == d::CONES_FEASIBLE) {
            ++feasible;
            for (int i = 0; i < rays.size(); ++i)
                if (mask >> i & 1u) EXPECT_LE(d::angularError(rays.centers[i], rays.bearings[i], f.witness), tau) << what;
            if (clearOfTangency) EXPECT_LE(nloptTheta, tau) << what << ": barrier witness, NLopt none";
        } else {
            ++infeasible;
            EXPECT_GT(nloptTheta, tau) << what << ": certified infeasible, NLopt has a point within tau";
            EXPECT_EQ(f.core & ~mask, 0u) << what;
            EXPECT_GE(popcount(f.core), 2) << what;
        }
        if (g.verdict != d::CONES_UNKNOWN) {
            ++sdpDecided;
            if (g.verdict != f.verdict) {
                ++againstSdp;
                ADD_FAILURE() << what << ": barrier " << f.verdict << ", SDP " << g.verdict;
            }
        }
    };
    for (int n = 5; n <= 12; n += 1)
        for (int index = 0; index < 6; ++index) {
            Track t;
            if (!makeTrack(n, 1 + index % 3, index, &t)) continue;
            const auto rays = raysOf(t);
            ft::SyntheticRandom rng(78, 100 * n + index);
            for (int trial = 0; trial < 8; ++trial) {
                uint64_t mask = 0;
                while (popcount(mask) < 2)
                    mask = static_cast<uint64_t>(rng.uniform() * static_cast<double>(uint64_t(1) << n));
                std::vector<int> views;
                for (int i = 0; i < n; ++i)
                    if (mask >> i & 1u) views.push_back(i);
                const double theta = bestMaxAngle(rays, views);
                const std::string what = "n " + std::to_string(n) + " index " + std::to_string(index) + " mask " +
                                         std::to_string(mask);
                check(rays, mask, kTau, theta, std::abs(theta - kTau) > 1e-2 * kTau, what + " at 2 deg");
                if (!(theta > 1e-6 && theta < 80.0 * kDeg)) continue;
                for (double delta : {1e-2, 1e-4, 1e-7}) {
                    check(rays, mask, theta * (1.0 + delta), theta, false, what + " at theta(1+" + std::to_string(delta) + ")");
                    check(rays, mask, theta * (1.0 - delta), theta, false, what + " at theta(1-" + std::to_string(delta) + ")");
                    nearTangent += 2;
                }
            }
        }
    std::printf("[ consensus ] cone barrier: %d decided (%d feasible, %d infeasible), %d unknown (%d near-tangent "
                "cases); %d of %d SDP-decided disagree; at 2 degrees %.1f us per barrier decision, %.1f us per SDP one\n",
                decided, feasible, infeasible, unknown, nearTangent, againstSdp, sdpDecided,
                1e6 * barrierSeconds / timed, 1e6 * sdpSeconds / timed);
    EXPECT_EQ(againstSdp, 0);
    EXPECT_GT(feasible, 100);
    EXPECT_GT(infeasible, 100);
    // Unknown only next to tangency (theta (1 -+ 1e-4 or 1e-7)): at most those cases.
    EXPECT_LE(unknown, nearTangent * 2 / 3);
}

// Above 12 views: at n = 16 and 20 with consensusMaxProofViews raised to n, S is proven and is a
// maximum consensus by the NLopt brute force over the sets of |S| + 1 views; with the default
// limit (16), the same tracks give a feasible S at least as large as the true inlier set, proven
// at n = 16 and unproven at n = 20.
TEST(Consensus, ProofAboveTwelveViewsWhenRaisedAndUnprovenAboveTheDefaultLimit) {
    const int defaultLimit = ft::TriangulationParams().consensusMaxProofViews;
    int tracks = 0, provenRaised = 0;
    for (int n : {16, 20})
        for (int index = 0; index < 3; ++index) {
            const int k = 2 + index;
            Track t;
            if (!makeTrack(n, k, index, &t)) continue;
            const auto rays = raysOf(t);
            std::vector<bool> truthInliers(n);
            for (int i = 0; i < n; ++i) truthInliers[i] = !t.isOutlier[i];
            const bool truthFeasible = nloptFeasible(rays, maskOf(truthInliers));
            const std::string what = "n = " + std::to_string(n) + ", index " + std::to_string(index);

            const ft::TriangulationResult byDefault = ft::triangulateRays(t.centers, t.bearings, robust());
            ASSERT_EQ(static_cast<int>(byDefault.inliers.size()), n) << what;
            EXPECT_EQ(byDefault.consensusProven, n <= defaultLimit) << what;
            EXPECT_EQ(byDefault.status, ft::STATUS_OK) << what;
            const uint64_t S0 = maskOf(byDefault.inliers);
            EXPECT_TRUE(nloptFeasible(rays, S0)) << what;
            if (truthFeasible) EXPECT_GE(popcount(S0), n - k) << what;

            ft::TriangulationParams raised = robust();
            raised.consensusMaxProofViews = n;
            const ft::TriangulationResult r = ft::triangulateRays(t.centers, t.bearings, raised);
            ++tracks;
            provenRaised += r.consensusProven;
            EXPECT_TRUE(r.consensusProven) << what;
            const uint64_t S = maskOf(r.inliers);
            const int m = popcount(S);
            ASSERT_GE(m, 2) << what;
            EXPECT_GE(m, popcount(S0)) << what;
            EXPECT_TRUE(nloptFeasible(rays, S)) << what;
            if (!r.consensusProven) continue;
            const uint64_t all = (uint64_t(1) << n) - 1;
            for (uint64_t T = (uint64_t(1) << (m + 1)) - 1; m < n && T <= all;) {
                EXPECT_FALSE(nloptFeasible(rays, T)) << what << ": proven, yet NLopt finds " << T << " feasible";
                const uint64_t c = T | (T - 1);
                T = (c + 1) | (((~c & (c + 1)) - 1) >> (__builtin_ctzll(T) + 1));
            }
        }
    EXPECT_EQ(tracks, 6);
    EXPECT_EQ(provenRaised, tracks);
}

// No outliers and a generous threshold: the result is METHOD_AUTO's bit for bit, every view an
// inlier, and the (trivial) maximality proven.
TEST(Consensus, NoOutliersGiveTheAutoResultBitForBit) {
    ft::TriangulationParams robustParams = robust();
    robustParams.maxAngularError = 10.0 * kDeg;
    for (int n : {2, 3, 4, 8, 12}) {
        for (int index = 0; index < 20; ++index) {
            Track t;
            if (!makeTrack(n, 0, index, &t)) continue;
            const ft::TriangulationResult a = ft::triangulateRays(t.centers, t.bearings);
            const ft::TriangulationResult b = ft::triangulateRays(t.centers, t.bearings, robustParams);
            const std::string what = "n = " + std::to_string(n) + ", index " + std::to_string(index);
            EXPECT_EQ(a.status, b.status) << what;
            EXPECT_EQ(a.exact, b.exact) << what;
            EXPECT_EQ(a.certifiedBy, b.certifiedBy) << what;
            EXPECT_EQ(a.iterations, b.iterations) << what;
            for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(a.point[q], b.point[q])) << what;
            EXPECT_TRUE(sameBits(a.cost, b.cost)) << what;
            EXPECT_TRUE(sameBits(a.residual, b.residual)) << what;
            EXPECT_TRUE(sameBits(a.bound, b.bound)) << what;
            ASSERT_EQ(a.angularErrors.size(), b.angularErrors.size());
            for (size_t i = 0; i < a.angularErrors.size(); ++i) EXPECT_TRUE(sameBits(a.angularErrors[i], b.angularErrors[i]));
            EXPECT_EQ(std::count(b.inliers.begin(), b.inliers.end(), true), n) << what;
            EXPECT_EQ(std::count(a.inliers.begin(), a.inliers.end(), true), n) << what;
            EXPECT_TRUE(b.consensusProven) << what;
            EXPECT_FALSE(a.consensusProven) << what;
        }
    }
}

// Nearly parallel inlier rays (1e-4 rad apart at the point) give LOW_PARALLAX with the point
// returned, with and without outlier handling; a third, wrong view is left out of the inliers.
TEST(Consensus, NearlyParallelInlierRaysGiveLowParallax) {
    const cv::Vec3d X(0.3, -0.2, 100.0);
    cv::Mat centers = (cv::Mat_<double>(3, 3) << 0, 0, 0, 0.01, 0, 0, 5, 0, 0);
    cv::Mat bearings(3, 3, CV_64F);
    for (int i = 0; i < 3; ++i) {
        cv::Vec3d w = X - cv::Vec3d(centers.ptr<double>(i));
        if (i == 2) w = cv::Vec3d(-0.5, 0.5, 1.0);  // a wrong view
        for (int q = 0; q < 3; ++q) bearings.at<double>(i, q) = w[q];
    }
    ft::TriangulationParams p = robust();
    p.minTriangulationAngle = 1.0 * kDeg;
    const ft::TriangulationResult r = ft::triangulateRays(centers, bearings, p);
    EXPECT_EQ(r.status, ft::STATUS_LOW_PARALLAX) << ft::statusToString(r.status);
    EXPECT_EQ(r.inliers, (std::vector<bool>{true, true, false}));
    EXPECT_TRUE(std::isfinite(r.point[2]));
    EXPECT_EQ(r.angularErrors.size(), 3u);
    EXPECT_GT(r.angularErrors[2], 10.0 * kDeg);  // the outlier's error is still reported

    ft::TriangulationParams q;
    q.minTriangulationAngle = 1.0 * kDeg;
    const ft::TriangulationResult two = ft::triangulateRays(centers.rowRange(0, 2), bearings.rowRange(0, 2), q);
    EXPECT_EQ(two.status, ft::STATUS_LOW_PARALLAX) << ft::statusToString(two.status);
    EXPECT_NEAR(two.point[2], 100.0, 1e-3);
    q.minTriangulationAngle = 1e-6;  // below the 1e-4 rad of the rays: OK
    EXPECT_EQ(ft::triangulateRays(centers.rowRange(0, 2), bearings.rowRange(0, 2), q).status, ft::STATUS_OK);
}

// Two views that disagree (rays 90 degrees apart, no common point within tau): NO_CONSENSUS,
// no point, no inlier; proven (the only larger set, both views, is certified infeasible).
TEST(Consensus, TwoDisagreeingViewsGiveNoConsensus) {
    cv::Mat centers = (cv::Mat_<double>(2, 3) << 0, 0, 0, 1, 0, 0);
    cv::Mat bearings = (cv::Mat_<double>(2, 3) << -1, 0, 1, 1, 0, 1);
    const ft::TriangulationResult r = ft::triangulateRays(centers, bearings, robust());
    EXPECT_EQ(r.status, ft::STATUS_NO_CONSENSUS) << ft::statusToString(r.status);
    EXPECT_TRUE(std::isnan(r.point[0]));
    EXPECT_EQ(r.inliers, (std::vector<bool>{false, false}));
    EXPECT_TRUE(r.consensusProven);
    EXPECT_STREQ(ft::statusToString(ft::STATUS_NO_CONSENSUS), "NO_CONSENSUS");
    EXPECT_STREQ(ft::statusToString(ft::STATUS_LOW_PARALLAX), "LOW_PARALLAX");
}

// The batch: inliers laid over all V cameras (false where unseen); results independent of the
// thread count and of the order of the tracks, with the maximum consensus and with the default
// rule (at-point MSAC).
TEST(Consensus, BatchResultsIndependentOfThreadsAndTrackOrder) {
    ft::SyntheticSettings s;
    s.numCameras = 8;
    s.imageNoise = 1.0;
    const ft::SyntheticInstance rig = ft::makeSyntheticInstance(s, 0);
    const int P = 96, V = 8;
    cv::Mat uv(P, 2 * V, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
    ft::SyntheticRandom rng(5, 0);
    for (int p = 0; p < P; ++p) {
        const cv::Vec3d X = rig.point + cv::Vec3d(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5));
        for (int v = 0; v < V; ++v) {
            if (v == p % V) continue;  // one view unseen per track
            cv::Vec2d px;
            const ft::Camera& cam = rig.cameras[v];
            if (cam.projectCam(cam.R_cam_from_world * X + cam.t_cam_from_world, px) != ft::LIFT_OK) continue;
            px += cv::Vec2d(rng.uniform(-1, 1), rng.uniform(-1, 1));
            if (v == (p + 3) % V) px += cv::Vec2d(120.0, -80.0);  // one outlier per track
            uv.at<double>(p, 2 * v) = px[0], uv.at<double>(p, 2 * v + 1) = px[1];
        }
    }
    ft::TriangulationParams byDefault;
    byDefault.maxAngularError = kTau;
    for (const ft::TriangulationParams& params : {robust(), byDefault}) {
    SCOPED_TRACE("inlierRule " + std::to_string(params.inlierRule));
    ft::setNumThreads(1);
    const auto one = ft::triangulatePoints(rig.cameras, uv, params);
    ft::setNumThreads(2);
    const auto two = ft::triangulatePoints(rig.cameras, uv, params);
    cv::Mat reversed;
    cv::flip(uv, reversed, 0);
    const auto back = ft::triangulatePoints(rig.cameras, reversed, params);
    ft::setNumThreads(1);
    int outliersFound = 0;
    for (int p = 0; p < P; ++p) {
        const auto& a = one[p];
        for (const ft::TriangulationResult* b : {&two[p], &back[P - 1 - p]}) {
            EXPECT_EQ(a.status, b->status);
            EXPECT_EQ(a.inliers, b->inliers);
            EXPECT_EQ(a.consensusProven, b->consensusProven);
            for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(a.point[q], b->point[q])) << p;
        }
        ASSERT_EQ(static_cast<int>(a.inliers.size()), V);
        EXPECT_FALSE(a.inliers[p % V]);  // unseen
        outliersFound += !a.inliers[(p + 3) % V];
    }
    EXPECT_GE(outliersFound, P - 2);
    }
}

// Every setting of outlier handling out of range is a cv::Exception naming the field.
TEST(Consensus, BadOutlierSettingsThrow) {
    cv::Mat centers = (cv::Mat_<double>(2, 3) << 0, 0, 0, 1, 0, 0);
    cv::Mat bearings = (cv::Mat_<double>(2, 3) << 0, 0, 1, -0.01, 0, 1);
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), -1e-3, M_PI / 2, 2.0, HUGE_VAL}) {
        ft::TriangulationParams p;
        p.maxAngularError = bad;
        expectThrowMentioning([&] { ft::triangulateRays(centers, bearings, p); }, "maxAngularError");
    }
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), -0.1, M_PI, HUGE_VAL}) {
        ft::TriangulationParams p;
        p.minTriangulationAngle = bad;
        expectThrowMentioning([&] { ft::triangulateRays(centers, bearings, p); }, "minTriangulationAngle");
    }
    for (int bad : {-1, 65}) {
        ft::TriangulationParams p;
        p.consensusMaxProofViews = bad;
        expectThrowMentioning([&] { p.check(); }, "consensusMaxProofViews");
    }
}

// The existing misuse catalogue still errors with outlier handling on.
TEST(Consensus, MisuseStillThrowsWithOutlierHandlingOn) {
    const ft::TriangulationParams p = robust();
    cv::Mat one = (cv::Mat_<double>(1, 3) << 0, 0, 0);
    expectThrowMentioning([&] { ft::triangulateRays(one, one, p); }, "at least two rays");
    cv::Mat centers = (cv::Mat_<double>(2, 3) << 0, 0, 0, std::nan(""), 0, 0);
    cv::Mat bearings = (cv::Mat_<double>(2, 3) << 0, 0, 1, 0, 0, 1);
    expectThrowMentioning([&] { ft::triangulateRays(centers, bearings, p); }, "centers[1] is not finite");
    cv::Mat zero = (cv::Mat_<double>(2, 3) << 0, 0, 1, 0, 0, 0);
    expectThrowMentioning([&] { ft::triangulateRays(centers.rowRange(0, 1), zero, p); }, "bearings 2");
    cv::Mat c2 = (cv::Mat_<double>(2, 3) << 0, 0, 0, 1, 0, 0);
    expectThrowMentioning([&] { ft::triangulateRays(c2, zero, p); }, "bearings[1] has no direction");
    ft::SyntheticSettings s;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 0);
    std::vector<cv::Point2d> three(3, cv::Point2d(600, 400));
    expectThrowMentioning([&] { ft::triangulate(inst.cameras, three, p); }, "imagePoints has 3 points");
    std::vector<cv::Point2d> nanPixels(inst.cameras.size(), cv::Point2d(600, 400));
    nanPixels[1].x = std::nan("");
    expectThrowMentioning([&] { ft::triangulate(inst.cameras, nanPixels, p); }, "imagePoints[1] is not finite");
    // Statuses keep their meaning: zero baseline and parallel rays are DEGENERATE.
    cv::Mat same = (cv::Mat_<double>(2, 3) << 1, 1, 1, 1, 1, 1);
    EXPECT_EQ(ft::triangulateRays(same, bearings, p).status, ft::STATUS_DEGENERATE);
}


// Outlier handling with a view whose pixel does not lift (outside the unified model's valid
// region, xi = 1.5): the view is an outlier and the other views decide, in triangulate(),
// triangulatePoints() and triangulateObservations() alike, bit for bit the result of the four
// lifted views alone; with outlier handling off the point stays STATUS_OUTSIDE_VALID_REGION.
TEST(Consensus, AViewOutsideTheValidRegionIsAnOutlierNotThePointsEnd) {
    const cv::Matx33d K(300, 0, 600, 0, 300, 400, 0, 0, 1);
    std::vector<ft::Camera> cameras;
    for (int i = 0; i < 5; ++i)
        cameras.emplace_back(K, cv::noArray(), 1.5, cv::Vec3d(0, 0, 0), cv::Vec3d(-i, 0.2 * i, 0));
    const cv::Vec3d X(2.0, 0.5, 5.0);
    std::vector<cv::Vec2d> uv(5);
    for (int i = 0; i < 5; ++i) {
        ASSERT_EQ(ft::LIFT_OK, cameras[i].projectCam(cameras[i].R_cam_from_world * X + cameras[i].t_cam_from_world, uv[i]));
        uv[i] += cv::Vec2d(0.3 * (i % 2) - 0.1, 0.2 - 0.1 * i);  // sub-pixel noise
    }
    uv[2] = cv::Vec2d(600 + 300 * 2.0, 400);  // normalized radius 2 > 1 / sqrt(xi^2 - 1)
    const ft::TriangulationParams params = robust();

    const ft::TriangulationResult r = ft::triangulate(cameras, uv, params);
    EXPECT_EQ(ft::STATUS_OK, r.status) << ft::statusToString(r.status);
    EXPECT_EQ(r.inliers, (std::vector<bool>{true, true, false, true, true}));
    ASSERT_EQ(5u, r.viewStatus.size());
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, r.viewStatus[2]);
    ASSERT_EQ(5u, r.angularErrors.size());
    EXPECT_TRUE(std::isnan(r.angularErrors[2]));  // no ray: no angle
    EXPECT_TRUE(std::isfinite(r.reprojectionErrors[2]));  // the point still projects there
    EXPECT_LT(cv::norm(r.point - X), 0.05);

    std::vector<ft::Camera> four{cameras[0], cameras[1], cameras[3], cameras[4]};
    std::vector<cv::Vec2d> fourPixels{uv[0], uv[1], uv[3], uv[4]};
    const ft::TriangulationResult ref = ft::triangulate(four, fourPixels, params);
    EXPECT_EQ(ref.status, r.status);
    EXPECT_EQ(ref.exact, r.exact);
    EXPECT_EQ(ref.consensusProven, r.consensusProven);
    for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(ref.point[q], r.point[q]));
    for (int j = 0, i = 0; i < 5; ++i)
        if (i != 2) EXPECT_TRUE(sameBits(ref.angularErrors[j++], r.angularErrors[i])) << i;

    cv::Mat dense(1, 10, CV_64F);
    for (int i = 0; i < 5; ++i) dense.at<double>(0, 2 * i) = uv[i][0], dense.at<double>(0, 2 * i + 1) = uv[i][1];
    const auto batch = ft::triangulatePoints(cameras, dense, params);
    ASSERT_EQ(1u, batch.size());
    EXPECT_EQ(r.status, batch[0].status);
    EXPECT_EQ(r.inliers, batch[0].inliers);
    for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(r.point[q], batch[0].point[q]));

    const ft::ObservationBatch obs = ft::triangulateObservations(cameras, {7, 7, 7, 7, 7}, {0, 1, 2, 3, 4}, uv, params);
    ASSERT_EQ(1u, obs.numPoints());
    EXPECT_EQ(r.status, obs.status[0]);
    EXPECT_EQ(4, obs.numInliers[0]);
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, obs.viewStatus[2]);
    EXPECT_FALSE(obs.inliers[2]);
    for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(r.point[q], obs.points[0][q]));

    const ft::TriangulationResult off = ft::triangulate(cameras, uv);  // outlier handling off
    EXPECT_EQ(ft::STATUS_OUTSIDE_VALID_REGION, off.status);
    EXPECT_EQ(off.inliers, std::vector<bool>(5, false));
}

// ---- The inlier rule INLIERS_AT_POINT (TriangulationParams::inlierRule) ----

namespace {

ft::TriangulationParams atPoint(int rule = ft::INLIERS_AT_POINT) {
    ft::TriangulationParams p = robust();
    p.inlierRule = rule;
    return p;
}

// The rows of m where keep is true.
cv::Mat rowsWhere(const cv::Mat& m, const std::vector<bool>& keep) {
    cv::Mat out;
    for (int i = 0; i < m.rows; ++i)
        if (keep[i]) out.push_back(m.row(i));
    return out;
}

// r's point and figures are, bit for bit, those of the solve without outlier handling on r's
// inlier rows (the certified solve on the set, every method setting otherwise alike).
void expectSolveOnInliers(const cv::Mat& centers, const cv::Mat& bearings, const ft::TriangulationResult& r,
                          const std::string& what, const ft::TriangulationParams& off = ft::TriangulationParams()) {
    const ft::TriangulationResult s =
        ft::triangulateRays(rowsWhere(centers, r.inliers), rowsWhere(bearings, r.inliers), off);
    EXPECT_EQ(s.status, r.status) << what;
    EXPECT_EQ(s.exact, r.exact) << what;
    EXPECT_EQ(s.certifiedBy, r.certifiedBy) << what;
    EXPECT_EQ(s.iterations, r.iterations) << what;
    for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(s.point[q], r.point[q])) << what;
    EXPECT_TRUE(sameBits(s.cost, r.cost)) << what;
    EXPECT_TRUE(sameBits(s.residual, r.residual)) << what;
    EXPECT_TRUE(sameBits(s.bound, r.bound)) << what;
    for (int i = 0, j = 0; i < static_cast<int>(r.inliers.size()); ++i)
        if (r.inliers[i]) EXPECT_TRUE(sameBits(s.angularErrors[j++], r.angularErrors[i])) << what << ", view " << i;
}

}  // namespace

// The proof-first rule INLIERS_MAX_CONSENSUS (set explicitly; it was the default until the
// at-point MSAC rule replaced it): the point is, bit for bit, the solve without outlier handling
// on the consensus rows (what the maximum consensus computed before the other rules existed).
TEST(Consensus, MaxConsensusRuleIsTheSolveOnTheConsensusRowsBitForBit) {
    int tracks = 0;
    for (int n : {4, 5, 8, 12})
        for (int k = 1; k <= n - 3 && k <= 4; ++k)
            for (int index = 0; index < 4; ++index) {
                Track t;
                if (!makeTrack(n, k, index, &t)) continue;
                const std::string what = "n = " + std::to_string(n) + ", k = " + std::to_string(k) + ", index " +
                                         std::to_string(index);
                const ft::TriangulationResult a = ft::triangulateRays(t.centers, t.bearings, robust());
                if (a.status == ft::STATUS_NO_CONSENSUS) continue;
                expectSolveOnInliers(t.centers, t.bearings, a, what);
                ++tracks;
            }
    EXPECT_GE(tracks, 40);
}

// The default rule is INLIERS_AT_POINT_MSAC: inlierRule's default is it, and outlier handling
// switched on alone (maxAngularError > 0, every other field default) gives, bit for bit, the
// results of the rule set explicitly; on the protocol it differs from the maximum consensus on some tracks (so the default is not the old
// rule), and on the wide fixed point below it drops the outlier the maximum consensus keeps.
TEST(Consensus, DefaultInlierRuleIsAtPointMsacBitForBit) {
    EXPECT_EQ(ft::TriangulationParams().inlierRule, ft::INLIERS_AT_POINT_MSAC);
    ft::TriangulationParams byDefault;
    byDefault.maxAngularError = kTau;
    const ft::TriangulationParams explicitRule = atPoint(ft::INLIERS_AT_POINT_MSAC);
    int tracks = 0, differFromMax = 0;
    for (int n = 4; n <= 12; ++n)
        for (int k = 1; k <= n - 3; ++k)
            for (int index = 0; index < 4; ++index) {
                Track t;
                if (!makeTrack(n, k, index, &t)) continue;
                const std::string what = "n = " + std::to_string(n) + ", k = " + std::to_string(k) + ", index " +
                                         std::to_string(index);
                const ft::TriangulationResult a = ft::triangulateRays(t.centers, t.bearings, byDefault);
                const ft::TriangulationResult b = ft::triangulateRays(t.centers, t.bearings, explicitRule);
                EXPECT_EQ(a.status, b.status) << what;
                EXPECT_EQ(a.inliers, b.inliers) << what;
                EXPECT_EQ(a.consensusProven, b.consensusProven) << what;
                EXPECT_EQ(a.exact, b.exact) << what;
                for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(a.point[q], b.point[q])) << what;
                ASSERT_EQ(a.angularErrors.size(), b.angularErrors.size()) << what;
                for (size_t i = 0; i < a.angularErrors.size(); ++i)
                    EXPECT_TRUE(sameBits(a.angularErrors[i], b.angularErrors[i])) << what;
                const ft::TriangulationResult m = ft::triangulateRays(t.centers, t.bearings, robust());
                differFromMax += a.inliers != m.inliers;
                ++tracks;
            }
    std::printf("[ consensus ] default rule: %d tracks, %d with an inlier set other than the maximum consensus\n",
                tracks, differFromMax);
    EXPECT_GE(tracks, 150);
    EXPECT_GE(differFromMax, 1);

    // The wide fixed point of AtPointMsacLeavesAWideFixedPointForTheInliers.
    const cv::Vec3d X(0.0, 0.0, 10.0);
    const cv::Mat centers = (cv::Mat_<double>(4, 3) << -2, 0, 0, 0, 1, 0, 2, 0, 0, 0, -1, 0);
    cv::Mat bearings(4, 3, CV_64F);
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d w = (i == 3 ? X + cv::Vec3d(0.46, 0.0, 0.0) : X) - cv::Vec3d(centers.ptr<double>(i));
        for (int q = 0; q < 3; ++q) bearings.at<double>(i, q) = w[q];
    }
    const ft::TriangulationResult r = ft::triangulateRays(centers, bearings, byDefault);
    EXPECT_EQ(r.inliers, (std::vector<bool>{true, true, true, false}));
    EXPECT_FALSE(r.consensusProven);
    EXPECT_LT(cv::norm(r.point - X), 1e-6);
    EXPECT_EQ(ft::triangulateRays(centers, bearings, robust()).inliers, std::vector<bool>(4, true));
}

// INLIERS_AT_POINT and INLIERS_AT_POINT_MSAC on the outlier protocol (n = 4..12,
// k = 1..n-3): the result is a fixed point, every inlier within tau at the returned point and
// every other view beyond it; the point is the certified solve on the inliers, bit for bit;
// consensusProven only with |S| views, S being the maximum consensus of the default rule; at
// point finds the true inlier set at least as often as the maximum consensus, and the MSAC
// choice at least as often as at point.
TEST(Consensus, AtPointInliersAreExactlyTheViewsWithinTauAtThePoint) {
    const int perCell = 4;
    int truthOf[3] = {0, 0, 0};
    for (int rule : {ft::INLIERS_AT_POINT, ft::INLIERS_AT_POINT_MSAC}) {
        int tracks = 0, fixedPoints = 0, truthAtPoint = 0, truthMax = 0, dropped = 0;
        for (int n = 4; n <= 12; ++n)
            for (int k = 1; k <= n - 3; ++k)
                for (int index = 0; index < perCell; ++index) {
                    Track t;
                    if (!makeTrack(n, k, index, &t)) continue;
                    const std::string what = "rule " + std::to_string(rule) + ", n = " + std::to_string(n) + ", k = " +
                                             std::to_string(k) + ", index " + std::to_string(index);
                    const ft::TriangulationResult m = ft::triangulateRays(t.centers, t.bearings, robust());
                    const ft::TriangulationResult r = ft::triangulateRays(t.centers, t.bearings, atPoint(rule));
                    ASSERT_EQ(static_cast<int>(r.inliers.size()), n) << what;
                    if (m.status == ft::STATUS_NO_CONSENSUS) {
                        EXPECT_EQ(r.status, ft::STATUS_NO_CONSENSUS) << what;
                        continue;
                    }
                    ++tracks;
                    ASSERT_EQ(static_cast<int>(r.angularErrors.size()), n) << what;
                    bool fixed = true;
                    for (int i = 0; i < n; ++i) {
                        const bool within = r.angularErrors[i] <= kTau;
                        if (within != r.inliers[i]) {
                            fixed = false;
                            ADD_FAILURE() << what << ", view " << i << ": inlier " << r.inliers[i] << ", theta "
                                          << r.angularErrors[i] / kDeg << " deg";
                        }
                    }
                    fixedPoints += fixed;
                    expectSolveOnInliers(t.centers, t.bearings, r, what);
                    const int mCount = static_cast<int>(std::count(m.inliers.begin(), m.inliers.end(), true));
                    const int rCount = static_cast<int>(std::count(r.inliers.begin(), r.inliers.end(), true));
                    if (rCount != mCount) EXPECT_FALSE(r.consensusProven) << what;
                    else EXPECT_EQ(r.consensusProven, m.consensusProven) << what;
                    dropped += rCount < mCount;
                    std::vector<bool> truth(n);
                    for (int i = 0; i < n; ++i) truth[i] = !t.isOutlier[i];
                    truthAtPoint += r.inliers == truth;
                    truthMax += m.inliers == truth;
                }
        std::printf("[ consensus ] inlier rule %d: %d tracks, %d fixed points, %d with views of S dropped; true inlier "
                    "set: %d by the rule, %d by the maximum consensus\n",
                    rule, tracks, fixedPoints, dropped, truthAtPoint, truthMax);
        ASSERT_GE(tracks, 150);
        EXPECT_EQ(fixedPoints, tracks);
        EXPECT_GE(truthAtPoint, truthMax);
        truthOf[0] = truthMax;
        truthOf[rule] = truthAtPoint;
    }
    EXPECT_GE(truthOf[ft::INLIERS_AT_POINT_MSAC], truthOf[ft::INLIERS_AT_POINT]);
}

// A "wide" fixed point: three exact rays at X = (0, 0, 10) and a fourth aimed 0.46 m beside X
// (2.6 degrees at X). The four views' optimum pulls the point until the outlier is at 1.94
// degrees and the inliers at 0.65, so INLIERS_AT_POINT keeps all four (S, proven). The MSAC
// choice restarts without each view: without the outlier the three inliers' optimum is X, where
// the outlier is 2.6 degrees off, a fixed point of score 0 + tau^2 below the wide one's
// (1.94^2 + 3 * 0.65^2 deg^2), so it drops the outlier, returns X and is not proven.
TEST(Consensus, AtPointMsacLeavesAWideFixedPointForTheInliers) {
    const cv::Vec3d X(0.0, 0.0, 10.0);
    cv::Mat centers = (cv::Mat_<double>(4, 3) << -2, 0, 0, 0, 1, 0, 2, 0, 0, 0, -1, 0);
    cv::Mat bearings(4, 3, CV_64F);
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d w = (i == 3 ? X + cv::Vec3d(0.46, 0.0, 0.0) : X) - cv::Vec3d(centers.ptr<double>(i));
        for (int q = 0; q < 3; ++q) bearings.at<double>(i, q) = w[q];
    }
    const ft::TriangulationResult a = ft::triangulateRays(centers, bearings, atPoint());
    EXPECT_EQ(a.inliers, std::vector<bool>(4, true));
    EXPECT_TRUE(a.consensusProven);
    for (int i = 0; i < 4; ++i) EXPECT_LE(a.angularErrors[i], kTau) << i;
    EXPECT_GT(a.angularErrors[3], 1.9 * kDeg);

    const ft::TriangulationResult r = ft::triangulateRays(centers, bearings, atPoint(ft::INLIERS_AT_POINT_MSAC));
    EXPECT_EQ(r.status, ft::STATUS_OK) << ft::statusToString(r.status);
    EXPECT_EQ(r.inliers, (std::vector<bool>{true, true, true, false}));
    EXPECT_FALSE(r.consensusProven);
    EXPECT_TRUE(r.exact);
    EXPECT_LT(cv::norm(r.point - X), 1e-6);
    EXPECT_GT(r.angularErrors[3], kTau);
    double wide = 0.0, chosen = 0.0;
    for (int i = 0; i < 4; ++i)
        wide += std::min(a.angularErrors[i] * a.angularErrors[i], kTau * kTau),
            chosen += std::min(r.angularErrors[i] * r.angularErrors[i], kTau * kTau);
    EXPECT_LT(chosen, wide);
    expectSolveOnInliers(centers, bearings, r, "wide fixed point");
}

// Two tracks of bench_consensus.py (seed 14, n = 5, k = 2 gross outliers, tracks 100 and 391; the
// world rays as lifted there, to 17 digits). The maximum consensus S has four views (the true three
// and an outlier); the at-point iteration from S drops an inlier and keeps the outlier (track 100:
// R = {0, 2, 4}, its inliers' part of the score below tau^2; track 391: R = {1, 4}, two views). The
// restarts used to be skipped there ("no fixed point with fewer views scores lower"), yet the true
// set has more views than R and scores lower: the MSAC rule (the default) now restarts whenever
// the iteration dropped views of S (from R minus each view; from S minus each view when R has two
// views, track 391) and returns the true set, whose point is within 0.4 of the truth where R's is
// 7.3-7.8 off (pycolmap: 0.37 and 0.32).
TEST(Consensus, AtPointMsacRestartsWhenTheIterationDroppedViewsOfTheMaximumConsensus) {
    const cv::Mat centers = (cv::Mat_<double>(5, 3) << 36.231819644003046, 26.335067451198682, 48.831648589466326,
                             8.091084330880715, -66.93622476225141, 72.98093821580385,
                             -83.61839545961917, -20.38926465777059, 7.8993598404737275,
                             -21.66534098887481, -22.15638251563386, 11.257348351132828,
                             72.81184108299894, -41.16451504461749, -20.943324563160555);
    struct Case {
        cv::Mat bearings;
        cv::Vec3d truth;
        std::vector<bool> trueSet, atPointSet;
    };
    const Case cases[] = {
        {(cv::Mat_<double>(5, 3) << -0.6815548052814202, -0.6314212264056628, -0.3698517030407924,
          -0.686384965765295, -0.023189328830403175, -0.7268685808313429,
          0.16921129532794216, -0.9458948959700634, -0.27685805625125504,
          -0.8278414944514622, -0.5219178534260199, -0.20562153179943382,
          -0.9760049062811567, -0.19653397405990983, 0.0937487064194994),
         cv::Vec3d(-67.40635196430442, -69.5458472551248, -7.037178559282697),
         {true, true, false, false, true}, {true, false, true, false, true}},
        {(cv::Mat_<double>(5, 3) << 0.4738009023419767, -0.2620872844670397, -0.8407276373836071,
          0.3904390371551407, 0.4635865880571418, -0.7953897369459231,
          0.9744258817716958, 0.06573974703842575, -0.2148778410929732,
          0.9058149641616027, 0.12532636182309542, -0.40471292755865995,
          -0.4200027227924795, 0.8765798347516096, -0.23495852007055312),
         cv::Vec3d(55.272216841603836, -11.542837882443946, -22.831249628149706),
         {false, true, true, true, false}, {false, true, false, false, true}},
    };
    ft::TriangulationParams byDefault;
    byDefault.maxAngularError = kTau;
    for (const Case& k : cases) {
        const std::string what = "track with true set " + ::testing::PrintToString(k.trueSet);
        const ft::TriangulationResult m = ft::triangulateRays(centers, k.bearings, robust());
        EXPECT_EQ(std::count(m.inliers.begin(), m.inliers.end(), true), 4) << what;
        const ft::TriangulationResult a = ft::triangulateRays(centers, k.bearings, atPoint());
        EXPECT_EQ(a.inliers, k.atPointSet) << what;
        EXPECT_GT(cv::norm(a.point - k.truth), 5.0) << what;
        const ft::TriangulationResult r = ft::triangulateRays(centers, k.bearings, byDefault);
        EXPECT_EQ(r.status, ft::STATUS_OK) << what;
        EXPECT_EQ(r.inliers, k.trueSet) << what;
        EXPECT_TRUE(r.exact) << what;
        EXPECT_FALSE(r.consensusProven) << what;  // three views, S has four
        EXPECT_LT(cv::norm(r.point - k.truth), 0.5) << what;
        for (int i = 0; i < 5; ++i) EXPECT_EQ(r.inliers[i], r.angularErrors[i] <= kTau) << what << ", view " << i;
        double scoreR = 0.0, score = 0.0;
        for (int i = 0; i < 5; ++i)
            scoreR += std::min(a.angularErrors[i] * a.angularErrors[i], kTau * kTau),
                score += std::min(r.angularErrors[i] * r.angularErrors[i], kTau * kTau);
        EXPECT_LT(score, scoreR) << what;
        expectSolveOnInliers(centers, k.bearings, r, what);
    }
}

// The same wide fixed point with METHOD_SDP: the MSAC restarts explore with METHOD_AUTO's fast
// path (up to |R| SDP restarts per point were the slowest setting of bench_pathological), but the
// winner is re-solved with METHOD_SDP, so the result is, bit for bit, METHOD_SDP's solve on the
// returned set, with the SDP's bound.
TEST(Consensus, AtPointMsacWithTheSdpMethodReturnsTheSdpSolveOnItsSet) {
    const cv::Vec3d X(0.0, 0.0, 10.0);
    cv::Mat centers = (cv::Mat_<double>(4, 3) << -2, 0, 0, 0, 1, 0, 2, 0, 0, 0, -1, 0);
    cv::Mat bearings(4, 3, CV_64F);
    for (int i = 0; i < 4; ++i) {
        const cv::Vec3d w = (i == 3 ? X + cv::Vec3d(0.46, 0.0, 0.0) : X) - cv::Vec3d(centers.ptr<double>(i));
        for (int q = 0; q < 3; ++q) bearings.at<double>(i, q) = w[q];
    }
    ft::TriangulationParams p = atPoint(ft::INLIERS_AT_POINT_MSAC);
    p.method = ft::METHOD_SDP;
    const ft::TriangulationResult r = ft::triangulateRays(centers, bearings, p);
    EXPECT_EQ(r.status, ft::STATUS_OK) << ft::statusToString(r.status);
    EXPECT_EQ(r.inliers, (std::vector<bool>{true, true, true, false}));
    EXPECT_TRUE(r.exact);
    EXPECT_EQ(r.certifiedBy, 0);  // METHOD_SDP's own certificate; a METHOD_AUTO solve would name its step
    EXPECT_TRUE(std::isfinite(r.bound));
    EXPECT_LT(cv::norm(r.point - X), 1e-5);
    ft::TriangulationParams sdp;
    sdp.method = ft::METHOD_SDP;
    expectSolveOnInliers(centers, bearings, r, "wide fixed point, METHOD_SDP", sdp);
}

// An outlier whose cone meets the inliers' within tau but that is off by more than tau at the
// inliers' optimum: four exact rays at X = (0, 0, 10) and a fifth ray aimed 0.5 m beside X
// (2.7 degrees at X; the point X + (0, 0.3, 0) has all five within 2 degrees). The maximum
// consensus holds all five views (proven: there is no larger set) and its point is pulled
// towards the outlier; INLIERS_AT_POINT drops it, returns the four inliers' optimum (X), and its
// consensusProven is false (the set is smaller than the maximum consensus).
TEST(Consensus, AtPointDropsAnOutlierWhoseConeMeetsTheInliersButMissesTheirOptimum) {
    const cv::Vec3d X(0.0, 0.0, 10.0);
    cv::Mat centers = (cv::Mat_<double>(5, 3) << -2, 0, 0, -1, 0.5, 0, 1, -0.5, 0, 2, 0, 0, 3, 0, 0);
    cv::Mat bearings(5, 3, CV_64F);
    for (int i = 0; i < 5; ++i) {
        const cv::Vec3d aim = i == 4 ? X + cv::Vec3d(0.0, 0.5, 0.0) : X;
        const cv::Vec3d w = aim - cv::Vec3d(centers.ptr<double>(i));
        for (int q = 0; q < 3; ++q) bearings.at<double>(i, q) = w[q];
    }
    const cv::Vec3d outlierRay = X + cv::Vec3d(0.0, 0.5, 0.0) - cv::Vec3d(3, 0, 0);
    const cv::Vec3d toX = X - cv::Vec3d(3, 0, 0);
    ASSERT_GT(std::acos(outlierRay.dot(toX) / cv::norm(outlierRay) / cv::norm(toX)), kTau);

    const ft::TriangulationResult m = ft::triangulateRays(centers, bearings, robust());
    EXPECT_EQ(m.status, ft::STATUS_OK) << ft::statusToString(m.status);
    EXPECT_EQ(m.inliers, std::vector<bool>(5, true));
    EXPECT_TRUE(m.consensusProven);
    EXPECT_GT(m.angularErrors[4], kTau);  // the outlier is beyond tau at the five views' optimum
    EXPECT_GT(cv::norm(m.point - X), 0.01);

    const ft::TriangulationResult r = ft::triangulateRays(centers, bearings, atPoint());
    EXPECT_EQ(r.status, ft::STATUS_OK) << ft::statusToString(r.status);
    EXPECT_EQ(r.inliers, (std::vector<bool>{true, true, true, true, false}));
    EXPECT_FALSE(r.consensusProven);
    EXPECT_TRUE(r.exact);
    EXPECT_LT(cv::norm(r.point - X), 1e-6);
    EXPECT_GT(r.angularErrors[4], kTau);
    for (int i = 0; i < 4; ++i) EXPECT_LE(r.angularErrors[i], 1e-6) << i;
    expectSolveOnInliers(centers, bearings, r, "constructed track");
}

// No outliers and a generous threshold: INLIERS_AT_POINT gives METHOD_AUTO's result bit for bit
// (every view is within tau at the all-view optimum, so the set is stable at once).
TEST(Consensus, AtPointWithoutOutliersGivesTheAutoResultBitForBit) {
    int tracks = 0;
    for (int rule : {ft::INLIERS_AT_POINT, ft::INLIERS_AT_POINT_MSAC})
    for (int n : {2, 3, 4, 8, 12}) {
        ft::TriangulationParams p = atPoint(rule);
        p.maxAngularError = 10.0 * kDeg;
        for (int index = 0; index < 20; ++index) {
            Track t;
            if (!makeTrack(n, 0, index, &t)) continue;
            const ft::TriangulationResult a = ft::triangulateRays(t.centers, t.bearings);
            const ft::TriangulationResult b = ft::triangulateRays(t.centers, t.bearings, p);
            const std::string what = "rule " + std::to_string(rule) + ", n = " + std::to_string(n) + ", index " +
                                     std::to_string(index);
            EXPECT_EQ(a.status, b.status) << what;
            EXPECT_EQ(a.exact, b.exact) << what;
            EXPECT_EQ(a.certifiedBy, b.certifiedBy) << what;
            EXPECT_EQ(a.iterations, b.iterations) << what;
            for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(a.point[q], b.point[q])) << what;
            EXPECT_TRUE(sameBits(a.cost, b.cost)) << what;
            EXPECT_TRUE(sameBits(a.residual, b.residual)) << what;
            EXPECT_TRUE(sameBits(a.bound, b.bound)) << what;
            EXPECT_TRUE(sameBits(a.gap, b.gap)) << what;
            ASSERT_EQ(a.angularErrors.size(), b.angularErrors.size());
            for (size_t i = 0; i < a.angularErrors.size(); ++i) EXPECT_TRUE(sameBits(a.angularErrors[i], b.angularErrors[i]));
            EXPECT_EQ(a.inliers, b.inliers) << what;
            EXPECT_TRUE(b.consensusProven) << what;
            ++tracks;
        }
    }
    EXPECT_GE(tracks, 180);
}

// A view whose pixel does not lift stays an outlier under INLIERS_AT_POINT (it has no ray, so no
// angle to test), and the result is bit for bit that of the lifted views alone; the same through
// triangulatePoints and triangulateObservations.
TEST(Consensus, AtPointKeepsAViewOutsideTheValidRegionAnOutlier) {
    const cv::Matx33d K(300, 0, 600, 0, 300, 400, 0, 0, 1);
    std::vector<ft::Camera> cameras;
    for (int i = 0; i < 5; ++i)
        cameras.emplace_back(K, cv::noArray(), 1.5, cv::Vec3d(0, 0, 0), cv::Vec3d(-i, 0.2 * i, 0));
    const cv::Vec3d X(2.0, 0.5, 5.0);
    std::vector<cv::Vec2d> uv(5);
    for (int i = 0; i < 5; ++i) {
        ASSERT_EQ(ft::LIFT_OK, cameras[i].projectCam(cameras[i].R_cam_from_world * X + cameras[i].t_cam_from_world, uv[i]));
        uv[i] += cv::Vec2d(0.3 * (i % 2) - 0.1, 0.2 - 0.1 * i);
    }
    uv[2] = cv::Vec2d(600 + 300 * 2.0, 400);  // outside the valid region (xi = 1.5)
    uv[4] += cv::Vec2d(150.0, 0.0);           // and a plain outlier
    const ft::TriangulationParams params = atPoint();
    const ft::TriangulationResult r = ft::triangulate(cameras, uv, params);
    EXPECT_EQ(ft::STATUS_OK, r.status) << ft::statusToString(r.status);
    EXPECT_EQ(r.inliers, (std::vector<bool>{true, true, false, true, false}));
    EXPECT_EQ(ft::LIFT_OUTSIDE_MODEL, r.viewStatus[2]);
    EXPECT_TRUE(std::isnan(r.angularErrors[2]));
    EXPECT_GT(r.angularErrors[4], kTau);

    std::vector<ft::Camera> four{cameras[0], cameras[1], cameras[3], cameras[4]};
    std::vector<cv::Vec2d> fourPixels{uv[0], uv[1], uv[3], uv[4]};
    const ft::TriangulationResult ref = ft::triangulate(four, fourPixels, params);
    EXPECT_EQ(ref.inliers, (std::vector<bool>{true, true, true, false}));
    EXPECT_EQ(ref.consensusProven, r.consensusProven);
    for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(ref.point[q], r.point[q]));

    cv::Mat dense(1, 10, CV_64F);
    for (int i = 0; i < 5; ++i) dense.at<double>(0, 2 * i) = uv[i][0], dense.at<double>(0, 2 * i + 1) = uv[i][1];
    const auto batch = ft::triangulatePoints(cameras, dense, params);
    EXPECT_EQ(r.inliers, batch[0].inliers);
    for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(r.point[q], batch[0].point[q]));
    const ft::ObservationBatch obs = ft::triangulateObservations(cameras, {7, 7, 7, 7, 7}, {0, 1, 2, 3, 4}, uv, params);
    EXPECT_EQ(3, obs.numInliers[0]);
    EXPECT_FALSE(obs.inliers[2]);
    EXPECT_FALSE(obs.inliers[4]);
    for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(r.point[q], obs.points[0][q]));
}

// inlierRule outside {INLIERS_MAX_CONSENSUS, INLIERS_AT_POINT} is a cv::Exception naming the
// field, from check() and from every entry point, also with outlier handling off.
TEST(Consensus, UnknownInlierRuleThrows) {
    cv::Mat centers = (cv::Mat_<double>(2, 3) << 0, 0, 0, 1, 0, 0);
    cv::Mat bearings = (cv::Mat_<double>(2, 3) << 0, 0, 1, -0.01, 0, 1);
    for (int bad : {-1, 3, 99}) {
        ft::TriangulationParams p = robust();
        p.inlierRule = bad;
        expectThrowMentioning([&] { p.check(); }, "inlierRule " + std::to_string(bad) + " is not available");
        expectThrowMentioning([&] { ft::triangulateRays(centers, bearings, p); }, "inlierRule");
        p.maxAngularError = 0.0;
        expectThrowMentioning([&] { ft::triangulateRays(centers, bearings, p); }, "INLIERS_AT_POINT_MSAC");
    }
}

// One view of track t (chosen from k) turned by 1.5-4 tau about a random axis normal to its
// bearing: an outlier the at-point iteration and the MSAC restarts must handle.
namespace {
void turnOneViewOut(const forward_tracks::Track& t, int k, double tau, cv::fisheyetri::detail::Rays* rays) {
    std::mt19937_64 rng(k);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const int j = static_cast<int>(U(rng) * static_cast<int>(t.centers.size()));
    const Eigen::Vector3d axis = t.bearings[j].cross(Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5)).normalized();
    rays->bearings[j] = Eigen::AngleAxisd((1.5 + 2.5 * U(rng)) * tau, axis) * t.bearings[j];
}
}  // namespace

// The screen of METHOD_AUTO's MSAC restarts (AutoOptions::screenRestarts, robust_point.cpp's
// restartComesBack: a restart from R minus a view whose warm-started local solve comes straight
// back to R is not run) changes no outcome: on forward-motion tracks (bench/forward_tracks.hpp,
// both lenses, 10-40 views) at tau = 2, 1 and 0.5 degrees, every third one with a view turned by
// 1.5 to 4 tau (near-threshold outliers), the record with the screen is the record without it,
// bit for bit (set, status, point, bound, certificate, proof). The restarts matter on these
// tracks: on many of them the MSAC set is not the INLIERS_AT_POINT one. A fourth pass puts tau a
// hair (1e-7 of it) above the track's largest angle at its every-view point, so that R is every
// view and dropping one moves views across tau: the screen's margins decide there.
TEST(Consensus, AtPointMsacRestartScreenChangesNoOutcome) {
    namespace detail = cv::fisheyetri::detail;
    forward_tracks::Settings s;
    int tracks = 0, restartsMattered = 0;
    for (double tauDeg : {2.0, 1.0, 0.5, 0.0}) {
        for (int lens : {forward_tracks::WIDE_ANGLE, forward_tracks::FISHEYE})
            for (int k = 0; k < 40; ++k) {
                const forward_tracks::Track t = forward_tracks::makeTrack(s, lens, 28, k);
                detail::Rays rays = forward_tracks::raysOf(t);
                ft::TriangulationParams p;
                if (tauDeg > 0.0) {
                    p.maxAngularError = tauDeg * kDeg;
                } else {
                    ft::TriangulationResult every;
                    detail::solveAllViews(rays, p, detail::solverOptionsOf(p), "test", &every);
                    p.maxAngularError = (1.0 + 1e-7) * *std::max_element(every.angularErrors.begin(), every.angularErrors.end());
                }
                if (k % 3 == 0 && tauDeg > 0.0) turnOneViewOut(t, k, p.maxAngularError, &rays);
                ft::TriangulationParams plain = p;
                plain.inlierRule = ft::INLIERS_AT_POINT;
                const detail::SolverOptions screened = detail::solverOptionsOf(p);
                detail::SolverOptions unscreened = screened;
                unscreened.automatic.screenRestarts = false;
                ft::TriangulationResult a, b, c;
                detail::solveRobustPoint(rays, p, screened, "test", &a);
                detail::solveRobustPoint(rays, p, unscreened, "test", &b);
                detail::solveRobustPoint(rays, plain, detail::solverOptionsOf(plain), "test", &c);
                const std::string what = "tau " + std::to_string(tauDeg) + " lens " + std::to_string(lens) + " track " + std::to_string(k);
                ++tracks;
                restartsMattered += a.inliers != c.inliers;
                EXPECT_EQ(a.status, b.status) << what;
                EXPECT_EQ(a.inliers, b.inliers) << what;
                EXPECT_EQ(a.exact, b.exact) << what;
                EXPECT_EQ(a.certifiedBy, b.certifiedBy) << what;
                EXPECT_EQ(a.consensusProven, b.consensusProven) << what;
                EXPECT_TRUE(sameBits(a.residualLowerBound, b.residualLowerBound)) << what;
                for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(a.point[q], b.point[q])) << what;
            }
    }
    EXPECT_EQ(tracks, 320);
    std::printf("MSAC restart screen: %d tracks, the MSAC set differs from INLIERS_AT_POINT's on %d\n", tracks, restartsMattered);
    EXPECT_GE(restartsMattered, 10);
}

// The at-point iteration's move-on guess (AutoOptions::movesOn): a set whose local point does not
// keep it skips its certificates, and a deferred set the iteration ends on is solved again in full.
// On forward tracks (both lenses, every third with a view turned out by 1.5-4 tau, so that the
// consensus set S and the end set R differ), the record with the guess is the record without it,
// bit for bit, also when every set is guessed to move on (the worst case of a wrong guess), and the
// guess did skip certificates. Broken on purpose: without the full re-solve of a deferred end set
// (robust_point.cpp, deferredTrial[end]) the always-guessing records differ.
TEST(Consensus, MoveOnGuessSkipsCertificatesAndChangesNoOutcome) {
    namespace detail = cv::fisheyetri::detail;
    forward_tracks::Settings s;
    int tracks = 0;
    long skipped = 0;
    for (double tauDeg : {2.0, 1.0}) {
        for (int lens : {forward_tracks::WIDE_ANGLE, forward_tracks::FISHEYE})
            for (int k = 0; k < 60; ++k) {
                const forward_tracks::Track t = forward_tracks::makeTrack(s, lens, 31, k);
                detail::Rays rays = forward_tracks::raysOf(t);
                ft::TriangulationParams p;
                p.maxAngularError = tauDeg * kDeg;
                if (k % 3 == 0) turnOneViewOut(t, k, p.maxAngularError, &rays);
                const detail::SolverOptions o = detail::solverOptionsOf(p);
                ft::TriangulationResult r[3];  // the guess off, on, and always "moves on"
                for (int mode : {0, 1, 2}) {
                    detail::atPointMoveOnGuess() = mode;
                    detail::robustPointCounters() = detail::RobustPointCounters();
                    detail::solveRobustPoint(rays, p, o, "test", &r[mode]);
                    if (mode == 1) skipped += detail::robustPointCounters().movedOnUncertified;
                }
                detail::atPointMoveOnGuess() = 1;
                const std::string what = "tau " + std::to_string(tauDeg) + " lens " + std::to_string(lens) + " track " + std::to_string(k);
                ++tracks;
                const ft::TriangulationResult& b = r[0];
                for (int mode : {1, 2}) {
                    const ft::TriangulationResult& a = r[mode];
                    EXPECT_EQ(a.status, b.status) << what << " mode " << mode;
                    EXPECT_EQ(a.inliers, b.inliers) << what << " mode " << mode;
                    EXPECT_EQ(a.exact, b.exact) << what << " mode " << mode;
                    EXPECT_EQ(a.certifiedBy, b.certifiedBy) << what << " mode " << mode;
                    EXPECT_TRUE(sameBits(a.residualLowerBound, b.residualLowerBound)) << what << " mode " << mode;
                    EXPECT_TRUE(sameBits(a.bound, b.bound)) << what << " mode " << mode;
                    for (int q = 0; q < 3; ++q) EXPECT_TRUE(sameBits(a.point[q], b.point[q])) << what << " mode " << mode;
                }
            }
    }
    EXPECT_EQ(tracks, 240);
    std::printf("move-on guess: %d tracks, %ld at-point solves skipped their certificates\n", tracks, skipped);
    EXPECT_GE(skipped, 20);
}

// The restart screen itself (consensus/restart_screen.hpp) against the restarts it skips: on
// forward-motion tracks (both lenses), R every view and xR its METHOD_AUTO point, for every view
// j the exploration's own solve on R minus j (solveAllViews, METHOD_AUTO without certificates,
// from R minus j's algebraic estimate) gives the largest angle T_j of R's views at its point.
// With tau a hair (1e-6 of it) below T_j the restart does not come back (a view is out), and the
// screen must not say it does; a hair above, it comes back, and the screen must see it on most
// restarts; at 1.05 T_j the first step (the downdated Newton passes) alone must, on most.
TEST(Consensus, RestartScreenComesBackOnlyWhereTheRestartComesBack) {
    namespace detail = cv::fisheyetri::detail;
    forward_tracks::Settings s;
    ft::TriangulationParams p;
    detail::SolverOptions explore = detail::solverOptionsOf(p);
    explore.automatic.useLagrangian = explore.automatic.useWeightedLagrangian = explore.automatic.useInverseDepth = false;
    explore.automatic.useConvexity = explore.automatic.useSdp = false;
    int restarts = 0, wronglyBack = 0, seenBack = 0, byDowndate = 0;
    detail::RestartScreen screen;
    for (int lens : {forward_tracks::WIDE_ANGLE, forward_tracks::FISHEYE})
        for (int k = 0; k < 30; ++k) {
            const forward_tracks::Track t = forward_tracks::makeTrack(s, lens, 29, k);
            const int n = static_cast<int>(t.centers.size());
            detail::Rays rays = forward_tracks::raysOf(t);
            detail::PointProblem all;
            ASSERT_TRUE(detail::makeProblem(rays, p.minDistanceRel, p.maxDistanceRel, &all));
            ft::TriangulationResult every;
            detail::solveAllViews(rays, p, detail::solverOptionsOf(p), "test", &every);
            const std::vector<char> R(n, 1);
            for (int j = 0; j < n; ++j) {
                detail::Rays sub;
                for (int i = 0; i < n; ++i)
                    if (i != j) sub.centers.push_back(t.centers[i]), sub.bearings.push_back(t.bearings[i]);
                ft::TriangulationResult r;
                detail::solveAllViews(sub, p, explore, "test", &r);
                ASSERT_EQ(static_cast<int>(r.angularErrors.size()), n - 1);
                const Eigen::Vector3d x(r.point[0], r.point[1], r.point[2]);
                double T = detail::angularError(t.centers[j], t.bearings[j].normalized(), x);
                for (double e : r.angularErrors) T = std::max(T, e);
                ++restarts;
                for (double margin : {-1e-6, 1e-6, 0.05}) {
                    const double tau = T * (1.0 + margin);
                    if (!screen.prepare(all, R, every.point, tau, explore.automatic.local)) continue;
                    const bool back = screen.comesBack(j);
                    if (margin < 0) wronglyBack += back;
                    else if (margin < 0.01) seenBack += back;
                    else byDowndate += screen.decidedByBound + screen.decidedByDowndate;  // steps 0 and 1: no solve
                }
            }
        }
    std::printf("restart screen: %d restarts; a hair above T_j the screen saw %d come back, at 1.05 T_j the downdate "
                "alone %d; a hair below T_j it wrongly claimed %d\n", restarts, seenBack, byDowndate, wronglyBack);
    EXPECT_GE(restarts, 1000);
    EXPECT_EQ(wronglyBack, 0);
    EXPECT_GE(seenBack, restarts * 8 / 10);
    EXPECT_GE(byDowndate, restarts * 8 / 10);
}

// findConsensus' witness is a point with every view of S within tau, also where the search stops
// at its first hypothesis (S every view: no local solve on it, the hypothesis' own point is the
// witness), on the protocol with and without outliers and on forward-motion tracks.
TEST(Consensus, WitnessHasEveryConsensusViewWithinTau) {
    namespace detail = cv::fisheyetri::detail;
    detail::ConeWorkspace ws;
    int sets = 0, everyView = 0;
    auto check = [&](const detail::Rays& worldRays, const std::string& what) {
        detail::PointProblem problem;
        ASSERT_TRUE(detail::makeProblem(worldRays, 1e-6, 1e6, &problem)) << what;
        detail::ConsensusOptions co;
        co.tau = kTau;
        const detail::ConsensusOutcome c = detail::findConsensus(problem, co, &ws);
        ++sets;
        everyView += c.count == problem.size();
        for (int i = 0; i < problem.size(); ++i)
            if (c.inliers[i]) EXPECT_LE(detail::angularError(problem.rays.centers[i], problem.rays.bearings[i], c.witness), kTau) << what << ", view " << i;
    };
    for (int n : {3, 6, 12, 24})
        for (int k : {0, 1}) {
            for (int index = 0; index < 15; ++index) {
                Track t;
                if (!makeTrack(n, k, index, &t)) continue;
                detail::Rays rays;
                for (int i = 0; i < n; ++i)
                    rays.centers.push_back(Eigen::Vector3d(t.centers.ptr<double>(i))), rays.bearings.push_back(Eigen::Vector3d(t.bearings.ptr<double>(i)));
                check(rays, "n " + std::to_string(n) + " k " + std::to_string(k) + " index " + std::to_string(index));
            }
        }
    forward_tracks::Settings s;
    for (int k = 0; k < 20; ++k) {
        const forward_tracks::Track t = forward_tracks::makeTrack(s, k % 2, 30, k);
        detail::Rays rays = forward_tracks::raysOf(t);
        check(rays, "forward track " + std::to_string(k));
    }
    EXPECT_GE(sets, 100);
    EXPECT_GE(everyView, 40);
}

// AutoOptions::deferExpensive, which the at-point iteration uses on the sets on its way: a solve
// that is not deferred is the full solve bit for bit (point, residual, bound, certifiedBy), and a
// deferred one is the full solve's local optimum, not exact, where the full solve needed one of
// the expensive steps (or proved nothing). Forward tracks of both lenses, many of which the
// cheap certificates do not prove (a third on an exactly straight path).
TEST(Consensus, DeferredAutoSolveIsTheFullSolveWhereverItIsNotDeferred) {
    namespace detail = cv::fisheyetri::detail;
    forward_tracks::Settings s;
    s.minViews = 3;
    s.maxViews = 30;
    s.jitter = 0.02;
    detail::SdpTriangulator sdp;
    int deferred = 0, kept = 0, expensive = 0;
    for (int k = 0; k < 300; ++k) {
        s.jitter = k % 3 == 0 ? 0.0 : 0.02;  // an exactly straight path: the cheap certificates rarely prove it
        const forward_tracks::Track t = forward_tracks::makeTrack(s, k % 2, 9501, k);
        detail::Rays rays = forward_tracks::raysOf(t);
        detail::PointProblem unit;
        if (!detail::makeProblem(rays, 1e-6, 1e6, &unit)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(unit, 1e-12);
        detail::AutoOptions full, cheap;
        cheap.deferExpensive = true;
        detail::AutoStats fs, cs;
        const detail::Estimate a = detail::solveAuto(unit, x0.point, full, &sdp, &fs);
        const detail::Estimate b = detail::solveAuto(unit, x0.point, cheap, &sdp, &cs);
        const bool fullNeededMore = !a.exact || fs.inverseDepth || fs.certifiedBy == detail::CERTIFIED_CONVEXITY ||
                                    fs.certifiedBy == detail::CERTIFIED_SDP || fs.movedToInfinity;
        expensive += fullNeededMore;
        ASSERT_FALSE(fs.deferred);
        if (cs.deferred) {
            ++deferred;
            EXPECT_FALSE(b.exact) << k;
            EXPECT_TRUE(fullNeededMore) << k;
            EXPECT_EQ(0, std::memcmp(b.point.data(), fs.local.point.data(), sizeof(double) * 3)) << k;
            continue;
        }
        ++kept;
        EXPECT_FALSE(fullNeededMore && !fs.onBoundary) << k;
        EXPECT_EQ(0, std::memcmp(a.point.data(), b.point.data(), sizeof(double) * 3)) << k;
        EXPECT_EQ(0, std::memcmp(&a.residual, &b.residual, sizeof(double))) << k;
        EXPECT_EQ(0, std::memcmp(&a.residualLowerBound, &b.residualLowerBound, sizeof(double))) << k;
        EXPECT_EQ(a.exact, b.exact) << k;
        EXPECT_EQ(fs.certifiedBy, cs.certifiedBy) << k;
    }
    // Both kinds occur, and every track the full solve proved only by an expensive step is deferred.
    EXPECT_GT(deferred, 10);
    EXPECT_GT(kept, 100);
    std::printf("deferred %d, kept %d, full solves that needed an expensive step or proved nothing %d\n", deferred, kept, expensive);
}
