// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Pre-sized memory of the interior-point solver (Workspace::Impl).
#ifndef FISHEYETRI_SDP_WORKSPACE_HPP
#define FISHEYETRI_SDP_WORKSPACE_HPP

#include "problem.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <vector>

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

/// Number of constraints whose Schur columns assembleSchur() (kernels.hpp) builds together; the
/// workspace sizes its Schur scratch (Workspace::Impl::schurH) by it.
constexpr int kSchurBatch = 8;

/// Dense state and scratch of one PSD block.
struct PsdBlockWork {
    int n = 0;
    Mat C;                   ///< scaled objective block
    Mat X, Z;                ///< current iterate
    Mat Xprev, Zprev;        ///< last accepted iterate (fallback on breakdown)
    Mat Xbest, Zbest;        ///< iterate with the smallest max(pres, dres, gap) so far
    Mat Zinv;                ///< Z^{-1}
    Mat P, Q;                ///< Schur operator factors: G = P A Q (HKM: X, Z^{-1}; NT: W, W)
    Mat Rd;                  ///< dual residual C - Z - A^T y
    Mat PRdQ;                ///< P Rd Q
    Mat dX, dZ, dXa, dZa;    ///< corrector and predictor directions
    Mat K;                   ///< right-hand side of the linearized complementarity
    Mat T1, T2, T3;          ///< scratch
    Mat G;                   ///< Schur scratch G = P A_k Q
    Mat Ak;                  ///< dense scratch copy of one A_k (dense Schur path)
    Mat Kpos;                ///< small-block Schur path: position kernel (N x N, N = n(n+1)/2)
    Mat Tpos, TposT;         ///< small-block Schur path: Kpos A (N x nc) and its transpose
    Mat Gnt, GntInv;         ///< NT scaling G and G^{-1} (W = G G^T)
    Vec sigma;               ///< NT scaled eigenvalues (G^{-1} X G^{-T} = diag(sigma))
    Eigen::LLT<Mat> cholX, cholZ;
    Eigen::LLT<Mat> cholStep;  ///< scratch of maxStepPsd (positive definiteness at the cap)
    Eigen::SelfAdjointEigenSolver<Mat> eig;
    Eigen::Tridiagonalization<Mat> tri;  ///< NT: eigenvectors without Eigen's internal temporary
    Vec triDiag, triSub, hhWork;

    void resize(int size);
};

/// Dense state and scratch of the LP block.
struct LpWork {
    int n = 0;
    Vec c, x, z, xprev, zprev, xbest, zbest, rd, prdq, prdqCorr, dx, dz, dxa, dza, k, d;
    Vec colVal;  ///< constraint values in column order (LP Schur step)
    void resize(int size);
};

}  // namespace detail

/// Everything a solve needs, sized by setup().
struct Workspace::Impl {
    detail::Structure s;
    std::vector<double> values;            ///< scaled constraint values by slot
    std::vector<double> schurValues;       ///< values, halved on diagonals (for <A, G + G^T>)
    std::vector<detail::PsdBlockWork> blocks;
    detail::LpWork lp;
    detail::Vec b;                         ///< scaled right-hand side
    detail::Vec rowScale;                  ///< A_k(user) = rowScale[k] * A_k(scaled)
    detail::Vec y, y_prev, y_best, dy, dya, rp, rhs, tmp;
    detail::Mat M;                         ///< Schur complement (lower triangle)
    detail::Vec schurDiag;                 ///< diagonal of the Schur complement before the ridge
    std::vector<double> schurSmall;        ///< Schur scratch of the small-block path (nc x nc)
    std::vector<double> schurH;            ///< Schur scratch: gathered (G + G^T) values, kSchurBatch per entry
    Eigen::LLT<detail::Mat> cholM;
    double scaleB = 1.0, scaleC = 1.0;     ///< X(user) = scaleB X, (y, Z)(user) = scaleC (y, Z)
    double normB = 0.0, normC = 0.0;       ///< norms of the user's b and C
    int totalDim = 0;                      ///< sum of block sizes (the barrier parameter nu)

    void setup(const Problem& pb);
};

}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv

#endif  // FISHEYETRI_SDP_WORKSPACE_HPP
