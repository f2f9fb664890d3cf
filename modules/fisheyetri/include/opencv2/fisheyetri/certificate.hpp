// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Exported optimality certificates (TriangulationParams::exportCertificates) and their check.
#ifndef OPENCV_FISHEYETRI_CERTIFICATE_HPP
#define OPENCV_FISHEYETRI_CERTIFICATE_HPP

#include <limits>
#include <vector>

#include <opencv2/core.hpp>

namespace cv {
namespace fisheyetri {

/** @brief What a verifier needs to re-check a certified point without the solver (certificate 1,
 * the Lagrangian dual of the bearing formulation, @cite Chesi2014 for the criterion).
 *
 * Data (world frame of the call): n centres c_i, n unit bearings w_i (the ones the solve used),
 * the point x, multipliers mu (n) and l (n x n, symmetric, zero diagonal), tau and lowerBound.
 * With d_ij = c_j - c_i and [d]_x the cross-product matrix, let L be the symmetric 3n x 3n matrix
 *   L_ii = (1 + mu_i) I_3,   L_ij = -l_ij [d_ij]_x  (i != j),
 * and for any u* in R^{3n} (the verifier's choice; u*_i = (x - c_i) / ||x - c_i|| is the natural one)
 *   Lag(u) = sum_i ||u_i - w_i||^2 / 2 + sum_i (mu_i / 2)(||u_i||^2 - 1) + sum_{i<j} l_ij det[u_i, u_j, d_ij],
 *   r = L u* - w (the gradient of Lag at u*; w stacks the w_i),
 *   B = (Lag(u*) - ||r||^2 / (2 tau)) / n.
 * The certificate is valid when
 *   (C1) tau > 0 and L - tau I is positive definite, and
 *   (C2) lowerBound <= B.
 * Then for every x' != c_i: mean_i ||u_i(x') - w_i||^2 / 2 >= lowerBound, u_i(x') the unit vector
 * along x' - c_i, i.e. f(x') = mean_i (1 - cos theta_i(x')) >= lowerBound for unit w_i (the
 * criterion, also behind the cameras). Proof: u_i(x') is feasible for the constraints ||u_i|| = 1
 * and det[u_i, u_j, d_ij] = 0 (x' - c_i, x' - c_j and d_ij are coplanar), on which Lag = n f; Lag is
 * quadratic with Hessian L >= tau I, so Lag(u) >= Lag(u*) + r.(u - u*) + tau ||u - u*||^2 / 2 >=
 * Lag(u*) - ||r||^2 / (2 tau) for every u. The certified optimality of `point` is the further
 * claim f(point) - lowerBound <= max(relTol f(point), absTol) (the library's certificate 1
 * tolerance: relTol 1e-9, absTol 1e-15).
 *
 * kind = 0: no certificate was exported (the point was not certified by certificate 1, or
 * TriangulationParams::exportCertificates is off; certificates 2 and 3 are not exported yet). */
struct CV_EXPORTS Certificate {
    int kind = 0;                    //!< the TriangulationResult::certifiedBy it proves (1), 0 none
    std::vector<Vec3d> centers;      //!< (n) c_i, world frame
    std::vector<Vec3d> bearings;     //!< (n) unit w_i, world frame
    Vec3d point = Vec3d::all(std::numeric_limits<double>::quiet_NaN());  //!< x, world frame
    std::vector<double> mu;          //!< (n) mu_i = cos theta_i(x) - 1 (exact: cos >= 1/2, Sterbenz)
    std::vector<double> l;           //!< (n x n) row-major, symmetric, zero diagonal
    double tau = 0.0;                //!< a proven lower bound of lambda_min(L)
    double lowerBound = -std::numeric_limits<double>::infinity();  //!< the bound on f it proves
};

/** @brief Re-checks a certificate in the library's rigorous arithmetic (certificate 1's
 * error-bounded decision, src/certificate.hpp): the bound of (C2) recomputed from the centres,
 * bearings, point and l (mu_i recomputed as cos theta_i(x) - 1 and compared), with tau proven for
 * L again (Gershgorin or a Cholesky whose backward error is bounded).
 * @param certificate a Certificate of kind 1.
 * @param lowerBound if not null, receives the recomputed bound (-inf when none follows).
 * @return true when mu matches, certificate.tau does not exceed the proven lambda_min bound and
 * certificate.lowerBound does not exceed the recomputed bound. False for kind 0 or malformed
 * certificates (wrong sizes, non-finite entries, l not symmetric or with a non-zero diagonal). */
CV_EXPORTS bool verifyCertificate(const Certificate& certificate, double* lowerBound = nullptr);

}  // namespace fisheyetri
}  // namespace cv

#endif
