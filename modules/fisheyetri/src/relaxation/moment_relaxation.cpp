// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Building the moment relaxation (TAC 2014 eqs. 16-22) in the solver's (D) form.
#include "moment_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace cv {
namespace fisheyetri {
namespace detail {

void distanceBounds(const Rays& rays, double f0, double minDistance, double maxDistance, std::vector<double>* dLow,
                    std::vector<double>* dHigh, double margin) {
    const int n = rays.size();
    const double pi = 3.14159265358979323846;
    dLow->assign(n, minDistance);
    dHigh->resize(n);
    for (int i = 0; i < n; ++i) (*dHigh)[i] = maxDistance + rays.centers[i].norm();
    const double cmin = 1.0 - n * std::max(f0, 0.0) * (1.0 + 1e-9) - 1e-15;  // -inf for f0 = inf
    if (!(cmin > 0.0) || !std::isfinite(cmin)) return;
    const double theta = std::acos(std::min(1.0, cmin));
    // Two views together: (1 - cos a_i) + (1 - cos a_j) <= n f0, and 1 - cos is convex and
    // increasing on [0, pi/2] (cheirality), so (a_i + a_j) / 2 <= acos(1 - n f0 / 2) (Jensen).
    const double thetaPair = std::acos(std::min(1.0, 0.5 * (1.0 + cmin)));
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            if (i == j) continue;
            const Eigen::Vector3d base = rays.centers[j] - rays.centers[i];
            const double b = base.norm();
            if (!(b > 0.0)) continue;
            const double phi = std::acos(std::max(-1.0, std::min(1.0, rays.bearings[i].dot(rays.bearings[j]))));
            if (phi - 2.0 * thetaPair > 0.0) {
                const double gamma = std::min(phi - 2.0 * thetaPair, pi / 2);
                (*dHigh)[i] = std::min((*dHigh)[i], b / std::sin(gamma) * (1.0 + margin));
            }
            const double angleJ = std::acos(std::max(-1.0, std::min(1.0, -base.dot(rays.bearings[j]) / b)));
            const double lo = angleJ - theta, hi = angleJ + theta;
            // ||x - c_i|| = b sin(beta) / sin(gamma) >= b min sin(beta) / max sin(gamma); the wide
            // form (margin 1e-6, the box localizers') keeps max sin(gamma) = 1.
            double sinGammaMax = 1.0;
            if (margin < 1e-6) {
                const double glo = std::max(0.0, phi - 2.0 * thetaPair), ghi = std::min(pi, phi + 2.0 * thetaPair);
                if (ghi < pi / 2) sinGammaMax = std::sin(ghi);
                else if (glo > pi / 2) sinGammaMax = std::sin(glo);
                sinGammaMax = std::min(1.0, sinGammaMax * (1.0 + 1e-12) + 1e-300);
            }
            if (lo > 0.0 && hi < pi)
                (*dLow)[i] = std::max((*dLow)[i], b * std::min(std::sin(lo), std::sin(hi)) / sinGammaMax * (1.0 - margin));
        }
    // Through a second view j: x = c_j + d u with d in [dLow_j, dHigh_j] and angle(u, w_j) <= theta,
    // so the angle psi between u and c_i - c_j is within theta of angleJ, and
    //   ||x - c_i||^2 = (d - b cos psi)^2 + (b sin psi)^2
    // is at least its minimum over d in [dLow_j, dHigh_j] at psi = max(0, angleJ - theta) (it
    // increases with psi for d >= 0) and at most its maximum at psi = min(pi, angleJ + theta), at
    // an end of the range. This bounds a view whose centre is close to the point (c_i nearly on ray
    // j, where the sine rule above gives nothing: its dLow was eps, its moments up to 1e16), from
    // the distance range of a farther view. Two passes (the views' ranges improve each other).
    for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                if (i == j) continue;
                const Eigen::Vector3d v = rays.centers[i] - rays.centers[j];
                const double b = v.norm();
                if (!(b > 0.0)) continue;
                const double angleJ = std::acos(std::max(-1.0, std::min(1.0, v.dot(rays.bearings[j]) / b)));
                const double lo = (*dLow)[j], hi = (*dHigh)[j];
                const double round = 8.0 * std::numeric_limits<double>::epsilon() * (b + hi);
                const double psiLo = std::max(0.0, angleJ - theta), psiHi = std::min(pi, angleJ + theta);
                const auto dist = [&](double d, double psi) {
                    return std::sqrt((d - b * std::cos(psi)) * (d - b * std::cos(psi)) + b * std::sin(psi) * b * std::sin(psi));
                };
                const double nearest = std::min(hi, std::max(lo, b * std::cos(psiLo)));
                const double low = dist(nearest, psiLo) * (1.0 - margin) - round;
                if (low > (*dLow)[i]) (*dLow)[i] = low;
                if (std::isfinite(hi)) {
                    const double high = std::max(dist(lo, psiHi), dist(hi, psiHi)) * (1.0 + margin) + round;
                    if (high < (*dHigh)[i]) (*dHigh)[i] = high;
                }
            }
    // Near a centre, through the other views' budget: for ||x - c_i|| <= q < b_ij, the angle at c_j
    // between x - c_j and c_i - c_j is at most asin(q / b_ij), so view j's error is at least
    // alpha_j - asin(q / b_ij), alpha_j = angle(c_i - c_j, w_j). When the sum of the other views'
    // 1 - cos of those lower bounds exceeds n f0, no point of the sublevel set is within q of c_i:
    // dLow_i >= q, the largest such q by bisection (the sum decreases with q). This is the bound of
    // a centre close to the point, which the pair bounds above leave at eps when c_i lies inside
    // the other views' cones.
    const double budget = n * std::max(f0, 0.0) * (1.0 + 1e-9) + 1e-15;
    for (int i = 0; i < n; ++i) {
        double bmin = std::numeric_limits<double>::infinity();
        for (int j = 0; j < n; ++j)
            if (j != i) bmin = std::min(bmin, (rays.centers[i] - rays.centers[j]).norm());
        if (!(bmin > 0.0) || !std::isfinite(bmin)) continue;
        const auto spent = [&](double q) {  // sum over j != i of the least 1 - cos within q of c_i
            double sum = 0.0;
            for (int j = 0; j < n; ++j) {
                if (j == i) continue;
                const Eigen::Vector3d v = rays.centers[i] - rays.centers[j];
                const double b = v.norm();
                const double alpha = std::atan2(v.cross(rays.bearings[j]).norm(), v.dot(rays.bearings[j]));
                const double a = std::max(0.0, alpha - std::asin(std::min(1.0, q / b)) * (1.0 + 1e-12) - 1e-15);
                const double h = std::sin(0.5 * std::min(a, pi));
                sum += 2.0 * h * h * (1.0 - 1e-12);
            }
            return sum;
        };
        if (!(spent(0.0) > budget)) continue;
        double in = 0.0, out = bmin;  // spent(in) > budget >= spent(out) (or out = bmin)
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (in + out);
            if (spent(mid) > budget) in = mid;
            else out = mid;
        }
        (*dLow)[i] = std::max((*dLow)[i], in * (1.0 - margin));
    }
}

RelaxationFrame makeFrame(const Rays& rays, const Eigen::Vector3d& x0, double minDistance, double maxDistance, double level) {
    RelaxationFrame frame;
    frame.x0 = x0;
    const double f0 = residual(rays, x0);
    frame.tau = std::min(0.3, std::max(1e-8, std::sqrt(std::max(f0, 0.0))));
    double s = std::numeric_limits<double>::infinity();
    for (const auto& c : rays.centers) s = std::min(s, (x0 - c).norm());
    frame.sigma = frame.tau * s;
    frame.minDistance = minDistance;
    frame.maxDistance = maxDistance;
    // The sublevel-set bounds need a feasible x0 (else that set may be empty and the bound vacuous):
    // otherwise only the bounds every feasible point satisfies (eps, rho).
    const bool feasible = isFeasible(rays, x0, minDistance, maxDistance);
    frame.f0 = feasible ? (level >= f0 ? level : f0) : std::numeric_limits<double>::infinity();
    distanceBounds(rays, frame.f0, minDistance, maxDistance, &frame.dLow, &frame.dHigh);
    distanceBounds(rays, frame.f0, minDistance, maxDistance, &frame.dLowTight, &frame.dHighTight, 1e-10);
    return frame;
}

namespace {

std::string keyString(const std::vector<std::pair<int, int>>& monomial) {
    std::string key;
    for (const auto& ve : monomial) key += std::to_string(ve.first) + "^" + std::to_string(ve.second) + ",";
    return key;
}

using EPoly = PolynomialOf<Enclosed>;

// Divided by the largest |coefficient| (a positive scaling): the exact divisor max_g |c~_g| is within
// max_g r_g of the floating-point one (max is 1-Lipschitz in the sup norm).
void normalizeMaxAbs(EPoly& p) {
    double m = 0.0, mr = 0.0;
    for (const Enclosed& c : p.coef) {
        m = std::max(m, std::abs(c.v));
        mr = std::max(mr, c.r);
    }
    if (m > 0.0) {
        const Enclosed divisor(m, mr);
        for (Enclosed& c : p.coef)
            if (!c.isZero()) c /= divisor;
    }
}

}  // namespace

double frameDistance(const Eigen::Vector3d& x0, const Eigen::Vector3d& c) {
    const double d0 = x0[0] - c[0], d1 = x0[1] - c[1], d2 = x0[2] - c[2];
    return std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
}

int MomentRelaxation::addMoment(const std::vector<std::pair<int, int>>& monomial) {
    const std::string key = keyString(monomial);
    const auto it = momentId_.find(key);
    if (it != momentId_.end()) return it->second;
    const int id = numMoments_++;
    momentId_[key] = id;
    monomialOf_.push_back(monomial);
    return id;
}

MomentRelaxation::MomentRelaxation(int numViews, bool sparse, const RelaxationOptions& options)
    : n_(numViews), sparse_(sparse), options_(options) {
    if (numViews < 2) throw std::invalid_argument("MomentRelaxation: need at least two views");
    const int N = 3 + n_;
    if (!sparse_ && N > 24) throw std::invalid_argument("MomentRelaxation: the dense relaxation supports up to 21 views");
    addMoment({});  // moment 0: the constant monomial
    const int numCliques = sparse_ ? n_ : 1;
    for (int c = 0; c < numCliques; ++c) {
        std::vector<int> vars;
        if (sparse_) vars = {0, 1, 2, 3 + c};
        else
            for (int v = 0; v < N; ++v) vars.push_back(v);
        const int nv = static_cast<int>(vars.size());
        Clique clique{vars, MonomialBasis(nv, 4), {}, {}};
        // Gram basis: 1, delta, eta, and the products eta_i delta_k. No monomial of p has a pure
        // fourth power (delta_k^4, eta_i^4) or delta^3, so by the Newton-polytope argument
        // (Reznick 1978) delta_k delta_l and eta_i eta_j cannot occur in any SOS decomposition
        // of p: dropping them loses nothing and gives the Gram side a strictly feasible point.
        for (int k = 0; k < nv; ++k) clique.gram.push_back(clique.basis.variable(k));
        clique.gram.insert(clique.gram.begin(), 0);
        for (int e = 3; e < nv; ++e)
            for (int k = 0; k < 3; ++k)
                clique.gram.push_back(clique.basis.product(clique.basis.variable(e), clique.basis.variable(k)));
        clique.moment.assign(clique.basis.size(), -1);
        auto globalMonomial = [&](int m) {
            std::vector<std::pair<int, int>> mono;
            for (int k = 0; k < nv; ++k) {
                const int e = clique.basis.exponent(m, k);
                if (e > 0) mono.emplace_back(vars[k], e);
            }
            std::sort(mono.begin(), mono.end());
            return mono;
        };
        for (size_t a = 0; a < clique.gram.size(); ++a)
            for (size_t b = a; b < clique.gram.size(); ++b) {
                const int m = clique.basis.product(clique.gram[a], clique.gram[b]);
                if (clique.moment[m] < 0) clique.moment[m] = addMoment(globalMonomial(m));
            }
        cliques_.push_back(std::move(clique));
    }
    for (int i = 0; i < n_; ++i) {
        const int c = sparse_ ? i : 0;
        equalityClique_.push_back(c);
        etaMoment_.push_back(cliques_[c].moment[cliques_[c].basis.variable(sparse_ ? 3 : 3 + i)]);
    }
    // Constant multipliers s_j >= 0 (the lowest degree, as in the paper): one scalar L(m_j) >= 0
    // per inequality, the solver's LP block. With CheiralityMultiplier ETA / FULL the cheirality
    // constraints get SOS multipliers of degree 2 instead: the localizing matrix L(m_j v v^T) >= 0
    // over v = (1, eta) or (1, delta, eta) of the clique (its (0, 0) entry is L(m_j)).
    int lpRows = 0, psdBlocks = static_cast<int>(cliques_.size());
    for (int i = 0; i < n_; ++i)
        for (int kind = 0; kind < 3; ++kind) {
            Localizer loc;
            loc.clique = sparse_ ? i : 0;
            if (kind == 1 && options_.cheirality != CheiralityMultiplier::CONSTANT) {
                Clique& cl = cliques_[loc.clique];
                const int nv = static_cast<int>(cl.vars.size());
                loc.block = psdBlocks++;
                loc.basis.push_back(0);
                for (int k = options_.cheirality == CheiralityMultiplier::FULL ? 0 : 3; k < nv; ++k) loc.basis.push_back(cl.basis.variable(k));
                loc.support = {0, cl.basis.variable(0), cl.basis.variable(1), cl.basis.variable(2)};  // w.q is affine in delta
                registerLocalizer(loc);
            } else {
                loc.row = lpRows++;
            }
            localizers_.push_back(loc);
        }
    {
        Localizer loc;
        loc.row = lpRows++;
        localizers_.push_back(loc);
    }
    if (options_.ballRows)
        for (int i = 0; i < n_; ++i) {
            Localizer loc;
            loc.clique = sparse_ ? i : 0;
            loc.row = lpRows++;
            loc.ball = true;
            loc.view = i;
            localizers_.push_back(loc);
        }
    if (options_.boxLocalizers)
        for (int i = 0; i < n_; ++i) {
            Localizer loc;
            loc.clique = sparse_ ? i : 0;
            const Clique& cl = cliques_[loc.clique];
            const int eta = cl.basis.variable(sparse_ ? 3 : 3 + i);
            loc.block = psdBlocks++;
            loc.basis = {0, cl.basis.variable(0), cl.basis.variable(1), cl.basis.variable(2)};
            loc.support = {0, eta, cl.basis.product(eta, eta)};
            loc.box = true;
            loc.view = i;
            registerLocalizer(loc);
            localizers_.push_back(loc);
        }
    for (int k = 0; k < 3; ++k) firstMoment_.push_back(cliques_[0].moment[cliques_[0].basis.variable(k)]);
    for (int i = 0; i < n_; ++i) firstMoment_.push_back(etaMoment_[i]);

    kOfMoment_.assign(numMoments_, -1);
    for (int id = 1; id < numMoments_; ++id) {
        if (std::find(etaMoment_.begin(), etaMoment_.end(), id) != etaMoment_.end()) continue;
        kOfMoment_[id] = static_cast<int>(varOfMoment_.size());
        varOfMoment_.push_back(id);
    }
    recordStructure();
}

void MomentRelaxation::registerLocalizer(const Localizer& loc) {
    Clique& cl = cliques_[loc.clique];
    const int nv = static_cast<int>(cl.vars.size());
    auto globalMonomial = [&](int m) {
        std::vector<std::pair<int, int>> mono;
        for (int k = 0; k < nv; ++k) {
            const int e = cl.basis.exponent(m, k);
            if (e > 0) mono.emplace_back(cl.vars[k], e);
        }
        std::sort(mono.begin(), mono.end());
        return mono;
    };
    for (size_t a = 0; a < loc.basis.size(); ++a)
        for (size_t b = a; b < loc.basis.size(); ++b)
            for (int g : loc.support) {
                const int m = cl.basis.product(g, cl.basis.product(loc.basis[a], loc.basis[b]));
                if (m < 0) throw std::logic_error("MomentRelaxation: a localizer of degree > 4");
                if (cl.moment[m] < 0) cl.moment[m] = addMoment(globalMonomial(m));
            }
}

void MomentRelaxation::recordStructure() {
    // Generic random data gives every structurally possible coefficient a non-zero value, so the
    // layout recorded here holds every entry any later point can produce.
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    Rays rays;
    for (int i = 0; i < n_; ++i) {
        rays.centers.emplace_back(U(rng), U(rng), U(rng));
        rays.bearings.push_back(Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized());
    }
    RelaxationFrame frame;
    frame.x0 = Eigen::Vector3d(U(rng), U(rng), U(rng)) * 3.0;
    frame.tau = 0.37;
    frame.sigma = 0.61;
    frame.minDistance = 0.013;
    frame.maxDistance = 7.0;
    frame.dLow.assign(n_, 0.011);
    frame.dHigh.assign(n_, 13.0);
    recorded_ = false;
    build(rays, frame, &layout_);
    recorded_ = true;
}

double MomentRelaxation::build(const Rays& rays, const RelaxationFrame& frame, sdp::Problem* problem, ProblemRadius* radius) {
    if (rays.size() != n_) throw std::invalid_argument("MomentRelaxation::build: wrong number of views");
    const double tau = frame.tau, sigma = frame.sigma;
    objective_.assign(cliques_.size(), EPoly());
    for (size_t c = 0; c < cliques_.size(); ++c) objective_[c] = EPoly::constant(cliques_[c].basis, 0.0);
    equality_.assign(n_, EPoly());
    inequality_.assign(localizers_.size(), EPoly());

    for (int i = 0; i < n_; ++i) {
        const int c = equalityClique_[i];
        const MonomialBasis& B = cliques_[c].basis;
        const int etaLocal = sparse_ ? 3 : 3 + i;
        // r0 is a parameter of the frame (any r0 > 0 gives a valid relaxation): the double
        // frameDistance(); d0 = x0 - c_i and everything after it carry their rounding (Enclosed).
        const double r0 = frameDistance(frame.x0, rays.centers[i]);
        Enclosed u0[3];
        for (int k = 0; k < 3; ++k) u0[k] = (Enclosed(frame.x0[k]) - Enclosed(rays.centers[i][k])) / Enclosed(r0);
        const Eigen::Vector3d& w = rays.bearings[i];
        const Enclosed a = Enclosed(sigma) / Enclosed(r0);
        // q(z) = u0 + a delta (3 polynomials), s(z) = 1 + tau eta_i.
        std::vector<EPoly> q(3);
        for (int k = 0; k < 3; ++k) {
            q[k] = EPoly::constant(B, u0[k]);
            addScaled(q[k], EPoly::variable(B, k), a);
        }
        EPoly s = EPoly::constant(B, 1.0);
        addScaled(s, EPoly::variable(B, etaLocal), Enclosed(tau));
        // Objective (1/2n) ||w - s q||^2 / tau^2: the papers' criterion as an SOS residual.
        const Enclosed half = Enclosed(0.5) / (Enclosed(static_cast<double>(n_)) * Enclosed(tau) * Enclosed(tau));
        for (int k = 0; k < 3; ++k) {
            EPoly e = EPoly::constant(B, w[k]);
            addScaled(e, multiply(B, s, q[k]), Enclosed(-1.0));
            addScaled(objective_[c], multiply(B, e, e), half);
        }
        // l_i = s^2 ||q||^2 - 1 = 0 (y_i ||x - c_i|| = 1), divided by tau.
        EPoly qq = EPoly::constant(B, 0.0);
        for (int k = 0; k < 3; ++k) addScaled(qq, multiply(B, q[k], q[k]), Enclosed(1.0));
        EPoly l = multiply(B, multiply(B, s, s), qq);
        l.coef[0] -= 1.0;
        for (Enclosed& v : l.coef)
            if (!v.isZero()) v /= Enclosed(tau);
        equality_[i] = l;
        // m: y_i >= 0; cheirality w.(x - c_i) >= 0; ||x - c_i||^2 >= eps^2 (each scaled by r0).
        EPoly wq = EPoly::constant(B, 0.0);
        for (int k = 0; k < 3; ++k) addScaled(wq, q[k], Enclosed(w[k]));
        EPoly away = qq;
        const Enclosed er = Enclosed(frame.minDistance) / Enclosed(r0);
        away.coef[0] -= er * er;
        inequality_[3 * i] = s;
        inequality_[3 * i + 1] = wq;
        inequality_[3 * i + 2] = away;
    }
    {
        // rho^2 - ||x||^2 >= 0, divided by rho^2, in clique 0.
        const MonomialBasis& B = cliques_[0].basis;
        EPoly m = EPoly::constant(B, 1.0);
        for (int k = 0; k < 3; ++k) {
            EPoly xk = EPoly::constant(B, Enclosed(frame.x0[k]) / Enclosed(frame.maxDistance));
            addScaled(xk, EPoly::variable(B, k), Enclosed(sigma) / Enclosed(frame.maxDistance));
            addScaled(m, multiply(B, xk, xk), Enclosed(-1.0));
        }
        inequality_[3 * n_] = m;
    }
    for (size_t j = 3 * n_ + 1; j < localizers_.size(); ++j) {
        // Box localizer of view i: (s - lo)(hi - s) / tau^2 = (eta + L)(H - eta), s = 1 + tau eta,
        // lo = r0 / dHigh = 1 - tau L, hi = r0 / dLow = 1 + tau H.
        const int i = localizers_[j].view;
        const MonomialBasis& B = cliques_[localizers_[j].clique].basis;
        const int etaLocal = sparse_ ? 3 : 3 + i;
        const double r0 = frameDistance(frame.x0, rays.centers[i]);
        if (localizers_[j].ball) {
            // (dHigh / r0)^2 - ||q||^2 >= 0, q = u0 + a delta = (x - c_i) / r0; clamped so that x0 stays feasible.
            Enclosed u0[3];
            for (int k = 0; k < 3; ++k) u0[k] = (Enclosed(frame.x0[k]) - Enclosed(rays.centers[i][k])) / Enclosed(r0);
            const Enclosed a = Enclosed(sigma) / Enclosed(r0), R = maxWith(1.0, Enclosed(frame.dHigh[i]) / Enclosed(r0));
            EPoly m = EPoly::constant(B, R * R);
            for (int k = 0; k < 3; ++k) {
                EPoly qk = EPoly::constant(B, u0[k]);
                addScaled(qk, EPoly::variable(B, k), a);
                addScaled(m, multiply(B, qk, qk), Enclosed(-1.0));
            }
            inequality_[j] = m;
            continue;
        }
        // Clamped at 0: x0 itself (eta = 0) stays feasible whatever the round-off.
        const Enclosed L = maxWith(0.0, (Enclosed(1.0) - Enclosed(r0) / Enclosed(frame.dHigh[i])) / Enclosed(tau));
        const Enclosed H = maxWith(0.0, (Enclosed(r0) / Enclosed(frame.dLow[i]) - Enclosed(1.0)) / Enclosed(tau));
        EPoly lower = EPoly::constant(B, L), upper = EPoly::constant(B, H);
        addScaled(lower, EPoly::variable(B, etaLocal), Enclosed(1.0));
        addScaled(upper, EPoly::variable(B, etaLocal), Enclosed(-1.0));
        inequality_[j] = multiply(B, lower, upper);
    }
    for (auto& m : inequality_) normalizeMaxAbs(m);

    // Elimination of the moment of eta_i through L(l_i) = 0.
    elimination_.assign(n_, std::vector<Enclosed>());
    for (int i = 0; i < n_; ++i) {
        const Clique& cl = cliques_[equalityClique_[i]];
        const int etaLocal = sparse_ ? 3 : 3 + i;
        const int etaIndex = cl.basis.variable(etaLocal);
        const Enclosed pivot = equality_[i].coef[etaIndex];
        std::vector<Enclosed>& E = elimination_[i];
        E.assign(numMoments_, Enclosed(0.0));
        for (int m = 0; m < cl.basis.size(); ++m) {
            if (m == etaIndex || equality_[i].coef[m].isZero()) continue;
            if (cl.moment[m] < 0) throw std::logic_error("MomentRelaxation: l_i has a monomial outside the moments");
            E[cl.moment[m]] += -equality_[i].coef[m] / pivot;
        }
    }
    emit(problem, !recorded_, frame.tau, radius);
    return objectiveConstant_.v;
}

int MomentRelaxation::slot(int k, int block, int row, int col) const {
    const unsigned long long key = ((static_cast<unsigned long long>(k) * 4096ull + block) * 4096ull + row) * 4096ull + col;
    const auto it = slotOf_.find(key);
    return it == slotOf_.end() ? -1 : it->second;
}

void MomentRelaxation::emit(sdp::Problem* problem, bool record, double tau, ProblemRadius* radius) {
    const int K = numVariables();
    if (record) {
        slotOf_.clear();
        problem->psdBlockSizes.clear();
        for (const auto& c : cliques_) problem->psdBlockSizes.push_back(static_cast<int>(c.gram.size()));
        int lpRows = 0;
        for (const auto& loc : localizers_) {
            if (loc.block >= 0) problem->psdBlockSizes.push_back(static_cast<int>(loc.basis.size()));
            else ++lpRows;
        }
        problem->lpSize = lpRows;
        problem->A.assign(K, {});
    } else {
        if (problem->A.size() != layout_.A.size() || problem->psdBlockSizes != layout_.psdBlockSizes) *problem = layout_;
        for (auto& Ak : problem->A)
            for (auto& e : Ak) e.value = 0.0;
    }
    problem->C.clear();
    problem->b.setZero(K);
    ProblemRadius localRadius;
    ProblemRadius& rad = radius ? *radius : localRadius;
    rad.C.clear();
    rad.b.setZero(K);
    rad.A.resize(K);
    for (int k = 0; k < K; ++k) rad.A[k].assign(problem->A[k].size(), 0.0);

    // Affine accumulator over the solver variables, with elimination of the eta moments (a touched
    // entry stays in the structure whatever cancels: structure must not depend on cancellation).
    std::vector<Enclosed> acc(K, Enclosed(0.0));
    std::vector<char> isTouched(K, 0);
    std::vector<int> touched;
    Enclosed constant(0.0);
    std::vector<int> etaOwner(numMoments_, -1);
    for (int i = 0; i < n_; ++i) etaOwner[etaMoment_[i]] = i;
    auto addK = [&](int k, const Enclosed& v) {
        if (!isTouched[k]) {
            isTouched[k] = 1;
            touched.push_back(k);
        }
        acc[k] += v;
    };
    auto accumulate = [&](int id, const Enclosed& coef) {
        if (id < 0) throw std::logic_error("MomentRelaxation: a monomial outside the relaxation's moments");
        if (id == 0) {
            constant += coef;
        } else if (etaOwner[id] >= 0) {
            const std::vector<Enclosed>& E = elimination_[etaOwner[id]];
            constant += coef * E[0];
            for (int beta = 1; beta < numMoments_; ++beta)
                if (!E[beta].isZero()) addK(kOfMoment_[beta], coef * E[beta]);
        } else {
            addK(kOfMoment_[id], coef);
        }
    };
    auto flush = [&](int block, int row, int col) {
        if (!constant.isZero()) {
            problem->C.push_back({block, row, col, constant.v});
            rad.C.push_back(constant.r);
        }
        for (int k : touched) {
            const Enclosed& value = acc[k];
            if (record) {
                const unsigned long long key = ((static_cast<unsigned long long>(k) * 4096ull + block) * 4096ull + row) * 4096ull + col;
                slotOf_[key] = static_cast<int>(problem->A[k].size());
                problem->A[k].push_back({block, row, col, -value.v});
                rad.A[k].push_back(value.r);
            } else {
                const int s = slot(k, block, row, col);
                if (s < 0) throw std::logic_error("MomentRelaxation: entry outside the recorded structure");
                problem->A[k][s].value = -value.v;
                rad.A[k][s] = value.r;
            }
            acc[k] = Enclosed(0.0);
            isTouched[k] = 0;
        }
        touched.clear();
        constant = Enclosed(0.0);
    };

    // Moment matrices: M[a][b] = v_{a b}.
    for (size_t c = 0; c < cliques_.size(); ++c) {
        const Clique& cl = cliques_[c];
        const int size = static_cast<int>(cl.gram.size());
        // Congruence scaling D M D of the moment matrix (the same psd cone): the products
        // eta_i delta_k enter p with O(tau^2) coefficients, so their rows are scaled by tau to
        // keep the Gram and moment matrices balanced.
        auto scaleOf = [&](int a) { return Enclosed(cl.basis.degree(cl.gram[a]) == 2 ? tau : 1.0); };
        for (int a = 0; a < size; ++a)
            for (int b = a; b < size; ++b) {
                accumulate(cl.moment[cl.basis.product(cl.gram[a], cl.gram[b])], scaleOf(a) * scaleOf(b));
                flush(static_cast<int>(c), a, b);
            }
    }
    // Inequalities with constant multipliers: L(m_j) = sum_g m_g v_g >= 0 (LP block); with SOS
    // multipliers, the localizing matrices L(m_j v_a v_b) (PSD blocks after the cliques').
    int lpBlock = static_cast<int>(cliques_.size());
    for (const auto& loc : localizers_)
        if (loc.block >= 0) ++lpBlock;
    for (size_t j = 0; j < localizers_.size(); ++j) {
        const Localizer& loc = localizers_[j];
        const Clique& cl = cliques_[loc.clique];
        const EPoly& m = inequality_[j];
        if (loc.block >= 0) {
            const int size = static_cast<int>(loc.basis.size());
            // Box localizers: the delta rows are scaled by tau (a congruence, as for the Gram rows
            // eta_i delta_k): unscaled, the solver's primal residual at the end is ~1e-9 and the
            // bound's safety term reaches 1e-5 relative on some outlier instances.
            auto rowScale = [&](int a) { return Enclosed(a > 0 && loc.box ? tau : 1.0); };
            for (int a = 0; a < size; ++a)
                for (int b = a; b < size; ++b) {
                    const int ab = cl.basis.product(loc.basis[a], loc.basis[b]);
                    const Enclosed sab = rowScale(a) * rowScale(b);
                    for (int g : loc.support)
                        if (!m.coef[g].isZero()) accumulate(cl.moment[cl.basis.product(g, ab)], m.coef[g] * sab);
                    for (int g = 0; g < cl.basis.size(); ++g)
                        if (!m.coef[g].isZero() && std::find(loc.support.begin(), loc.support.end(), g) == loc.support.end())
                            throw std::logic_error("MomentRelaxation: an inequality outside its localizer's support");
                    flush(loc.block, a, b);
                }
            continue;
        }
        for (int g = 0; g < cl.basis.size(); ++g)
            if (!m.coef[g].isZero()) accumulate(cl.moment[g], m.coef[g]);
        flush(lpBlock, loc.row, loc.row);
    }
    // Objective: minimize sum_a o_a v_a  <=>  (D) maximize b^T y with b = -o.
    for (size_t c = 0; c < cliques_.size(); ++c) {
        const Clique& cl = cliques_[c];
        for (int m = 0; m < cl.basis.size(); ++m)
            if (!objective_[c].coef[m].isZero()) accumulate(cl.moment[m], objective_[c].coef[m]);
    }
    objectiveConstant_ = constant;
    rad.objectiveConstant = constant.r;
    for (int k : touched) {
        problem->b[k] = -acc[k].v;
        rad.b[k] = acc[k].r;
        acc[k] = Enclosed(0.0);
        isTouched[k] = 0;
    }
    touched.clear();
    constant = Enclosed(0.0);
}

Eigen::VectorXd MomentRelaxation::momentBounds(const Rays& rays, const RelaxationFrame& frame) const {
    const double inf = std::numeric_limits<double>::infinity();
    Eigen::VectorXd zmax(3 + n_);
    double D = frame.maxDistance + frame.x0.norm();
    const double cmin = 1.0 - n_ * frame.f0 * (1.0 + 1e-9) - 1e-15;  // -inf for f0 = inf
    const double theta = cmin > -1.0 ? std::acos(std::min(1.0, cmin)) : 3.14159265358979323846;
    for (int i = 0; i < n_; ++i) {
        const Eigen::Vector3d d0 = frame.x0 - rays.centers[i];
        const double r0 = frameDistance(frame.x0, rays.centers[i]);
        const double off = std::acos(std::max(-1.0, std::min(1.0, rays.bearings[i].dot(d0) / r0)));
        const double radial = std::max(frame.dHighTight[i] - r0, r0 - frame.dLowTight[i]);
        D = std::min(D, radial + r0 * std::min(2.0, (theta + off) * (1.0 + 1e-9)) + 1e-12 * r0);
    }
    D = D / frame.sigma * (1.0 + 1e-9);
    zmax.head<3>().setConstant(D);
    for (int i = 0; i < n_; ++i) {
        const double r0 = frameDistance(frame.x0, rays.centers[i]);
        const double lo = (r0 / frame.dHighTight[i] - 1.0) / frame.tau, hi = (r0 / frame.dLowTight[i] - 1.0) / frame.tau;
        zmax[3 + i] = std::max(std::abs(lo), std::abs(hi)) * (1.0 + 1e-12);
    }
    Eigen::VectorXd out(numVariables());
    for (int k = 0; k < numVariables(); ++k) {
        double v = 1.0;
        for (const auto& ve : monomialOf_[varOfMoment_[k]]) v *= std::pow(zmax[ve.first], ve.second);
        out[k] = std::isfinite(v) ? v : inf;
    }
    return out;
}

Eigen::VectorXd MomentRelaxation::momentsAt(const Eigen::VectorXd& z) const {
    Eigen::VectorXd out(numVariables());
    for (int k = 0; k < numVariables(); ++k) {
        double v = 1.0;
        for (const auto& ve : monomialOf_[varOfMoment_[k]])
            for (int e = 0; e < ve.second; ++e) v *= z[ve.first];
        out[k] = v;
    }
    return out;
}

Eigen::VectorXd MomentRelaxation::firstMoments(const Eigen::VectorXd& y) const {
    auto value = [&](int id) { return id == 0 ? 1.0 : y[kOfMoment_[id]]; };
    Eigen::VectorXd z(3 + n_);
    for (int k = 0; k < 3; ++k) z[k] = value(firstMoment_[k]);
    for (int i = 0; i < n_; ++i) {
        const std::vector<Enclosed>& E = elimination_[i];
        double v = E[0].v;
        for (int beta = 1; beta < numMoments_; ++beta)
            if (!E[beta].isZero()) v += E[beta].v * value(beta);
        z[3 + i] = v;
    }
    return z;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
