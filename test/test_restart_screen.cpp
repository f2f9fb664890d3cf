// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Step 0 of the MSAC restart screen (consensus/restart_screen.hpp, doc/restart_screen.md): the
// derivative bounds it rests on, checked against finite differences, and its decisions checked
// against the restarts it skips.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "opencv2/fisheyetri.hpp"
#include "consensus/restart_screen.hpp"
#include "consensus/robust_point.hpp"
#include "forward_tracks.hpp"
#include "params.hpp"
#include "point_core.hpp"
#include "rays.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

// h^T H(x) h of one view's term (viewModel's exact Hessian).
double curvature(const Eigen::Vector3d& c, const Eigen::Vector3d& w, const Eigen::Vector3d& x, const Eigen::Vector3d& h) {
    return h.dot(detail::viewModel(c, w, x).H * h);
}

// D^3 f(x)[h,h,h] by the five-point derivative of t -> h^T H(x + t h) h at 0.
double thirdDerivative(const Eigen::Vector3d& c, const Eigen::Vector3d& w, const Eigen::Vector3d& x, const Eigen::Vector3d& h,
                       double step) {
    const auto q = [&](double t) { return curvature(c, w, x + t * h, h); };
    return (q(-2 * step) - 8 * q(-step) + 8 * q(step) - q(2 * step)) / (12 * step);
}

struct Sample {
    Eigen::Vector3d c, w, x, h;
};

// Random configurations: r in [0.5, 5], w at any angle to x - c (up to 179 degrees), h at any
// angle to x - c, with a share near the cases that make each bound sharp (h orthogonal to
// x - c; h nearly along x - c with w nearly orthogonal to it).
std::vector<Sample> samples(int count) {
    std::mt19937_64 rng(2814);
    std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
    std::vector<Sample> out;
    for (int k = 0; k < count; ++k) {
        Sample s;
        s.c = Eigen::Vector3d(U(rng), U(rng), U(rng));
        const Eigen::Vector3d d = Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized() * (0.5 + 4.5 * P(rng));
        s.x = s.c + d;
        const Eigen::Vector3d u = d.normalized(), side = u.unitOrthogonal();
        const int kind = k % 4;
        const double wAngle = kind == 1 ? M_PI / 2 * (1.0 + 0.02 * U(rng)) : 3.12 * P(rng);
        s.w = Eigen::AngleAxisd(wAngle, side) * u;
        s.w = Eigen::AngleAxisd(2 * M_PI * P(rng), u) * s.w;  // any azimuth about u
        if (kind == 0) {                                       // orthogonal to x - c
            s.h = Eigen::AngleAxisd(2 * M_PI * P(rng), u) * side;
        } else if (kind == 1) {  // nearly along x - c
            s.h = Eigen::AngleAxisd(0.05 * P(rng), Eigen::AngleAxisd(2 * M_PI * P(rng), u) * side) * u;
        } else {
            s.h = Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
        }
        if (kind == 3) s.w = Eigen::AngleAxisd(M_PI / 2, u.cross(s.h).normalized()) * u;  // w orthogonal to u, in u-h's plane
        s.h *= 0.5 + P(rng);
        out.push_back(s);
    }
    return out;
}

}  // namespace

// viewModel's gradient and Hessian are the exact derivatives of f = 1 - cos theta (central
// differences of f and of g), which step 0's Newton-Kantorovich argument needs (not a
// Gauss-Newton model).
TEST(RestartScreen, ViewModelIsTheExactGradientAndHessian) {
    for (const Sample& s : samples(400)) {
        const detail::ViewModel m = detail::viewModel(s.c, s.w, s.x);
        const double r = (s.x - s.c).norm(), e = 1e-5 * r;
        ASSERT_NEAR(m.f, 1.0 - s.w.dot((s.x - s.c) / r), 1e-14);
        for (int a = 0; a < 3; ++a) {
            const Eigen::Vector3d da = Eigen::Vector3d::Unit(a) * e;
            const detail::ViewModel p = detail::viewModel(s.c, s.w, s.x + da), n = detail::viewModel(s.c, s.w, s.x - da);
            EXPECT_NEAR((p.f - n.f) / (2 * e), m.g[a], 1e-7 / r);
            const Eigen::Vector3d column = (p.g - n.g) / (2 * e);
            for (int b = 0; b < 3; ++b) EXPECT_NEAR(column[b], m.H(b, a), 1e-6 / (r * r));
        }
    }
}

// |D^3 f(x)[h,h,h]| <= kThirdDerivative ||h||^3 / r^3 (3, restart_screen.md), and 3 is the sharp
// constant: the finite-difference third derivative reaches 0.999 of it (h orthogonal to x - c,
// w orthogonal to u in the plane of u and h); and the split form step 0 uses,
// |D^3 f[h,h,h]| <= 6 (||h||^2 ||P h|| sin theta + ||h|| ||P h||^2) / r^3, holds and is sharp to
// 1% where h is nearly along x - c and w nearly orthogonal to it.
TEST(RestartScreen, ThirdDerivativeOfAViewIsBoundedByTheSharpConstants) {
    double worstPlain = 0.0, worstSplit = 0.0;
    int checked = 0;
    for (const Sample& s : samples(4000)) {
        const Eigen::Vector3d d = s.x - s.c;
        const double r = d.norm(), hn = s.h.norm();
        const double fd = thirdDerivative(s.c, s.w, s.x, s.h, 1e-3 * r / hn);
        const double err = 1e-6 * hn * hn * hn / (r * r * r);  // the difference's error (O(step^4) and round-off)
        const double plain = detail::kThirdDerivative * hn * hn * hn / (r * r * r);
        const Eigen::Vector3d u = d / r, ph = s.h - u * u.dot(s.h);
        const double sine = u.cross(s.w).norm(), phn = ph.norm();
        const double split = detail::kThirdDerivativeSplit * (hn * hn * phn * sine + hn * phn * phn) / (r * r * r);
        EXPECT_LE(std::abs(fd), plain + err) << "sample " << checked;
        EXPECT_LE(std::abs(fd), split + err) << "sample " << checked;
        worstPlain = std::max(worstPlain, std::abs(fd) / plain);
        if (split > 1e3 * err) worstSplit = std::max(worstSplit, std::abs(fd) / split);
        ++checked;
    }
    std::printf("third derivative: %d samples, largest |D^3 f| / bound: plain %.6f, split %.6f\n", checked, worstPlain, worstSplit);
    EXPECT_GE(worstPlain, 0.999);
    EXPECT_GE(worstSplit, 0.99);
}

// Step 0 alone (RestartScreen::bound) against the restarts it would skip, on forward-motion
// tracks (both lenses, 10-40 views): R every view, or, on every third track, the MSAC set of a
// track with one view turned by 1.5 to 4 tau (so that views outside R enter its test), xR R's
// point. Where step 0 says the restart from R minus j comes back with radius mu, the
// exploration's own solve on R minus j (solveAllViews, METHOD_AUTO without certificates) ends
// within mu of xR (normalized frame), below F_j(xR), with every view of R within tau and every
// other beyond it. With tau a hair (1e-6) below the largest angle of R's views at that point
// (the restart does not come back) but above their largest angle at xR, step 0 never says it does. It must decide a fair share of
// the restarts (it is step 0's point). The same for step 1's one-pass test (RestartScreen::onePass):
// where it decides, the restart ends within its mu of x1 = xR + s_j, and a hair below it never
// claims the restart; it must decide a fair share of the restarts step 0 leaves.
TEST(RestartScreen, BoundDecidesOnlyRestartsThatComeBack) {
    forward_tracks::Settings settings;
    ft::TriangulationParams p;
    p.maxAngularError = 2.0 * M_PI / 180.0;  // INLIERS_AT_POINT_MSAC (the default rule) at COLMAP's threshold
    const double tau = p.maxAngularError;
    detail::SolverOptions explore = detail::solverOptionsOf(p);
    explore.automatic.useLagrangian = explore.automatic.useWeightedLagrangian = explore.automatic.useInverseDepth = false;
    explore.automatic.useConvexity = explore.automatic.useSdp = false;
    explore.automatic.local.fallbackToNlopt = false;
    int restarts = 0, decided = 0, withOutside = 0, wronglyBack = 0, tried = 0;
    int onePassDecided = 0, onePassOnly = 0, wronglyBack1 = 0, tried1 = 0;
    double worstShare = 0.0, worstShare1 = 0.0;
    detail::RestartScreen screen;
    for (int lens : {forward_tracks::WIDE_ANGLE, forward_tracks::FISHEYE})
        for (int k = 0; k < 40; ++k) {
            const forward_tracks::Track t = forward_tracks::makeTrack(settings, lens, 31, k);
            const int n = static_cast<int>(t.centers.size());
            detail::Rays rays;
            rays.centers = t.centers;
            rays.bearings = t.bearings;
            if (k % 3 == 0) {
                std::mt19937_64 rng(k);
                std::uniform_real_distribution<double> U(0.0, 1.0);
                const int j = static_cast<int>(U(rng) * n);
                const Eigen::Vector3d axis = t.bearings[j].cross(Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5)).normalized();
                rays.bearings[j] = Eigen::AngleAxisd((1.5 + 2.5 * U(rng)) * tau, axis) * t.bearings[j];
            }
            detail::PointProblem all;
            ASSERT_TRUE(detail::makeProblem(rays, p.minDistanceRel, p.maxDistanceRel, &all));
            ft::TriangulationResult at;
            detail::solveRobustPoint(rays, p, detail::solverOptionsOf(p), "test", &at);
            if (at.status != ft::STATUS_OK) continue;
            std::vector<char> R(n);
            int m = 0;
            for (int i = 0; i < n; ++i) m += R[i] = at.inliers[i] ? 1 : 0;
            if (m < 4) continue;
            const Eigen::Vector3d xRw(at.point[0], at.point[1], at.point[2]);  // world frame
            const Eigen::Vector3d xR = (xRw - all.normalization.origin) / all.normalization.scale;
            if (!screen.prepare(all, R, at.point, tau, explore.automatic.local)) continue;
            for (int j = 0; j < n; ++j) {
                if (!R[j]) continue;
                ++restarts;
                double mu = -1.0, mu1 = -1.0;
                Eigen::Vector3d x1;
                const bool byBound = screen.bound(j, &mu), byOnePass = screen.onePass(j, &mu1, &x1);
                if (!byBound && !byOnePass) continue;
                decided += byBound;
                onePassDecided += byOnePass, onePassOnly += byOnePass && !byBound;
                withOutside += byBound && m < n;
                const std::string what = "lens " + std::to_string(lens) + " track " + std::to_string(k) + " view " + std::to_string(j);
                detail::Rays sub;
                for (int i = 0; i < n; ++i)
                    if (R[i] && i != j) sub.centers.push_back(rays.centers[i]), sub.bearings.push_back(rays.bearings[i]);
                ft::TriangulationResult r;
                detail::solveAllViews(sub, p, explore, "test", &r);
                // Without certificates the local optimum is STATUS_NOT_CERTIFIED (or OK when trivially proven).
                ASSERT_TRUE(r.status == ft::STATUS_OK || r.status == ft::STATUS_NOT_CERTIFIED) << what << " status " << r.status;
                const Eigen::Vector3d xw(r.point[0], r.point[1], r.point[2]);
                const Eigen::Vector3d x = (xw - all.normalization.origin) / all.normalization.scale;
                if (byBound) {
                    EXPECT_LE((x - xR).norm(), mu) << what;
                    worstShare = std::max(worstShare, (x - xR).norm() / mu);
                }
                if (byOnePass) {  // step 1's one-pass test: the restart's point within mu1 of x1
                    EXPECT_LE((x - x1).norm(), mu1) << what;
                    worstShare1 = std::max(worstShare1, (x - x1).norm() / mu1);
                }
                double fAt = 0.0, fR = 0.0, T = 0.0, TR = 0.0;  // R's largest angle at x_j and at xR
                for (int i = 0; i < n; ++i) {
                    const double e = detail::angularError(rays.centers[i], rays.bearings[i].normalized(), xw);
                    if (R[i]) EXPECT_LE(e, tau) << what << " view " << i;
                    else EXPECT_GT(e, tau) << what << " view " << i;
                    if (R[i]) T = std::max(T, e), TR = std::max(TR, detail::angularError(rays.centers[i], rays.bearings[i].normalized(), xRw));
                    if (!R[i] || i == j) continue;
                    fAt += detail::viewModel(all.rays.centers[i], all.rays.bearings[i], x).f;
                    fR += detail::viewModel(all.rays.centers[i], all.rays.bearings[i], xR).f;
                }
                EXPECT_LE(fAt, fR * (1.0 + 1e-12)) << what;
                // A hair below T the restart's point has a view of R beyond tau: steps 0 and 1's
                // one-pass test must refuse. Where that tau is still above R's angles at xR (every
                // margin at xR positive), the refusal rests on the bounds, not on prepare().
                detail::RestartScreen below;
                const double tauBelow = T * (1.0 - 1e-6);
                if (tauBelow > TR * (1.0 + 1e-6) && below.prepare(all, R, at.point, tauBelow, explore.automatic.local)) {
                    if (byBound) ++tried, wronglyBack += below.bound(j);
                    if (byOnePass) ++tried1, wronglyBack1 += below.onePass(j);
                }
            }
        }
    std::printf("restart screen step 0: %d restarts, %d decided (%d with views outside R), largest |x_j - xR| / mu %.3f; "
                "a hair below the restart's angle: %d tried, %d wrongly claimed\n",
                restarts, decided, withOutside, worstShare, tried, wronglyBack);
    std::printf("restart screen step 1's one-pass test: %d decided (%d not by step 0), largest |x_j - x1| / mu %.4f; "
                "a hair below the restart's angle: %d tried, %d wrongly claimed\n",
                onePassDecided, onePassOnly, worstShare1, tried1, wronglyBack1);
    EXPECT_GE(restarts, 1000);
    EXPECT_GE(decided, restarts / 5);
    EXPECT_GE(withOutside, 20);
    EXPECT_EQ(wronglyBack, 0);
    EXPECT_GE(tried, 200);
    EXPECT_GE(onePassOnly, restarts / 5);
    EXPECT_EQ(wronglyBack1, 0);
    EXPECT_GE(tried1, 200);
}
