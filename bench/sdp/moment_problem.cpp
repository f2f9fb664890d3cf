// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Generator of triangulation-shaped moment relaxations (see moment_problem.hpp).
#include "moment_problem.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <tuple>
#include <vector>

namespace sdpbench {

namespace sdp = cv::fisheyetri::sdp;

namespace {

using Exp = std::array<int, 8>;       // exponents of z (at most 7 variables)
using Poly = std::map<Exp, double>;   // sparse polynomial
using Affine = std::map<int, double>; // moment as an affine form: key 0 = constant (y_0 = 1)

int degree(const Exp& e) {
    int s = 0;
    for (int v : e) s += v;
    return s;
}

Poly constant(double c) { return Poly{{Exp{}, c}}; }

Poly variable(int k) {
    Exp e{};
    e[k] = 1;
    return Poly{{e, 1.0}};
}

Poly operator+(const Poly& a, const Poly& b) {
    Poly r = a;
    for (const auto& t : b) r[t.first] += t.second;
    return r;
}

Poly operator*(const Poly& a, const Poly& b) {
    Poly r;
    for (const auto& s : a)
        for (const auto& t : b) {
            Exp e;
            for (int i = 0; i < 8; ++i) e[i] = s.first[i] + t.first[i];
            r[e] += s.second * t.second;
        }
    return r;
}

Poly operator*(double c, const Poly& a) {
    Poly r = a;
    for (auto& t : r) t.second *= c;
    return r;
}

// All exponents of d variables with total degree <= maxDeg, graded (then lexicographic) order.
std::vector<Exp> monomials(int d, int maxDeg) {
    std::vector<Exp> out;
    Exp e{};
    std::function<void(int, int)> rec = [&](int var, int left) {
        if (var == d) {
            out.push_back(e);
            return;
        }
        for (int p = 0; p <= left; ++p) {
            e[var] = p;
            rec(var + 1, left - p);
        }
        e[var] = 0;
    };
    rec(0, maxDeg);
    std::stable_sort(out.begin(), out.end(), [](const Exp& a, const Exp& b) {
        const int da = degree(a), db = degree(b);
        if (da != db) return da < db;
        return a > b;
    });
    return out;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
    std::normal_distribution<double> n;
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    return q.normalized().toRotationMatrix();
}

}  // namespace

MomentProblem makeMomentProblem(int nCameras, unsigned seed, Conditioning conditioning) {
    const int n = nCameras, d = n + 3;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unif(-1.0, 1.0);
    std::normal_distribution<double> normal;

    // Scene: a point near the origin, cameras on a sphere of radius ~4 looking roughly at it.
    Eigen::Vector3d x0(unif(rng), unif(rng), unif(rng));
    std::vector<Eigen::Vector3d> c(n), a(n);
    std::vector<Eigen::Matrix3d> O(n);
    for (int i = 0; i < n; ++i) {
        Eigen::Vector3d dir(normal(rng), normal(rng), normal(rng));
        c[i] = 4.0 * dir.normalized();
        // O_i: camera axes in world; the third axis points from c_i to the origin (perturbed).
        const Eigen::Vector3d axis = (-c[i] + 0.3 * Eigen::Vector3d(unif(rng), unif(rng), unif(rng))).normalized();
        Eigen::Matrix3d R = randomRotation(rng);
        Eigen::Vector3d u = (R.col(0) - R.col(0).dot(axis) * axis).normalized();
        O[i].col(0) = u;
        O[i].col(1) = axis.cross(u);
        O[i].col(2) = axis;
        const Eigen::Vector3d bearing = (O[i].transpose() * (x0 - c[i])).normalized();
        a[i] = (bearing + 0.01 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).normalized();
    }
    double eps = 0.1, rho = 10.0;
    // Polynomials x_k(w), y_i(w) in the solver's variables w (the relaxation's variables).
    std::vector<Poly> x(3), y(n);
    // The objective actually posed is (h - objectiveOffset) / objectiveScale.
    double hOffset = 0.0, hScale = 1.0;
    // The moments of w at the true point (to evaluate h there).
    std::array<double, 8> wTrue{};
    // Centre of the rho ball (the origin of the world frame).
    Eigen::Vector3d rhoCentre = Eigen::Vector3d::Zero();
    if (conditioning == Conditioning::Raw) {
        for (int k = 0; k < 3; ++k) x[k] = variable(k);
        for (int i = 0; i < n; ++i) y[i] = variable(3 + i);
        for (int k = 0; k < 3; ++k) wTrue[k] = x0[k];
        for (int i = 0; i < n; ++i) wTrue[3 + i] = 1.0 / (x0 - c[i]).norm();
    } else {
        // Normalized frame: centres in the unit ball (centroid at the origin, radius 1). All of
        // eps, rho, the centres and the point change with the frame; the bearings do not, and
        // y_i becomes S y_i, so the constraints keep their form.
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (const auto& ci : c) centroid += ci / n;
        double S = 0.0;
        for (const auto& ci : c) S = std::max(S, (ci - centroid).norm());
        for (auto& ci : c) ci = (ci - centroid) / S;
        x0 = (x0 - centroid) / S;
        eps /= S;
        // rho^2 - |x_world|^2 = S^2 (rho'^2 - |x + centroid / S|^2): the ball stays a ball, its
        // centre moves. Expressed below with rhoCentre.
        rho /= S;
        rhoCentre = -centroid / S;
        // A noisy point estimate (as the algebraic or local estimate of the product would be).
        const Eigen::Vector3d xhat = x0 + 0.005 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        // Residual of the estimate, f = (1/2n) sum |w_i - u_i|^2 with w_i = O_i a_i the world
        // bearings and u_i the unit direction to the estimate; tau = sqrt(f) and the step
        // sigma = tau min_i |xhat - c_i| as in the product (relaxation/moment_relaxation.cpp).
        double f = 0.0, rmin = std::numeric_limits<double>::infinity();
        for (int i = 0; i < n; ++i) {
            const Eigen::Vector3d dvec = xhat - c[i];
            f += (O[i] * a[i] - dvec.normalized()).squaredNorm() / (2.0 * n);
            rmin = std::min(rmin, dvec.norm());
        }
        const double tau = std::min(0.3, std::max(1e-8, std::sqrt(f)));
        const double sigma = tau * rmin;
        // x = xhat + sigma delta, y_i = (1 + tau eta_i) / |xhat - c_i|.
        for (int k = 0; k < 3; ++k) x[k] = constant(xhat[k]) + sigma * variable(k);
        for (int i = 0; i < n; ++i) {
            const double r0 = (xhat - c[i]).norm();
            y[i] = constant(1.0 / r0) + (tau / r0) * variable(3 + i);
            wTrue[3 + i] = (r0 / (x0 - c[i]).norm() - 1.0) / tau;
        }
        for (int k = 0; k < 3; ++k) wTrue[k] = (x0[k] - xhat[k]) / sigma;
        hScale = tau * tau;
        // The rho constraint about its (moved) centre: shift x by it.
    }
    auto dist2 = [&](int i) {
        Poly r;
        for (int k = 0; k < 3; ++k) {
            const Poly t = x[k] + constant(-c[i][k]);
            r = r + t * t;
        }
        return r;
    };
    // O_i^T (x - c_i), component r.
    auto camCoord = [&](int i, int r) {
        Poly p = constant(-O[i].col(r).dot(c[i]));
        for (int k = 0; k < 3; ++k) p = p + O[i](k, r) * x[k];
        return p;
    };

    std::vector<Poly> ineq;  // g_j(z) >= 0
    for (int i = 0; i < n; ++i) ineq.push_back(y[i]);
    for (int i = 0; i < n; ++i) ineq.push_back(camCoord(i, 2));
    for (int i = 0; i < n; ++i) ineq.push_back(dist2(i) + constant(-eps * eps));
    {
        Poly g = constant(rho * rho);
        for (int k = 0; k < 3; ++k) {
            const Poly t = x[k] + constant(-rhoCentre[k]);
            g = g + (-1.0) * (t * t);
        }
        ineq.push_back(g);
        Poly gy = constant(n / (eps * eps));
        for (int i = 0; i < n; ++i) gy = gy + (-1.0) * (y[i] * y[i]);
        ineq.push_back(gy);
    }
    std::vector<Poly> eq;  // l_i(z) = 0
    for (int i = 0; i < n; ++i) eq.push_back(y[i] * y[i] * dist2(i) + constant(-1.0));
    Poly h;
    for (int i = 0; i < n; ++i)
        for (int r = 0; r < 3; ++r) h = h + (a[i][r] / n) * (y[i] * camCoord(i, r));
    if (conditioning == Conditioning::Normalized) {
        // Scale each constraint to a largest coefficient of 1, and pose (h - h(xhat)) / tau^2
        // (the optimum is then O(1), so the solver's relative tolerances apply to it).
        auto normalize = [](Poly& p) {
            double mx = 0.0;
            for (const auto& t : p) mx = std::max(mx, std::abs(t.second));
            if (mx > 0.0)
                for (auto& t : p) t.second /= mx;
        };
        for (Poly& g : ineq) normalize(g);
        for (Poly& l : eq) normalize(l);
        hOffset = h[Exp{}];
        h.erase(Exp{});
        for (auto& t : h) t.second /= hScale;
    }

    const std::vector<Exp> mons = monomials(d, 4);
    std::map<Exp, int> index;
    for (size_t k = 0; k < mons.size(); ++k) index[mons[k]] = static_cast<int>(k);
    const int nm = static_cast<int>(mons.size());
    const int n2 = static_cast<int>(monomials(d, 2).size()), n1 = d + 1;

    // Moments as affine forms; the equalities eliminate one moment each: in raw coordinates the
    // degree-4 moment with the largest coefficient, in the conditioned ones the moment with the
    // largest coefficient (that of eta_i, as in the product), which keeps the substitution
    // well-conditioned (the degree-4 coefficients there are O(tau^2 sigma^2)).
    std::vector<Affine> expr(nm);
    for (int k = 0; k < nm; ++k) expr[k] = Affine{{k, 1.0}};
    std::vector<char> eliminated(nm, 0);
    for (const Poly& l : eq) {
        Affine f;
        for (const auto& t : l)
            for (const auto& u : expr[index.at(t.first)]) f[u.first] += t.second * u.second;
        int e = -1;
        for (const auto& t : f)
            if (t.first != 0 && !eliminated[t.first] &&
                (conditioning == Conditioning::Normalized || degree(mons[t.first]) == 4) &&
                (e < 0 || std::abs(t.second) > std::abs(f[e])))
                e = t.first;
        const double ce = f[e];
        Affine sub;
        for (const auto& t : f)
            if (t.first != e) sub[t.first] = -t.second / ce;
        for (Affine& g : expr) {
            auto it = g.find(e);
            if (it == g.end()) continue;
            const double coef = it->second;
            g.erase(it);
            for (const auto& t : sub) g[t.first] += coef * t.second;
        }
        eliminated[e] = 1;
    }
    std::vector<int> freeIndex(nm, -1);
    int m = 0;
    for (int k = 1; k < nm; ++k)
        if (!eliminated[k]) freeIndex[k] = m++;

    MomentProblem out;
    sdp::Problem& pb = out.problem;
    out.numMoments = nm;
    out.numEliminated = static_cast<int>(eq.size());
    pb.psdBlockSizes.push_back(n2);
    for (size_t j = 0; j < ineq.size(); ++j) pb.psdBlockSizes.push_back(n1);
    pb.A.assign(m, {});
    pb.b = Eigen::VectorXd::Zero(m);

    // Block entry (i, j) of L_y(g b_i b_j): C gets the constant part, A_k minus the y_k part.
    std::map<std::tuple<int, int, int, int>, double> acc;  // (k + 1 or 0 for C, block, i, j)
    auto addBlock = [&](int block, const Poly& g, int size) {
        for (int i = 0; i < size; ++i)
            for (int j = i; j < size; ++j) {
                const Poly p = g * Poly{{mons[i], 1.0}} * Poly{{mons[j], 1.0}};
                for (const auto& t : p)
                    for (const auto& u : expr[index.at(t.first)]) {
                        const int k = u.first == 0 ? 0 : freeIndex[u.first] + 1;
                        acc[{k, block, i, j}] += (k == 0 ? 1.0 : -1.0) * t.second * u.second;
                    }
            }
    };
    addBlock(0, constant(1.0), n2);
    for (size_t j = 0; j < ineq.size(); ++j) addBlock(static_cast<int>(j) + 1, ineq[j], n1);
    for (const auto& t : acc) {
        if (t.second == 0.0) continue;
        const auto [k, block, i, j] = t.first;
        const sdp::Entry e{block, i, j, t.second};
        if (k == 0) pb.C.push_back(e);
        else pb.A[k - 1].push_back(e);
    }
    for (const auto& t : h)
        for (const auto& u : expr[index.at(t.first)]) {
            if (u.first == 0) out.objectiveConstant += t.second * u.second;
            else pb.b[freeIndex[u.first]] += t.second * u.second;
        }

    // The posed objective at the true point.
    for (const auto& t : h) {
        double v = t.second;
        for (int k = 0; k < d; ++k) v *= std::pow(wTrue[k], t.first[k]);
        out.valueAtTruePoint += v;
    }
    out.objectiveOffset = hOffset;
    out.objectiveScale = hScale;
    return out;
}

}  // namespace sdpbench
