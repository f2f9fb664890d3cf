// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// HKM and NT search directions and the Newton system solve through the Schur complement.
#include "direction.hpp"

#include <cmath>

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

namespace {

// Eigenvalues (ascending, in bw.eig) and eigenvectors (into V) of the symmetric A: Householder
// tridiagonalization, implicit QR on the tridiagonal matrix, V = Q V_tri (Golub-Van Loan 8.3).
// Done by hand because SelfAdjointEigenSolver::compute allocates a temporary for Q.
void symmetricEigen(PsdBlockWork& bw, const Mat& A, Mat& V) {
    if (bw.n == 1) {
        bw.triDiag[0] = A(0, 0);
        bw.eig.computeFromTridiagonal(bw.triDiag, bw.triSub, Eigen::ComputeEigenvectors);
        V.setIdentity();
        return;
    }
    bw.tri.compute(A);
    bw.triDiag = bw.tri.diagonal();
    bw.triSub = bw.tri.subDiagonal();
    bw.tri.matrixQ().evalTo(bw.T2, bw.hhWork);
    bw.eig.computeFromTridiagonal(bw.triDiag, bw.triSub, Eigen::ComputeEigenvectors);
    V.noalias() = bw.T2 * bw.eig.eigenvectors();
}

// NT scaling of one block (Todd-Toh-Tutuncu 1998): G, G^{-1}, s, and W = G G^T into P and Q.
void setNtScaling(PsdBlockWork& bw) {
    bw.T3 = bw.cholX.matrixL();                 // L
    bw.T2.noalias() = bw.Z * bw.T3;
    bw.T1.noalias() = bw.T3.transpose() * bw.T2;  // L^T Z L
    Mat& V = bw.GntInv;
    symmetricEigen(bw, bw.T1, V);
    for (int i = 0; i < bw.n; ++i) bw.sigma[i] = std::sqrt(std::max(bw.eig.eigenvalues()[i], 0.0));
    bw.Gnt.noalias() = bw.T3 * V;
    bw.T2 = V;
    bw.cholX.matrixU().solveInPlace(bw.T2);     // L^{-T} V
    for (int i = 0; i < bw.n; ++i) {
        const double r = std::sqrt(bw.sigma[i]);
        bw.Gnt.col(i) /= r;
        bw.T2.col(i) *= r;
    }
    bw.GntInv = bw.T2.transpose();
    bw.P.noalias() = bw.Gnt * bw.Gnt.transpose();
    bw.Q = bw.P;
}

}  // namespace

void setOperators(Impl& w, Direction dir) {
    for (PsdBlockWork& bw : w.blocks) {
        if (dir == Direction::NT) {
            setNtScaling(bw);
        } else {
            bw.P = bw.X;
            bw.Q = bw.Zinv;
        }
        bw.T1.noalias() = bw.Rd * bw.Q;
        bw.PRdQ.noalias() = bw.P * bw.T1;
    }
    w.lp.d = w.lp.x.cwiseQuotient(w.lp.z);
    w.lp.prdq = w.lp.d.cwiseProduct(w.lp.rd);
}

void setPredictorRhs(Impl& w) {
    for (PsdBlockWork& bw : w.blocks) bw.K = -bw.X;
    w.lp.k = -w.lp.x;
}

void setCorrectorRhs(Impl& w, Direction dir, double sigmaMu) {
    for (PsdBlockWork& bw : w.blocks) {
        if (dir == Direction::NT) {
            bw.T2.noalias() = bw.dXa * bw.GntInv.transpose();
            bw.T1.noalias() = bw.GntInv * bw.T2;     // dXa~
            bw.T2.noalias() = bw.dZa * bw.Gnt;
            bw.T3.noalias() = bw.Gnt.transpose() * bw.T2;  // dZa~
            bw.K.noalias() = bw.T1 * bw.T3;
            for (int c = 0; c < bw.n; ++c)
                for (int r = 0; r < bw.n; ++r) {
                    double v = -0.5 * (bw.K(r, c) + bw.K(c, r));
                    if (r == c) v += sigmaMu - bw.sigma[r] * bw.sigma[r];
                    bw.T1(r, c) = 2.0 * v / (bw.sigma[r] + bw.sigma[c]);
                }
            bw.T2.noalias() = bw.T1 * bw.Gnt.transpose();
            bw.K.noalias() = bw.Gnt * bw.T2;
        } else {
            bw.T1.noalias() = -bw.dXa * bw.dZa;
            bw.T1.diagonal().array() += sigmaMu;
            bw.T2.noalias() = bw.T1 * bw.Zinv;
            bw.K = 0.5 * (bw.T2 + bw.T2.transpose()) - bw.X;
        }
    }
    w.lp.k = (sigmaMu - w.lp.dxa.cwiseProduct(w.lp.dza).array()).matrix().cwiseQuotient(w.lp.z) -
             w.lp.x;
}

void solveNewton(Impl& w, BlockMember dX, BlockMember dZ, Vec& dy, LpMember dx, LpMember dz) {
    for (PsdBlockWork& bw : w.blocks) bw.T1 = bw.K - bw.PRdQ;
    w.lp.*dx = w.lp.k - w.lp.prdq;
    applyA(w, &PsdBlockWork::T1, dx, w.rhs);
    w.rhs = w.rp - w.rhs;
    dy = w.rhs;
    w.cholM.solveInPlace(dy);
    applyAT(w, dy, dZ, dz);
    for (PsdBlockWork& bw : w.blocks) {
        Mat& DZ = bw.*dZ;
        DZ = bw.Rd - DZ;
        bw.T2.noalias() = DZ * bw.Q;
        bw.T3.noalias() = bw.P * bw.T2;
        bw.*dX = bw.K - 0.5 * (bw.T3 + bw.T3.transpose());
    }
    w.lp.*dz = w.lp.rd - w.lp.*dz;
    w.lp.*dx = w.lp.k - w.lp.d.cwiseProduct(w.lp.*dz);

    // One step of iterative refinement on the whole Newton system: the explicitly formed Schur
    // complement carries rounding errors of order eps ||P|| ||Q|| that grow as mu -> 0, so the
    // residual e = rp - A(dX) is measured with the operator itself and removed by
    // dy += M^{-1} e, dZ -= A^T(M^{-1} e), dX += sym(P A^T(M^{-1} e) Q).
    applyA(w, dX, dx, w.tmp);
    w.tmp = w.rp - w.tmp;
    w.cholM.solveInPlace(w.tmp);
    dy += w.tmp;
    applyAT(w, w.tmp, &PsdBlockWork::T1, &LpWork::prdqCorr);
    for (PsdBlockWork& bw : w.blocks) {
        bw.*dZ -= bw.T1;
        bw.T2.noalias() = bw.T1 * bw.Q;
        bw.T3.noalias() = bw.P * bw.T2;
        bw.*dX += 0.5 * (bw.T3 + bw.T3.transpose());
    }
    w.lp.*dz -= w.lp.prdqCorr;
    w.lp.*dx += w.lp.d.cwiseProduct(w.lp.prdqCorr);
}

}  // namespace detail
}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv
