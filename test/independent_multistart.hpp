// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// A test-owned global minimum of f (no library solver) for the certificate tests of forward motion.
#ifndef FISHEYETRI_TEST_INDEPENDENT_MULTISTART_HPP
#define FISHEYETRI_TEST_INDEPENDENT_MULTISTART_HPP

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <nlopt.h>

#include "rays.hpp"

namespace fisheyetri_test {

inline double multiStartObjective(unsigned, const double* x, double* grad, void* data) {
    const cv::fisheyetri::detail::Rays& rays = *static_cast<const cv::fisheyetri::detail::Rays*>(data);
    Eigen::Vector3d g;
    const double f = cv::fisheyetri::detail::residual(rays, Eigen::Vector3d(x[0], x[1], x[2]), &g);
    if (grad) grad[0] = g.x(), grad[1] = g.y(), grad[2] = g.z();
    return std::isfinite(f) ? f : 1e3;
}

/** The lowest f found over R^3 (no cheirality: the certified inequality holds everywhere): f on a
 * depth grid along every ray (0.05 to 5e4 rig radii), then NLopt's L-BFGS from the 12 best grid
 * points and from the far point along the mean bearing. Owned by the tests: no library solver. */
inline double independentMultiStart(const cv::fisheyetri::detail::Rays& rays) {
    namespace detail = cv::fisheyetri::detail;
    std::vector<std::pair<double, Eigen::Vector3d>> grid;
    for (int i = 0; i < rays.size(); ++i)
        for (double t = 0.05; t < 5e4; t *= 1.5) {
            const Eigen::Vector3d x = rays.centers[i] + t * rays.bearings[i];
            grid.emplace_back(detail::residual(rays, x), x);
        }
    std::sort(grid.begin(), grid.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& w : rays.bearings) mean += w;
    std::vector<Eigen::Vector3d> starts;
    for (size_t k = 0; k < std::min<size_t>(12, grid.size()); ++k) starts.push_back(grid[k].second);
    starts.push_back(1e4 * mean.normalized());
    double best = grid.front().first;
    for (const Eigen::Vector3d& s : starts) {
        nlopt_opt opt = nlopt_create(NLOPT_LD_LBFGS, 3);
        nlopt_set_min_objective(opt, multiStartObjective, const_cast<detail::Rays*>(&rays));
        nlopt_set_xtol_rel(opt, 1e-14);
        nlopt_set_ftol_abs(opt, 1e-22);
        nlopt_set_maxeval(opt, 3000);
        double x[3] = {s.x(), s.y(), s.z()}, f = 0;
        nlopt_optimize(opt, x, &f);
        nlopt_destroy(opt);
        best = std::min(best, detail::residual(rays, Eigen::Vector3d(x[0], x[1], x[2])));
    }
    return best;
}

}  // namespace fisheyetri_test

#endif
