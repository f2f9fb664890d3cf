// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The margin SOCP of a set of view cones by a four-variable barrier method, with its checked
// witness or Farkas certificate (see cone_barrier.hpp).
#include "cone_barrier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

constexpr int kMaxViews = 64;

// The set's data: s_i(p, gamma) = G_i p + s0_i - gamma e_0, p = (z1, z2, lambda).
struct Cones {
    int m = 0;
    int views[kMaxViews];
    Eigen::Matrix3d G[kMaxViews];
    Eigen::Vector3d s0[kMaxViews];
    Eigen::Vector3d a[kMaxViews], b[kMaxViews];
    Eigen::Vector3d W, e, n1, n2;
    double W2 = 0.0, beta = 0.0, sinTau = 0.0, cosTau = 0.0;

    Eigen::Vector3d pointX(const Eigen::Vector3d& p) const { return e * (1.0 + p(2) * beta) + p(0) * n1 + p(1) * n2; }
};

// The barrier -t gamma - sum_i log q_i - log lambda; +inf outside the interior.
double barrier(const Cones& c, const Eigen::Vector3d& p, double gamma, double t) {
    if (!(p(2) > 0.0)) return std::numeric_limits<double>::infinity();
    double f = -t * gamma - std::log(p(2));
    for (int k = 0; k < c.m; ++k) {
        Eigen::Vector3d s = c.G[k] * p + c.s0[k];
        s(0) -= gamma;
        const double q = s(0) * s(0) - s(1) * s(1) - s(2) * s(2);
        if (!(s(0) > 0.0) || !(q > 0.0)) return std::numeric_limits<double>::infinity();
        f -= std::log(q);
    }
    return std::isfinite(f) ? f : std::numeric_limits<double>::infinity();
}

// Every angle of the views of the set at x within tau.
bool witnessHolds(const Rays& rays, const Cones& c, const Eigen::Vector3d& x, double tau) {
    if (!x.allFinite()) return false;
    for (int k = 0; k < c.m; ++k)
        if (!(angularError(rays.centers[c.views[k]], rays.bearings[c.views[k]], x) <= tau)) return false;
    return true;
}

// The Farkas check of the SDP path for the views `subset` (indices into c's views) with the
// dual-cone vectors y and the multiplier mu >= 0 of lambda >= 0: phi(X, lambda) =
// sum_k y_k^T (X - lambda c_k) + mu lambda = nu h + r; nu + ||r|| B < 0 proves the views' cones
// disjoint (B bounds ||(X, lambda)|| on their normalized feasible set, see cone_feasibility.hpp).
bool certifies(const Rays& rays, const Cones& c, const int* subset, int count, const Eigen::Vector3d* y, double mu) {
    Eigen::Vector4d g = Eigen::Vector4d::Zero(), h = Eigen::Vector4d::Zero();
    double maxSpread = 0.0, minCentre = std::numeric_limits<double>::infinity(), scale = 0.0;
    for (int k = 0; k < count; ++k) {
        const int i = c.views[subset[k]];
        const Eigen::Vector3d& w = rays.bearings[i];
        const Eigen::Vector3d& ci = rays.centers[i];
        const Eigen::Vector3d& yk = y[subset[k]];
        g.head<3>() += yk;
        g(3) -= yk.dot(ci);
        h.head<3>() += w;
        h(3) -= w.dot(ci);
        scale += yk.norm() * (1.0 + ci.norm());
        minCentre = std::min(minCentre, ci.norm());
        for (int l = 0; l < k; ++l) maxSpread = std::max(maxSpread, (ci - rays.centers[c.views[subset[l]]]).norm());
    }
    g(3) += mu;
    scale += mu;
    if (!(maxSpread > 0.0) || !(scale > 0.0) || !g.allFinite() || !(h.squaredNorm() > 0.0)) return false;
    const double nu = g.dot(h) / h.squaredNorm();
    const double r = (g - nu * h).norm();
    const double lambdaMax = 1.0 / (c.cosTau * maxSpread);
    const double xMax = 1.0 / c.cosTau + lambdaMax * minCentre;
    const double B = std::hypot(xMax, lambdaMax);
    return nu + r * B < -1e-9 * scale;
}

}  // namespace

ConeFeasibility coneFeasibilityBarrier(const Rays& rays, uint64_t mask, double tau, bool smallCore) {
    ConeFeasibility out;
    if (!(tau > 0.0) || !(tau < 0.5 * M_PI)) return out;
    Cones c;
    for (int i = 0; i < rays.size() && i < kMaxViews; ++i)
        if (mask >> i & 1u) c.views[c.m++] = i;
    const int m = c.m;
    if (m < 2) return out;
    c.sinTau = std::sin(tau), c.cosTau = std::cos(tau);

    // The normalization h = 1 solved for X: X = W (1 + lambda beta) / |W|^2 + z1 n1 + z2 n2.
    c.W.setZero();
    for (int k = 0; k < m; ++k) {
        const int i = c.views[k];
        c.W += rays.bearings[i], c.beta += rays.bearings[i].dot(rays.centers[i]);
    }
    c.W2 = c.W.squaredNorm();
    if (!(c.W2 > 1e-6 * m * m)) return out;  // bearings that nearly cancel: not decided here
    orthonormalPair(c.W / std::sqrt(c.W2), &c.n1, &c.n2);
    c.e = c.W / c.W2;
    for (int k = 0; k < m; ++k) {
        const int i = c.views[k];
        const Eigen::Vector3d& w = rays.bearings[i];
        orthonormalPair(w, &c.a[k], &c.b[k]);
        Eigen::Matrix3d M;
        M.row(0) = c.sinTau * w.transpose();
        M.row(1) = c.cosTau * c.a[k].transpose();
        M.row(2) = c.cosTau * c.b[k].transpose();
        Eigen::Matrix3d D;
        D.col(0) = c.n1, D.col(1) = c.n2, D.col(2) = c.beta * c.e - rays.centers[i];
        c.G[k] = M * D;
        c.s0[k] = M * c.e;
    }
    if (!c.s0[0].allFinite()) return out;

    // Start: the least-squares point of the rays, itself a witness when it qualifies.
    Eigen::Vector3d p(0.0, 0.0, 0.1 / m);
    {
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
        for (int k = 0; k < m; ++k) {
            const int i = c.views[k];
            const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - rays.bearings[i] * rays.bearings[i].transpose();
            A += P;
            rhs += P * rays.centers[i];
        }
        const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
        const Eigen::Vector3d x0 = ldlt.solve(rhs);
        if (ldlt.info() == Eigen::Success && x0.allFinite()) {
            if (witnessHolds(rays, c, x0, tau)) {
                out.verdict = CONES_FEASIBLE;
                out.witness = x0;
                return out;
            }
            double hx = 0.0;
            for (int k = 0; k < m; ++k) hx += rays.bearings[c.views[k]].dot(x0 - rays.centers[c.views[k]]);
            if (hx > 0.0 && std::isfinite(hx)) {
                const Eigen::Vector3d X = x0 / hx;
                p = Eigen::Vector3d(c.n1.dot(X), c.n2.dot(X), 1.0 / hx);
            }
        }
    }
    double minMargin = std::numeric_limits<double>::infinity();
    for (int k = 0; k < m; ++k) {
        const Eigen::Vector3d s = c.G[k] * p + c.s0[k];
        minMargin = std::min(minMargin, s(0) - s.tail<2>().norm());
    }
    if (!std::isfinite(minMargin)) return out;
    double gamma = minMargin - std::max(c.sinTau / m, 0.5 * std::abs(minMargin));
    // t balancing the objective against the barrier's pull on gamma at the start.
    double t = 0.0;
    for (int k = 0; k < m; ++k) {
        Eigen::Vector3d s = c.G[k] * p + c.s0[k];
        s(0) -= gamma;
        t += 2.0 * s(0) / (s(0) * s(0) - s.tail<2>().squaredNorm());
    }
    t = std::max(t, (2.0 * m + 1.0) * m / c.sinTau);

    Eigen::Vector3d y[kMaxViews];
    double weight[kMaxViews];
    int all[kMaxViews];
    for (int k = 0; k < m; ++k) all[k] = k;
    const Eigen::Matrix3d J = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    int newton = 0;
    // The barrier's multipliers at the current point, and the certificate they give.
    auto tryCertificate = [&]() -> bool {
        if (!(gamma + (2.0 * m + 1.0) / t < 0.0)) return false;
        {
            double total = 0.0;
            for (int k = 0; k < m; ++k) {
                Eigen::Vector3d s = c.G[k] * p + c.s0[k];
                s(0) -= gamma;
                const double q = s(0) * s(0) - s.tail<2>().squaredNorm();
                const double z0 = 2.0 * s(0) / (t * q);
                Eigen::Vector2d z1 = (-2.0 / (t * q)) * s.tail<2>();
                const double zn = z1.norm();
                if (zn > z0) z1 *= z0 / zn;  // in Q^3 whatever the rounding
                y[k] = z0 * c.sinTau * rays.bearings[c.views[k]] + c.cosTau * (z1(0) * c.a[k] + z1(1) * c.b[k]);
                weight[k] = z0;
                total += z0;
            }
            const double mu = 1.0 / (t * p(2));
            if (certifies(rays, c, all, m, y, mu)) {
                out.verdict = CONES_INFEASIBLE;
                out.core = mask;
                out.iterations = newton;
                // The support of the multipliers, alone.
                for (double level : {1e-3, 1e-6}) {
                    int support[kMaxViews], count = 0;
                    uint64_t core = 0;
                    for (int k = 0; k < m; ++k)
                        if (weight[k] > level * total) support[count++] = k, core |= uint64_t(1) << c.views[k];
                    if (count >= 2 && count < m && certifies(rays, c, support, count, y, mu)) {
                        out.core = core;
                        break;
                    }
                }
                if (smallCore && __builtin_popcountll(out.core) > 4) {  // Helly: some 4 views suffice
                    int order[kMaxViews];
                    for (int k = 0; k < m; ++k) order[k] = k;
                    std::partial_sort(order, order + 4, order + m, [&weight](int u, int v) { return weight[u] > weight[v]; });
                    uint64_t four = 0;
                    for (int k = 0; k < 4; ++k) four |= uint64_t(1) << c.views[order[k]];
                    const ConeFeasibility sub = coneFeasibilityBarrier(rays, four, tau, false);
                    out.iterations += sub.iterations;
                    if (sub.verdict == CONES_INFEASIBLE) out.core = sub.core;
                }
                return true;
            }
        }
        return false;
    };
    constexpr int kMaxNewton = 120;
    for (int outer = 0; outer < 16 && newton < kMaxNewton; ++outer) {
        // Centering: damped Newton on the barrier at t.
        for (int inner = 0; inner < 30 && newton < kMaxNewton; ++inner) {
            Eigen::Vector4d g = Eigen::Vector4d::Zero();
            Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
            g(3) = -t;
            g(2) = -1.0 / p(2);
            H(2, 2) = 1.0 / (p(2) * p(2));
            for (int k = 0; k < m; ++k) {
                Eigen::Vector3d s = c.G[k] * p + c.s0[k];
                s(0) -= gamma;
                const double q = s(0) * s(0) - s.tail<2>().squaredNorm();
                Eigen::Matrix<double, 3, 4> A;
                A.leftCols<3>() = c.G[k];
                A.col(3) = Eigen::Vector3d(-1.0, 0.0, 0.0);
                const Eigen::Vector4d Au = A.transpose() * (J * s);
                g -= (2.0 / q) * Au;
                H.noalias() -= (2.0 / q) * (A.transpose() * J * A);
                H.noalias() += (4.0 / (q * q)) * Au * Au.transpose();
            }
            const Eigen::LDLT<Eigen::Matrix4d> ldlt(H);
            const Eigen::Vector4d step = -ldlt.solve(g);
            if (ldlt.info() != Eigen::Success || !step.allFinite()) return out;
            ++newton;
            const double decrement = -g.dot(step);
            const double f0 = barrier(c, p, gamma, t);
            double alpha = 1.0;
            bool moved = false;
            for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
                const Eigen::Vector3d pt = p + alpha * step.head<3>();
                const double gt = gamma + alpha * step(3);
                if (barrier(c, pt, gt, t) <= f0 - 0.25 * alpha * decrement) {
                    p = pt, gamma = gt, moved = true;
                    break;
                }
            }
            if (!moved) break;
            if (gamma > 0.0) {  // every margin is positive: a witness, checked directly
                const Eigen::Vector3d x = c.pointX(p) / p(2);
                if (witnessHolds(rays, c, x, tau)) {
                    out.verdict = CONES_FEASIBLE;
                    out.witness = x;
                    out.iterations = newton;
                    return out;
                }
            }
            if (tryCertificate()) return out;
            if (decrement < 1e-4) break;
        }
        if (tryCertificate()) return out;
        if ((2.0 * m + 1.0) / t < 1e-14) break;  // the gap is at rounding: near-tangent cones
        t *= 10.0;
    }
    out.iterations = newton;
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
