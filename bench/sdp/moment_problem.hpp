// This file is part of the fisheyetri module.
// Random SDPs shaped like the degree-4 moment relaxation of multi-camera triangulation
// (Chesi, IEEE TAC 2014, eq. 16-22; Lasserre 2001), for benchmarking the embedded solver.
#ifndef FISHEYETRI_BENCH_SDP_MOMENT_PROBLEM_HPP
#define FISHEYETRI_BENCH_SDP_MOMENT_PROBLEM_HPP

#include "opencv2/fisheyetri/sdp.hpp"

namespace sdpbench {

/// A generated relaxation and what it was built from.
struct MomentProblem {
    cv::fisheyetri::sdp::Problem problem;  ///< (D) form: max b^T y, y = free moments
    int numMoments = 0;                    ///< moments of degree <= 4 (126, 210, 330)
    int numEliminated = 0;                 ///< moments removed by the degree-4 equalities
    double objectiveConstant = 0.0;        ///< relaxation value = b^T y + objectiveConstant
    double valueAtTruePoint = 0.0;         ///< h(z0): a lower bound of the relaxation value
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
MomentProblem makeMomentProblem(int nCameras, unsigned seed);

}  // namespace sdpbench

#endif  // FISHEYETRI_BENCH_SDP_MOMENT_PROBLEM_HPP
