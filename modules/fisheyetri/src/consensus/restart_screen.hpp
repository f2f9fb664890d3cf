// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The screen of the at-point MSAC restarts: which restarts from R minus one view would come
// straight back to R, decided without running them.
#ifndef FISHEYETRI_SRC_CONSENSUS_RESTART_SCREEN_HPP
#define FISHEYETRI_SRC_CONSENSUS_RESTART_SCREEN_HPP

#include <vector>

#include <opencv2/core.hpp>

#include "../gauss_newton.hpp"
#include "../problem.hpp"
#include "angle_test.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** INLIERS_AT_POINT_MSAC restarts, with METHOD_AUTO's exploration (the local solve without
 * certificates, moved to the far point along the mean bearing when that scores lower), from R
 * minus each view j: such a restart ends at once, not a fixed point, when at the point x*_j of
 * R minus j every view of R is within tau and no other view is (its next set is R again). On a
 * clean track every restart does; the screen says so without solveAllViews' pipeline
 * (normalization, algebraic start, local solve from it, classification, angular errors).
 *
 * comesBack(j) is true only when it shows that outcome, in two steps:
 * 1. R's local model at its point xR downdated by view j (the sum of R's view terms minus j's,
 *    gauss_newton.hpp's viewModel): Newton steps from xR, one pass over the views each, until a
 *    step contracts (||s_k|| <= 0.1 ||s_{k-1}||, the quadratic regime; at most three passes).
 *    Then x* is within mu = 2 ||s_k|| of the current x and each angle within mu / (r_i - mu) of
 *    its value there: decided when every view of R is within tau and every other one beyond it
 *    by more than that margin, x* is farther than mu from R minus j's constraints (rho and the
 *    centres, in R minus j's own normalized frame) and the far point along R minus j's mean
 *    bearing scores above f(x) >= f(x*) (f there is within 2 / (kFarFraction rho) of its limit
 *    1 - |mean w|, so that the exploration does not move to it).
 * 2. Else the local solve on R minus j warm-started at xR (no NLopt fallback): decided when it
 *    converges off the constraints, below the far point, with every view on R's side of tau.
 * The one assumption, as for any local search: x*_j is the local optimum nearest xR, which the
 * exploration's solve from R minus j's algebraic estimate also reaches (the views of R agree
 * within tau; test_consensus's AtPointMsacRestartScreenChangesNoOutcome checks the outcome bit
 * for bit against the unscreened restarts). Everything is computed in `all`'s frame (f and the
 * angles are similarity invariant). No heap allocation once warm. */
class RestartScreen {
public:
    /** R's model at xWorld (R's point, world frame); tau in (0, pi/2). False (screen nothing)
     * when R has fewer than three views, tau >= 1.5 rad or xWorld is at a centre of R. */
    bool prepare(const PointProblem& all, const std::vector<char>& R, const Vec3d& xWorld, double tau,
                 const GaussNewtonOptions& local);
    /** True only when the restart from R minus view j (a view of R) comes straight back to R. */
    bool comesBack(int j);

    int decidedByDowndate = 0;  //!< comesBack() true by step 1 since prepare()
    int decidedBySolve = 0;     //!< comesBack() true by step 2 since prepare()

private:
    bool downdate(int j);
    bool warmSolve(int j);
    bool sidesAgree(const Eigen::Vector3d& x, double mu, int skip, double nearCentre) const;

    const PointProblem* all_ = nullptr;
    const std::vector<char>* R_ = nullptr;
    double tau_ = 0.0;
    AngleTest test_ = AngleTest(0.0);
    GaussNewtonOptions local_;
    std::vector<ViewModel> terms_;
    PointProblem sub_;
    std::vector<char> mask_;
    Eigen::Vector3d xR_, G_, W_, C_;
    Eigen::Matrix3d H_;
    int m_ = 0;
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
