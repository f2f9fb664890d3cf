// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The SOS / moment relaxation of Chesi (TAC 2014, eqs. 16-22) for the embedded SDP solver.
#ifndef FISHEYETRI_SRC_RELAXATION_MOMENT_RELAXATION_HPP
#define FISHEYETRI_SRC_RELAXATION_MOMENT_RELAXATION_HPP

#include <limits>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "sdp/sdp.hpp"
#include "monomials.hpp"
#include "../rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** The data of one point in the frame the relaxation is solved in.
 *
 * Rays are normalized (rig in a unit ball about the origin). The variables are re-centred at the
 * best local estimate x0 and scaled: z = (delta, eta) with
 *   x = x0 + sigma delta,   y_i = (1 + tau eta_i) / r0_i,   r0_i = ||x0 - c_i||,   sigma = tau s,
 * tau = sqrt(f(x0)) (clamped) and s = min_i r0_i, so that the optimum sits at |z| ~ 1 and the
 * objective f / tau^2 is ~ 1: the same SDP as the papers', far better conditioned. */
struct RelaxationFrame {
    Eigen::Vector3d x0 = Eigen::Vector3d::Zero();
    double tau = 1.0;
    double sigma = 1.0;
    double minDistance = 1e-6;  //!< eps (normalized frame)
    double maxDistance = 1e6;   //!< rho: ||x|| <= rho (normalized frame)
    /** Bounds dLow_i <= ||x - c_i|| <= dHigh_i valid on the sublevel set {f <= f(x0)} of the
     * feasible set (distanceBounds()); used by the box localizers. */
    std::vector<double> dLow, dHigh;
    /** The same bounds with a round-off margin of 1e-10 instead of 1e-6 and the lower bound divided
     * by max sin(gamma) (momentBounds() only: the box localizers keep the wider form they were
     * tuned with). */
    std::vector<double> dLowTight, dHighTight;
    /** f(x0) when x0 is feasible (the sublevel set the bounds hold on), else +inf. */
    double f0 = std::numeric_limits<double>::infinity();
};

/** Bounds on ||x - c_i|| over the feasible points with f(x) <= f0 (the only ones that matter for
 * the minimum when a feasible point with f = f0 is known).
 *
 * On that set every view's cosine is >= 1 - n f0 (the n terms 1 - cos_j >= 0 sum to n f <= n f0),
 * so x - c_i lies in the cone of half-angle theta = acos(1 - n f0) about w_i. For two views i, j
 * with baseline b = ||c_j - c_i||, the sine rule in the triangle (c_i, c_j, x) gives
 * ||x - c_i|| = b sin(beta) / sin(gamma), beta the angle at c_j, gamma the angle at x, with
 * gamma in [phi - 2 theta, phi + 2 theta] (phi = angle(w_i, w_j)) and beta within theta of the
 * angle between c_i - c_j and w_j; hence ||x - c_i|| <= b / sin(min(phi - 2 theta2, pi/2)) when
 * phi > 2 theta2, theta2 = acos(1 - n f0 / 2) >= (a_i + a_j) / 2 for the two views' angular
 * errors (1 - cos a_i + 1 - cos a_j <= n f0, 1 - cos convex on [0, pi/2]), and
 * ||x - c_i|| >= b min(sin(beta_lo), sin(beta_hi)) when that interval lies in (0, pi). Falls
 * back to eps and rho + ||c_i||. Then through a second view j, from its range [dLow_j, dHigh_j]
 * and the angle psi between x - c_j and c_i - c_j (within theta of its value at w_j):
 * ||x - c_i||^2 = (d - b cos psi)^2 + (b sin psi)^2, minimized and maximized over d and psi (two
 * passes). Then near a centre, through the other views' budget: within q < b_ij of c_i, view j's
 * error is at least angle(c_i - c_j, w_j) - asin(q / b_ij), and where the sum of the other views'
 * 1 - cos of those exceeds n f0 no point of the sublevel set is that close: dLow_i >= q (the largest
 * such q, by bisection). The last bound is the one of a centre close to the point and inside the
 * other views' cones, which the pair bounds leave at eps (the papers' outlier cells: moments up to
 * 1e16 and eight lost certificates before it, test/test_sdp_method.cpp).
 * A relative margin (default 1e-6) covers round-off. A relaxation with
 * these bounds bounds min f over the sublevel set, which is min f over the feasible set as long
 * as a feasible point with f = f0 exists. */
void distanceBounds(const Rays& rays, double f0, double minDistance, double maxDistance, std::vector<double>* dLow,
                    std::vector<double>* dHigh, double margin = 1e-6);  // margin < 1e-6: also b min sin(beta) / max sin(gamma)

/** The frame for rays and a local estimate x0 (tau from f(x0), clamped to [1e-8, 0.3]); the
 * distance bounds from distanceBounds() with f0 = f(x0) if x0 is feasible, else eps and rho's.
 * A `level` above f(x0) is used as f0 instead (the bounds then hold on the larger sublevel set
 * {f <= level}: SdpTriangulator's snapped data, sdp_method.hpp). */
RelaxationFrame makeFrame(const Rays& rays, const Eigen::Vector3d& x0, double minDistance, double maxDistance,
                          double level = -1.0);

/** r0 = ||x0 - c|| in double as sqrt((d0^2 + d1^2) + d2^2), d = fl(x0 - c) in this order: the
 * relaxation's r0_i (a parameter of the frame: exported certificates' verifiers recompute it so). */
double frameDistance(const Eigen::Vector3d& x0, const Eigen::Vector3d& c);

/** Degree of the SOS multipliers s_j of the cheirality constraints w_i.(x - c_i) >= 0. */
enum class CheiralityMultiplier {
    CONSTANT = 0,  //!< s_j >= 0 a scalar (the papers' lowest degree): one LP entry L(m_j) >= 0
    ETA = 1,       //!< s_j SOS over {1, eta}: localizing matrix L(m_j v v^T), v = (1, eta), no new moments
    FULL = 2       //!< s_j SOS over {1, delta, eta}: localizing matrix over (1, delta, eta), adds delta^3 moments
};

/** What the relaxation contains beyond the papers' lowest-degree one. */
struct RelaxationOptions {
    CheiralityMultiplier cheirality = CheiralityMultiplier::CONSTANT;
    /** Box localizers: the valid bound (y_i - 1/dHigh_i)(1/dLow_i - y_i) >= 0 (distanceBounds())
     * with an SOS multiplier over (1, delta): the localizing matrix L(b_i(z) v v^T), v = (1, delta),
     * uses only moments the moment matrix already has (eta_i^2 delta_k delta_l). It bounds the
     * moments eta_i^2 delta^2 that the lowest-degree relaxation leaves free, which is where it fails. */
    bool boxLocalizers = false;
    /** Ball rows: ||x - c_i||^2 <= dHigh_i^2 with constant multipliers (LP), which bound the
     * second moments of delta that the box localizers multiply. */
    bool ballRows = false;
};

/** Structure of the relaxation for n views, built once per (n, sparse, options) and reused.
 *
 * Moment (dual) form, which is the (D) side of the solver: y = the moments of degree <= 4 of z,
 * free; Z = the moment matrix over the Gram basis {1, delta, eta, eta_i delta_k} (the monomials of
 * degree <= 2 that the Newton polytope of p allows) and the scalars L(m_j) >= 0 of the 3n + 1
 * inequalities (constant multipliers s_j, the lowest degree, as in the paper); the equalities
 * L(l_i) = 0 (constant multipliers r_i) eliminate the first moment of eta_i. The (P) side is the
 * SOS / Gram form of eq. (22): X block 0 is the Gram matrix of p, the LP block the s_j, and
 * f_lower = tau^2 (o_0 - <C, X>).
 *
 * RelaxationOptions add localizing matrices (PSD blocks after the cliques' moment matrices, in
 * the order: cheirality localizers, box localizers), i.e. SOS multipliers of degree 2 for the
 * cheirality constraints and for the box constraints on y_i. Every localizer's moments are
 * registered at construction; with CheiralityMultiplier::CONSTANT / ETA and box localizers
 * there are no moments beyond those of the moment matrix.
 *
 * Dense: one clique with all 3 + n variables. Sparse (correlative sparsity): cliques
 * {delta, eta_i}, one moment matrix of size 15 per clique. */
class MomentRelaxation {
public:
    MomentRelaxation(int numViews, bool sparse, const RelaxationOptions& options = RelaxationOptions());

    int numViews() const { return n_; }
    bool sparse() const { return sparse_; }
    const RelaxationOptions& options() const { return options_; }
    int numMoments() const { return numMoments_; }  //!< including the constant moment 0
    int numVariables() const { return static_cast<int>(varOfMoment_.size()); }

    /** Fills `problem` for the point (values change, structure is fixed per relaxation); returns
     * the objective constant o_0 (scaled units: f / tau^2). Every coefficient is computed with its
     * rounding error bounded (Enclosed): `radius`, if not null, receives the bounds, so that
     * |A_exact - problem->A| <= radius->A entrywise (likewise C, b, o_0), the exact relaxation being
     * these formulas in real arithmetic on the double inputs (rays, the frame's x0, tau, sigma,
     * eps, rho, dLow, dHigh, and r0_i = frameDistance(x0, c_i)). The doubles are the plain
     * floating-point build's. */
    double build(const Rays& rays, const RelaxationFrame& frame, sdp::Problem* problem, ProblemRadius* radius = nullptr);

    /** A priori bounds Ybar_k >= |y_k(z)| for every solver variable k (the moment z^alpha_k) over
     * a box that holds every feasible point of the sublevel set {f <= f(x0)} (all feasible points
     * when x0 is not feasible), so the global minimizer:
     * - eta_i in [(r0_i / dHigh_i - 1) / tau, (r0_i / dLow_i - 1) / tau] (the box localizers' bounds);
     * - |delta_k| <= ||x - x0|| / sigma, and ||x - x0|| <= rho + ||x0||, and for every view i
     *   ||x - x0|| <= max(dHigh_i - r0_i, r0_i - dLow_i) + r0_i min(2, theta + angle(w_i, x0 - c_i)):
     *   x - c_i = d u with d in [dLow_i, dHigh_i] and angle(u, w_i) <= theta = acos(1 - n f0)
     *   (each of the n terms 1 - cos is at most n f0), and the chord |u - u0| is at most the angle.
     * Used by safeDualUpperBound(). */
    Eigen::VectorXd momentBounds(const Rays& rays, const RelaxationFrame& frame) const;

    /** The solver variables at the point z = (delta_0..2, eta_0..n-1): y_k = z^alpha_k, the
     * moments of the Dirac measure at z (what momentBounds() bounds; for tests). */
    Eigen::VectorXd momentsAt(const Eigen::VectorXd& z) const;

    /** Moments of the first-order monomials (delta_0..2, eta_0..n-1) from the solver's y. */
    Eigen::VectorXd firstMoments(const Eigen::VectorXd& y) const;

private:
    struct Clique {
        std::vector<int> vars;          // global variables, local order
        MonomialBasis basis;            // local monomials of degree <= 4
        std::vector<int> moment;        // local monomial -> global moment id (0 = constant, -1 = unused)
        std::vector<int> gram;          // local monomials of the moment (Gram) matrix
    };
    struct Localizer {                  // one inequality m_j >= 0
        int clique = 0;
        int row = -1;                   // constant multiplier: its row in the LP block
        int block = -1;                 // SOS multiplier: its PSD block (localizing matrix)
        std::vector<int> basis;         // SOS multiplier: local monomials of the localizing matrix
        std::vector<int> support;       // SOS multiplier: local monomials m_j may have
        bool box = false;               // a box localizer (its delta rows are scaled by tau)
        bool ball = false;              // a ball row: ||x - c_i|| <= dHigh_i (LP)
        int view = -1;                  // box / ball: its view
    };
    // An affine expression in the moments, accumulated per block entry.
    int addMoment(const std::vector<std::pair<int, int>>& monomial);
    void registerLocalizer(const Localizer& loc);  // adds the moments of its localizing matrix
    void recordStructure();
    void emit(sdp::Problem* problem, bool record, double tau, ProblemRadius* radius);
    int slot(int k, int block, int row, int col) const;

    int n_;
    bool sparse_;
    RelaxationOptions options_;
    std::vector<Clique> cliques_;
    std::vector<int> equalityClique_;               // l_i lives in clique equalityClique_[i]
    std::vector<Localizer> localizers_;             // 3n + 1 inequalities
    std::vector<int> etaMoment_;                    // global moment id of eta_i (eliminated)
    std::vector<int> firstMoment_;                  // global moment ids of delta_0..2, eta_i
    int numMoments_ = 0;
    std::vector<int> varOfMoment_;                  // solver variable k -> moment id
    std::vector<int> kOfMoment_;                    // moment id -> solver variable (-1: constant or eliminated)
    std::unordered_map<std::string, int> momentId_;
    std::vector<std::vector<std::pair<int, int>>> monomialOf_;  // moment id -> (global variable, exponent)

    // Per-point polynomials (local bases), filled by build().
    std::vector<PolynomialOf<Enclosed>> objective_;   // per clique, f / tau^2
    std::vector<PolynomialOf<Enclosed>> equality_;    // l_i (in its clique)
    std::vector<PolynomialOf<Enclosed>> inequality_;  // m_j (in its clique)
    std::vector<std::vector<Enclosed>> elimination_;  // per i: moment id -> coefficient (dense over moments), [0] = constant
    Enclosed objectiveConstant_;

    // Fixed emission layout: position -> slot in problem->A[k].
    std::unordered_map<unsigned long long, int> slotOf_;
    sdp::Problem layout_;                           // the recorded structure, copied into fresh problems
    bool recorded_ = false;
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
