// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The per-track cost outside the certificates (doc/per_track_cost.md): Gauss-Newton's far-point
// step and the consensus' start, on the forward-motion tracks of bench_forward.
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "algebraic.hpp"
#include "forward_tracks.hpp"
#include "gauss_newton.hpp"
#include "local_refine.hpp"
#include "problem.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

// The track as the per-point core sees it: normalized, with the algebraic start.
bool prepare(const forward_tracks::Track& t, detail::PointProblem* problem, Eigen::Vector3d* x0) {
    detail::Rays rays = forward_tracks::raysOf(t);
    if (!detail::makeProblem(rays, 1e-6, 1e6, problem)) return false;
    detail::AlgebraicStats alg;
    *x0 = detail::solveAlgebraic(*problem, 1e-12, &alg).point;
    return !alg.degenerate && problem->isFeasible(*x0);
}

}  // namespace

// Far points, the algebraic start short of them in depth: without the far-point step Newton's
// method in x creeps out by at most a third of the distance per step (7.3 steps per solve on these
// tracks); with it, 4.5. The optimum is the one METHOD_LOCAL's NLopt routine reaches.
TEST(GaussNewton, FarPointsConvergeInFewStepsToTheSameOptimum) {
    forward_tracks::Settings settings;
    int total = 0, same = 0, steps = 0;
    for (uint64_t k = 0; k < 300; ++k) {
        const forward_tracks::Track track = forward_tracks::makeTrack(settings, static_cast<int>(k % 2), 7207, k);
        detail::PointProblem problem;
        Eigen::Vector3d x0;
        if (!prepare(track, &problem, &x0)) continue;
        detail::GaussNewtonStats st;
        const detail::Estimate gn = detail::solveGaussNewton(problem, x0, detail::GaussNewtonOptions(), &st);
        ASSERT_TRUE(gn.feasible) << "track " << k;
        ++total;
        steps += st.steps;
        const detail::Estimate ref = detail::refineLocal(problem, x0, detail::LocalOptions());
        const double scale = 1.0 + ref.point.norm();
        if (gn.residual <= ref.residual * (1.0 + 1e-9) + 1e-18 && (gn.point - ref.point).norm() <= 1e-6 * scale) ++same;
        else
            ADD_FAILURE() << "track " << k << ": GN f " << gn.residual << " NLopt f " << ref.residual << " |dx| "
                          << (gn.point - ref.point).norm() / scale;
    }
    ASSERT_GE(total, 250);
    const double mean = static_cast<double>(steps) / total;
    std::printf("[far-point step] %d tracks: %.2f Gauss-Newton steps per solve, %d at NLopt's optimum\n", total, mean, same);
    EXPECT_EQ(same, total);
    EXPECT_LE(mean, 5.5);
}

// One far point started at a fifth of its optimum's distance from the centroid, on its ray from
// there: the case the far-point step is for (plain Newton: about log(5)/log(4/3) + 4 = 10 steps).
TEST(GaussNewton, FarPointStartedAtAFifthOfItsDepthConvergesInSixSteps) {
    forward_tracks::Settings settings;
    settings.minParallaxDeg = settings.maxParallaxDeg = 1.5;
    settings.outlierShare = 0.0;
    const forward_tracks::Track track = forward_tracks::makeTrack(settings, forward_tracks::WIDE_ANGLE, 7211, 3);
    detail::PointProblem problem;
    Eigen::Vector3d x0;
    ASSERT_TRUE(prepare(track, &problem, &x0));
    const detail::Estimate opt = detail::solveGaussNewton(problem, x0, detail::GaussNewtonOptions());
    ASSERT_TRUE(opt.converged);
    ASSERT_GT(opt.point.norm(), 10.0);  // far: beyond ten times the cameras' extent
    detail::GaussNewtonStats st;
    const detail::Estimate gn = detail::solveGaussNewton(problem, 0.2 * opt.point, detail::GaussNewtonOptions(), &st);
    EXPECT_TRUE(gn.converged);
    EXPECT_FALSE(st.usedNlopt);
    EXPECT_LE((gn.point - opt.point).norm(), 1e-9 * opt.point.norm());
    EXPECT_LE(st.steps, 6);
}
