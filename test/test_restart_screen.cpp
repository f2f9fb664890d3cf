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

// Step 0b's coordinates (restart_screen.cpp, boundInverseDepth): x(z) = o + D (n + a t1 + b t2) / k.
// There f(z) = 1 - w . y / ||y||, y = n + a t1 + b t2 - (k / D) e (e = c - o), and its third derivative
// along v is bounded by the split form with v -> M v (M = [t1, t2, -e / D]) and r -> ||y||:
// |D^3 f(z)[v,v,v]| <= 6 (||M v||^2 ||P M v|| sin theta + ||M v|| ||P M v||^2) / ||y||^3. Checked against
// the five-point derivative of t -> d^2/dt^2 f(x(z + t v)) (the chain rule's exact second derivative
// from viewModel's g and H), on far points with little parallax and on random configurations.
TEST(RestartScreen, ThirdDerivativeInInverseDepthIsBoundedByTheSplitForm) {
    std::mt19937_64 rng(2815);
    std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
    double worst = 0.0;
    int checked = 0;
    for (int k = 0; k < 3000; ++k) {
        const Eigen::Vector3d o = Eigen::Vector3d(U(rng), U(rng), U(rng));
        const Eigen::Vector3d n = Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized();
        const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
        const double D = 0.2 + P(rng), depth = (k % 2 ? 2.0 + 40.0 * P(rng) : 0.5 + 3.0 * P(rng)) * D;
        const Eigen::Vector3d e = Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized() * D * P(rng);
        const Eigen::Vector3d c = o + e;
        const Eigen::Vector3d z(0.3 * U(rng), 0.3 * U(rng), D / depth * (0.8 + 0.4 * P(rng)));
        const auto xOf = [&](const Eigen::Vector3d& q) { return Eigen::Vector3d(o + D * (n + q[0] * t1 + q[1] * t2) / q[2]); };
        const Eigen::Vector3d x = xOf(z), u = (x - c).normalized();
        const Eigen::Vector3d w = Eigen::AngleAxisd((k % 3 ? 0.05 : 2.0) * P(rng), u.unitOrthogonal()) * u;
        const Eigen::Vector3d v = Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized() * (0.5 + P(rng)) * z[2];
        // d^2/dt^2 f(x(z + t v)) = dx^T H dx + g . d2x, dx = J v, d2x = the second derivative of x along v.
        const auto second = [&](double t) {
            const Eigen::Vector3d q = z + t * v;
            const Eigen::Vector3d d = n + q[0] * t1 + q[1] * t2, dd = v[0] * t1 + v[1] * t2;
            const Eigen::Vector3d dx = D * (dd / q[2] - d * v[2] / (q[2] * q[2]));
            const Eigen::Vector3d d2x = D * (-2.0 * dd * v[2] / (q[2] * q[2]) + 2.0 * d * v[2] * v[2] / (q[2] * q[2] * q[2]));
            const detail::ViewModel m = detail::viewModel(c, w, xOf(q));
            return dx.dot(m.H * dx) + m.g.dot(d2x);
        };
        const double step = 1e-3;
        const double fd = (second(-2 * step) - 8 * second(-step) + 8 * second(step) - second(2 * step)) / (12 * step);
        const Eigen::Vector3d y = n + z[0] * t1 + z[1] * t2 - z[2] / D * e;
        const Eigen::Vector3d Mv = v[0] * t1 + v[1] * t2 - v[2] / D * e, uy = y.normalized();
        const double yn = y.norm(), mv = Mv.norm(), pmv = (Mv - uy * uy.dot(Mv)).norm(), sine = uy.cross(w).norm();
        ASSERT_LT((uy - u).norm(), 1e-9);  // y is along x - c
        const double bound = detail::kThirdDerivativeSplit * (mv * mv * pmv * sine + mv * pmv * pmv) / (yn * yn * yn);
        const double err = 1e-6 * mv * mv * mv / (yn * yn * yn);
        EXPECT_LE(std::abs(fd), bound + err) << "sample " << k;
        if (bound > 1e3 * err) worst = std::max(worst, std::abs(fd) / bound);
        ++checked;
    }
    std::printf("third derivative in inverse depth: %d samples, largest |D^3 f| / split bound %.4f\n", checked, worst);
    EXPECT_GE(worst, 0.5);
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
    int decided0b = 0, only0b = 0, wronglyBack0b = 0, tried0b = 0;
    double worstShare = 0.0, worstShare1 = 0.0, worstShare0b = 0.0;
    detail::RestartScreen screen;
    for (int lens : {forward_tracks::WIDE_ANGLE, forward_tracks::FISHEYE})
        for (int k = 0; k < 40; ++k) {
            const forward_tracks::Track t = forward_tracks::makeTrack(settings, lens, 31, k);
            const int n = static_cast<int>(t.centers.size());
            detail::Rays rays = forward_tracks::raysOf(t);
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
                double mu = -1.0, mu1 = -1.0, mu0b = -1.0;
                Eigen::Vector3d x1;
                const bool byBound = screen.bound(j, &mu), byOnePass = screen.onePass(j, &mu1, &x1);
                const bool by0b = screen.boundInverseDepth(j, &mu0b);
                if (!byBound && !byOnePass && !by0b) continue;
                decided += byBound;
                decided0b += by0b, only0b += by0b && !byBound;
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
                if (by0b) {  // step 0b: the restart's point within mu0b of xR
                    EXPECT_LE((x - xR).norm(), mu0b) << what << " (step 0b)";
                    worstShare0b = std::max(worstShare0b, (x - xR).norm() / mu0b);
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
                    if (by0b) ++tried0b, wronglyBack0b += below.boundInverseDepth(j);
                }
            }
        }
    std::printf("restart screen step 0: %d restarts, %d decided (%d with views outside R), largest |x_j - xR| / mu %.3f; "
                "a hair below the restart's angle: %d tried, %d wrongly claimed\n",
                restarts, decided, withOutside, worstShare, tried, wronglyBack);
    std::printf("restart screen step 1's one-pass test: %d decided (%d not by step 0), largest |x_j - x1| / mu %.4f; "
                "a hair below the restart's angle: %d tried, %d wrongly claimed\n",
                onePassDecided, onePassOnly, worstShare1, tried1, wronglyBack1);
    std::printf("restart screen step 0b (inverse depth): %d decided (%d not by step 0), largest |x_j - xR| / mu %.4f; "
                "a hair below the restart's angle: %d tried, %d wrongly claimed\n",
                decided0b, only0b, worstShare0b, tried0b, wronglyBack0b);
    EXPECT_GE(restarts, 1000);
    EXPECT_GE(only0b, restarts / 20);
    EXPECT_EQ(wronglyBack0b, 0);
    EXPECT_GE(tried0b, 200);
    EXPECT_GE(decided, restarts / 5);
    EXPECT_GE(withOutside, 20);
    EXPECT_EQ(wronglyBack, 0);
    EXPECT_GE(tried, 200);
    EXPECT_GE(onePassOnly, restarts / 5);
    EXPECT_EQ(wronglyBack1, 0);
    EXPECT_GE(tried1, 200);
}
