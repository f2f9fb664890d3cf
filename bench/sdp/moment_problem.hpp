// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Random SDPs shaped like the degree-4 moment relaxation of multi-camera triangulation
// (Chesi, IEEE TAC 2014, eq. 16-22; Lasserre 2001), for benchmarking the embedded solver.
#ifndef FISHEYETRI_BENCH_SDP_MOMENT_PROBLEM_HPP
#define FISHEYETRI_BENCH_SDP_MOMENT_PROBLEM_HPP

#include "sdp/sdp.hpp"

namespace sdpbench {

/// Coordinates in which the relaxation is written (both give the same SDP shape).
enum class Conditioning {
    /// The paper's raw coordinates z = (x, y_1..y_n): cameras on a radius-4 sphere, eps = 0.1,
    /// rho = 10, y bound n / eps^2. Badly conditioned and degenerate (an IPM stress test).
    Raw,
    /// As the product solves it (relaxation/moment_relaxation.cpp): normalized frame
    /// (centres in the unit ball), variables re-centred at a noisy estimate xhat and scaled,
    /// x = xhat + sigma delta, y_i = (1 + tau eta_i) / |xhat - c_i|, tau = sqrt(f(xhat)),
    /// sigma = tau min_i |xhat - c_i|; every g_j and l_i scaled to a largest coefficient of 1,
    /// objective (h - h(xhat)) / tau^2. An affine change of variables: same monomials, blocks
    /// and constraints as Raw.
    Normalized
};

/// A generated relaxation and what it was built from.
struct MomentProblem {
    cv::fisheyetri::sdp::Problem problem;  ///< (D) form: max b^T y, y = free moments
    int numMoments = 0;                    ///< moments of degree <= 4 (126, 210, 330)
    int numEliminated = 0;                 ///< moments removed by the degree-4 equalities
    /// Relaxation value of the posed objective = b^T y + objectiveConstant; the bound on h is
    /// objectiveOffset + objectiveScale * (b^T y + objectiveConstant).
    double objectiveConstant = 0.0;
    double objectiveOffset = 0.0;          ///< h(xhat) (Normalized), 0 (Raw)
    double objectiveScale = 1.0;           ///< tau^2 (Normalized), 1 (Raw)
    double valueAtTruePoint = 0.0;         ///< posed objective at the true point: a lower bound of the relaxation value
};

/**
 * @brief Moment relaxation for @p nCameras cameras in z = (x, y_1..y_n) in R^{n+3}.
 *
 * Random cameras (centres c_i, rotations O_i) look at a random point x0; the measured bearings
 * a_i are the true ones plus noise. Constraints of the paper: l_i(z) = y_i^2 |x - c_i|^2 - 1 = 0
 * (degree 4, each eliminates one moment), and localizing blocks of size n+4 for y_i >= 0,
 * e3^T O_i^T (x - c_i) >= 0, |x - c_i|^2 >= eps^2, rho^2 - |x|^2 >= 0, plus the redundant
 * n / eps^2 - sum y_i^2 >= 0 that makes the feasible set visibly compact. Objective
 * h(z) = (1/n) sum_i y_i (O_i^T (x - c_i))^T a_i. The moments of z0 = (x0, 1/|x0 - c_i|) are
 * feasible.
 */
MomentProblem makeMomentProblem(int nCameras, unsigned seed,
                                Conditioning conditioning = Conditioning::Raw);

}  // namespace sdpbench

#endif  // FISHEYETRI_BENCH_SDP_MOMENT_PROBLEM_HPP
