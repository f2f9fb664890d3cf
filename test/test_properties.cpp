// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Properties on seeded random instances: similarity invariance, view permutation and
// duplication, certificate soundness against the library's own multi-start (the independent
// reference is test_soundness.cpp), concurrent calls.
// FISHEYETRI_PROPERTY_INSTANCES (environment) scales the instance counts for long runs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlopt.h>
#include <opencv2/calib3d.hpp>

#include "local_refine.hpp"
#include "lift_pixels.hpp"
#include "problem.hpp"
#include "opencv2/fisheyetri.hpp"
#include "rays.hpp"
#include "sdp_method.hpp"
#include "algebraic.hpp"
#include "soundness_scenes.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

int instances(int ciCount) {
    const char* e = std::getenv("FISHEYETRI_PROPERTY_INSTANCES");
    return e ? std::max(1, std::atoi(e)) : ciCount;
}

/** FISHEYETRI_PROPERTY_FIRST (environment): the first scene of the soundness run (default 0), so
 * that a long run can be split into ranges run side by side. */
int firstScene() {
    const char* e = std::getenv("FISHEYETRI_PROPERTY_FIRST");
    return e ? std::max(0, std::atoi(e)) : 0;
}

cv::Matx33d randomRotation(std::mt19937_64& rng) {
    std::normal_distribution<double> N(0.0, 1.0);
    const Eigen::Quaterniond q(N(rng), N(rng), N(rng), N(rng));
    cv::Matx33d R;
    const Eigen::Matrix3d M = q.normalized().toRotationMatrix();
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R(i, j) = M(i, j);
    return R;
}

using Scene = fisheyetri_test::SoundnessScene;

/** Scene `seed` of the soundness distribution (soundness_scenes.hpp, its base stratum). */
bool makeScene(uint64_t seed, Scene* s) { return fisheyetri_test::makeSoundnessScene(seed, fisheyetri_test::SceneDistribution(), s); }

// The world moved by x' = scale * Q x + shift: cameras see the same pixels.
std::vector<ft::Camera> moved(const std::vector<ft::Camera>& cams, double scale, const cv::Matx33d& Q,
                              const cv::Vec3d& shift) {
    std::vector<ft::Camera> out = cams;
    for (ft::Camera& c : out) {
        const cv::Matx33d R = c.R_cam_from_world * Q.t();
        c.t_cam_from_world = scale * c.t_cam_from_world - R * shift;
        c.R_cam_from_world = R;
    }
    return out;
}

// The similarity test's instance k and its world motion x' = scale * Q x + shift (drawn in
// order from one generator: instance k's motion needs the draws of 0..k-1 first).
struct SimilarityCase {
    ft::SyntheticInstance inst;
    double scale = 1.0;
    cv::Matx33d Q;
    cv::Vec3d shift;
};

class SimilarityCases {
public:
    SimilarityCases() : rng_(1501) {}
    // Instance k's motion (k ascending; the instance itself only when `instance` is true).
    SimilarityCase next(int k, bool instance = true) {
        SimilarityCase c;
        if (instance) {
            ft::SyntheticSettings st;
            st.numCameras = 2 + k % 7;
            st.imageNoise = 2.0;
            st.calibrationError = 1.0;
            st.outlier = k % 5 == 0;
            st.seed = 1502;
            c.inst = ft::makeSyntheticInstance(st, k);
        }
        c.scale = std::pow(10.0, -6.0 + 12.0 * U_(rng_));
        c.Q = randomRotation(rng_);
        c.shift = c.scale * 100.0 * cv::Vec3d(U_(rng_) - 0.5, U_(rng_) - 0.5, U_(rng_) - 0.5);
        return c;
    }

private:
    std::mt19937_64 rng_;
    std::uniform_real_distribution<double> U_{0.0, 1.0};
};


// The world bearing of a pixel (the camera's lift, rotated into the world frame).
cv::Vec3d worldBearing(const ft::Camera& cam, const cv::Vec2d& pixel) {
    cv::Vec3d b;
    if (cam.liftPixel(pixel, b) != ft::LIFT_OK) return cv::Vec3d::all(std::nan(""));
    return cv::normalize(cam.R_world_from_cam() * b);
}

// A test-owned solver of the weighted problem min_x sum_i weight_i (1 - w_i.u_i(x)) subject to
// cheirality w_i.(x - c_i) >= 0: NLopt's SLSQP with the analytic gradient, in the rig's own
// normalization (centroid, mean distance to it), from each given start; the best feasible end.
struct WeightedRays {
    std::vector<Eigen::Vector3d> centers, bearings;  // normalized frame
    std::vector<double> weights;
};

double weightedObjective(unsigned, const double* v, double* grad, void* data) {
    const WeightedRays* p = static_cast<const WeightedRays*>(data);
    const Eigen::Vector3d x(v[0], v[1], v[2]);
    double f = 0.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < p->centers.size(); ++i) {
        const Eigen::Vector3d d = x - p->centers[i];
        const double r = std::max(d.norm(), 1e-300);
        const Eigen::Vector3d u = d / r;
        const double c = p->bearings[i].dot(u);
        f += p->weights[i] * (1.0 - c);
        g -= p->weights[i] * (p->bearings[i] - c * u) / r;
    }
    if (grad) grad[0] = g.x(), grad[1] = g.y(), grad[2] = g.z();
    return f;
}

struct Cheirality {
    const WeightedRays* rays;
    size_t index;
};

double cheiralityConstraint(unsigned, const double* v, double* grad, void* data) {
    const Cheirality* c = static_cast<const Cheirality*>(data);
    const Eigen::Vector3d& w = c->rays->bearings[c->index];
    if (grad) grad[0] = -w.x(), grad[1] = -w.y(), grad[2] = -w.z();
    return -w.dot(Eigen::Vector3d(v[0], v[1], v[2]) - c->rays->centers[c->index]);  // <= 0
}

struct WeightedOptimum {
    cv::Vec3d point = cv::Vec3d::all(std::nan(""));
    double residual = std::numeric_limits<double>::infinity();
};

WeightedOptimum solveWeighted(const std::vector<ft::Camera>& cams, const std::vector<cv::Vec2d>& pixels,
                              const std::vector<double>& weights, const std::vector<cv::Vec3d>& starts) {
    const size_t n = cams.size();
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    for (const ft::Camera& c : cams) origin += Eigen::Vector3d(c.center()[0], c.center()[1], c.center()[2]) / n;
    double scale = 0.0;
    for (const ft::Camera& c : cams) scale += (Eigen::Vector3d(c.center()[0], c.center()[1], c.center()[2]) - origin).norm() / n;
    WeightedRays rays;
    for (size_t i = 0; i < n; ++i) {
        const cv::Vec3d c = cams[i].center(), w = worldBearing(cams[i], pixels[i]);
        rays.centers.push_back((Eigen::Vector3d(c[0], c[1], c[2]) - origin) / scale);
        rays.bearings.push_back(Eigen::Vector3d(w[0], w[1], w[2]));
    }
    rays.weights = weights;
    std::vector<Cheirality> constraints(n);
    WeightedOptimum best;
    for (const cv::Vec3d& s : starts) {
        double v[3] = {(s[0] - origin.x()) / scale, (s[1] - origin.y()) / scale, (s[2] - origin.z()) / scale};
        nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, 3);
        nlopt_set_min_objective(opt, weightedObjective, &rays);
        for (size_t i = 0; i < n; ++i) {
            constraints[i] = {&rays, i};
            nlopt_add_inequality_constraint(opt, cheiralityConstraint, &constraints[i], 1e-12);
        }
        nlopt_set_xtol_rel(opt, 1e-14);
        nlopt_set_ftol_abs(opt, 1e-18);
        nlopt_set_maxeval(opt, 5000);
        double f = 0.0;
        const nlopt_result status = nlopt_optimize(opt, v, &f);
        nlopt_destroy(opt);
        if (status < 0) continue;
        bool feasible = true;
        for (size_t i = 0; i < n; ++i) feasible = feasible && cheiralityConstraint(3, v, nullptr, &constraints[i]) <= 0.0;
        f = weightedObjective(3, v, nullptr, &rays);
        if (feasible && f < best.residual) {
            best.residual = f;
            best.point = cv::Vec3d(origin.x() + scale * v[0], origin.y() + scale * v[1], origin.z() + scale * v[2]);
        }
    }
    return best;
}

}  // namespace

TEST(Properties, SimilarityOfTheWorldMovesThePointAndKeepsStatusExactAndCost) {
    SimilarityCases cases;
    const int first = firstScene(), count = instances(300);
    for (int k = 0; k < first; ++k) cases.next(k, false);  // the motions of the instances before
    int tried = 0, ok = 0, statusChanged = 0;
    for (int k = first; k < first + count; ++k) {
        const SimilarityCase c = cases.next(k);
        const ft::SyntheticInstance& inst = c.inst;
        const double scale = c.scale;
        const cv::Matx33d& Q = c.Q;
        const cv::Vec3d& shift = c.shift;
        const ft::TriangulationResult a = ft::triangulate(inst.cameras, inst.imagePoints);
        const ft::TriangulationResult b = ft::triangulate(moved(inst.cameras, scale, Q, shift), inst.imagePoints);
        ++tried;
        // Every instance is checked (a long run reports each one whose status changes).
        EXPECT_EQ(a.status, b.status) << "instance " << k << " scale " << scale << " certifiedBy " << a.certifiedBy << " / "
                                      << b.certifiedBy;
        EXPECT_EQ(a.exact, b.exact) << "instance " << k << " scale " << scale;
        if (a.status != b.status) ++statusChanged;
        if (a.status != ft::STATUS_OK || a.status != b.status) continue;
        ++ok;
        // The cost is a mean of cosines (in [-1, 1]): 1e-9 absolute, as the issue asks.
        EXPECT_NEAR(a.cost, b.cost, 1e-9) << "instance " << k << " scale " << scale;
        // The point to 1e-6 of the scene size (the local solver's x tolerance is 1e-13 of the
        // rig's size, but depth along nearly parallel rays is far less determined than the cost).
        const cv::Vec3d expected = scale * (Q * a.point) + shift;
        EXPECT_LE(cv::norm(b.point - expected), 1e-6 * scale * (100.0 + cv::norm(a.point)))
            << "instance " << k << " scale " << scale;
    }
    std::printf("[ properties ] similarity invariance: instances %d..%d (%d OK, %d changed status)\n", first, first + tried - 1, ok,
                statusChanged);
    EXPECT_GT(ok, tried / 2);
}

// The 19 instances of the 10^6-instance run (doc/soundness_record.md, 7635599) whose status
// changed under the similarity because the inverse-depth certificate's coordinates followed the
// world axes: certified (certifiedBy 2) in one frame only, the other's bisection out of boxes
// (instance 31550: 117 boxes in one frame, 493 in the other). Its frame is the data's now
// (certificate_inverse_depth.hpp, "Coordinates"): the decision, the status and the certificate
// are those of the unmoved world.
TEST(Properties, InverseDepthCertificateDecidesTheSameUnderTheRecordedSimilarities) {
    const std::vector<int> recorded = {31550,  184780, 188140, 197520, 209170, 225100, 360930, 467195, 469855, 561325,
                                       606845, 691195, 691945, 791190, 823250, 845720, 880545, 904485, 963425};
    SimilarityCases cases;
    int certified = 0;
    for (int k = 0; k <= recorded.back(); ++k) {
        const bool wanted = std::find(recorded.begin(), recorded.end(), k) != recorded.end();
        const SimilarityCase c = cases.next(k, wanted);
        if (!wanted) continue;
        const ft::TriangulationResult a = ft::triangulate(c.inst.cameras, c.inst.imagePoints);
        const ft::TriangulationResult b = ft::triangulate(moved(c.inst.cameras, c.scale, c.Q, c.shift), c.inst.imagePoints);
        EXPECT_EQ(a.status, b.status) << "instance " << k << " certifiedBy " << a.certifiedBy << " / " << b.certifiedBy;
        EXPECT_EQ(a.exact, b.exact) << "instance " << k;
        EXPECT_EQ(a.certifiedBy, b.certifiedBy) << "instance " << k;
        certified += a.exact && b.exact;
        if (!a.exact && !b.exact) std::printf("[ properties ] instance %d: %s / %s in both frames (f %.17g)\n", k, ft::statusToString(a.status),
                                  a.exact ? "exact" : "not certified", a.residual);
    }
    std::printf("[ properties ] the %zu recorded inverse-depth instances: %d certified in both frames\n", recorded.size(), certified);
    // They were certified in one frame; in the data's frame 18 of the 19 are certified in both
    // (measured), the 19th in neither: most must stay certified.
    EXPECT_GE(certified, static_cast<int>(recorded.size()) * 3 / 4);
}

// The same similarities with METHOD_SDP (dense, and sparse on every other instance): the SDP step is
// solved in a canonical frame of the data (sdp_method.hpp, canonicalRotationOf), so that a
// similarity of the world reaches the interior-point solver as round-off of its data only, and
// the exact flag and the status stay. Round-off alone moved the path (14 or 42 iterations when
// the HKM run stalls and NT runs; 10 flags in 10^5 on 8644f5d), so the solver now sees the data
// snapped to a grid (snapToSolverGrid: the same bits in both frames, the same path and bound,
// carried back to the data as given). FISHEYETRI_PROPERTY_FIRST / _INSTANCES
// select a range for long runs (doc/soundness_record.md).
TEST(Properties, SimilarityKeepsTheExactFlagOfTheSdpStep) {
    SimilarityCases cases;
    const int first = firstScene(), count = instances(200);
    // Regressions, which CI runs with 0..199: instance 465 (sparse) changed its flag before the
    // canonical frame (f 1.93199e-3; bound 1.93189e-3 in one frame, 1.93199e-3 in the other); 6480
    // (dense) and 12761 (sparse) after it, in the 3 10^4-instance run (doc/soundness_record.md): one
    // frame's bound missed by 1.3e-4 f and 1.0e-3 f, its projected Gram matrix a little outside
    // the cone in the optimum's kernel, priced at the moment box's trace (the eigenvalue term is
    // now per eigenvector, and a near miss is solved twice: sdp_method.hpp).
    const std::vector<int> regressions = {465, 6480, 12761};
    const bool ci = std::getenv("FISHEYETRI_PROPERTY_INSTANCES") == nullptr && first == 0;
    const int last = ci ? regressions.back() : first + count - 1;
    int tried = 0, exact = 0, flips = 0;
    double worstBound = 0.0;  // max |bound_a - bound_b| / f
    int farStatus = 0;  // status changes of the local solve at the far bound (above)
    int worstAt = -1, changed = 0;  // changed: instances whose bound changed by more than 1e-7 f
    for (int k = 0; k <= last; ++k) {
        const bool wanted = k >= first && (k < first + count || (ci && std::find(regressions.begin(), regressions.end(), k) != regressions.end()));
        const SimilarityCase c = cases.next(k, wanted);
        if (!wanted) continue;
        ft::TriangulationParams params;
        params.method = ft::METHOD_SDP;
        params.sdpSparse = k % 2 == 1;
        const ft::TriangulationResult a = ft::triangulate(c.inst.cameras, c.inst.imagePoints, params);
        const ft::TriangulationResult b =
            ft::triangulate(moved(c.inst.cameras, c.scale, c.Q, c.shift), c.inst.imagePoints, params);
        ++tried;
        exact += a.exact;
        flips += a.exact != b.exact;
        // METHOD_SDP's local solve on diverging rays may reach the far bound in one frame
        // (BEHIND_CAMERA, DEGENERATE) and stop short of it in the other (instance 2765, one of the
        // four of METHOD_AUTO's regression below, whose far-point rule METHOD_SDP does not apply):
        // upstream of the SDP step, counted and printed. Every other status must agree.
        // (STATUS_AT_INFINITY: the far point since issue 27, BEHIND_CAMERA before; 2765 is AT_INFINITY / NOT_CERTIFIED.)
        const auto farSide = [](int st) {
            return st == ft::STATUS_BEHIND_CAMERA || st == ft::STATUS_DEGENERATE || st == ft::STATUS_AT_INFINITY;
        };
        if (a.status != b.status && (farSide(a.status) || farSide(b.status))) {
            ++farStatus;
            std::printf("[ properties ] instance %d: status %s / %s (the local solve at the far bound)\n", k,
                        ft::statusToString(a.status), ft::statusToString(b.status));
        } else {
            EXPECT_EQ(a.status, b.status) << "instance " << k << " scale " << c.scale << " sparse " << params.sdpSparse;
        }
        EXPECT_EQ(a.exact, b.exact) << "instance " << k << " scale " << c.scale << " sparse " << params.sdpSparse
                                    << ": f " << a.residual << " / " << b.residual << " bound " << a.residualLowerBound
                                    << " / " << b.residualLowerBound;
        if (std::isfinite(a.residualLowerBound) && std::isfinite(b.residualLowerBound) && a.residual > 0.0) {
            changed += std::abs(a.residualLowerBound - b.residualLowerBound) > 1e-7 * a.residual;
            if (std::abs(a.residualLowerBound - b.residualLowerBound) / a.residual > worstBound) {
                worstBound = std::abs(a.residualLowerBound - b.residualLowerBound) / a.residual;
                worstAt = k;
            }
        }
        if (a.status != ft::STATUS_OK || b.status != ft::STATUS_OK) continue;
        EXPECT_NEAR(a.cost, b.cost, 1e-9) << "instance " << k;
    }
    std::printf("[ properties ] SDP similarity invariance: %d instances in %d..%d, %d exact, %d exact flags changed, "
                "largest bound change %.3g f (instance %d), %d bounds changed by more than 1e-7 f, %d far-bound status changes\n",
                tried, first, last, exact, flips, worstBound, worstAt, changed, farStatus);
    EXPECT_GT(exact, tried / 2);
}

// The ten instances of the 10^5 run on 8644f5d that changed their exact flag under their
// similarity (doc/soundness_record.md: one frame's bound missed certRelTol by 1.4-570x, its
// interior-point path a different one): the SDP step now solves snapped data (sdp_method.hpp,
// snapToSolverGrid), the same bits in both frames, and carries the bound back to the data as given.
TEST(Properties, TheTenRecordedSdpFlipsKeepTheirExactFlagUnderTheirSimilarity) {
    const std::vector<int> found = {9185, 11610, 28595, 41805, 59425, 73600, 74635, 77623, 83470, 85253};
    SimilarityCases cases;
    for (int k = 0, next = 0; next < static_cast<int>(found.size()); ++k) {
        const bool wanted = k == found[next];
        const SimilarityCase c = cases.next(k, wanted);
        if (!wanted) continue;
        ++next;
        ft::TriangulationParams params;
        params.method = ft::METHOD_SDP;
        params.sdpSparse = k % 2 == 1;
        const ft::TriangulationResult a = ft::triangulate(c.inst.cameras, c.inst.imagePoints, params);
        const ft::TriangulationResult b =
            ft::triangulate(moved(c.inst.cameras, c.scale, c.Q, c.shift), c.inst.imagePoints, params);
        EXPECT_EQ(a.status, b.status) << "instance " << k;
        EXPECT_EQ(a.exact, b.exact) << "instance " << k << ": f " << a.residual << " / " << b.residual << " bound "
                                    << a.residualLowerBound << " / " << b.residualLowerBound;
        // The same path: the bounds agree to round-off of the carried-back bound.
        EXPECT_NEAR(a.residualLowerBound, b.residualLowerBound, 1e-9 * a.residual) << "instance " << k;
    }
}

// Regression from the 10^5-instance run of the test above: two views whose rays diverge (an
// outlier view), so that the criterion's optimum is its limit at infinity along the mean bearing
// and f is flat far out. METHOD_AUTO's local solve reached the far bound in one frame
// (BEHIND_CAMERA) and stopped short of it in the other, at a worse point that nothing proves
// (NOT_CERTIFIED). Unproven points are now compared with that limit, and both frames give
// the point at the far bound, the better residual: STATUS_AT_INFINITY (the far point is in front
// of both views; BEHIND_CAMERA before issue 27).
TEST(Properties, SimilarityKeepsTheStatusOfDivergingRaysWhoseOptimumIsAtInfinity) {
    const std::vector<int> found = {2765, 47705, 80500, 82460};
    SimilarityCases cases;
    for (int k = 0, next = 0; next < static_cast<int>(found.size()); ++k) {
        const bool wanted = k == found[next];
        const SimilarityCase c = cases.next(k, wanted);
        if (!wanted) continue;
        ++next;
        ASSERT_EQ(c.inst.cameras.size(), 2u) << "instance " << k;
        const ft::TriangulationResult a = ft::triangulate(c.inst.cameras, c.inst.imagePoints);
        const ft::TriangulationResult b =
            ft::triangulate(moved(c.inst.cameras, c.scale, c.Q, c.shift), c.inst.imagePoints);
        EXPECT_EQ(a.status, ft::STATUS_AT_INFINITY) << "instance " << k << ": " << ft::statusToString(a.status);
        EXPECT_EQ(b.status, ft::STATUS_AT_INFINITY) << "instance " << k << ": " << ft::statusToString(b.status);
        EXPECT_FALSE(a.exact || b.exact) << "instance " << k;
        // Both at the known limit along the mean bearing: each angular error is half the angle
        // between the two bearings (recomputed here from the pixels), and f = 1 - |mean w_i|, to
        // the far bound's 1/rho (rho = 1e6 rig radii).
        const cv::Vec3d w0 = worldBearing(c.inst.cameras[0], c.inst.imagePoints[0]);
        const cv::Vec3d w1 = worldBearing(c.inst.cameras[1], c.inst.imagePoints[1]);
        const double half = 0.5 * std::atan2(cv::norm(w0.cross(w1)), w0.dot(w1));
        const double limit = 1.0 - 0.5 * cv::norm(w0 + w1);
        // The far point is at kFarFraction * rho from the rig's centre, the centres within one rig
        // radius of it: each ray's angle is within farAngle of the limit's, and f within
        // sin(half) * farAngle (twice that as the tolerance).
        const double farAngle = 1.0 / (detail::kFarFraction * ft::TriangulationParams().maxDistanceRel);
        ASSERT_EQ(a.angularErrors.size(), 2u);
        ASSERT_EQ(b.angularErrors.size(), 2u);
        for (int i = 0; i < 2; ++i) {
            EXPECT_NEAR(a.angularErrors[i], half, 2.0 * farAngle) << "instance " << k << " view " << i;
            EXPECT_NEAR(b.angularErrors[i], half, 2.0 * farAngle) << "instance " << k << " view " << i;
        }
        EXPECT_NEAR(a.residual, limit, 2.0 * std::sin(half) * farAngle) << "instance " << k;
        EXPECT_NEAR(b.residual, limit, 2.0 * std::sin(half) * farAngle) << "instance " << k;
        EXPECT_GE(std::min(a.residual, b.residual), limit - 1e-15) << "instance " << k;  // the infimum
    }
}

TEST(Properties, PermutingTheViewsChangesNothingInThePoint) {
    std::mt19937_64 rng(1503);
    const int count = instances(300);
    int ok = 0, exact = 0;
    for (int k = 0; k < count; ++k) {
        ft::SyntheticSettings st;
        st.numCameras = 2 + k % 9;
        st.imageNoise = 3.0;
        st.calibrationError = 1.0;
        st.seed = 1504;
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(st, k);
        std::vector<int> order(inst.cameras.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
        std::shuffle(order.begin(), order.end(), rng);
        std::vector<ft::Camera> cams;
        std::vector<cv::Vec2d> px;
        for (int i : order) cams.push_back(inst.cameras[i]), px.push_back(inst.imagePoints[i]);
        const ft::TriangulationResult a = ft::triangulate(inst.cameras, inst.imagePoints);
        const ft::TriangulationResult b = ft::triangulate(cams, px);
        ASSERT_EQ(a.status, b.status) << "instance " << k;
        EXPECT_EQ(a.exact, b.exact) << "instance " << k;
        if (a.status != ft::STATUS_OK) continue;
        ++ok;
        exact += a.exact;
        EXPECT_NEAR(a.cost, b.cost, 1e-12) << "instance " << k;
        EXPECT_LE(cv::norm(a.point - b.point), 1e-7 * (1.0 + cv::norm(a.point))) << "instance " << k;
        for (size_t j = 0; j < order.size(); ++j)
            EXPECT_NEAR(a.angularErrors[order[j]], b.angularErrors[j], 1e-7) << "instance " << k;
    }
    std::printf("[ properties ] view permutation: %d instances, %d OK (%d certified) compared point by point\n", count, ok,
                exact);
    // The comparison runs on OK instances only: a floor, so that a change that made them rare
    // cannot pass by skipping (measured: see the line above; floors well below it).
    EXPECT_GE(ok, 0.9 * count);
    EXPECT_GE(exact, 0.9 * count);
}

// Duplicating view `dup` is the problem with that view's weight doubled: f_b(x) = 1 - (1/(n+1))
// (sum_i cos theta_i + cos theta_dup). The result is compared with that reweighted problem solved
// by the test's own optimizer (NLopt SLSQP, from A's point and from pair midpoints).
TEST(Properties, DuplicatingAViewSolvesTheReweightedProblem) {
    const int count = instances(200);
    int compared = 0, exact = 0;
    for (int k = 0; k < count; ++k) {
        ft::SyntheticSettings st;
        st.numCameras = 2 + k % 6;
        st.imageNoise = 2.0;
        st.seed = 1505;
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(st, k);
        const ft::TriangulationResult a = ft::triangulate(inst.cameras, inst.imagePoints);
        std::vector<ft::Camera> cams = inst.cameras;
        std::vector<cv::Vec2d> px = inst.imagePoints;
        const size_t n = cams.size(), dup = k % n;
        cams.push_back(cams[dup]);
        px.push_back(px[dup]);
        const ft::TriangulationResult b = ft::triangulate(cams, px);
        if (a.status != ft::STATUS_OK) continue;
        ++compared;
        // A point in front of every view, certified or reported as not certified, never an error.
        ASSERT_TRUE(b.status == ft::STATUS_OK || b.status == ft::STATUS_NOT_CERTIFIED) << "instance " << k;
        for (double t : b.angularErrors) EXPECT_LT(t, CV_PI / 2) << "instance " << k;
        std::vector<double> weights(n, 1.0 / (n + 1));
        weights[dup] = 2.0 / (n + 1);
        std::vector<cv::Vec3d> starts = {a.point};
        for (size_t i = 0; i + 1 < n && starts.size() < 4; ++i) {
            // The midpoint of the common perpendicular of rays i and i+1 (when it is in front).
            const cv::Vec3d c0 = cams[i].center(), c1 = cams[i + 1].center();
            const cv::Vec3d w0 = worldBearing(cams[i], px[i]), w1 = worldBearing(cams[i + 1], px[i + 1]);
            const double d = w0.dot(w1), e = w0.dot(c1 - c0), g = w1.dot(c1 - c0), den = 1.0 - d * d;
            if (!(den > 1e-12)) continue;
            const double s0 = (e - d * g) / den, s1 = (d * e - g) / den;
            if (s0 > 0 && s1 > 0) starts.push_back(0.5 * (c0 + s0 * w0 + c1 + s1 * w1));
        }
        std::vector<ft::Camera> views(cams.begin(), cams.begin() + n);
        std::vector<cv::Vec2d> pixels(px.begin(), px.begin() + n);
        const WeightedOptimum ref = solveWeighted(views, pixels, weights, starts);
        ASSERT_TRUE(std::isfinite(ref.residual)) << "instance " << k;
        // The reported residual is the reweighted f at the reported point (recomputed here) ...
        double f = 0.0;
        for (size_t i = 0; i < n; ++i) {
            const cv::Vec3d u = cv::normalize(b.point - views[i].center());
            f += weights[i] * (1.0 - u.dot(worldBearing(views[i], pixels[i])));
        }
        EXPECT_NEAR(b.residual, f, 1e-12 + 1e-9 * f) << "instance " << k;
        // ... never above the test optimizer's, and, when certified, its optimum.
        EXPECT_LE(b.residual, ref.residual * (1.0 + 1e-9) + 1e-15) << "instance " << k << " dup " << dup;
        if (!b.exact) continue;
        ++exact;
        EXPECT_GE(ref.residual, b.residual * (1.0 - 2e-5) - 1e-13) << "instance " << k;
        const double size = cv::norm(b.point - views[0].center());
        EXPECT_LE(cv::norm(b.point - ref.point), 1e-5 * size) << "instance " << k << " dup " << dup;
    }
    std::printf("[ properties ] view duplication: %d instances, %d compared with the reweighted optimum (%d certified)\n",
                count, compared, exact);
    EXPECT_GE(compared, 0.9 * count);
    EXPECT_GE(exact, 0.9 * compared);
}

// A multi-start of the library's own local solver (refineLocal, on the library's objective): a
// cheap cross-check, not independent of the solvers (Soundness.NoCertifiedPointIsBeatenByThe-
// IndependentReference is).
TEST(Properties, NoCertifiedPointIsBeatenByALocalMultiStart) {
    const int first = firstScene(), count = instances(400);
    int scenes = 0, exact = 0;
    for (int k = first; k < first + count; ++k) {
        Scene s;
        if (!makeScene(static_cast<uint64_t>(k), &s)) continue;
        ++scenes;
        const ft::TriangulationResult r = ft::triangulate(s.cameras, s.pixels);
        if (!r.exact) continue;
        ++exact;
        detail::Rays rays;
        ASSERT_TRUE(detail::liftToRays(s.cameras, s.pixels, &rays));
        detail::PointProblem unit;
        ASSERT_TRUE(detail::makeProblem(rays, 1e-6, 1e6, &unit));
        const double best = detail::multiStartLocal(unit, 16, static_cast<uint32_t>(k) + 1515, detail::LocalOptions());
        // Certified means f - f_lower <= max(certRelTol f, certAbsTol), certRelTol = 1e-5: a
        // feasible point lower by more than that (plus round-off) contradicts the certificate.
        EXPECT_GE(best, r.residual - (2e-5 * r.residual + 1e-13))
            << "scene " << k << ": certified f = " << r.residual << " (by " << r.certifiedBy
            << ") but the multi-start found f = " << best;
    }
    std::printf("[ properties ] certificate soundness: scenes %d..%d: %d scenes, %d certified, checked against 16 starts each\n",
                first, first + count - 1, scenes, exact);
    EXPECT_GT(exact, scenes / 2);
}

// Regression: the long soundness run's two false certificates (n = 3, the point ~2.5e4 rig radii
// away). The SDP ended SOLVED_INACCURATE there and its safeguarded bound lay above the optimum; an
// inexact stage now gives no bound. Either the point is not certified, or it is the optimum.
TEST(Properties, FarLowParallaxScenesOfTheLongRunAreNotFalselyCertified) {
    for (int k : {8352, 11669}) {
        Scene s;
        ASSERT_TRUE(makeScene(static_cast<uint64_t>(k), &s));
        const ft::TriangulationResult r = ft::triangulate(s.cameras, s.pixels);
        detail::Rays rays;
        ASSERT_TRUE(detail::liftToRays(s.cameras, s.pixels, &rays));
        detail::PointProblem unit;
        ASSERT_TRUE(detail::makeProblem(rays, 1e-6, 1e6, &unit));
        const double best = detail::multiStartLocal(unit, 16, static_cast<uint32_t>(k) + 1515, detail::LocalOptions());
        ASSERT_LT(best, r.residual * (1.0 - 2e-5)) << "scene " << k << ": the multi-start no longer beats AUTO's point";
        EXPECT_FALSE(r.exact) << "scene " << k << ": certified f = " << r.residual << " but the multi-start found f = " << best;
        if (std::isfinite(r.residualLowerBound)) EXPECT_LE(r.residualLowerBound, best) << "scene " << k;
    }
}

// The root cause of those two: the old safeguard took the computed moments y for the minimizer's
// y*, and an inexact stage's y is not it. The bound is now a proof for any solve (safe_bound.hpp),
// so every stage, SOLVED_INACCURATE included, gives a finite bound below the optimum, where the old
// stage-1 "bound" was 1.5489490e-4 > 1.5487971e-4 on scene 8352.
TEST(Properties, EveryStageOfTheFarScenesGivesABoundBelowTheOptimum) {
    for (int k : {8352, 11669}) {
        Scene s;
        ASSERT_TRUE(makeScene(static_cast<uint64_t>(k), &s));
        detail::Rays rays;
        ASSERT_TRUE(detail::liftToRays(s.cameras, s.pixels, &rays));
        detail::PointProblem unit;
        ASSERT_TRUE(detail::makeProblem(rays, 1e-6, 1e6, &unit));
        const double best = detail::multiStartLocal(unit, 16, static_cast<uint32_t>(k) + 1515, detail::LocalOptions());
        const detail::Estimate local = detail::refineLocal(unit, detail::solveAlgebraic(unit, 1e-12).point, detail::LocalOptions());
        for (int stages = 1; stages <= 3; ++stages) {
            detail::SdpOptions options;
            options.tighten = stages >= 2;
            options.tightenFurther = stages >= 3;
            detail::SdpTriangulator sdp;
            detail::SdpStats stats;
            const detail::Estimate e = sdp.solve(unit, local.point, options, &stats);
            EXPECT_EQ(stages, stats.stages) << "scene " << k;
            EXPECT_TRUE(std::isfinite(e.residualLowerBound)) << "scene " << k << " stages " << stages;
            EXPECT_LE(e.residualLowerBound, best) << "scene " << k << " stages " << stages << " solver "
                                                  << cv::fisheyetri::sdp::toString(stats.info.status);
            EXPECT_FALSE(e.exact && e.residual > best * (1.0 + 2e-5)) << "scene " << k;
        }
    }
}

TEST(Properties, ThreadsCallingTriangulateAndBatchOnSharedCamerasMatchSerialCalls) {
    ft::SyntheticSettings st;
    st.numCameras = 4;
    st.imageNoise = 1.0;
    const ft::SyntheticInstance rig = ft::makeSyntheticInstance(st, 7);
    std::vector<std::vector<cv::Vec2d>> points;
    for (int k = 0; k < 64; ++k) points.push_back(ft::makeSyntheticInstance(st, 7).imagePoints);
    for (int k = 0; k < 64; ++k)
        for (auto& p : points[k]) p += cv::Vec2d(0.05 * k, -0.03 * k);
    cv::Mat tracks(64, 8, CV_64F);
    for (int k = 0; k < 64; ++k)
        for (int v = 0; v < 4; ++v) tracks.at<double>(k, 2 * v) = points[k][v][0], tracks.at<double>(k, 2 * v + 1) = points[k][v][1];
    std::vector<ft::TriangulationResult> serial;
    for (const auto& p : points) serial.push_back(ft::triangulate(rig.cameras, p));
    const std::vector<ft::TriangulationResult> serialBatch = ft::triangulatePoints(rig.cameras, tracks);
    ft::setNumThreads(2);
    std::vector<std::vector<ft::TriangulationResult>> got(4);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            if (t % 2 == 0) {
                for (const auto& p : points) got[t].push_back(ft::triangulate(rig.cameras, p));
            } else {
                got[t] = ft::triangulatePoints(rig.cameras, tracks);
            }
        });
    for (auto& th : threads) th.join();
    ft::setNumThreads(1);
    for (int t = 0; t < 4; ++t) {
        const auto& ref = t % 2 == 0 ? serial : serialBatch;
        ASSERT_EQ(ref.size(), got[t].size());
        for (size_t k = 0; k < ref.size(); ++k) {
            EXPECT_EQ(ref[k].status, got[t][k].status);
            EXPECT_EQ(ref[k].point, got[t][k].point) << "thread " << t << " point " << k;
            EXPECT_EQ(ref[k].exact, got[t][k].exact);
        }
    }
}
