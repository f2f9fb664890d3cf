// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The perspective family's lift (perspective::lift): the 1-D Newton along md's direction from a
// fixed-point start for radial-only distortions, and the 2-D Newton's adjugate solve for
// tangential ones, return what the former lift returned (a 2-D Newton with J^-1 from m = md, then
// from the radial inverse), with the same statuses at the region's edge.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <random>
#include <vector>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "models/models.hpp"

namespace ft = cv::fisheyetri;
namespace pd = cv::fisheyetri::detail::perspective;

namespace {

double radialR(const pd::Params& p, double s) {
    return (1.0 + s * (p.k1 + s * (p.k2 + s * p.k3))) / (1.0 + s * (p.k4 + s * (p.k5 + s * p.k6)));
}

// The former 2-D Newton from *m (tolerance 1e-13 (1 + |md|), fold test det J > 0, damping, halving
// into the disc), with J.inverse().
bool formerNewton(const pd::Params& p, const Eigen::Vector2d& md, Eigen::Vector2d* m) {
    const double tol = 1e-13 * (1.0 + md.norm());
    Eigen::Matrix2d J;
    for (int it = 0; it < 60; ++it) {
        const Eigen::Vector2d r = pd::distort(p, *m, &J) - md;
        if (r.norm() <= tol) return true;
        if (!(J.determinant() > 0.0)) return false;
        Eigen::Vector2d step = J.inverse() * r;
        const double maxStep = 0.5 * (1.0 + m->norm());
        if (step.norm() > maxStep) step *= maxStep / step.norm();
        Eigen::Vector2d next = *m - step;
        while (!(next.squaredNorm() < p.rMax * p.rMax) && step.norm() > 1e-300) {
            step *= 0.5;
            next = *m - step;
        }
        if (!next.allFinite()) return false;
        *m = next;
    }
    return false;
}

// The former lift (undistort from m = md, then from the radial inverse; valid-region test) for
// Params with the identity focal map (pixel = md).
int formerLift(const pd::Params& p, const Eigen::Vector2d& md, Eigen::Vector3d* bearing) {
    Eigen::Vector2d m = md;
    const bool distorted = p.k1 != 0.0 || p.k2 != 0.0 || p.p1 != 0.0 || p.p2 != 0.0 || p.k3 != 0.0 || p.k4 != 0.0 ||
                           p.k5 != 0.0 || p.k6 != 0.0;
    if (distorted && p.p1 == 0.0 && p.p2 == 0.0 && std::isfinite(p.rMax) && !(md.norm() < p.rMax * radialR(p, p.rMax * p.rMax)))
        return ft::LIFT_OUTSIDE_MODEL;
    if (distorted && !formerNewton(p, md, &m)) {
        const double rho = md.norm();
        const auto g = [&](double r, double* dg) {
            const double s = r * r;
            const double num = 1.0 + s * (p.k1 + s * (p.k2 + s * p.k3)), den = 1.0 + s * (p.k4 + s * (p.k5 + s * p.k6));
            const double dnum = p.k1 + s * (2.0 * p.k2 + s * 3.0 * p.k3), dden = p.k4 + s * (2.0 * p.k5 + s * 3.0 * p.k6);
            const double R = num / den;
            *dg = R + 2.0 * s * ((dnum * den - num * dden) / (den * den));
            return r * R;
        };
        m = rho > 0.0 ? Eigen::Vector2d(md * (cv::fisheyetri::detail::radialInverse(g, rho, p.rMax) / rho)) : md;
        if (!m.allFinite() || !formerNewton(p, md, &m)) return ft::LIFT_NOT_CONVERGED;
    }
    if (!(m.squaredNorm() < p.rMax * p.rMax)) return ft::LIFT_OUTSIDE_MODEL;
    if (p.p1 != 0.0 || p.p2 != 0.0) {
        Eigen::Matrix2d J;
        pd::distort(p, m, &J);
        if (!(J.determinant() > 0.0)) return ft::LIFT_OUTSIDE_MODEL;
    }
    const Eigen::Vector3d X(m.x(), m.y(), 1.0);
    *bearing = X / X.norm();
    return ft::LIFT_OK;
}

pd::Params paramsOf(double k1, double k2, double p1, double p2, double k3, double k4, double k5, double k6) {
    pd::Params p{{1.0, 1.0, 0.0, 0.0}, k1, k2, p1, p2, k3, k4, k5, k6, 0.0};
    p.rMax = pd::rMaxOf(p);
    return p;
}

struct Tally {
    int lifted = 0, refused = 0, compared = 0, nearEdge = 0, newlyConverged = 0;
    double errNew = 0, errFormer = 0, worstNew = 0, worstFormer = 0;
    void print(const char* what) const {
        std::printf("%s: %d lifts, error to the true ray: mean %.3g (former %.3g), worst %.3g (former %.3g); %d lifts the former did not converge on\n", what, compared,
                    errNew / compared, errFormer / compared, worstNew, worstFormer, newlyConverged);
    }
};

// md from m drawn over the disc |m| < min(r_max, 3) (a third of the draws in its outer 5%), and md
// beyond the image of the disc: the same status, and the same bearing to 1e-14, as the former lift.
void expectSameAsFormer(const pd::Params& p, std::mt19937& rng, Tally* t) {
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const double rEdge = std::min(p.rMax, 3.0);
    for (int k = 0; k < 60; ++k) {
        const double phi = 2.0 * CV_PI * U(rng);
        const bool edge = k % 3 == 0;
        const double r = rEdge * (edge ? 0.95 + 0.0499 * U(rng) : std::sqrt(U(rng)));
        const Eigen::Vector2d md = pd::distort(p, Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi)), nullptr);
        Eigen::Vector3d b(0, 0, 0), ref(0, 0, 0);
        const int status = pd::lift(p, md, &b), former = formerLift(p, md, &ref);
        if (former == ft::LIFT_NOT_CONVERGED && status == ft::LIFT_OK) ++t->newlyConverged;  // checked below
        else ASSERT_EQ(status, former) << std::setprecision(17) << "k1 " << p.k1 << " k2 " << p.k2 << " p " << p.p1 << " " << p.p2 << " k3-6 " << p.k3 << " " << p.k4 << " " << p.k5 << " " << p.k6 << " r " << r << " phi " << phi;
        if (status != ft::LIFT_OK) continue;
        if (former != ft::LIFT_OK) ref = b;  // newly converged: the residual test below is its check
        ++t->lifted, ++t->compared, t->nearEdge += edge;
        // Both pass the residual test |md(m) - md| <= tol = 1e-13 (1 + |md|), which leaves the root
        // uncertain by tol / g'(r) along the radius (g(r) = r R(r^2), |dm/dmd| ~ 1 / g'): the two
        // bearings agree to 1e-14 plus twice that, and the new one is no farther from the truth.
        const Eigen::Vector2d m(b.x() / b.z(), b.y() / b.z());
        const double tol = 1e-13 * (1.0 + md.norm());
        Eigen::Matrix2d J;
        pd::distort(p, m, &J);
        // (m recomputed from the bearing: its rounding, amplified by J, on top)
        EXPECT_LE((pd::distort(p, m, nullptr) - md).norm(), 1.01 * tol + 1e-15 * J.norm() * (1.0 + m.norm()));
        const double sigmaMin = J.jacobiSvd().singularValues()(1);
        EXPECT_LE((b - ref).norm(), 1e-14 + 2.0 * tol / sigmaMin)
            << "k1 " << p.k1 << " k2 " << p.k2 << " r " << r << " r_max " << p.rMax;
        const Eigen::Vector3d X(r * std::cos(phi), r * std::sin(phi), 1.0);
        const double errNew = (b - X / X.norm()).norm(), errFormer = (ref - X / X.norm()).norm();
        t->errNew += errNew, t->errFormer += errFormer;
        t->worstNew = std::max(t->worstNew, errNew), t->worstFormer = std::max(t->worstFormer, errFormer);
    }
    if (!std::isfinite(p.rMax) || p.p1 != 0.0 || p.p2 != 0.0) return;
    // Beyond r_max's image: refused, as before.
    const double edgeRho = p.rMax * radialR(p, p.rMax * p.rMax);
    for (double f : {1.0 + 1e-12, 1.001, 1.2, 3.0}) {
        const double phi = 2.0 * CV_PI * U(rng);
        const Eigen::Vector2d md = f * edgeRho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
        Eigen::Vector3d b, ref;
        EXPECT_EQ(pd::lift(p, md, &b), ft::LIFT_OUTSIDE_MODEL) << "rho / g(r_max) = " << f;
        EXPECT_EQ(formerLift(p, md, &ref), ft::LIFT_OUTSIDE_MODEL);
        ++t->refused;
    }
}

}  // namespace

// SIMPLE_RADIAL, RADIAL and OPENCV / FULL_OPENCV with p1 = p2 = 0 (the 1-D path), 400 calibrations
// each, half with strong barrel distortion (r_max inside the disc drawn).
TEST(PerspectiveLift, RadialOnlyOneDimensionalNewtonReturnsTheFormer2DNewtonsBearingAndStatus) {
    std::mt19937 rng(2801);
    std::uniform_real_distribution<double> mild(-0.3, 0.3), strong(-1.5, -0.3), k2s(-0.05, 0.3), small(-0.05, 0.05);
    Tally t;
    for (int kind = 0; kind < 4; ++kind)
        for (int c = 0; c < 400; ++c) {
            const double k1 = c % 2 ? strong(rng) : mild(rng);
            pd::Params p;
            if (kind == 0) p = paramsOf(k1, 0, 0, 0, 0, 0, 0, 0);                               // SIMPLE_RADIAL
            if (kind == 1) p = paramsOf(k1, k2s(rng), 0, 0, 0, 0, 0, 0);                         // RADIAL
            if (kind == 2) p = paramsOf(k1, small(rng), 0, 0, 0, 0, 0, 0);                       // OPENCV, p = 0
            if (kind == 3) p = paramsOf(k1, small(rng), 0, 0, small(rng), small(rng), small(rng), small(rng));  // FULL_OPENCV
            expectSameAsFormer(p, rng, &t);
            if (HasFatalFailure()) return;
        }
    t.print("radial only");
    EXPECT_LE(t.newlyConverged, t.compared / 1000);
    EXPECT_LE(t.errNew, 1.05 * t.errFormer);  // as accurate on the whole, and as accurate at worst
    EXPECT_LE(t.worstNew, 1.05 * t.worstFormer);
    EXPECT_GT(t.compared, 50000);
    EXPECT_GT(t.nearEdge, 15000);
    EXPECT_GE(t.refused, 4 * 800);  // the strong half at least: r_max < 3 there
}

// OPENCV with tangential terms up to 0.06 (the 2-D Newton from md, its 2x2 solve by the adjugate):
// the same status and the same bearing as before, every one.
TEST(PerspectiveLift, TangentialLiftReturnsTheFormerBearingAndStatus) {
    std::mt19937 rng(2802);
    std::uniform_real_distribution<double> k1s(-0.4, 0.2), small(-0.05, 0.05), tang(-0.06, 0.06);
    Tally t;
    for (int c = 0; c < 800; ++c) {
        const pd::Params p = paramsOf(k1s(rng), small(rng), tang(rng), tang(rng), 0, 0, 0, 0);
        expectSameAsFormer(p, rng, &t);
        if (HasFatalFailure()) return;
    }
    t.print("tangential");
    EXPECT_EQ(t.newlyConverged, 0);  // the start picks the root here: md's, as before
    EXPECT_LE(t.errNew, 1.05 * t.errFormer);
    EXPECT_LE(t.worstNew, 1.05 * t.worstFormer);
    EXPECT_GT(t.compared, 30000);
}

// At the image of r_max and beyond it, the lift refuses with LIFT_OUTSIDE_MODEL; just inside it
// returns a ray inside the disc: SIMPLE_RADIAL k = -0.5 (r_max = 1/sqrt(1.5)).
TEST(PerspectiveLift, SimpleRadialRefusesAtAndBeyondTheImageOfRMaxAndLiftsJustInside) {
    const pd::Params p = paramsOf(-0.5, 0, 0, 0, 0, 0, 0, 0);
    ASSERT_NEAR(p.rMax, 1.0 / std::sqrt(1.5), 1e-12);
    const double edge = p.rMax * (1.0 - 0.5 * p.rMax * p.rMax);
    Eigen::Vector3d b;
    EXPECT_EQ(pd::lift(p, Eigen::Vector2d(edge, 0.0), &b), ft::LIFT_OUTSIDE_MODEL);
    EXPECT_EQ(pd::lift(p, Eigen::Vector2d(0.0, -1.01 * edge), &b), ft::LIFT_OUTSIDE_MODEL);
    const double inside = p.rMax * 0.999;
    const double rho = inside * (1.0 - 0.5 * inside * inside);
    ASSERT_EQ(pd::lift(p, Eigen::Vector2d(rho, 0.0), &b), ft::LIFT_OK);
    EXPECT_NEAR(b.x() / b.z(), inside, 1e-10);
    EXPECT_NEAR(b.y(), 0.0, 1e-300);
}
