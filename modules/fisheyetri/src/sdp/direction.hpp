// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Search directions (HKM, NT) of the Mehrotra predictor-corrector method.
#ifndef FISHEYETRI_SDP_DIRECTION_HPP
#define FISHEYETRI_SDP_DIRECTION_HPP

#include "kernels.hpp"

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

/// Schur operator factors of every block from the current iterate (cholX, cholZ, Zinv ready):
/// HKM (Helmberg-Rendl-Vanderbei-Wolkowicz 1996): P = X, Q = Z^{-1};
/// NT (Todd-Toh-Tutuncu 1998, sec. 3): X = L L^T, L^T Z L = V diag(s^2) V^T, G = L V diag(s)^{-1/2},
/// W = G G^T (so W Z W = X, G^{-1} X G^{-T} = G^T Z G = diag(s)), P = Q = W.
/// LP block: d = x / z. Also computes P Rd Q (needs Rd).
void setOperators(Impl& w, Direction dir);

/// Predictor right-hand side of the linearized complementarity: K = -X, k = -x.
void setPredictorRhs(Impl& w);

/// Corrector right-hand side with centering sigma*mu and Mehrotra's second-order term:
/// HKM: K = (sigma mu I - dXa dZa) Z^{-1} - X (symmetrized);
/// NT: K = G L_s^{-1}(sigma mu I - diag(s)^2 - sym(dXa~ dZa~)) G^T, dXa~ = G^{-1} dXa G^{-T},
/// dZa~ = G^T dZa G, L_s^{-1}(R)_ij = 2 R_ij / (s_i + s_j) (Todd-Toh-Tutuncu 1998).
/// LP: k = (sigma mu - dxa dza) / z - x.
void setCorrectorRhs(Impl& w, Direction dir, double sigmaMu);

/// Solve the Newton system  A(dX) = rp, A^T dy + dZ = Rd, dX + sym(P dZ Q) = K  by the Schur
/// complement M dy = rp - A(K - P Rd Q) (factor in w.cholM), dX projected onto A(dX) = rp with
/// the Gram factor w.cholAAt,
/// then dZ = Rd - A^T dy, dX = K - sym(P dZ Q). Results go to the given members.
void solveNewton(Impl& w, BlockMember dX, BlockMember dZ, Vec& dy, LpMember dx, LpMember dz);

}  // namespace detail
}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv

#endif  // FISHEYETRI_SDP_DIRECTION_HPP
