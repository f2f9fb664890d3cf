// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Step (4) (a) of the inverse-depth certificate (certificate_inverse_depth.hpp): the Hessian at a
// box's midpoint minus a positive semi-definite bound B of its variation. Checked against the
// Hessian in long double at sampled points: the bounds hold (H(z) >= H(z_m) - B), the plain one
// cannot be halved, and every box the test proves on forward tracks is convex where sampled.
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate.hpp"
#include "certificate_inverse_depth.hpp"
#include "forward_tracks.hpp"
#include "rays.hpp"

namespace detail = cv::fisheyetri::detail;

namespace {

using LD = long double;
using Vec3L = Eigen::Matrix<LD, 3, 1>;
using Mat3L = Eigen::Matrix<LD, 3, 3>;

// sum_i J_i^T N_i(v_i(z)) J_i in long double, J_i = [e0, e1, -d_i], v_i = (p0, p1, 1) - rho d_i,
// N(v) = [(u.w) I + u w^T + w u^T - 3 (u.w) u u^T] / |v|^2 (the Hessian of |v/|v| - w|^2 / 2).
Mat3L hessianSum(const std::vector<Eigen::Vector3d>& d, const std::vector<Eigen::Vector3d>& w, const Vec3L& z) {
    Mat3L H = Mat3L::Zero();
    for (size_t i = 0; i < d.size(); ++i) {
        const Vec3L di = d[i].cast<LD>(), wi = w[i].cast<LD>();
        const Vec3L v = Vec3L(z(0), z(1), 1.0L) - z(2) * di;
        const LD r2 = v.squaredNorm();
        const Vec3L u = v / std::sqrt(r2);
        const LD cw = u.dot(wi);
        const Mat3L N = (cw * Mat3L::Identity() + u * wi.transpose() + wi * u.transpose() - 3.0L * cw * u * u.transpose()) / r2;
        Mat3L J;
        J.col(0) = Vec3L(1, 0, 0);
        J.col(1) = Vec3L(0, 1, 0);
        J.col(2) = -di;
        H += J.transpose() * N * J;
    }
    return H;
}

// The gradient of sum_i |u_i - w_i|^2 / 2 in z (long double): J^T (-(w - (u.w) u) / |v|).
Vec3L gradientSum(const std::vector<Eigen::Vector3d>& d, const std::vector<Eigen::Vector3d>& w, const Vec3L& z) {
    Vec3L g = Vec3L::Zero();
    for (size_t i = 0; i < d.size(); ++i) {
        const Vec3L di = d[i].cast<LD>(), wi = w[i].cast<LD>();
        const Vec3L v = Vec3L(z(0), z(1), 1.0L) - z(2) * di;
        const LD r = v.norm();
        const Vec3L u = v / r;
        const Vec3L gv = -(wi - u.dot(wi) * u) / r;
        g += Vec3L(gv(0), gv(1), -di.dot(gv));
    }
    return g;
}

LD lambdaMin(const Mat3L& A) {
    Eigen::SelfAdjointEigenSolver<Mat3L> eig(0.5L * (A + A.transpose()), Eigen::EigenvaluesOnly);
    return eig.eigenvalues()(0);
}

Mat3L scaled(const Mat3L& A, const double scale[3]) {
    Mat3L out;
    for (int j = 0; j < 3; ++j)
        for (int l = 0; l < 3; ++l) out(j, l) = A(j, l) / (static_cast<LD>(scale[j]) * scale[l]);
    return out;
}

// 64 points of the box: its 8 corners and 56 uniform ones.
std::vector<Vec3L> samples(const double lo[3], const double hi[3], std::mt19937_64& rng) {
    std::vector<Vec3L> out;
    for (int c = 0; c < 8; ++c) out.push_back(Vec3L((c & 1) ? hi[0] : lo[0], (c & 2) ? hi[1] : lo[1], (c & 4) ? hi[2] : lo[2]));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    while (out.size() < 64) {
        Vec3L z;
        for (int j = 0; j < 3; ++j) z(j) = static_cast<LD>(lo[j]) + static_cast<LD>(unit(rng)) * (static_cast<LD>(hi[j]) - lo[j]);
        out.push_back(z);
    }
    return out;
}

Eigen::Vector3d randomUnit(std::mt19937_64& rng) {
    std::normal_distribution<double> g;
    const Eigen::Vector3d v(g(rng), g(rng), g(rng));
    return v.normalized();
}

}  // namespace

// The long-double Hessian above is the one of the header: it matches central differences of the
// gradient (itself independent of the Hessian formula) at random points.
TEST(InverseDepthLipschitz, TheLongDoubleHessianMatchesDifferencesOfTheGradient) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> s(-0.3, 0.3);
    double worst = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<Eigen::Vector3d> d(3), w(3);
        for (int i = 0; i < 3; ++i) d[i] = 2.0 * randomUnit(rng), w[i] = randomUnit(rng);
        const Vec3L z(s(rng), s(rng), 0.1 + 0.1 * s(rng));
        const Mat3L H = hessianSum(d, w, z);
        Mat3L F;
        const LD h = 1e-6L;
        for (int j = 0; j < 3; ++j) {
            Vec3L e = Vec3L::Zero();
            e(j) = h;
            F.col(j) = (gradientSum(d, w, z + e) - gradientSum(d, w, z - e)) / (2 * h);
        }
        worst = std::max(worst, static_cast<double>((F - H).cwiseAbs().maxCoeff() / (1 + H.cwiseAbs().maxCoeff())));
    }
    EXPECT_LT(worst, 1e-8);
}

// Both bounds B hold: sum_i J_i^T N_i J_i at 64 points of the box is above its value at the
// midpoint minus B (every eigenvalue of D^-1 (H(z) - H(z_m) + B) D^-1 >= 0), on random data and
// boxes (1, 3 or 10 views, flat and full boxes, bearings near and far from the rays) and on the
// configuration where the plain constant 3 is reached (u = e2, w = e0, a box along p0). Half of
// the plain B fails there: the constant cannot be halved. Near the split bound's edge (w = u, a
// box along rho only, d = -e2) the drop reaches ~0.5 of it, the factor its AM-GM step gives away.
TEST(InverseDepthLipschitz, VariationBoundsHoldAtSampledPointsAndThePlainOneCannotBeHalved) {
    std::mt19937_64 rng(2026);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int tested = 0, violations = 0, halvedFailures = 0, sharpTested = 0;
    double worstPlain = 0.0, worstSplit = 0.0;  // max over samples of -lambda_min(D^-1 dH D^-1) / lambda_max(D^-1 B D^-1)
    for (int trial = 0; trial < 600; ++trial) {
        const bool sharp = trial % 4 == 0;
        const bool radial = trial % 4 == 1;  // near the split bound's own edge: Dv along u, g across, w = u
        const int n = (sharp || radial) ? 1 : (trial % 3 == 0 ? 1 : trial % 3 == 1 ? 3 : 10);
        std::vector<Eigen::Vector3d> d(n), w(n);
        double zm[3], half[3], scale[3] = {1.0, 1.0, 1.0};
        if (sharp) {
            d[0] = (trial % 8 == 0) ? Eigen::Vector3d(0, 0, -1) : Eigen::Vector3d(0.3, -0.2, 2.0);
            w[0] = Eigen::Vector3d(1, 0, 0);
            zm[0] = zm[1] = zm[2] = 0.0;
            half[0] = std::ldexp(1.0, -6 - trial % 10);
            half[1] = half[2] = 0.0;
        } else if (radial) {
            d[0] = Eigen::Vector3d(0, 0, -1);
            w[0] = Eigen::Vector3d(0, 0, 1);
            zm[0] = zm[1] = zm[2] = 0.0;
            half[0] = half[1] = 0.0;
            half[2] = std::ldexp(1.0, -6 - trial % 10);
        } else {
            zm[0] = 0.6 * unit(rng) - 0.3;
            zm[1] = 0.6 * unit(rng) - 0.3;
            zm[2] = 0.2 * unit(rng);
            for (int i = 0; i < n; ++i) {
                d[i] = (0.1 + 10.0 * unit(rng)) * randomUnit(rng);
                const Eigen::Vector3d v = Eigen::Vector3d(zm[0], zm[1], 1.0) - zm[2] * d[i];
                w[i] = (trial % 2) ? randomUnit(rng) : (v.normalized() + 0.05 * randomUnit(rng)).normalized();
            }
            for (int j = 0; j < 3; ++j) {
                half[j] = (unit(rng) < 0.2) ? 0.0 : std::pow(10.0, -4.0 + 3.0 * unit(rng));
                scale[j] = std::ldexp(1.0, static_cast<int>(std::floor(5.0 * unit(rng))) - 2);
            }
        }
        double lo[3], hi[3];
        for (int j = 0; j < 3; ++j) lo[j] = zm[j] - half[j], hi[j] = zm[j] + half[j];
        Eigen::Matrix3d Bp, Bs;
        detail::inverseDepthLipschitzTest(d, w, lo, hi, scale, 1.0, &Bp, &Bs);
        if (!Bp.allFinite() || !Bs.allFinite()) continue;  // a v_i may vanish on the box: (a) stops
        ++tested;
        sharpTested += sharp;
        Vec3L mid;
        for (int j = 0; j < 3; ++j) mid(j) = static_cast<LD>(0.5 * lo[j] + 0.5 * hi[j]);
        const Mat3L Hm = hessianSum(d, w, mid);
        const Mat3L BpL = scaled(Bp.cast<LD>(), scale), BsL = scaled(Bs.cast<LD>(), scale);
        const LD normP = lambdaMin(-BpL) * -1, normS = lambdaMin(-BsL) * -1;
        bool halvedFails = false;
        for (const Vec3L& z : samples(lo, hi, rng)) {
            const Mat3L dH = scaled(hessianSum(d, w, z) - Hm, scale);
            const LD tol = 1e-12L * (1 + dH.cwiseAbs().maxCoeff() + BpL.cwiseAbs().maxCoeff());
            const LD lp = lambdaMin(dH + BpL), ls = lambdaMin(dH + BsL);
            if (lp < -tol || ls < -tol) {
                ++violations;
                if (violations < 12)
                    std::printf("violation trial %d sharp %d n %d: plain %.3Le split %.3Le tol %.1Le half %.2e %.2e %.2e dropratioP %.4Lf\n", trial, sharp, n,
                                lp, ls, tol, half[0], half[1], half[2], -lambdaMin(dH) / normP);
            }
            if (lambdaMin(dH + 0.5L * BpL) < -tol) halvedFails = true;
            const LD drop = -lambdaMin(dH);
            if (normP > 0) worstPlain = std::max(worstPlain, static_cast<double>(drop / normP));
            if (normS > 0) worstSplit = std::max(worstSplit, static_cast<double>(drop / normS));
        }
        halvedFailures += halvedFails;
    }
    std::printf("[ lipschitz ] %d boxes (%d at the sharp configuration): %d samples below H(z_m) - B; plain bound halved fails "
                "on %d boxes; largest drop of lambda_min over lambda_max(B): plain %.3f, split %.3f\n",
                tested, sharpTested, violations, halvedFailures, worstPlain, worstSplit);
    EXPECT_GT(tested, 400);
    EXPECT_GT(sharpTested, 100);
    EXPECT_EQ(violations, 0);
    EXPECT_GT(halvedFailures, 0);
    EXPECT_GT(worstPlain, 0.5);
    EXPECT_GT(worstSplit, 0.45);  // the split bound's AM-GM step costs it a factor up to 2 at its edge
}

// On forward tracks of both lenses (bench/forward_tracks.hpp), every box of the bisection and
// boxes around z^ up to 16 times the final box that test (a) proves have a positive definite
// Hessian at 64 sampled points each (long double, the frame's data from the exported proof).
TEST(InverseDepthLipschitz, EveryBoxItProvesOnForwardTracksIsConvexAtSampledPoints) {
    forward_tracks::Settings s;
    std::mt19937_64 rng(11);
    int tracks = 0, proved = 0, notConvex = 0, lens[2] = {0, 0};
    for (int k = 0; k < 80; ++k) {
        const forward_tracks::Track track = forward_tracks::makeTrack(s, k % 2, 5, k);
        detail::PointProblem unit;
        if (!detail::makeProblem(forward_tracks::raysOf(track), 1e-6, 1e6, &unit)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(unit, 1e-12);
        detail::AutoOptions o;
        o.useSdp = o.useConvexity = o.useInverseDepth = false;
        const detail::Estimate e = detail::solveAuto(unit, x0.point, o, nullptr);
        if (!e.feasible) continue;
        detail::InverseDepthProof proof;
        detail::inverseDepthBoundAt(unit.rays, e.point, detail::CertificateOptions(), nullptr, &proof);
        if (proof.leaves.empty()) continue;
        ++tracks;
        const int n = unit.rays.size();
        std::vector<Eigen::Vector3d> d(n), w(n);
        const Eigen::Vector3d c0 = unit.rays.centers[proof.reference];
        for (int i = 0; i < n; ++i) {
            d[i] = proof.M.transpose() * (unit.rays.centers[i] - c0);
            w[i] = proof.M.transpose() * unit.rays.bearings[i];
        }
        std::vector<std::array<double, 6>> boxes = proof.leaves;
        for (int g = 0; g <= 4; ++g) {
            std::array<double, 6> b;
            for (int j = 0; j < 3; ++j) {
                const double h = std::ldexp(std::max(proof.zHat[j] - proof.lo[j], proof.hi[j] - proof.zHat[j]), g);
                b[2 * j] = proof.zHat[j] - h;
                b[2 * j + 1] = proof.zHat[j] + h;
            }
            boxes.push_back(b);
        }
        for (const std::array<double, 6>& b : boxes) {
            const double lo[3] = {b[0], b[2], b[4]}, hi[3] = {b[1], b[3], b[5]};
            if (!detail::inverseDepthLipschitzTest(d, w, lo, hi, proof.scale, 1.0, nullptr, nullptr)) continue;
            ++proved;
            ++lens[k % 2];
            for (const Vec3L& z : samples(lo, hi, rng))
                if (!(lambdaMin(scaled(hessianSum(d, w, z), proof.scale)) > 0)) ++notConvex;
        }
    }
    std::printf("[ lipschitz ] %d forward tracks: %d boxes proved by (a) (%d pinhole-like, %d fisheye), %d of their samples "
                "not convex\n", tracks, proved, lens[0], lens[1], notConvex);
    EXPECT_GT(tracks, 60);
    EXPECT_GT(lens[0], 20);
    EXPECT_GT(lens[1], 20);
    EXPECT_EQ(notConvex, 0);
}
