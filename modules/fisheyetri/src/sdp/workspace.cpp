// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Sizing of the solver workspace: every buffer a solve touches is allocated here.
#include "workspace.hpp"

#include <algorithm>

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

void PsdBlockWork::resize(int size) {
    n = size;
    for (Mat* m : {&C, &X, &Z, &Xprev, &Zprev, &Xbest, &Zbest, &Zinv, &P, &Q, &Rd, &PRdQ, &dX, &dZ, &dXa, &dZa,
                   &K, &T1, &T2, &T3, &G, &Ak, &Gnt, &GntInv})
        m->setZero(size, size);
    sigma.setZero(size);
    // Sized by a factorization, not by assigning LLT(size): that constructor leaves its info
    // field uninitialized, and the move assignment reads it (undefined behaviour, UBSan).
    for (Eigen::LLT<Mat>* llt : {&cholX, &cholZ, &cholStep}) llt->compute(Mat::Identity(size, size));
    eig = Eigen::SelfAdjointEigenSolver<Mat>(size);
    tri = Eigen::Tridiagonalization<Mat>(size);
    triDiag.setZero(size);
    triSub.setZero(size > 1 ? size - 1 : 0);
    hhWork.setZero(size);
    // Run each factorization once so that all their internal buffers exist.
    Mat id = Mat::Identity(size, size);
    cholX.compute(id);
    cholZ.compute(id);
    cholStep.compute(id);
    eig.compute(id, Eigen::ComputeEigenvectors);
    eig.compute(id, Eigen::EigenvaluesOnly);
    tri.compute(id);
}

void LpWork::resize(int size) {
    n = size;
    for (Vec* v : {&c, &x, &z, &xprev, &zprev, &xbest, &zbest, &rd, &prdq, &prdqCorr, &dx, &dz, &dxa, &dza, &k, &d})
        v->setZero(size);
}

}  // namespace detail

void Workspace::Impl::setup(const Problem& pb) {
    s.build(pb);
    values.assign(s.numSlots, 0.0);
    schurValues.assign(s.numSlots, 0.0);
    blocks.resize(s.psdSizes.size());
    totalDim = s.lpSize;
    for (size_t j = 0; j < blocks.size(); ++j) {
        blocks[j].resize(s.psdSizes[j]);
        totalDim += s.psdSizes[j];
    }
    lp.resize(s.lpSize);
    lp.colVal.setZero(static_cast<Eigen::Index>(s.lp.colCon.size()));
    const int m = s.m;
    for (detail::Vec* v : {&b, &rowScale, &y, &y_prev, &y_best, &dy, &dya, &rp, &rhs, &tmp, &schurDiag}) v->setZero(m);
    M.setZero(m, m);
    size_t maxEntries = 0;
    for (const detail::PsdBlockPattern& bp : s.blocks) maxEntries = std::max(maxEntries, bp.row.size());
    schurH.assign(maxEntries * detail::kSchurBatch, 0.0);
    size_t schurSmallSize = 0;
    for (size_t j = 0; j < blocks.size(); ++j) {
        const detail::PsdBlockPattern& bp = s.blocks[j];
        const int N = bp.small ? bp.n * (bp.n + 1) / 2 : 0;
        const int nc = bp.small ? static_cast<int>(bp.cons.size()) : 0;
        blocks[j].Kpos.setZero(N, N);
        blocks[j].Tpos.setZero(N, nc);
        blocks[j].TposT.setZero(nc, N);
        schurSmallSize = std::max(schurSmallSize, static_cast<size_t>(nc) * nc);
    }
    schurSmall.assign(schurSmallSize, 0.0);
    cholM.compute(detail::Mat::Identity(m, m));  // sizes it (see PsdBlockWork::resize)
}

Workspace::Workspace() = default;
Workspace::~Workspace() = default;
Workspace::Workspace(Workspace&&) noexcept = default;
Workspace& Workspace::operator=(Workspace&&) noexcept = default;

void Workspace::setup(const Problem& problem) {
    auto impl = std::make_unique<Impl>();
    impl->setup(problem);
    impl_ = std::move(impl);
}

bool Workspace::matches(const Problem& problem) const {
    return impl_ && impl_->s.matches(problem);
}

bool Workspace::isSetUp() const { return static_cast<bool>(impl_); }

}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv
