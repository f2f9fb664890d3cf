// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Feasibility of an intersection of view cones {x : angle(w_i, x - c_i) <= tau}: the margin SDP
// and the checks of its witness and of its Farkas certificate (see cone_feasibility.hpp).
#include "cone_feasibility.hpp"

#include "cone_barrier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

// One view's arrow map L(d) = [[s, 0, u], [0, s, v], [u, v, s]], s = sin(tau) w.d,
// u = cos(tau) a.d, v = cos(tau) b.d, as sparse entries of block `block` scaled by `sign`.
void arrowEntries(int block, const Eigen::Vector3d& w, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  double sinTau, double cosTau, const Eigen::Vector3d& d, double sign, std::vector<sdp::Entry>* out) {
    const double s = sign * sinTau * w.dot(d), u = sign * cosTau * a.dot(d), v = sign * cosTau * b.dot(d);
    out->push_back({block, 0, 0, s});
    out->push_back({block, 1, 1, s});
    out->push_back({block, 2, 2, s});
    out->push_back({block, 0, 2, u});
    out->push_back({block, 1, 2, v});
}

// The adjoint of the arrow map: <L(d), Y> = L*(Y).d.
Eigen::Vector3d arrowAdjoint(const Eigen::Matrix3d& Y, const Eigen::Vector3d& w, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, double sinTau, double cosTau) {
    return sinTau * Y.trace() * w + 2.0 * cosTau * Y(0, 2) * a + 2.0 * cosTau * Y(1, 2) * b;
}

// Y projected onto the PSD cone (negative eigenvalues clipped): a valid multiplier whatever the
// solver's accuracy.
Eigen::Matrix3d psdPart(const Eigen::Matrix3d& Y) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (Y + Y.transpose()));
    const Eigen::Vector3d lambda = es.eigenvalues().cwiseMax(0.0);
    return es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
}

// Checks the Farkas certificate (Y_i over the views of `views`, mu >= 0) for those views alone:
// true when nu + ||r|| B < 0 (see the header), i.e. their cones have no common point.
bool certifies(const Rays& rays, const std::vector<int>& views, const std::vector<Eigen::Matrix3d>& Y, double mu,
               double sinTau, double cosTau) {
    Eigen::Vector4d g = Eigen::Vector4d::Zero(), h = Eigen::Vector4d::Zero();
    double maxSpread = 0.0, minCentre = std::numeric_limits<double>::infinity(), scale = 0.0;
    for (size_t k = 0; k < views.size(); ++k) {
        const int i = views[k];
        const Eigen::Vector3d& w = rays.bearings[i];
        const Eigen::Vector3d& c = rays.centers[i];
        Eigen::Vector3d a, b;
        orthonormalPair(w, &a, &b);
        const Eigen::Vector3d gi = arrowAdjoint(Y[k], w, a, b, sinTau, cosTau);
        g.head<3>() += gi;
        g(3) -= gi.dot(c);  // d_i = X - lambda c_i
        h.head<3>() += w;
        h(3) -= w.dot(c);
        scale += Y[k].trace();
        minCentre = std::min(minCentre, c.norm());
        for (size_t l = 0; l < k; ++l) maxSpread = std::max(maxSpread, (c - rays.centers[views[l]]).norm());
    }
    g(3) += mu;
    if (!(maxSpread > 0.0) || !(scale > 0.0) || !g.allFinite()) return false;
    const double nu = g.dot(h) / h.squaredNorm();
    const double r = (g - nu * h).norm();
    const double lambdaMax = 1.0 / (cosTau * maxSpread);
    const double xMax = 1.0 / cosTau + lambdaMax * minCentre;
    const double B = std::hypot(xMax, lambdaMax);
    // A margin far above rounding (the sums are O(scale)).
    return nu + r * B < -1e-9 * scale;
}

}  // namespace

ConeWorkspace::ConeWorkspace() {
    settings.maxIterations = 60;
    // The verdict rests on the checks of the witness and of the certificate, not on the solver's
    // tolerance; 1e-7 decides the protocol's sets as 1e-9 does, in fewer iterations.
    settings.tolerance = 1e-7;
}

ConeFeasibility coneFeasibilitySdp(const Rays& rays, uint64_t mask, double tau, ConeWorkspace* ws, bool smallCore) {
    ConeFeasibility out;
    std::vector<int> views;
    for (int i = 0; i < rays.size() && i < 64; ++i)
        if (mask >> i & 1u) views.push_back(i);
    const int m = static_cast<int>(views.size());
    if (m < 2) return out;
    const double sinTau = std::sin(tau), cosTau = std::cos(tau);

    // The normalization h.(X, lambda) = 1 solved for X: X = W (1 + lambda beta) / |W|^2 + N z.
    Eigen::Vector3d W = Eigen::Vector3d::Zero();
    double beta = 0.0;
    for (int i : views) W += rays.bearings[i], beta += rays.bearings[i].dot(rays.centers[i]);
    const double W2 = W.squaredNorm();
    if (!(W2 > 1e-6 * m * m)) return out;  // bearings that nearly cancel: not decided here
    Eigen::Vector3d n1, n2;
    orthonormalPair(W / std::sqrt(W2), &n1, &n2);
    const Eigen::Vector3d e = W / W2;

    // Variables y = (z1, z2, lambda, gamma); block i: arrow_i(d_i(y)) - gamma I >= 0; LP: lambda >= 0.
    sdp::Problem& pb = ws->problem;
    pb.psdBlockSizes.assign(m, 3);
    pb.lpSize = 1;
    pb.C.clear();
    pb.A.assign(4, {});
    pb.b = Eigen::Vector4d(0.0, 0.0, 0.0, 1.0);
    for (int k = 0; k < m; ++k) {
        const int i = views[k];
        const Eigen::Vector3d& w = rays.bearings[i];
        Eigen::Vector3d a, b;
        orthonormalPair(w, &a, &b);
        const Eigen::Vector3d f = W * (beta / W2) - rays.centers[i];
        arrowEntries(k, w, a, b, sinTau, cosTau, e, 1.0, &pb.C);
        arrowEntries(k, w, a, b, sinTau, cosTau, n1, -1.0, &pb.A[0]);
        arrowEntries(k, w, a, b, sinTau, cosTau, n2, -1.0, &pb.A[1]);
        arrowEntries(k, w, a, b, sinTau, cosTau, f, -1.0, &pb.A[2]);
        for (int r = 0; r < 3; ++r) pb.A[3].push_back({k, r, r, 1.0});
    }
    pb.A[2].push_back({m, 0, 0, -1.0});

    sdp::Info info;
    try {
        if (static_cast<int>(ws->workspaces.size()) <= m) ws->workspaces.resize(m + 1);
        info = sdp::solve(pb, ws->settings, ws->workspaces[m], &ws->solution);
    } catch (const std::exception&) {
        return out;  // non-finite data: not decided
    }
    out.iterations = info.iterations;
    const sdp::Solution& sol = ws->solution;
    if (sol.y.size() != 4 || !sol.y.allFinite()) return out;

    // A witness: the max-margin point, checked directly.
    const double lambda = sol.y(2), gamma = sol.y(3);
    if (gamma > 0.0 && lambda > 0.0) {
        const Eigen::Vector3d X = W * ((1.0 + lambda * beta) / W2) + sol.y(0) * n1 + sol.y(1) * n2;
        const Eigen::Vector3d x = X / lambda;
        bool all = x.allFinite();
        for (int i : views)
            if (all) all = angularError(rays.centers[i], rays.bearings[i], x) <= tau;
        if (all) {
            out.verdict = CONES_FEASIBLE;
            out.witness = x;
            return out;
        }
    }
    if (static_cast<int>(sol.X.size()) != m || sol.xLp.size() != 1) return out;
    // The Farkas certificate, checked for the whole set, then for its support alone.
    std::vector<Eigen::Matrix3d> Y(m);
    double total = 0.0;
    for (int k = 0; k < m; ++k) {
        Y[k] = psdPart(sol.X[k]);
        total += Y[k].trace();
    }
    const double mu = std::max(0.0, sol.xLp(0));
    if (!certifies(rays, views, Y, mu, sinTau, cosTau)) return out;
    out.verdict = CONES_INFEASIBLE;
    out.core = mask;
    for (double level : {1e-6, 1e-9}) {
        std::vector<int> support;
        std::vector<Eigen::Matrix3d> Ys;
        uint64_t core = 0;
        for (int k = 0; k < m; ++k)
            if (Y[k].trace() > level * total) {
                support.push_back(views[k]);
                Ys.push_back(Y[k]);
                core |= uint64_t(1) << views[k];
            }
        if (support.size() >= 2 && support.size() < views.size() && certifies(rays, support, Ys, mu, sinTau, cosTau)) {
            out.core = core;
            break;
        }
    }
    if (smallCore && __builtin_popcountll(out.core) > 4) {
        std::vector<int> order(m);
        for (int k = 0; k < m; ++k) order[k] = k;
        std::partial_sort(order.begin(), order.begin() + 4, order.end(),
                          [&Y](int a, int b) { return Y[a].trace() > Y[b].trace(); });
        uint64_t four = 0;
        for (int k = 0; k < 4; ++k) four |= uint64_t(1) << views[order[k]];
        const int iterations = out.iterations;
        const ConeFeasibility sub = coneFeasibilitySdp(rays, four, tau, ws, false);
        out.iterations = iterations + sub.iterations;
        if (sub.verdict == CONES_INFEASIBLE) out.core = sub.core;
    }
    return out;
}

ConeFeasibility coneFeasibility(const Rays& rays, uint64_t mask, double tau, ConeWorkspace* ws, bool smallCore) {
    ConeFeasibility out = coneFeasibilityBarrier(rays, mask, tau, smallCore);
    if (out.verdict != CONES_UNKNOWN) return out;
    const int iterations = out.iterations;
    out = coneFeasibilitySdp(rays, mask, tau, ws, smallCore);
    out.iterations += iterations;
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
