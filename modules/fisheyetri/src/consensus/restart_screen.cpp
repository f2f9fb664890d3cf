// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The screen of the at-point MSAC restarts (see restart_screen.hpp).
#include "restart_screen.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "consensus.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

constexpr int kMaxDowndatePasses = 3;  // Newton steps from xR before step 1 gives up
constexpr double kUlp = std::numeric_limits<double>::epsilon();

// An upper bound of the largest eigenvalue of the symmetric 3x3 matrix M: with q = trace / 3 and
// p = ||M - q I||_F / sqrt(6), the eigenvalues are q + 2 p cos(phi + 2 pi l / 3), l = 0, 1, 2, so
// lambda_max <= q + 2 p (no arccosine), rounded up by 1e-9 of the spectrum's scale.
double largestEigenvalueBound(const Eigen::Matrix3d& M) {
    const double q = (M(0, 0) + M(1, 1) + M(2, 2)) / 3.0;
    const double p1 = M(0, 1) * M(0, 1) + M(0, 2) * M(0, 2) + M(1, 2) * M(1, 2);
    const double d0 = M(0, 0) - q, d1 = M(1, 1) - q, d2 = M(2, 2) - q;
    const double p = std::sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1) / 6.0);
    return q + 2.0 * p + 1e-9 * (std::abs(q) + 2.0 * p);
}

// H += Hv on the upper triangle only: newtonStep() reads no other entry (the lower stays zero).
void addUpperTriangle(const Eigen::Matrix3d& Hv, Eigen::Matrix3d* H) {
    Eigen::Matrix3d& h = *H;
    h(0, 0) += Hv(0, 0), h(0, 1) += Hv(0, 1), h(0, 2) += Hv(0, 2);
    h(1, 1) += Hv(1, 1), h(1, 2) += Hv(1, 2), h(2, 2) += Hv(2, 2);
}

// L^{-1} M L^{-T} for the lower-triangular Li = L^{-1} (M symmetric, full).
Eigen::Matrix3d congruence(const Eigen::Matrix3d& Li, const Eigen::Matrix3d& M) {
    return Li * M * Li.transpose();
}

}  // namespace

bool& restartScreenOnePass() {
    thread_local bool on = true;
    return on;
}

bool& restartScreenInverseDepth() {
    thread_local bool on = true;
    return on;
}

RestartScreenCounters& restartScreenCounters() {
    thread_local RestartScreenCounters counters;
    return counters;
}

bool RestartScreen::prepare(const PointProblem& all, const std::vector<char>& R, const Vec3d& xWorld, double tau,
                            const GaussNewtonOptions& local) {
    all_ = &all, R_ = &R, tau_ = tau, local_ = local;
    test_ = AngleTest(tau);
    local_.fallbackToNlopt = false;
    decidedByBound = decidedByOnePass = decidedByDowndate = decidedBySolve = decidedByInverseDepth = 0;
    useOnePass = restartScreenOnePass();
    useInverseDepth = restartScreenInverseDepth();
    zq0_ = 0.0;
    const int n = all.size();
    xR_ = (Eigen::Vector3d(xWorld[0], xWorld[1], xWorld[2]) - all.normalization.origin) / all.normalization.scale;
    terms_.resize(n);
    centreDistance_.assign(n, 0.0);
    G_.setZero(), H_.setZero(), W_.setZero(), C_.setZero();
    m_ = 0;
    kappa_ = 0.0;  // step 0 decides nothing until the setup below completes
    if (!(tau < 1.5) || !xR_.allFinite()) return false;
    double sumG = 0.0, sumH = 0.0;
    f_ = invCubes_ = 0.0;
    rMinR_ = rMinAll_ = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
        if (!R[i]) continue;
        terms_[i] = viewModel(all.rays.centers[i], all.rays.bearings[i], xR_);
        const ViewModel& t = terms_[i];
        if (!(t.r > 0.0)) return false;
        G_ += t.g, H_ += t.H, W_ += all.rays.bearings[i], C_ += all.rays.centers[i];
        f_ += t.f, sumG += t.g.norm(), sumH += t.H.norm(), invCubes_ += 1.0 / (t.r * t.r * t.r);
        rMinR_ = std::min(rMinR_, t.r);
        ++m_;
    }
    if (m_ < 3) return false;
    // Step 0's setup: the margins of every view at xR, the sums of its bound, the centres'
    // distances from R's centroid.
    gSlack_ = 64.0 * (m_ + 2) * kUlp * sumG, hSlack_ = 64.0 * (m_ + 2) * kUlp * sumH;
    o_ = C_ / m_;
    d1_ = d2_ = 0.0, d1Index_ = -1;
    unit_.resize(n), margin_.resize(n), distance_.resize(n), outside_.clear();
    sumSin2R4_ = sumR4_ = sumSinR3_ = 0.0;
    Q2_.setZero(), Q3_.setZero();
    double sumQ2 = 0.0, sumQ3 = 0.0;
    minMarginR_ = minMargin2R_ = std::numeric_limits<double>::infinity();
    minMarginIndex_ = -1;
    const double allowance = 1e-9 * tau;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& c = all.rays.centers[i];
        const double r = R[i] ? terms_[i].r : (xR_ - c).norm();
        const double theta = angularError(c, all.rays.bearings[i], xR_);
        const double margin = (R[i] ? tau - theta : theta - tau) - allowance;
        if (!(margin > 0.0) || !(r > 0.0) || !std::isfinite(r)) return true;  // kappa_ stays 0: steps 1 and 2 only
        unit_[i] = (xR_ - c) / r, margin_[i] = margin, distance_[i] = r;
        rMinAll_ = std::min(rMinAll_, r);
        if (!R[i]) {
            outside_.push_back(i);
            continue;
        }
        const double sine = unit_[i].cross(all.rays.bearings[i]).norm() * (1.0 + 1e-12), r2 = r * r, r4 = r2 * r2;
        sumSin2R4_ += sine * sine / r4, sumR4_ += 1.0 / r4, sumSinR3_ += sine / (r2 * r);
        const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - unit_[i] * unit_[i].transpose();
        Q2_ += P / r2, Q3_ += P / (r2 * r), sumQ2 += 2.0 / r2, sumQ3 += 2.0 / (r2 * r);
        if (margin < minMarginR_) minMargin2R_ = minMarginR_, minMarginR_ = margin, minMarginIndex_ = i;
        else if (margin < minMargin2R_) minMargin2R_ = margin;
        const double d = (c - o_).norm();
        centreDistance_[i] = d;
        if (d > d1_) d2_ = d1_, d1_ = d, d1Index_ = i;
        else if (d > d2_) d2_ = d;
    }
    qSlack2_ = 64.0 * (m_ + 2) * kUlp * sumQ2, qSlack3_ = 64.0 * (m_ + 2) * kUlp * sumQ3;
    // Step 0b's frame: the direction of xR from R's centroid and two unit vectors across it.
    const double toPoint = (xR_ - o_).norm();
    if (toPoint > 0.0 && std::isfinite(toPoint)) {
        zn_ = (xR_ - o_) / toPoint, zq0_ = 1.0 / toPoint;
        zt1_ = zn_.unitOrthogonal(), zt2_ = zn_.cross(zt1_);
        double sin2 = 0.0;  // 1 - cos^2, to round-off (1e-14 covers it: u_i, n unit to a few ulps)
        for (int i = 0; i < n; ++i)
            if (R[i]) {
                const double c = unit_[i].dot(zn_);
                sin2 = std::max(sin2, 1.0 - c * c);
            }
        zSinR_ = std::sqrt(std::min(1.0, sin2 + 1e-14));
    }
    kappa_ = minMarginR_;
    return true;
}

bool RestartScreen::comesBack(int j) {
    RestartScreenCounters& counters = restartScreenCounters();
    if (useBound && bound(j)) return ++decidedByBound, ++counters.byBound, true;
    if (useBound && useInverseDepth && boundInverseDepth(j))
        return ++decidedByBound, ++decidedByInverseDepth, ++counters.byBound, ++counters.byInverseDepth, true;
    if (downdate(j)) return ++decidedByDowndate, ++counters.byDowndate, true;
    if (warmSolve(j)) return ++decidedBySolve, ++counters.bySolve, true;
    ++counters.notDecided;
    return false;
}

// Newton-Kantorovich in A's metric at a point x0 (restart_screen.hpp, step 0): A and g the computed
// Hessian and gradient of F_j at x0 (within hSlack and gSlack of the exact ones), Q2, Q3 and the
// sums over R minus j at x0 (or above them), rMin <= min r_i(x0) over R minus j. True when
// h < 1/2; then ||x*_j - x0||_A <= tz, ||v|| <= nu ||v||_A, B = A^{-1} (its upper triangle) and
// rootX >= sup ||P_i v|| / r_i-weighted over ||v||_A <= 1 (step 0's sqrt(X)).
bool RestartScreen::Kantorovich::solve() {
    // A's upper triangle (A symmetric), its cofactors, determinant and leading minors.
    const double a00 = A(0, 0), a01 = A(0, 1), a02 = A(0, 2), a11 = A(1, 1), a12 = A(1, 2), a22 = A(2, 2);
    const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
    const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
    const double det = a00 * c00 + a01 * c01 + a02 * c02;
    if (!(a00 > 0.0 && c22 > 0.0 && det > 0.0)) return false;  // not positive definite
    const double e2 = c00 + c11 + c22, trace = a00 + a11 + a22;
    const double lambdaLow = det / e2 * (1.0 - 1e-6) - hSlack;  // <= lambda_min of A and of the exact A
    if (!(lambdaLow > 1e-7 * trace)) return false;              // condition above 1e7: not here
    const double beta = 1.0 / lambdaLow;
    nu = std::sqrt(beta);   // ||v|| <= nu ||v||_A
    const double nuS = stretch * nu;  // ||M_i v|| <= nuS ||v||_A (nu in the Cartesian frame)
    if (!(beta * hSlack < 0.5)) return false;
    const double betaZ = 1.0 / (1.0 - beta * hSlack);  // ||(exact Hessian at x0)^{-1}|| in A's metric
    // B = A^{-1} (adjugate / det), s = -B g, alpha >= ||exact Newton step||_A.
    const double id = 1.0 / det;
    b00 = c00 * id, b01 = c01 * id, b02 = c02 * id, b11 = c11 * id, b12 = c12 * id, b22 = c22 * id;
    const Eigen::Vector3d s(-(b00 * g[0] + b01 * g[1] + b02 * g[2]), -(b01 * g[0] + b11 * g[1] + b12 * g[2]),
                            -(b02 * g[0] + b12 * g[1] + b22 * g[2]));
    const double alpha = betaZ * (std::sqrt(std::max(0.0, -g.dot(s))) * (1.0 + 1e-6) + nu * gSlack);
    const double rho = 2.0 * nuS * alpha * (1.0 + 1e-9);  // B(x0, rho) holds the z-ball of radius 2 alpha >= t*
    if (!std::isfinite(rho) || !(rho < 0.5 * rMin)) return false;
    const double q = 1.0 - rho / rMin;
    // X = sup v^T Q v and X3 = sup v^T Q3 v over ||v||_A <= 1, Q = sum_{i in R - j} P_i / r_i^2,
    // Q3 = sum P_i / r_i^3 at x0: the largest eigenvalues of L^{-1} Q L^{-T}, A = L L^T.
    const double l00 = std::sqrt(a00), l10 = a01 / l00, l20 = a02 / l00;
    const double l11 = std::sqrt(a11 - l10 * l10), l21 = (a12 - l20 * l10) / l11;
    const double l22 = std::sqrt(a22 - l20 * l20 - l21 * l21);
    if (!(l11 > 0.0) || !(l22 > 0.0)) return false;
    Eigen::Matrix3d Li = Eigen::Matrix3d::Zero();
    Li(0, 0) = 1.0 / l00, Li(1, 1) = 1.0 / l11, Li(2, 2) = 1.0 / l22;
    Li(1, 0) = -l10 * Li(0, 0) / l11;
    Li(2, 1) = -l21 * Li(1, 1) / l22;
    Li(2, 0) = -(l20 * Li(0, 0) + l21 * Li(1, 0)) / l22;
    const double X = largestEigenvalueBound(congruence(Li, Q2)) * (1.0 + 1e-6) + qSlack2 * beta;
    const double X3 = largestEigenvalueBound(congruence(Li, Q3)) * (1.0 + 1e-6) + qSlack3 * beta;
    if (!(X > 0.0) || !(X3 > 0.0)) return false;
    rootX = std::sqrt(X);
    // On the ball every view of R but j turns by phi <= ||P_i (x - xR)|| / (r_i - rho) <= 2 alpha rootX / q.
    const double phi = 2.0 * alpha * rootX / q * (1.0 + 1e-9);
    const double nu2 = nuS * nuS, nu3 = nu2 * nuS;
    const double omega = kThirdDerivativeSplit * (1.0 + 1e-9) / (q * q * q) *
                         (nu2 * rootX * std::sqrt(sumSin2R4) + 3.0 * nu2 * phi * rootX * std::sqrt(sumR4) +
                          nu3 * phi * sumSinR3 + 2.0 * nu3 * phi * phi * invCubes + nuS * X3);
    const double h = betaZ * omega * alpha;
    if (!(h < 0.5 * (1.0 - 1e-9))) return false;
    tz = 2.0 * alpha / (1.0 + std::sqrt(1.0 - 2.0 * h)) * (1.0 + 1e-9);  // ||x*_j - x0||_A <= tz
    return true;
}

// Steps 0 and 0b, once x*_j is known within mu of xR: x*_j off R minus j's constraints (the
// centres, and inside rho in R minus j's own normalization, whose scale is bounded from the two
// largest centre distances about R's centroid), and the far point along R minus j's mean bearing
// scoring above F_j(x*_j) <= F_j(xR) = F(xR) - f_j(xR) (x*_j minimizes F_j, convex on the ball).
bool RestartScreen::offConstraintsAndBelowTheFarPoint(int j, double mu) const {
    const PointProblem& all = *all_;
    const ViewModel& t = terms_[j];
    const int m1 = m_ - 1;
    const double dMax = j == d1Index_ ? d2_ : d1_, shift = centreDistance_[j] / m1;
    const double scaleLow = (dMax - shift) * (1.0 - 1e-9), scaleHigh = (dMax + shift) * (1.0 + 1e-9);
    if (!(scaleLow > 0.0)) return false;
    if (!(rMinR_ > 2.0 * kAtCentreFactor * all.minDistance * scaleHigh + 2.0 * mu)) return false;  // off the centres
    const Eigen::Vector3d origin = o_ + (o_ - all.rays.centers[j]) / m1;
    if (!((xR_ - origin).norm() + mu < 0.5 * all.maxDistance * scaleLow)) return false;  // inside rho of R minus j
    return farPointScoresAbove(j, (f_ - t.f) * (1.0 + 1e-9) + 64.0 * (m_ + 2) * kUlp * f_);
}

// The far point along R minus j's mean bearing scores above fUpper >= F_j at the restart's
// point, so that the exploration does not move to it (f there is within 2 / (kFarFraction rho) of
// its limit 1 - |mean w|).
bool RestartScreen::farPointScoresAbove(int j, double fUpper) const {
    const int m1 = m_ - 1;
    const double farLimit = 1.0 - (W_ - all_->rays.bearings[j]).norm() / m1;
    return farLimit - 2.0 / (kFarFraction * all_->maxDistance) > fUpper / m1;
}

// sqrt(trace(P B P)) for P = I - u u^T and B = A^{-1} (k.b's upper triangle), rounded up: the
// bound of ||P (x - x0)|| / ||x - x0||_A for view j and the views outside R.
double RestartScreen::Kantorovich::across(const Eigen::Vector3d& u) const {
    const double traceB = b00 + b11 + b22;
    const double uBu = b00 * u[0] * u[0] + b11 * u[1] * u[1] + b22 * u[2] * u[2] +
                       2.0 * (b01 * u[0] * u[1] + b02 * u[0] * u[2] + b12 * u[1] * u[2]);
    return std::sqrt(std::max(0.0, traceB - uBu) * (1.0 + 1e-6) + 1e-12 * traceB);
}

// The first Newton step of R minus j from xR on R's downdated model (steps 1's start): the
// gradient and Hessian at xR, the step, and R minus j's centroid (makeProblem's origin).
bool RestartScreen::firstStep(int j, Eigen::Vector3d* g, Eigen::Matrix3d* H, Eigen::Vector3d* s,
                              Eigen::Vector3d* origin) const {
    *g = G_ - terms_[j].g;
    *H = H_ - terms_[j].H;
    if (!newtonStep(*H, *g, s) || !s->allFinite()) return false;
    *origin = (C_ - all_->rays.centers[j]) / (m_ - 1);
    return true;
}

// Step 0 (restart_screen.hpp): Newton-Kantorovich at xR on R minus j in the metric of A, every
// quantity from prepare()'s sums, j's own term and the views outside R.
bool RestartScreen::bound(int j, double* radius) const {
    if (!(kappa_ > 0.0) || !(*R_)[j] || m_ < 3) return false;
    const ViewModel& t = terms_[j];
    Kantorovich k;
    k.A = H_ - t.H, k.g = G_ - t.g;
    const Eigen::Matrix3d Pj = Eigen::Matrix3d::Identity() - unit_[j] * unit_[j].transpose();
    const double rj = terms_[j].r;
    k.Q2 = Q2_ - Pj / (rj * rj), k.Q3 = Q3_ - Pj / (rj * rj * rj);
    k.gSlack = gSlack_, k.hSlack = hSlack_, k.qSlack2 = qSlack2_, k.qSlack3 = qSlack3_;
    k.sumSin2R4 = sumSin2R4_, k.sumR4 = sumR4_, k.sumSinR3 = sumSinR3_, k.invCubes = invCubes_, k.rMin = rMinR_;
    if (!k.solve()) return false;
    const double tz = k.tz, rootX = k.rootX;
    const double slack = 1e-9 * (1.0 + xR_.norm());  // the restart's solve: its point within slack of x*_j
    const double mu = k.nu * tz * (1.0 + 1e-6) + slack;  // ||x*_j - xR|| (and its solve's point) <= mu
    if (!(rMinAll_ > 2.0 * mu)) return false;
    // The views of R but j: angle moved <= (r_i rootX tz + slack) / (r_i - mu).
    if (!((rootX * tz + slack / rMinR_) / (1.0 - mu / rMinR_) < minMarginR_)) return false;
    // View j and the views outside R: ||P_i (x - xR)|| <= sqrt(trace(P_i B P_i)) ||x - xR||_A.
    const auto moved = [&](int i) { return (k.across(unit_[i]) * tz + slack) / (distance_[i] - mu); };
    if (!(moved(j) < margin_[j])) return false;
    for (int i : outside_)
        if (!(moved(i) < margin_[i])) return false;
    if (!offConstraintsAndBelowTheFarPoint(j, mu)) return false;
    if (radius) *radius = mu;
    return true;
}

// Step 0b (doc/restart_screen.md, "Step 0b"): step 0's Newton-Kantorovich in the inverse-depth
// coordinates z = (a, b, k), x(z) = o + D (n + a t1 + b t2) / k, about z0 = (0, 0, q0 D) (= xR).
// There x - c_i = (D / k) y_i with y_i(z) = n + a t1 + b t2 - (k / D) e_i, e_i = c_i - o, affine in
// z with the linear part M_i = [t1, t2, -e_i / D], and f_i depends on y_i's direction only: f_i(z)
// = 1 - w_i . y_i / ||y_i||, the Cartesian term of a view at the origin composed with an affine
// map, so its third derivative is bounded by the split form with v -> M_i v, r_i -> ||y_i||
// (||y_i(z0)|| = q0 r_i), ||M_i v|| <= sqrt(1 + ||e_i||^2 / D^2) ||v|| <= sqrt 2 ||v|| over R.
// P_i e_i = P_i (xR - o) = P_i n / q0, so P_i M_i = P_i N, N = [t1, t2, -n / (q0 D)], for every view:
// step 0's sums Q2, Q3 carry over by congruence with N. g and A at z0 from the Cartesian g, H by
// the chain rule with J = dx/dz = N / q0 and the second derivatives of x(z).
bool RestartScreen::boundInverseDepth(int j, double* radius) const {
    if (!(kappa_ > 0.0) || !(*R_)[j] || m_ < 3 || !(zq0_ > 0.0) || !(d1_ > 0.0)) return false;
    const PointProblem& all = *all_;
    const ViewModel& t = terms_[j];
    const double q0 = zq0_, D = d1_, k0 = q0 * D;
    const Eigen::Vector3d gx = G_ - t.g;
    const Eigen::Matrix3d Hx = H_ - t.H;
    Eigen::Matrix3d J, N;
    N.col(0) = zt1_, N.col(1) = zt2_, N.col(2) = -zn_ / k0;
    J = N / q0;
    // A = J^T H J + sum_k g_k d^2 x_k / dz^2: d^2x / da dk = -t1 / (q0^2 D), d^2x / db dk = -t2 / (q0^2 D),
    // d^2x / dk^2 = 2 n / (q0^3 D^2), the others 0.
    const double mixed = 1.0 / (q0 * q0 * D), curl = 2.0 / (q0 * q0 * q0 * D * D);
    Eigen::Matrix3d Az = J.transpose() * Hx * J;
    Az(0, 2) -= mixed * gx.dot(zt1_), Az(1, 2) -= mixed * gx.dot(zt2_), Az(2, 2) += curl * gx.dot(zn_);
    Az(2, 0) = Az(0, 2), Az(2, 1) = Az(1, 2);
    Kantorovich k;
    k.A = Az, k.g = J.transpose() * gx;
    // Round-off: ||J||_2 <= ||J||_F; the second derivatives' Frobenius norm; the products' own round-off.
    const double JF = std::sqrt(J.squaredNorm()), GF = std::sqrt(4.0 * mixed * mixed + curl * curl);
    k.gSlack = JF * gSlack_ * (1.0 + 1e-9) + 1e-12 * JF * gx.norm();
    k.hSlack = (JF * JF * hSlack_ + GF * gSlack_) * (1.0 + 1e-9) + 1e-12 * (JF * JF * Hx.norm() + GF * gx.norm());
    const Eigen::Matrix3d Pj = Eigen::Matrix3d::Identity() - unit_[j] * unit_[j].transpose();
    const double rj = t.r, NF2 = N.squaredNorm();
    const Eigen::Matrix3d Q2x = Q2_ - Pj / (rj * rj), Q3x = Q3_ - Pj / (rj * rj * rj);
    const double q02 = q0 * q0, q03 = q02 * q0, q04 = q02 * q02;
    k.Q2 = N.transpose() * Q2x * N / q02, k.Q3 = N.transpose() * Q3x * N / q03;
    k.qSlack2 = NF2 * (qSlack2_ + 1e-12 * Q2x.norm()) / q02 * (1.0 + 1e-9);
    k.qSlack3 = NF2 * (qSlack3_ + 1e-12 * Q3x.norm()) / q03 * (1.0 + 1e-9);
    k.sumSin2R4 = sumSin2R4_ / q04 * (1.0 + 1e-9), k.sumR4 = sumR4_ / q04 * (1.0 + 1e-9);
    k.sumSinR3 = sumSinR3_ / q03 * (1.0 + 1e-9), k.invCubes = invCubes_ / q03 * (1.0 + 1e-9);
    k.rMin = q0 * rMinR_ * (1.0 - 1e-9);
    k.stretch = std::sqrt(2.0) * (1.0 + 1e-9);
    if (!k.solve()) return false;
    const double tz = k.tz, rootX = k.rootX;
    const double dz = k.nu * tz * (1.0 + 1e-6);  // ||z*_j - z0|| <= dz
    if (!(dz < 0.5 * k0)) return false;
    // ||x*_j - xR|| = D ||n (1 / k - 1 / k0) + (a t1 + b t2) / k|| <= D dz (1 / k0 + 1) / (k0 - dz).
    const double slack = 1e-9 * (1.0 + xR_.norm());  // the restart's solve: its point within slack of x*_j
    const double mu = D * dz * (1.0 / k0 + 1.0) / (k0 - dz) * (1.0 + 1e-6) + slack;
    if (!(rMinAll_ > 2.0 * mu)) return false;
    const double extra = slack / (rMinAll_ - mu);  // the turn from x*_j to the restart's point
    // The views of R but j: ||P_i M_i dz|| <= ||y_i|| rootX tz (all of R's at once), or, per view,
    // P_i M_i v = P_i (a t1 + b t2) - P_i n v_k / k0 with ||P_i n|| <= sin gamma (gamma the largest
    // angle between n and a view of R at xR): ||P_i M_i v|| <= (sqrt(B_aa + B_bb) + sin gamma
    // sqrt(B_kk) / k0) ||v||_A; and ||y_i(z)|| >= q0 r_i - sqrt 2 dz.
    const double yMinR = q0 * rMinR_ * (1.0 - 1e-9);
    if (!(yMinR > 2.0 * k.stretch * dz)) return false;
    const double perView = (std::sqrt(k.b00 + k.b11) + zSinR_ * std::sqrt(k.b22) / k0) * (1.0 + 1e-6) / yMinR;
    const double turnR = std::min(rootX, perView) * tz / (1.0 - k.stretch * dz / yMinR) * (1.0 + 1e-9) + extra;
    // View j and the views outside R: ||P_i N dz|| <= sqrt(trace(P_i N B N^T P_i)) tz.
    Eigen::Matrix3d B;
    B << k.b00, k.b01, k.b02, k.b01, k.b11, k.b12, k.b02, k.b12, k.b22;
    const Eigen::Matrix3d NB = N * B * N.transpose();
    const double traceNB = NB.trace();
    const auto moved = [&](int i, double e) {
        const Eigen::Vector3d& u = unit_[i];
        const double across = std::sqrt(std::max(0.0, traceNB - u.dot(NB * u)) * (1.0 + 1e-6) + 1e-12 * traceNB);
        const double y = q0 * distance_[i] * (1.0 - 1e-9) - std::sqrt(1.0 + e * e / (D * D)) * dz * (1.0 + 1e-9);
        return y > 0.0 ? across * tz / y * (1.0 + 1e-9) + extra : std::numeric_limits<double>::infinity();
    };
    // R's view with the smallest margin (if not j) by its own bound, the others against the second
    // smallest margin.
    const int i0 = minMarginIndex_;
    if (i0 < 0) return false;
    if (i0 != j && !(moved(i0, centreDistance_[i0]) < minMarginR_)) return false;
    if (!(turnR < minMargin2R_)) return false;
    if (!(moved(j, centreDistance_[j]) < margin_[j])) return false;
    for (int i : outside_)
        if (!(moved(i, (all.rays.centers[i] - o_).norm()) < margin_[i])) return false;
    if (!offConstraintsAndBelowTheFarPoint(j, mu)) return false;
    if (radius) *radius = mu;
    return true;
}

// Every view on R's side of tau at any point within mu of x (its angle moved by mu / (r_i - mu)),
// and every view of R but `skip` farther than nearCentre from x; the angle tests without an
// arctangent where a bound decides them (AngleTest::withinBy, beyondBy: the same outcome).
bool RestartScreen::sidesAgree(const Eigen::Vector3d& x, double mu, int skip, double nearCentre) const {
    const PointProblem& all = *all_;
    const std::vector<char>& R = *R_;
    const AngleTest& test = test_;
    for (int i = 0; i < all.size(); ++i) {
        const Eigen::Vector3d& c = all.rays.centers[i];
        const Eigen::Vector3d& w = all.rays.bearings[i];
        const double dist = (x - c).norm();
        if (R[i] && i != skip && !(dist > nearCentre)) return false;
        if (!(dist > 2.0 * mu)) return false;
        const double moved = mu > 0.0 ? mu / (dist - mu) : 0.0;  // the largest change of the angle
        if (R[i] ? !test.withinBy(c, w, x, moved) : !test.beyondBy(c, w, x, moved, dist)) return false;
    }
    return true;
}

// Step 1's first pass at x1 = xR + s_j: R minus j's f, gradient and Hessian (upper triangle)
// summed as today's passes sum them, R minus j's scale, and, fused into the same pass, step 0's
// sums at x1 and the largest f_i (each view of R's side of tau). True when Newton-Kantorovich in
// the metric of the Hessian at x1 and the angle tests at x1 show the restart comes back.
bool RestartScreen::onePassAt(int j, const Eigen::Vector3d& x1, const Eigen::Vector3d& origin, double* fOut,
                              Eigen::Vector3d* gOut, Eigen::Matrix3d* hOut, double* scaleOut, double* radius) {
    const PointProblem& all = *all_;
    const std::vector<char>& R = *R_;
    const int n = all.size(), m1 = m_ - 1;
    double f = 0.0, scale2 = 0.0, fMaxSeen = 0.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero(), Q2 = Eigen::Matrix3d::Zero();
    double sumFR4 = 0.0, sumInvR2 = 0.0;
    double rMin = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
        if (!R[i] || i == j) continue;
        const Eigen::Vector3d& c = all.rays.centers[i];
        scale2 = std::max(scale2, (c - origin).squaredNorm());
        const ViewModel v = viewModel(c, all.rays.bearings[i], x1);
        f += v.f, g += v.g;
        addUpperTriangle(v.H, &H);
        // Step 0's sums at x1, from viewModel's 1 / r (the compiler shares it and u): no other
        // division or root per view. P = I - u u^T, upper triangle of P / r^2.
        const double ir = 1.0 / v.r, ir2 = ir * ir, ir4 = ir2 * ir2;
        const Eigen::Vector3d u = (x1 - c) * ir;
        sumFR4 += v.f * ir4, sumInvR2 += ir2;
        rMin = std::min(rMin, v.r), fMaxSeen = std::max(fMaxSeen, v.f);
        Q2(0, 0) += (1.0 - u[0] * u[0]) * ir2, Q2(0, 1) -= u[0] * u[1] * ir2, Q2(0, 2) -= u[0] * u[2] * ir2;
        Q2(1, 1) += (1.0 - u[1] * u[1]) * ir2, Q2(1, 2) -= u[1] * u[2] * ir2, Q2(2, 2) += (1.0 - u[2] * u[2]) * ir2;
    }
    *fOut = f, *gOut = g, *hOut = H, *scaleOut = std::sqrt(scale2);
    const double scale = *scaleOut;
    if (!(scale > 0.0) || !(rMin > 0.0) || !(rMin < std::numeric_limits<double>::infinity()) || !std::isfinite(f))
        return false;
    Q2(1, 0) = Q2(0, 1), Q2(2, 0) = Q2(0, 2), Q2(2, 1) = Q2(1, 2);
    // Round-off of the sums (restart_screen.hpp): ||g_i|| = sin theta_i / r_i <= 1 / r_i,
    // ||H_i||_F <= (sqrt 3 + 5) / r_i^2 <= 8 / r_i^2, ||P_i||_F = sqrt 2 <= 2.
    const double ulps = 64.0 * (m_ + 2) * kUlp;
    Kantorovich k;
    k.A = H, k.g = g, k.Q2 = Q2;
    // Q3 = sum P_i / r_i^3 <= Q2 / rMin (Loewner order), so X3 <= X / rMin.
    k.Q3 = Q2 / rMin * (1.0 + 1e-12);
    // The other sums from sum 1 / r^2 and rMin (fewer accumulators in the pass): sum 1 / r <=
    // sqrt((m - 1) sum 1 / r^2), sum 1 / r^3 <= sum 1 / r^2 / rMin, sum 1 / r^4 <= sum 1 / r^2 / rMin^2.
    const double sumInvR = std::sqrt(m1 * sumInvR2) * (1.0 + 1e-9), invCubes = sumInvR2 / rMin * (1.0 + 1e-9);
    const double sumR4 = invCubes / rMin * (1.0 + 1e-9);
    k.gSlack = ulps * sumInvR, k.hSlack = ulps * 8.0 * sumInvR2, k.qSlack2 = ulps * 2.0 * sumInvR2;
    k.qSlack3 = k.qSlack2 / rMin * (1.0 + 1e-12);
    // f_i = ||u_i - w_i||^2 / 2: the chord ||u_i - w_i|| = 2 sin(theta_i / 2) to 1e-14 (u_i and w_i
    // unit to a few ulps), so sin^2 theta_i <= 4 sin^2(theta_i / 2) <= 2 f_i (1 + 1e-6) + 2e-22;
    // sum sin / r^3 <= sqrt(sum sin^2 / r^4 sum 1 / r^2) (Cauchy-Schwarz).
    k.sumSin2R4 = (2.0 * sumFR4 * (1.0 + 1e-6) + 2e-22 * sumR4) * (1.0 + ulps);
    k.sumR4 = sumR4 * (1.0 + ulps), k.invCubes = invCubes * (1.0 + ulps), k.rMin = rMin * (1.0 - 1e-12);
    k.sumSinR3 = std::sqrt(k.sumSin2R4 * sumInvR2 * (1.0 + ulps)) * (1.0 + 1e-9);
    if (!k.solve()) return false;
    const double slack = 1e-9 * (1.0 + x1.norm());   // the restart's solve: its point within slack of x*_j
    const double mu = k.nu * k.tz * (1.0 + 1e-6) + slack;  // ||x*_j - x1|| (and its solve's point) <= mu
    if (!(k.rMin > 2.0 * mu)) return false;
    if (!((x1 - origin).norm() + mu < 0.5 * all.maxDistance * scale)) return false;  // rho of R minus j
    if (!(k.rMin > 2.0 * kAtCentreFactor * all.minDistance * scale + mu)) return false;  // off R minus j's centres
    // Every view on R's side of tau at the restart's point x^ (||x^ - x1|| <= mu): its angle moves
    // by at most ||P_i (x^ - x1)|| / (r_i - mu), as in step 0 about x1 in A1's metric: by
    // (r_i sqrt(X) tz + slack) / (r_i - mu) for the views of R but j, by (sqrt(trace(P_i B P_i)) tz
    // + slack) / (r_i - mu) for view j and the views outside R.
    const double movedR = (k.rootX * k.tz + slack / k.rMin) / (1.0 - mu / k.rMin) * (1.0 + 1e-9);
    const double limitR = tau_ * (1.0 - 1e-9) - movedR;
    if (!(limitR > 0.0)) return false;
    // The views of R but j at once: theta_i <= limitR when 2 sin(theta_i / 2) <= sqrt(2 f_i) + 1e-14
    // <= 2 sin(limitR / 2); else each by AngleTest::withinBy.
    const double chord = 2.0 * std::sin(0.5 * limitR) * (1.0 - 1e-12) - 1e-14;
    if (!(chord > 0.0 && fMaxSeen <= 0.5 * chord * chord * (1.0 - 1e-12)))
        for (int i = 0; i < n; ++i)
            if (R[i] && i != j && !test_.withinBy(all.rays.centers[i], all.rays.bearings[i], x1, movedR)) return false;
    const auto movedAcross = [&](int i, double dist) {  // view j and the views outside R
        const Eigen::Vector3d u = (x1 - all.rays.centers[i]) / dist;
        return (k.across(u) * k.tz + slack) / (dist * (1.0 - 1e-12) - mu) * (1.0 + 1e-9);
    };
    const auto sideKept = [&](int i) {
        const double dist = (x1 - all.rays.centers[i]).norm();
        if (!(dist * (1.0 - 1e-12) > 2.0 * mu)) return false;
        const double moved = movedAcross(i, dist);
        return R[i] ? test_.withinBy(all.rays.centers[i], all.rays.bearings[i], x1, moved)
                    : test_.beyondBy(all.rays.centers[i], all.rays.bearings[i], x1, moved, dist);
    };
    if (!sideKept(j)) return false;
    if (kappa_ > 0.0) {  // prepare() listed every view outside R
        for (int i : outside_)
            if (!sideKept(i)) return false;
    } else {
        for (int i = 0; i < n; ++i)
            if (!R[i] && !sideKept(i)) return false;
    }
    // F_j(x*_j) <= F_j(x1) (x*_j minimizes F_j, convex on the ball about x1).
    if (!farPointScoresAbove(j, f * (1.0 + 1e-9) + ulps * f)) return false;
    if (radius) *radius = mu;
    return true;
}

bool RestartScreen::onePass(int j, double* radius, Eigen::Vector3d* centre) {
    if (!(*R_)[j] || m_ < 3) return false;
    Eigen::Vector3d g, s, origin;
    Eigen::Matrix3d H;
    if (!firstStep(j, &g, &H, &s, &origin)) return false;
    const Eigen::Vector3d x1 = xR_ + s;
    double f = 0.0, scale = 0.0;
    if (!onePassAt(j, x1, origin, &f, &g, &H, &scale, radius)) return false;
    if (centre) *centre = x1;
    return true;
}

bool RestartScreen::downdate(int j) {
    const PointProblem& all = *all_;
    const std::vector<char>& R = *R_;
    const int n = all.size();
    RestartScreenCounters& counters = restartScreenCounters();
    // R minus j's normalization (makeProblem's: the centres' mean, their largest distance from it).
    Eigen::Vector3d g, s, origin;
    Eigen::Matrix3d H;
    if (!firstStep(j, &g, &H, &s, &origin)) return false;
    double scale = 0.0;
    if (!useOnePass) {
        double scale2 = 0.0;  // the largest squared distance (its square root is the largest distance, sqrt being monotone)
        for (int i = 0; i < n; ++i)
            if (R[i] && i != j) scale2 = std::max(scale2, (all.rays.centers[i] - origin).squaredNorm());
        scale = std::sqrt(scale2);
        if (!(scale > 0.0)) return false;
    }
    Eigen::Vector3d x = xR_;
    for (int pass = 0; pass < kMaxDowndatePasses; ++pass) {
        const double previous = s.norm();
        x += s;
        double f = 0.0;
        if (pass == 0 && useOnePass) {
            // The first pass with step 0's test at x1 fused in; else its sums go on as today's.
            if (onePassAt(j, x, origin, &f, &g, &H, &scale, nullptr))
                return ++decidedByOnePass, ++counters.byOnePass, ++counters.downdatePasses, true;
            if (!(scale > 0.0)) return false;
        } else {
            g.setZero(), H.setZero();
            for (int i = 0; i < n; ++i) {
                if (!R[i] || i == j) continue;
                const ViewModel v = viewModel(all.rays.centers[i], all.rays.bearings[i], x);
                f += v.f, g += v.g;
                addUpperTriangle(v.H, &H);
            }
        }
        if (!newtonStep(H, g, &s) || !s.allFinite()) return false;
        const double step = s.norm();
        if (!(step <= 0.1 * previous + 1e-12 * (1.0 + x.norm()))) continue;  // not contracting yet
        const double mu = 2.0 * step;
        if (!((x - origin).norm() + mu < 0.5 * all.maxDistance * scale)) return false;  // rho of R minus j
        const double nearCentre = 2.0 * kAtCentreFactor * all.minDistance * scale + mu;
        if (!sidesAgree(x, mu, j, nearCentre)) return false;
        if (!farPointScoresAbove(j, f)) return false;
        counters.downdatePasses += pass + 2;  // the Newton passes and sidesAgree's
        return true;
    }
    return false;
}

bool RestartScreen::warmSolve(int j) {
    const PointProblem& all = *all_;
    mask_.assign(R_->begin(), R_->end());
    mask_[j] = 0;
    subProblem(all, mask_, &sub_);
    GaussNewtonStats st;
    const Estimate e = solveGaussNewton(sub_, xR_, local_, &st);
    if (!e.converged || !e.feasible || st.minCosine <= kCheiralityBoundary || sub_.atInfinity(e.point) || sub_.atCentre(e.point))
        return false;
    const Estimate far = farEstimateAlongTheMeanBearing(sub_);
    if (far.feasible && !(far.residual >= e.residual)) return false;
    return sidesAgree(e.point, 0.0, -1, -std::numeric_limits<double>::infinity());
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
