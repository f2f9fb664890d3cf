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

}  // namespace

bool RestartScreen::prepare(const PointProblem& all, const std::vector<char>& R, const Vec3d& xWorld, double tau,
                            const GaussNewtonOptions& local) {
    all_ = &all, R_ = &R, tau_ = tau, local_ = local;
    test_ = AngleTest(tau);
    local_.fallbackToNlopt = false;
    decidedByDowndate = decidedBySolve = 0;
    const int n = all.size();
    xR_ = (Eigen::Vector3d(xWorld[0], xWorld[1], xWorld[2]) - all.normalization.origin) / all.normalization.scale;
    terms_.resize(n);
    G_.setZero(), H_.setZero(), W_.setZero(), C_.setZero();
    m_ = 0;
    if (!(tau < 1.5) || !xR_.allFinite()) return false;
    for (int i = 0; i < n; ++i) {
        if (!R[i]) continue;
        terms_[i] = viewModel(all.rays.centers[i], all.rays.bearings[i], xR_);
        if (!(terms_[i].r > 0.0)) return false;
        G_ += terms_[i].g, H_ += terms_[i].H, W_ += all.rays.bearings[i], C_ += all.rays.centers[i];
        ++m_;
    }
    return m_ >= 3;
}

bool RestartScreen::comesBack(int j) {
    if (downdate(j)) return ++decidedByDowndate, true;
    if (warmSolve(j)) return ++decidedBySolve, true;
    return false;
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

bool RestartScreen::downdate(int j) {
    const PointProblem& all = *all_;
    const std::vector<char>& R = *R_;
    const int n = all.size(), m1 = m_ - 1;
    Eigen::Vector3d g = G_ - terms_[j].g, s;
    Eigen::Matrix3d H = H_ - terms_[j].H;
    if (!newtonStep(H, g, &s) || !s.allFinite()) return false;
    // R minus j's normalization (makeProblem's: the centres' mean, their largest distance from it).
    const Eigen::Vector3d origin = (C_ - all.rays.centers[j]) / m1;
    double scale2 = 0.0;  // the largest squared distance (its square root is the largest distance, sqrt being monotone)
    for (int i = 0; i < n; ++i)
        if (R[i] && i != j) scale2 = std::max(scale2, (all.rays.centers[i] - origin).squaredNorm());
    const double scale = std::sqrt(scale2);
    if (!(scale > 0.0)) return false;
    Eigen::Vector3d x = xR_;
    for (int pass = 0; pass < kMaxDowndatePasses; ++pass) {
        const double previous = s.norm();
        x += s;
        double f = 0.0;
        g.setZero(), H.setZero();
        for (int i = 0; i < n; ++i) {
            if (!R[i] || i == j) continue;
            const ViewModel v = viewModel(all.rays.centers[i], all.rays.bearings[i], x);
            f += v.f, g += v.g;
            // The upper triangle only: newtonStep() reads no other entry (the lower stays zero).
            H(0, 0) += v.H(0, 0), H(0, 1) += v.H(0, 1), H(0, 2) += v.H(0, 2);
            H(1, 1) += v.H(1, 1), H(1, 2) += v.H(1, 2), H(2, 2) += v.H(2, 2);
        }
        if (!newtonStep(H, g, &s) || !s.allFinite()) return false;
        const double step = s.norm();
        if (!(step <= 0.1 * previous + 1e-12 * (1.0 + x.norm()))) continue;  // not contracting yet
        const double mu = 2.0 * step;
        if (!((x - origin).norm() + mu < 0.5 * all.maxDistance * scale)) return false;  // rho of R minus j
        const double nearCentre = 2.0 * kAtCentreFactor * all.minDistance * scale + mu;
        if (!sidesAgree(x, mu, j, nearCentre)) return false;
        const double farLimit = 1.0 - (W_ - all.rays.bearings[j]).norm() / m1;
        return farLimit - 2.0 / (kFarFraction * all.maxDistance) > f / m1;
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
