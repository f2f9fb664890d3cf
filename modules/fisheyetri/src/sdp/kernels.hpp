// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Linear operators, Schur complement and step kernels of the interior-point solver.
#ifndef FISHEYETRI_SDP_KERNELS_HPP
#define FISHEYETRI_SDP_KERNELS_HPP

#include "workspace.hpp"

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

using Impl = Workspace::Impl;
using BlockMember = Mat PsdBlockWork::*;
using LpMember = Vec LpWork::*;

/// Copy the values of A (by slot), b and C into the workspace and scale them: A_k and b_k by
/// 1/||A_k||_F (row scaling), then b by 1/max(1, ||b||) and C by 1/max(1, ||C||_F).
void loadScaledData(const Problem& pb, bool scaling, Impl& w);

/// out_k = <A_k, Q> for the blocks' member @p q and the LP member @p qlp (Q may be unsymmetric:
/// only its symmetric part counts).
void applyA(const Impl& w, BlockMember q, LpMember qlp, Vec& out);

/// Blocks' member @p s = sum_k y_k A_k (dense symmetric), LP member @p slp likewise.
void applyAT(Impl& w, const Vec& y, BlockMember s, LpMember slp);

/// Schur complement M_kl = sum_j <A_k, P_j A_l Q_j> + sum_i a_ki a_li d_i into w.M (lower
/// triangle), by index sums over the sparse entries of each A_k (Helmberg-Rendl-Vanderbei-
/// Wolkowicz 1996 for HKM, P = X, Q = Z^{-1}; Todd-Toh-Tutuncu 1998 for NT, P = Q = W;
/// the element-wise formulas of Fujisawa-Kojima-Nakata 1997).
void assembleSchur(Impl& w);

// kSchurBatch, the number of constraints whose Schur columns assembleSchur() builds together, is
// declared in workspace.hpp (it sizes the workspace's Schur scratch).

/// min(cap, largest alpha with L L^T + alpha D psd), from the smallest eigenvalue of
/// S = L^{-1} D L^{-T}: Householder tridiagonalization of S, then Sturm-sequence bisection for
/// lambda_min (skipped when no eigenvalue lies below -1/cap); @p chol holds L. Scratch: bw.T3,
/// bw.tri, bw.triDiag, bw.triSub.
/// @p base = L L^T is the matrix the step starts from (X or Z); if base + cap D is positive
/// definite the cap is returned at once. Scratch also bw.cholStep.
double maxStepPsd(PsdBlockWork& bw, const Mat& base, const Mat& D, const Eigen::LLT<Mat>& chol,
                  double cap);

/// Largest alpha (infinity if unbounded) with x + alpha dx >= 0.
double maxStepLp(const Vec& x, const Vec& dx);

}  // namespace detail
}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv

#endif  // FISHEYETRI_SDP_KERNELS_HPP
