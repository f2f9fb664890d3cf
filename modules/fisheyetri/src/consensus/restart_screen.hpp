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
 * comesBack(j) is true only when it shows that outcome, in three steps:
 * 0. The bound: O(1) per restart after prepare()'s O(n) pass, plus O(1) per view outside R
 *    (doc/restart_screen.md derives it). F_j = sum_{i in R, i != j} f_i, f_i = 1 - cos theta_i
 *    (viewModel's term; its H is the exact Hessian, not a Gauss-Newton model). At xR: A = H - H_j,
 *    g = G - g_j (R's sums minus j's), B = A^{-1}, s = -B g. Newton-Kantorovich in A's metric
 *    (z = A^{1/2} (x - xR), so the Hessian at xR is I):
 *    - beta = 1 / lambda_low >= ||B||, lambda_low = det A / e2(A) (e2 the sum of the 2x2 principal
 *      minors: lambda_mid lambda_max <= e2), nu = sqrt(beta): ||v|| <= nu ||v||_A;
 *    - alpha >= ||s||_A = sqrt(-g.s) (the z-step);
 *    - omega >= sup |D^3 F_j(x)[v,v,v]| over ||v||_A <= 1 and x on the ball ||x - xR||_A <= 2 alpha
 *      (inside B(xR, rho), rho = 2 nu alpha), from each view's split third-derivative bound
 *      |D^3 f_i(x)[v,v,v]| <= 6 (||v||^2 ||P_i v|| sin theta_i + ||v|| ||P_i v||^2) / r_i(x)^3
 *      (kThirdDerivativeSplit; the plain bound is 3 ||v||^3 / r^3, kThirdDerivative; both
 *      sharp-constant forms are checked against finite differences in test_restart_screen), with
 *      r_i(x) >= q r_i (q = 1 - rho / r_min), ||P_i(x) v|| <= ||P_i v|| + ||v|| phi and
 *      sin theta_i(x) <= sin theta_i + phi, phi = 2 alpha sqrt(X) / q the largest turn of a view of
 *      R on the ball, and Cauchy-Schwarz against X = sup v^T Q v and X3 = sup v^T Q3 v over
 *      ||v||_A <= 1, Q = sum_{i in R - j} P_i / r_i^2, Q3 = sum P_i / r_i^3 at xR (prepare() sums
 *      them over R; j's term is subtracted): the largest eigenvalues of L^{-1} Q L^{-T} and
 *      L^{-1} Q3 L^{-T}, A = L L^T (3x3 Cholesky), bounded by k + 2p (k = trace / 3,
 *      p = ||M - k I||_F / sqrt 6: the trigonometric form's cos <= 1, no arccosine), giving
 *      omega = 6 / q^3 (nu^2 sqrt(X) T1 + 3 nu^2 phi sqrt(X) T2 + nu^3 phi T3 + 2 nu^3 phi^2 T4
 *      + nu X3), T1^2 = sum sin^2 / r^4, T2^2 = sum 1 / r^4, T3 = sum sin / r^3, T4 = sum 1 / r^3;
 *    - h = omega alpha < 1/2: F_j has a unique stationary point x*_j with ||x*_j - xR||_A <= t =
 *      2 alpha / (1 + sqrt(1 - 2h)), F_j is strictly convex on that ball, so F_j(x*_j) <= F_j(xR)
 *      = F(xR) - f_j(xR), and ||x*_j - xR|| <= mu = nu t.
 *    Decided when, with each view's margin at xR computed once (m_i = tau - theta_i for the views
 *    of R, theta_i - tau for the others, angularError(), less 1e-9 tau):
 *    - the views of R but j turn by at most (sqrt(X) t r_i + e) / (r_i - mu) < min_R m_i, view j and
 *      every view outside R by at most (sqrt(trace(P_i B P_i)) t + e) / (r_i - mu) < m_i
 *      (||P_i (x - xR)|| <= ||P_i A^{-1/2}|| ||x - xR||_A; trace(P B P) = trace B - u^T B u);
 *      e = 1e-9 (1 + ||xR||) covers the restart's own solve (it stops at 1e-13 (1 + ||x||));
 *    - min_i r_i > 2 mu over every view; min_{i in R} r_i > 2 kAtCentreFactor eps scale_hi + 2 mu;
 *      ||xR - origin_j|| + mu < rho scale_lo / 2 (step 1's constraint tests): origin_j = R minus
 *      j's centroid = o + (o - c_j) / (m - 1) (o R's centroid), so its scale is within
 *      D_j / (m - 1) of the largest D_i = ||c_i - o|| but j's (the first or second largest);
 *    - the far point along R minus j's mean bearing scores above (F(xR) - f_j(xR)) / (m - 1)
 *      as in step 1.
 *    Round-off: the sums G, H, Q, Q3 carry 64 (m + 2) ulps of the sums of their terms' norms
 *    (they widen alpha, beta, X and X3); the eigenvalue bounds 1e-6 of themselves; lambda_low
 *    keeps 1e-6 of itself (A's condition capped at 1e7); mu and t 1e-6 of themselves; every
 *    other comparison a relative 1e-9.
 * 0b. Where step 0 refuses: the same Newton-Kantorovich in inverse-depth coordinates z = (a, b, k),
 *    x(z) = o + D (n + a t1 + b t2) / k (boundInverseDepth; doc/restart_screen.md, "Step 0b"), where
 *    a far point's criterion is nearly quadratic along the depth direction; O(1) per restart from
 *    step 0's sums (g and A by the chain rule, Q and Q3 by congruence), decided by step 0's tests
 *    with mu the bound on ||x*_j - xR|| it gives; R's views turn by the smaller of step 0's bound
 *    and a per-view one (the tangent part and sin gamma times the depth part), R's view with the
 *    smallest margin by its own bound.
 * 1. R's local model at its point xR downdated by view j (the sum of R's view terms minus j's,
 *    gauss_newton.hpp's viewModel): the Newton step s_j from xR, then at x1 = xR + s_j one pass
 *    over the views (onePassAt) that also takes step 0's sums at x1 and runs step 0's
 *    Newton-Kantorovich about x1 in the metric of the exact Hessian there (alpha is then the
 *    second Newton step): decided as step 0, with mu bounding ||x*_j - x1||, the views of R but j
 *    at once from their largest f_i, view j and the views outside R in O(1) each
 *    (doc/restart_screen.md, "Step 1 in one pass"). Else, from that pass's sums, Newton steps, one
 *    pass over the views each, until a step contracts (||s_k|| <= 0.1 ||s_{k-1}||, the quadratic
 *    regime; at most three passes).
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

    int decidedByBound = 0;     //!< comesBack() true by step 0 since prepare()
    int decidedByOnePass = 0;   //!< comesBack() true by step 1's one-pass test since prepare()
    int decidedByDowndate = 0;  //!< comesBack() true by step 1 since prepare() (the one-pass test included)
    int decidedBySolve = 0;     //!< comesBack() true by step 2 since prepare()

    /** Step 0 alone (for the tests): true only when the bound shows the restart comes back; then
     * *radius (if given) is mu, the bound on ||x*_j - xR|| in `all`'s normalized frame. */
    bool bound(int j, double* radius = nullptr) const;

    bool useBound = true;  //!< run step 0 (false: steps 1 and 2 only, as at fcf3c0b)

    /** Step 0b alone (for the tests): step 0's Newton-Kantorovich in inverse-depth coordinates
     * z = (a, b, k) about xR, x(z) = o + D (n + a t1 + b t2) / k (o R's centroid, n the unit
     * direction of xR - o, t1, t2 across it, D the largest ||c_i - o|| over R; doc/restart_screen.md,
     * "Step 0b"), O(1) per restart from step 0's sums. True only when it shows the restart comes
     * back; then *radius (if given) bounds ||x*_j - xR|| in `all`'s normalized frame. */
    bool boundInverseDepth(int j, double* radius = nullptr) const;

    int decidedByInverseDepth = 0;  //!< comesBack() true by step 0b since prepare() (counted in decidedByBound too)
    bool useInverseDepth = true;    //!< try step 0b where step 0 fails; prepare() sets it from restartScreenInverseDepth()

    /** Step 1's one-pass test alone (for the tests): true only when Newton-Kantorovich at x1 = xR +
     * s_j (the first Newton step of R minus j) and the angle tests at x1 show the restart comes
     * back; then *radius (if given) is mu, the bound on ||x*_j - x1||, and *centre (if given) x1,
     * both in `all`'s normalized frame. */
    bool onePass(int j, double* radius = nullptr, Eigen::Vector3d* centre = nullptr);

    bool useOnePass = true;  //!< try step 1's one-pass test first (false: step 1 as at 4cf0698); prepare() sets it from restartScreenOnePass()

private:
    bool offConstraintsAndBelowTheFarPoint(int j, double mu) const;
    bool farPointScoresAbove(int j, double fUpper) const;
    bool firstStep(int j, Eigen::Vector3d* g, Eigen::Matrix3d* H, Eigen::Vector3d* s, Eigen::Vector3d* origin) const;
    // Newton-Kantorovich at a point x0 in the metric of A (step 0's derivation, about x0).
    struct Kantorovich {
        Eigen::Matrix3d A, Q2, Q3;  // A: the upper triangle is read
        Eigen::Vector3d g;
        double gSlack = 0.0, hSlack = 0.0, qSlack2 = 0.0, qSlack3 = 0.0;
        double sumSin2R4 = 0.0, sumR4 = 0.0, sumSinR3 = 0.0, invCubes = 0.0, rMin = 0.0;
        // ||M_i v|| <= stretch ||v|| for the map M_i from the coordinates to view i's ray vector
        // (1 in the Cartesian frame; step 0b's inverse-depth coordinates: sqrt 2).
        double stretch = 1.0;
        // Outputs of solve(): ||x*_j - x0||_A <= tz, ||v|| <= nu ||v||_A, sqrt(X), B = A^{-1}.
        double tz = 0.0, nu = 0.0, rootX = 0.0, b00 = 0.0, b01 = 0.0, b02 = 0.0, b11 = 0.0, b12 = 0.0, b22 = 0.0;
        bool solve();
        double across(const Eigen::Vector3d& u) const;  //!< sqrt(trace(P B P)), P = I - u u^T, rounded up
    };
    // The pass at x1 (onePass) computes the first Newton pass's sums and keeps these for the
    // fallback.
    bool onePassAt(int j, const Eigen::Vector3d& x1, const Eigen::Vector3d& origin, double* f, Eigen::Vector3d* g,
                   Eigen::Matrix3d* H, double* scale, double* radius);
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
    // Step 0's O(n) setup (prepare()): D_i = ||c_i - o|| for the views of R (o R's centroid),
    // the two largest and the first's index; F(xR); sum_{i in R} 1 / r_i^3; min r_i over R and
    // over every view; kappa; the round-off allowances of the sums G and H.
    std::vector<double> centreDistance_;
    double d1_ = 0.0, d2_ = 0.0, f_ = 0.0, invCubes_ = 0.0, rMinR_ = 0.0, rMinAll_ = 0.0, kappa_ = 0.0;
    double gSlack_ = 0.0, hSlack_ = 0.0;
    // Per view: the unit direction (xR - c_i) / r_i, the margin m_i and r_i; the views outside R.
    std::vector<Eigen::Vector3d> unit_;
    std::vector<double> margin_, distance_;
    std::vector<int> outside_;
    // Over R: sums of sin^2 theta / r^4, 1 / r^4, sin theta / r^3 (and invCubes_, 1 / r^3), of
    // P_i / r_i^2 and P_i / r_i^3 (P_i = I - u_i u_i^T) with their round-off allowances; the
    // smallest margin.
    double sumSin2R4_ = 0.0, sumR4_ = 0.0, sumSinR3_ = 0.0, qSlack2_ = 0.0, qSlack3_ = 0.0;
    Eigen::Matrix3d Q2_, Q3_;
    double minMarginR_ = 0.0;
    int d1Index_ = -1;
    Eigen::Vector3d o_;
    // Step 0b's frame (prepare()): n = (xR - o) / ||xR - o||, t1, t2 across it, q0 = 1 / ||xR - o||.
    Eigen::Vector3d zn_, zt1_, zt2_;
    double zq0_ = 0.0;
    // sin of the largest angle between n and (xR - c_i) / r_i over R (step 0b's per-view turn bound).
    double zSinR_ = 0.0;
    // The view of R with the smallest margin at xR and the second smallest margin (step 0b tests
    // that view on its own, the others against the second).
    int minMarginIndex_ = -1;
    double minMargin2R_ = 0.0;
};

/** Counts of the screen's decisions on this thread (bench_consensus_cost prints them). */
struct RestartScreenCounters {
    long long byBound = 0, byDowndate = 0, bySolve = 0, notDecided = 0;
    long long byOnePass = 0;       //!< of byDowndate: by step 1's one-pass test
    long long byInverseDepth = 0;  //!< of byBound: by step 0b (inverse-depth coordinates)
    long long downdatePasses = 0;  //!< O(n) passes over the views of the restarts step 1 decided
};
RestartScreenCounters& restartScreenCounters();
/** Whether prepare() turns step 1's one-pass test on (RestartScreen::useOnePass) on this thread:
 * true unless a benchmark sets it (bench_consensus_cost --one-pass-ab). */
bool& restartScreenOnePass();
/** Whether prepare() turns step 0b on (RestartScreen::useInverseDepth) on this thread: true unless a
 * benchmark sets it (bench_consensus_cost --inverse-depth-ab). */
bool& restartScreenInverseDepth();

/** The sharp bound of one view's third derivative (restart_screen.md): for f(x) = 1 - w.(x - c) /
 * ||x - c|| (||w|| = 1), |D^3 f(x)[h,h,h]| <= kThirdDerivative ||h||^3 / ||x - c||^3. */
constexpr double kThirdDerivative = 3.0;
/** The split form step 0 uses: |D^3 f(x)[v,v,v]| <= kThirdDerivativeSplit (||v||^2 ||P v|| sin theta
 * + ||v|| ||P v||^2) / ||x - c||^3, P = I - u u^T, u = (x - c) / ||x - c||, theta = angle(w, u). */
constexpr double kThirdDerivativeSplit = 6.0;

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
