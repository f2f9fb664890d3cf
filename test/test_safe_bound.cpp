// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Adversarial tests of the SDP step's lower bound (relaxation/safe_bound.hpp): it must stay below
// the optimum whatever the solver returns: planted SDPs with a known optimum and primal points
// pushed off feasibility, capped and loose solves on far and outlier scenes, and the a priori
// moment box checked against the minimizer's moments.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include "algebraic.hpp"
#include "independent_reference.hpp"
#include "local_refine.hpp"
#include "lift_pixels.hpp"
#include "opencv2/fisheyetri.hpp"
#include "rays.hpp"
#include "relaxation/moment_relaxation.hpp"
#include "relaxation/safe_bound.hpp"
#include "sdp_method.hpp"
#include "soundness_scenes.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;
namespace sdp = cv::fisheyetri::sdp;

namespace {

// ---- Planted SDPs --------------------------------------------------------------------------

/** An SDP pair with a known dual optimum: integer data, so that y* (integers) and
 * Z* = C - A^T y* = V V^T (V integer, rank-deficient) are exactly feasible for (D) as stored;
 * X* = W W^T with W spanning Z*'s kernel (and x_lp* > 0 where z_lp* = 0) is complementary, so
 * max (D) = b^T y* = <C, X*> (b = A(X*) as rounded: y* stays feasible whatever b is). */
struct Planted {
    sdp::Problem problem;
    Eigen::VectorXd y;              // y*
    std::vector<Eigen::MatrixXd> X; // X*
    Eigen::VectorXd xLp;
    long double value = 0.0L;       // b^T y*, in long double
    double magnitude = 0.0;         // sum |b_k y*_k|
};

Planted plant(uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> small(-3, 3), size(2, 6), rankOf(0, 4);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    Planted p;
    const int blocks = 1 + static_cast<int>(U(rng) * 3);
    for (int j = 0; j < blocks; ++j) p.problem.psdBlockSizes.push_back(size(rng));
    p.problem.lpSize = static_cast<int>(U(rng) * 4);
    const int B = blocks;
    int dim = p.problem.lpSize;
    for (int s : p.problem.psdBlockSizes) dim += s * (s + 1) / 2;
    const int m = std::max(1, std::min(dim - 1, 2 + static_cast<int>(U(rng) * dim)));
    p.y.resize(m);
    for (int k = 0; k < m; ++k) p.y[k] = small(rng);
    // Dense C per block (upper triangle), starting from Z*.
    std::vector<Eigen::MatrixXd> C(B);
    p.X.resize(B);
    for (int j = 0; j < B; ++j) {
        const int s = p.problem.psdBlockSizes[j];
        const int r = std::min(s - 1, rankOf(rng));
        Eigen::MatrixXd V(s, r);
        for (int a = 0; a < s; ++a)
            for (int b = 0; b < r; ++b) V(a, b) = small(rng);
        C[j] = V * V.transpose();  // Z*_j, integer, psd, rank <= r < s
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(C[j]);
        const Eigen::VectorXd& ev = eig.eigenvalues();
        Eigen::MatrixXd X = Eigen::MatrixXd::Zero(s, s);
        for (int a = 0; a < s; ++a)
            if (std::abs(ev[a]) < 1e-9 * (1.0 + ev.cwiseAbs().maxCoeff()))
                X += (0.5 + U(rng)) * eig.eigenvectors().col(a) * eig.eigenvectors().col(a).transpose();
        p.X[j] = X;
    }
    Eigen::VectorXd cLp(p.problem.lpSize);
    p.xLp.resize(p.problem.lpSize);
    for (int q = 0; q < p.problem.lpSize; ++q) {
        const bool active = U(rng) < 0.5;
        cLp[q] = active ? 0.0 : 1.0 + static_cast<int>(U(rng) * 3);
        p.xLp[q] = active ? 0.5 + U(rng) : 0.0;
    }
    // A_k: sparse integer entries; C += y_k A_k.
    p.problem.A.resize(m);
    for (int k = 0; k < m; ++k) {
        const int entries = 1 + static_cast<int>(U(rng) * 4);
        for (int e = 0; e < entries; ++e) {
            sdp::Entry en;
            en.block = std::min(static_cast<int>(U(rng) * (B + (p.problem.lpSize > 0 ? 1 : 0))), B);
            if (en.block == B && p.problem.lpSize == 0) en.block = 0;
            const int s = en.block == B ? p.problem.lpSize : p.problem.psdBlockSizes[en.block];
            en.row = std::min(s - 1, static_cast<int>(U(rng) * s));
            en.col = en.block == B ? en.row : std::min(s - 1, static_cast<int>(U(rng) * s));
            if (en.row > en.col) std::swap(en.row, en.col);
            en.value = small(rng);
            if (en.value == 0.0) en.value = 1.0;
            p.problem.A[k].push_back(en);
            if (en.block == B) {
                cLp[en.row] += p.y[k] * en.value;
            } else {
                C[en.block](en.row, en.col) += p.y[k] * en.value;
                if (en.row != en.col) C[en.block](en.col, en.row) += p.y[k] * en.value;
            }
        }
    }
    for (int j = 0; j < B; ++j)
        for (int a = 0; a < C[j].rows(); ++a)
            for (int b = a; b < C[j].cols(); ++b)
                if (C[j](a, b) != 0.0) p.problem.C.push_back({j, a, b, C[j](a, b)});
    for (int q = 0; q < p.problem.lpSize; ++q)
        if (cLp[q] != 0.0) p.problem.C.push_back({B, q, q, cLp[q]});
    // b = A(X*).
    p.problem.b.resize(m);
    for (int k = 0; k < m; ++k) {
        double s = 0.0;
        for (const sdp::Entry& e : p.problem.A[k])
            s += e.block == B ? e.value * p.xLp[e.row] : e.value * p.X[e.block](e.row, e.col) * (e.row == e.col ? 1.0 : 2.0);
        p.problem.b[k] = s;
    }
    for (int k = 0; k < m; ++k) {
        p.value += static_cast<long double>(p.problem.b[k]) * p.y[k];
        p.magnitude += std::abs(p.problem.b[k] * p.y[k]);
    }
    return p;
}

Eigen::MatrixXd randomSymmetric(int s, std::mt19937_64& rng) {
    std::normal_distribution<double> N(0.0, 1.0);
    Eigen::MatrixXd E(s, s);
    for (int a = 0; a < s; ++a)
        for (int b = 0; b <= a; ++b) E(a, b) = E(b, a) = N(rng);
    return E;
}

// ---- Scenes --------------------------------------------------------------------------------

/** A scene of the soundness strata in the library's frame: the normalized problem, the local
 * estimate the SDP step starts from, and the lowest feasible f known (the local point's and the
 * independent reference's point's, evaluated by the library's f), with the reference's point. */
struct Hard {
    detail::PointProblem unit;
    Eigen::Vector3d local, best;
    double fMin = std::numeric_limits<double>::infinity();
    const char* stratum = "";
    int k = 0;
};

bool makeHard(int k, const fisheyetri_test::SceneDistribution& d, Hard* h) {
    fisheyetri_test::SoundnessScene s;
    if (!fisheyetri_test::makeSoundnessScene(static_cast<uint64_t>(k), d, &s)) return false;
    detail::Rays rays;
    if (!detail::liftToRays(s.cameras, s.pixels, &rays)) return false;
    if (!detail::makeProblem(rays, 1e-6, 1e6, &h->unit)) return false;
    h->stratum = d.name;
    h->k = k;
    h->local = detail::refineLocal(h->unit, detail::solveAlgebraic(h->unit, 1e-12).point, detail::LocalOptions()).point;
    const fisheyetri_test::ReferenceCriterion crit(s.centers, s.bearings);
    const fisheyetri_test::ReferenceMinimum ref = fisheyetri_test::referenceMinimum(crit);
    const detail::Normalization& nrm = h->unit.normalization;
    const Eigen::Vector3d refUnit = (ref.point - nrm.origin) / nrm.scale;
    h->best = h->local;
    if (h->unit.isFeasible(h->local)) h->fMin = detail::residual(h->unit.rays, h->local);
    if (h->unit.isFeasible(refUnit) && detail::residual(h->unit.rays, refUnit) < h->fMin) {
        h->fMin = detail::residual(h->unit.rays, refUnit);
        h->best = refUnit;
    }
    return std::isfinite(h->fMin);
}

/** Far and low-parallax scenes and scenes with outlier views (n <= 5 for the dense relaxations). */
std::vector<Hard> hardScenes(int perStratum) {
    const std::vector<fisheyetri_test::SceneDistribution> strata = fisheyetri_test::soundnessStrata();
    std::vector<Hard> out;
    for (int which : {1, 2}) {
        fisheyetri_test::SceneDistribution d = strata[which];
        d.nHi = std::min(d.nHi, 5);
        for (int k = 0, got = 0; got < perStratum && k < 10 * perStratum; ++k) {
            Hard h;
            if (!makeHard(k, d, &h)) continue;
            out.push_back(h);
            ++got;
        }
    }
    return out;
}

/** The bound of one relaxation of a scene solved with `settings`, from whatever the solver ends
 * with (every status, MAX_ITERATIONS included: the bound is meant to hold for any X), and then
 * from that X pushed off feasibility by each of `perturbations` (X + eps E, E symmetric with
 * entries ~ |X|, and X - eps |X| I), appended to `lowers`. */
sdp::Status boundsOf(const Hard& h, const detail::RelaxationOptions& relaxation, const sdp::Settings& settings,
                     const std::vector<double>& perturbations, std::vector<double>* lowers) {
    const detail::RelaxationFrame frame =
        detail::makeFrame(h.unit.rays, h.local, h.unit.minDistance, h.unit.maxDistance);
    detail::MomentRelaxation rel(h.unit.size(), false, relaxation);
    sdp::Problem problem;
    const double constant = rel.build(h.unit.rays, frame, &problem);
    sdp::Workspace ws;
    sdp::Solution solution;
    const sdp::Status status = sdp::solve(problem, settings, ws, &solution).status;
    const Eigen::VectorXd box = rel.momentBounds(h.unit.rays, frame);
    lowers->push_back(detail::lowerBoundFromSolution(frame, constant, problem, solution, box));
    std::mt19937_64 rng(static_cast<uint64_t>(h.k) * 31 + 5);
    for (double eps : perturbations) {
        for (int kind = 0; kind < 2; ++kind) {
            sdp::Solution off = solution;
            for (Eigen::MatrixXd& X : off.X) {
                const double scale = X.cwiseAbs().maxCoeff();
                if (kind == 0) X += eps * scale * randomSymmetric(static_cast<int>(X.rows()), rng);
                else X -= eps * scale * Eigen::MatrixXd::Identity(X.rows(), X.cols());
            }
            for (int q = 0; q < off.xLp.size(); ++q) off.xLp[q] *= kind == 0 ? 1.0 + eps : 1.0 - eps;
            lowers->push_back(detail::lowerBoundFromSolution(frame, constant, problem, off, box));
        }
    }
    return status;
}

}  // namespace

TEST(SafeBound, PlantedSdpsAreBoundedAboveTheirOptimumFromPrimalsOffFeasibility) {
    int cases = 0, tight = 0;
    double worstTightGap = 0.0;
    for (uint64_t seed = 0; seed < 150; ++seed) {
        const Planted p = plant(seed + 2300);
        std::mt19937_64 rng(seed + 77);
        std::uniform_real_distribution<double> U(0.0, 1.0);
        const int m = p.problem.numConstraints();
        // The box: |y*| exactly (the tightest valid one) or a loose one.
        for (bool exactBox : {true, false}) {
            Eigen::VectorXd box = p.y.cwiseAbs();
            if (!exactBox)
                for (int k = 0; k < m; ++k) box[k] = box[k] * (1.0 + 9.0 * U(rng)) + U(rng);
            for (double eps : {0.0, 1e-14, 1e-10, 1e-6, 1e-3, 1e-1, 1.0}) {
                for (int kind = 0; kind < 3; ++kind) {
                    // kind 0: X* + eps E (E symmetric, off the cone and off A(X) = b); kind 1:
                    // X* - eps I (indefinite); kind 2: X* (1 + eps) + eps I (psd, infeasible).
                    sdp::Solution sol;
                    sol.X = p.X;
                    sol.xLp = p.xLp;
                    for (size_t j = 0; j < sol.X.size(); ++j) {
                        const int s = static_cast<int>(sol.X[j].rows());
                        const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(s, s);
                        if (kind == 0) sol.X[j] += eps * randomSymmetric(s, rng);
                        if (kind == 1) sol.X[j] -= eps * I;
                        if (kind == 2) sol.X[j] = sol.X[j] * (1.0 + eps) + eps * I;
                    }
                    for (int q = 0; q < sol.xLp.size(); ++q)
                        sol.xLp[q] += kind == 1 ? -eps : eps * (kind == 0 ? 2.0 * U(rng) - 1.0 : 1.0);
                    // y and Z are off too: the bound must not use them.
                    sol.y = p.y + eps * Eigen::VectorXd::Random(m);
                    sol.Z.clear();
                    const double upper = detail::safeDualUpperBound(p.problem, sol, box);
                    ++cases;
                    ASSERT_FALSE(std::isnan(upper)) << "seed " << seed;
                    EXPECT_GE(static_cast<long double>(upper), p.value)
                        << "seed " << seed << " eps " << eps << " kind " << kind << " exact box " << exactBox
                        << ": the bound " << upper << " is below max (D) = " << static_cast<double>(p.value);
                    if (eps <= 1e-10) {
                        // Near X* the bound is tight (not a vacuous +inf).
                        const double gap = (upper - static_cast<double>(p.value)) / (1.0 + p.magnitude);
                        worstTightGap = std::max(worstTightGap, gap);
                        tight += gap <= 1e-6;
                    }
                }
            }
        }
    }
    std::printf("[ safe bound ] planted SDPs: %d primal points, the bound within 1e-6 of max (D) on %d of the "
                "near-optimal ones (worst %.1e)\n", cases, tight, worstTightGap);
    EXPECT_GE(tight, 150 * 2 * 3 * 3 * 0.95);
}

TEST(SafeBound, CappedAndLooseSolvesOfFarAndOutlierScenesBoundTheMinimum) {
    const std::vector<Hard> scenes = hardScenes(8);
    const detail::SdpOptions defaults;
    int bounds = 0, finite = 0, unperturbed = 0, close = 0;
    for (const Hard& h : scenes) {
        for (const detail::RelaxationOptions& rel : {defaults.relaxation, defaults.tightened, defaults.further}) {
            std::vector<sdp::Settings> variants;
            for (int cap : {1, 2, 4, 8, 16}) {
                sdp::Settings s = defaults.settings;
                s.maxIterations = cap;
                variants.push_back(s);
            }
            for (double tol : {1e-6, 1e-5, 1e-4, 1e-3}) {
                sdp::Settings s = defaults.settings;
                s.tolerance = tol;
                s.inaccurateTolerance = std::max(s.inaccurateTolerance, tol);
                variants.push_back(s);
            }
            variants.push_back(defaults.settings);  // the default solve, also pushed off feasibility
            for (size_t v = 0; v < variants.size(); ++v) {
                const sdp::Settings& s = variants[v];
                std::vector<double> perturbations;
                if (v == variants.size() - 1) perturbations = {1e-9, 1e-6, 1e-3};
                std::vector<double> lowers;
                const sdp::Status status = boundsOf(h, rel, s, perturbations, &lowers);
                for (size_t j = 0; j < lowers.size(); ++j) {
                    const double lower = lowers[j];
                    ++bounds;
                    if (!std::isfinite(lower)) continue;
                    ++finite;
                    if (j == 0) ++unperturbed, close += lower >= h.fMin * (1.0 - 1e-3);
                    EXPECT_LE(lower, h.fMin * (1.0 + 1e-12))
                        << h.stratum << " scene " << h.k << " n " << h.unit.size() << " cap " << s.maxIterations
                        << " tol " << s.tolerance << " status " << sdp::toString(status) << " perturbation " << j
                        << ": bound " << lower << " above f = " << h.fMin;
                }
            }
        }
    }
    std::printf("[ safe bound ] far and outlier scenes: %zu scenes, %d bounds (capped, loose and perturbed solves), %d "
                "finite; of the %d unperturbed, %d within 1e-3 f of the minimum\n",
                scenes.size(), bounds, finite, unperturbed, close);
    // The check has teeth: most solves give a bound, and many a tight one.
    EXPECT_GE(finite, bounds / 2);
    EXPECT_GE(close, unperturbed / 10);  // measured: 82 of 480 (caps 1-4 and stage 1 are loose)
}

TEST(SafeBound, LooseSdpTolerancesNeverCertifyAboveTheMinimum) {
    const std::vector<Hard> scenes = hardScenes(6);
    int certified = 0, runs = 0;
    for (const Hard& h : scenes) {
        for (double tol : {1e-6, 1e-5, 1e-4, 1e-3}) {
            detail::SdpOptions o;
            o.settings.tolerance = tol;
            o.settings.inaccurateTolerance = std::max(o.settings.inaccurateTolerance, tol);
            detail::SdpTriangulator sdp;
            const detail::Estimate e = sdp.solve(h.unit, h.local, o);
            ++runs;
            if (std::isfinite(e.residualLowerBound)) EXPECT_LE(e.residualLowerBound, h.fMin * (1.0 + 1e-12)) << h.stratum << " scene " << h.k << " tol " << tol;
            if (!e.exact) continue;
            ++certified;
            EXPECT_LE(e.residual, h.fMin * (1.0 + 2e-5) + 1e-13) << h.stratum << " scene " << h.k << " tol " << tol;
        }
    }
    std::printf("[ safe bound ] sdpTolerance 1e-6..1e-3: %d runs, %d certified\n", runs, certified);
    EXPECT_GT(certified, 0);
}

// The box of momentBounds() must hold the global minimizer z* (and every feasible point of the
// sublevel set {f <= f(x0)}, x0 included): |y_k(z*)| <= Ybar_k for every solver variable, with z*
// computed here from RelaxationFrame's definition (delta = (x - x0) / sigma, eta_i =
// (r0_i / |x - c_i| - 1) / tau).
TEST(SafeBound, TheMomentBoxHoldsTheMinimizersMoments) {
    const std::vector<fisheyetri_test::SceneDistribution> strata = fisheyetri_test::soundnessStrata();
    int checked = 0;
    double worstRatio = 0.0;  // max_k |y_k(z*)| / Ybar_k
    for (size_t which = 0; which < strata.size(); ++which) {
        for (int k = 0, got = 0; got < 12 && k < 100; ++k) {
            Hard h;
            if (!makeHard(k, strata[which], &h)) continue;
            ++got;
            const int n = h.unit.size();
            const detail::RelaxationFrame frame =
                detail::makeFrame(h.unit.rays, h.local, h.unit.minDistance, h.unit.maxDistance);
            for (bool sparse : {false, true}) {
                if (!sparse && n > 6) continue;
                const detail::MomentRelaxation rel(n, sparse, detail::SdpOptions::withBox(detail::CheiralityMultiplier::ETA));
                const Eigen::VectorXd box = rel.momentBounds(h.unit.rays, frame);
                for (const Eigen::Vector3d& x : {h.best, h.local}) {
                    if (!(detail::residual(h.unit.rays, x) <= frame.f0)) continue;
                    Eigen::VectorXd z(3 + n);
                    z.head<3>() = (x - frame.x0) / frame.sigma;
                    for (int i = 0; i < n; ++i) {
                        const double r0 = (frame.x0 - h.unit.rays.centers[i]).norm();
                        z[3 + i] = (r0 / (x - h.unit.rays.centers[i]).norm() - 1.0) / frame.tau;
                    }
                    const Eigen::VectorXd y = rel.momentsAt(z);
                    ++checked;
                    for (int v = 0; v < y.size(); ++v) {
                        EXPECT_LE(std::abs(y[v]), box[v]) << strata[which].name << " scene " << k << " variable " << v;
                        if (box[v] > 0.0) worstRatio = std::max(worstRatio, std::abs(y[v]) / box[v]);
                    }
                }
            }
        }
    }
    std::printf("[ safe bound ] moment box: %d minimizers and local points checked, max |y_k(z*)| / Ybar_k = %.3g\n",
                checked, worstRatio);
    EXPECT_GT(checked, 40);
}

// distanceBounds() through the other views' budget (a centre close to the point, inside the other
// views' cones): on the eight instances of the papers' outlier cells where it decides the
// certificate, for the levels F = 1.5 f* and 3 f* (the sublevel set of f* itself is the minimizer
// alone), every feasible point of {f <= F} found by sampling between each centre and the point
// lies within [dLow_i, dHigh_i] of every centre i, for the wide and the tight forms; and the bound
// is not vacuous (at F = f*, dLow > 1e-3 for the centre closest to the point).
TEST(SafeBound, TheDistanceBoundsOfACentreCloseToThePointHoldOnTheSublevelSet) {
    ft::SyntheticSettings s;
    s.numCameras = 4;
    s.imageNoise = 1.0;
    s.calibrationError = 1.0;
    s.outlier = true;
    s.seed = 77;
    std::mt19937_64 rng(4242);
    std::normal_distribution<double> N(0.0, 1.0);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    int inSublevel = 0;
    double closest = std::numeric_limits<double>::infinity();  // min over samples and views of |x - c_i| / dLow_i
    for (uint64_t k : {11, 66, 107, 134, 167, 188, 210, 217}) {
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        detail::Rays rays;
        detail::liftToRays(inst.cameras, inst.imagePoints, &rays);
        detail::PointProblem unit;
        ASSERT_TRUE(detail::makeProblem(rays, 1e-6, 1e6, &unit));
        const int n = unit.size();
        const Eigen::Vector3d x0 =
            detail::refineLocal(unit, detail::solveAlgebraic(unit, 1e-12).point, detail::LocalOptions()).point;
        const double f0 = detail::residual(unit.rays, x0);
        {
            std::vector<double> lo, hi;
            detail::distanceBounds(unit.rays, f0, unit.minDistance, unit.maxDistance, &lo, &hi, 1e-10);
            int near = 0;
            for (int i = 1; i < n; ++i)
                if ((x0 - unit.rays.centers[i]).norm() < (x0 - unit.rays.centers[near]).norm()) near = i;
            EXPECT_GT(lo[near], 1e-3) << "instance " << k << ": the near centre's bound is vacuous";
        }
        for (double level : {1.5, 3.0}) {
            const double F = level * f0;
            std::vector<double> lo, hi, loTight, hiTight;
            detail::distanceBounds(unit.rays, F, unit.minDistance, unit.maxDistance, &lo, &hi);
            detail::distanceBounds(unit.rays, F, unit.minDistance, unit.maxDistance, &loTight, &hiTight, 1e-10);
            const double theta = std::acos(std::max(-1.0, 1.0 - n * F));
            for (int i = 0; i < n; ++i) {
                // x = c_i + d v, d uniform in [0, 1.2 r0], v within the cone of {f <= F} about the
                // direction to x0 (half-angle acos(1 - n F)).
                const double r0 = (x0 - unit.rays.centers[i]).norm();
                const Eigen::Vector3d u0 = (x0 - unit.rays.centers[i]) / r0;
                for (int t = 0; t < 20000; ++t) {
                    const Eigen::Vector3d a = u0.cross(Eigen::Vector3d(N(rng), N(rng), N(rng))).normalized();
                    const double phi = theta * std::sqrt(U(rng));
                    const Eigen::Vector3d v = std::cos(phi) * u0 + std::sin(phi) * a;
                    const Eigen::Vector3d x = unit.rays.centers[i] + 1.2 * r0 * U(rng) * v;
                    if (!unit.isFeasible(x) || !(detail::residual(unit.rays, x) <= F)) continue;
                    ++inSublevel;
                    for (int j = 0; j < n; ++j) {
                        const double d = (x - unit.rays.centers[j]).norm();
                        if (j == i) closest = std::min(closest, d / lo[j]);
                        EXPECT_GE(d, std::max(lo[j], loTight[j])) << "instance " << k << " level " << level << " view " << j;
                        EXPECT_LE(d, std::min(hi[j], hiTight[j])) << "instance " << k << " level " << level << " view " << j;
                    }
                }
            }
        }
    }
    std::printf("[ safe bound ] near-centre distance bounds: %d sampled points of the sublevel sets, closest at %.3g dLow\n",
                inSublevel, closest);
    EXPECT_GT(inSublevel, 1000);
}

// The relaxation's stored data are rounded (MomentRelaxation::build() in floating point); the bound
// must hold for the exact data. Planted SDPs (exact integer data, known max (D) = b^T y*) are stored
// with every C, A and b entry moved by up to 2^-40 of its size, the moves' bounds given as the
// ProblemRadius: with it the bound of the stored data stays above the exact max (D) at every primal
// point; without it (the data taken as exact, as before) it falls below on most near-optimal ones,
// since C moved down under X*'s support lowers <C, X*> by more than the old round-off margins.
TEST(SafeBound, APlantedRelaxationStoredWithRoundedDataIsBoundedAboveItsExactOptimum) {
    int cases = 0, oldBelow = 0, near = 0;
    double worstGap = 0.0;
    for (uint64_t seed = 0; seed < 100; ++seed) {
        const Planted p = plant(seed + 7100);
        std::mt19937_64 rng(seed + 31);
        std::uniform_real_distribution<double> U(0.0, 1.0);
        const int m = p.problem.numConstraints(), B = p.problem.lpBlock();
        sdp::Problem stored = p.problem;
        detail::ProblemRadius radius;
        const auto move = [&](double value, double* r) {
            *r = std::ldexp(std::max(1.0, std::abs(value)), -40);
            return value + (2.0 * U(rng) - 1.0) * *r;
        };
        radius.C.resize(stored.C.size());
        for (size_t q = 0; q < stored.C.size(); ++q) {
            sdp::Entry& e = stored.C[q];
            // Down where X* lives (its diagonal): the worst case for a bound taking C as exact.
            radius.C[q] = std::ldexp(std::max(1.0, std::abs(e.value)), -40);
            const bool support = e.row == e.col && (e.block == B ? p.xLp[e.row] > 0.0 : p.X[e.block](e.row, e.row) > 1e-9);
            e.value = support ? e.value - radius.C[q] : move(e.value, &radius.C[q]);
        }
        radius.A.resize(m);
        radius.b.resize(m);
        for (int k = 0; k < m; ++k) {
            radius.A[k].resize(stored.A[k].size());
            for (size_t q = 0; q < stored.A[k].size(); ++q) stored.A[k][q].value = move(stored.A[k][q].value, &radius.A[k][q]);
            stored.b[k] = move(stored.b[k], &radius.b[k]);
        }
        const Eigen::VectorXd box = p.y.cwiseAbs();
        for (double eps : {0.0, 1e-12, 1e-6, 1e-2}) {
            for (int kind = 0; kind < 2; ++kind) {
                sdp::Solution sol;
                sol.X = p.X;
                sol.xLp = p.xLp;
                for (size_t j = 0; j < sol.X.size(); ++j) {
                    const int s = static_cast<int>(sol.X[j].rows());
                    if (kind == 0) sol.X[j] += eps * randomSymmetric(s, rng);
                    else sol.X[j] -= eps * Eigen::MatrixXd::Identity(s, s);
                }
                sol.y = p.y;
                for (bool repair : {true, false}) {
                    const double upper = detail::safeDualUpperBound(stored, sol, box, nullptr, nullptr, repair, &radius);
                    const double old = detail::safeDualUpperBound(stored, sol, box, nullptr, nullptr, repair);
                    ++cases;
                    ASSERT_FALSE(std::isnan(upper)) << "seed " << seed;
                    EXPECT_GE(static_cast<long double>(upper), p.value)
                        << "seed " << seed << " eps " << eps << " kind " << kind << " repair " << repair << ": the bound " << upper
                        << " is below the exact max (D) = " << static_cast<double>(p.value);
                    oldBelow += static_cast<long double>(old) < p.value;
                    if (eps == 0.0) {
                        ++near;
                        worstGap = std::max(worstGap, (upper - static_cast<double>(p.value)) / (1.0 + p.magnitude));
                    }
                }
            }
        }
    }
    std::printf("[ safe bound ] planted SDPs with rounded data: %d primal points, none below the exact max (D) (worst gap at X* "
                "%.2g relative); the data taken as exact: %d below it\n", cases, worstGap, oldBelow);
    EXPECT_GT(oldBelow, cases / 10);  // the planted rounding is adversarial: ignoring it fails
    EXPECT_LE(worstGap, 1e-6);        // and charging it stays tight
}

// The enclosures of relaxation/enclosed.hpp hold: random chains of +, -, *, / and max on doubles,
// each result's radius at least its distance to the same chain in __float128 (113-bit mantissa; its
// own rounding, ~2^-113 relative per step, is far below the radii, which take the double roundings
// exactly).
TEST(SafeBound, EnclosedArithmeticBoundsItsDistanceToTheExactValue) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    std::uniform_int_distribution<int> op(0, 4);
    int checked = 0;
    for (int chain = 0; chain < 2000; ++chain) {
        detail::Enclosed x(U(rng) * 3.0);
        __float128 exact = x.v;
        for (int step = 0; step < 12; ++step) {
            const double c = U(rng) * std::ldexp(1.0, static_cast<int>(U(rng) * 8.0));
            switch (op(rng)) {
                case 0: x = x + detail::Enclosed(c), exact = exact + c; break;
                case 1: x = x - detail::Enclosed(c), exact = exact - c; break;
                case 2: x = x * detail::Enclosed(c), exact = exact * c; break;
                case 3:
                    if (std::abs(c) > 1e-3) x = x / detail::Enclosed(c), exact = exact / c;
                    break;
                default: x = detail::maxWith(0.0, x), exact = (exact > 0 ? exact : __float128(0)); break;
            }
            const __float128 diff = exact - static_cast<__float128>(x.v);
            const __float128 distance = diff < 0 ? -diff : diff, size = exact < 0 ? -exact : exact;
            ++checked;
            // The reference's own rounding: 2^-113 relative per step.
            ASSERT_GE(static_cast<__float128>(x.r), distance - 1e-30 * size) << "chain " << chain << " step " << step << ": radius "
                                                                              << x.r << ", distance " << static_cast<double>(distance);
        }
    }
    std::printf("[ safe bound ] enclosed arithmetic: %d results, each within its radius\n", checked);
    EXPECT_GT(checked, 20000);
}
