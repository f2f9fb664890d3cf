// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// An independent reference for the global minimum of the angular criterion: written in the test,
// it shares no code with the library (no include of the library: Eigen and the standard library
// only). Its own objective, its own feasible set, a scan of depth along every ray up to rho,
// random starts spread over the feasible set, and a Nelder-Mead polish (the library's local
// solvers are SLSQP and Gauss-Newton, both gradient based).
#ifndef FISHEYETRI_TEST_INDEPENDENT_REFERENCE_HPP
#define FISHEYETRI_TEST_INDEPENDENT_REFERENCE_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fisheyetri_test {

/** The criterion and its feasible set, in the world frame of the data.
 *
 * f(x) = (1/n) sum_i (1 - cos theta_i(x)), theta_i the angle between x - c_i and the unit bearing
 * w_i, evaluated as 2 sin^2(theta_i / 2) with theta_i = atan2(|d x w|, d.w) (no cancellation).
 * Feasible: every d_i.w_i >= 0 (in front of every view), |x - c_i| >= eps and |x - o| <= rho, with
 * o the centres' mean, s = max_i |c_i - o|, eps = epsRel s, rho = rhoRel s (the library's
 * minDistanceRel and maxDistanceRel, whose defaults are 1e-6 and 1e6). */
class ReferenceCriterion {
public:
    ReferenceCriterion(std::vector<Eigen::Vector3d> centers, std::vector<Eigen::Vector3d> bearings,
                       double epsRel = 1e-6, double rhoRel = 1e6)
        : c_(std::move(centers)), w_(std::move(bearings)) {
        for (Eigen::Vector3d& w : w_) w.normalize();
        origin_.setZero();
        for (const Eigen::Vector3d& c : c_) origin_ += c;
        origin_ /= static_cast<double>(c_.size());
        double s = 0.0;
        for (const Eigen::Vector3d& c : c_) s = std::max(s, (c - origin_).norm());
        scale_ = s;
        eps_ = epsRel * s;
        rho_ = rhoRel * s;
    }

    int size() const { return static_cast<int>(c_.size()); }
    const Eigen::Vector3d& center(int i) const { return c_[i]; }
    const Eigen::Vector3d& bearing(int i) const { return w_[i]; }
    const Eigen::Vector3d& origin() const { return origin_; }
    double scale() const { return scale_; }
    double eps() const { return eps_; }
    double rho() const { return rho_; }

    bool feasible(const Eigen::Vector3d& x) const {
        if (!x.allFinite() || (x - origin_).norm() > rho_) return false;
        for (int i = 0; i < size(); ++i) {
            const Eigen::Vector3d d = x - c_[i];
            if (d.norm() < eps_ || d.dot(w_[i]) < 0.0) return false;
        }
        return true;
    }

    /** f(x) wherever defined (also outside the feasible set). */
    double value(const Eigen::Vector3d& x) const {
        double sum = 0.0;
        for (int i = 0; i < size(); ++i) {
            const Eigen::Vector3d d = x - c_[i];
            const double theta = std::atan2(d.cross(w_[i]).norm(), d.dot(w_[i]));
            const double h = std::sin(0.5 * theta);
            sum += 2.0 * h * h;
        }
        return sum / size();
    }

    /** f(x) on the feasible set, +inf outside it (the polish's barrier). */
    double feasibleValue(const Eigen::Vector3d& x) const {
        return feasible(x) ? value(x) : std::numeric_limits<double>::infinity();
    }

private:
    std::vector<Eigen::Vector3d> c_, w_;
    Eigen::Vector3d origin_;
    double scale_ = 0.0, eps_ = 0.0, rho_ = 0.0;
};

/** Nelder-Mead on R^3 (reflection 1, expansion 2, contraction 1/2, shrink 1/2), from x0 with
 * initial steps `step` along the axes; stops after maxEvaluations or when the simplex's values
 * agree to ftol (relative) and its vertices to xtol (absolute, per coordinate). */
template <class F>
Eigen::Vector3d nelderMead(const F& f, const Eigen::Vector3d& x0, const Eigen::Vector3d& step, int maxEvaluations,
                           double ftol, double xtol, double* fbest) {
    std::array<Eigen::Vector3d, 4> p;
    std::array<double, 4> v;
    p[0] = x0;
    v[0] = f(x0);
    for (int k = 0; k < 3; ++k) {
        p[k + 1] = x0;
        p[k + 1][k] += step[k];
        v[k + 1] = f(p[k + 1]);
    }
    int evaluations = 4;
    std::array<int, 4> order = {0, 1, 2, 3};
    while (evaluations < maxEvaluations) {
        std::sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
        const int best = order[0], worst = order[3], second = order[2];
        double spread = 0.0;
        for (int k = 1; k < 4; ++k) spread = std::max(spread, (p[order[k]] - p[best]).cwiseAbs().maxCoeff());
        if (std::isfinite(v[worst]) && v[worst] - v[best] <= ftol * std::abs(v[best]) && spread <= xtol) break;
        Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) centroid += p[order[k]];
        centroid /= 3.0;
        const Eigen::Vector3d reflected = centroid + (centroid - p[worst]);
        const double fr = f(reflected);
        ++evaluations;
        if (fr < v[best]) {
            const Eigen::Vector3d expanded = centroid + 2.0 * (centroid - p[worst]);
            const double fe = f(expanded);
            ++evaluations;
            if (fe < fr) {
                p[worst] = expanded, v[worst] = fe;
            } else {
                p[worst] = reflected, v[worst] = fr;
            }
            continue;
        }
        if (fr < v[second]) {
            p[worst] = reflected, v[worst] = fr;
            continue;
        }
        const bool outside = fr < v[worst];
        const Eigen::Vector3d contracted =
            outside ? Eigen::Vector3d(centroid + 0.5 * (reflected - centroid)) : Eigen::Vector3d(centroid + 0.5 * (p[worst] - centroid));
        const double fc = f(contracted);
        ++evaluations;
        if (fc < (outside ? fr : v[worst])) {
            p[worst] = contracted, v[worst] = fc;
            continue;
        }
        for (int k = 1; k < 4; ++k) {
            const int j = order[k];
            p[j] = p[best] + 0.5 * (p[j] - p[best]);
            v[j] = f(p[j]);
            ++evaluations;
        }
    }
    int best = 0;
    for (int k = 1; k < 4; ++k)
        if (v[k] < v[best]) best = k;
    *fbest = v[best];
    return p[best];
}

/** The reference's answer: the lowest feasible value it found and where. */
struct ReferenceMinimum {
    Eigen::Vector3d point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    double value = std::numeric_limits<double>::infinity();
    int evaluations = 0;
};

/** Settings of the search (the defaults are the CI's and the long run's). */
struct ReferenceSearch {
    int depthsPerRay = 240;   //!< log-spaced depths from eps to rho along every ray and the mean bearing
    int randomStarts = 600;   //!< plus 40 per view: random feasible points
    int polished = 6;         //!< the lowest distinct samples polished
    int restarts = 3;         //!< Nelder-Mead restarts from each polished point
    uint64_t seed = 1;
};

/** The global search. Samples: (1) along every ray c_i + t w_i and along the mean bearing from o,
 * t log-spaced over [eps, rho] (the far optimum of nearly parallel rays lies far out along them);
 * (2) random points c_i + t R w_i, t log-uniform in [eps, rho], R a rotation by 10^U(-7, 0) rad
 * about a random axis (the feasible set hugs the rays), and o + t v, v uniform on the sphere, t
 * log-uniform. The `polished` lowest samples that are not within 1e-3 (relative) of a better one
 * are polished by Nelder-Mead in coordinates (a, b, s) about o: x = o + exp(s) unit(m + a e1 + b e2),
 * m the sample's direction from o, so depth is searched on a log scale (flat, far-out minima). */
inline ReferenceMinimum referenceMinimum(const ReferenceCriterion& crit, const ReferenceSearch& search = ReferenceSearch()) {
    ReferenceMinimum out;
    const int n = crit.size();
    const double logEps = std::log(crit.eps()), logRho = std::log(crit.rho());
    std::vector<std::pair<double, Eigen::Vector3d>> samples;
    const auto sample = [&](const Eigen::Vector3d& x) {
        const double v = crit.feasibleValue(x);
        ++out.evaluations;
        if (std::isfinite(v)) samples.emplace_back(v, x);
    };
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) mean += crit.bearing(i);
    for (int k = 0; k < search.depthsPerRay; ++k) {
        const double t = std::exp(logEps + (logRho - logEps) * k / (search.depthsPerRay - 1.0));
        for (int i = 0; i < n; ++i) sample(crit.center(i) + t * crit.bearing(i));
        if (mean.norm() > 1e-12) sample(crit.origin() + t * mean.normalized());
    }
    std::mt19937_64 rng(search.seed * 0x2545F4914F6CDD1Dull + 7);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::normal_distribution<double> N(0.0, 1.0);
    const auto unit = [&]() {
        for (;;) {
            const Eigen::Vector3d v(N(rng), N(rng), N(rng));
            if (v.norm() > 1e-9) return Eigen::Vector3d(v.normalized());
        }
    };
    const int randoms = search.randomStarts + 40 * n;
    for (int k = 0; k < randoms; ++k) {
        const double t = std::exp(logEps + (logRho - logEps) * U(rng));
        if (k % 4 == 3) {
            sample(crit.origin() + t * unit());
            continue;
        }
        const int i = std::min(n - 1, static_cast<int>(U(rng) * n));
        const Eigen::Vector3d w = crit.bearing(i);
        const Eigen::Vector3d axis = w.cross(unit()).normalized();
        const double angle = std::pow(10.0, -7.0 + 7.0 * U(rng));
        const Eigen::Vector3d v = std::cos(angle) * w + std::sin(angle) * axis.cross(w);
        sample(crit.center(i) + t * v);
    }
    std::sort(samples.begin(), samples.end(),
              [](const std::pair<double, Eigen::Vector3d>& a, const std::pair<double, Eigen::Vector3d>& b) {
                  return a.first < b.first;
              });
    std::vector<Eigen::Vector3d> starts;
    for (const auto& s : samples) {
        if (static_cast<int>(starts.size()) >= search.polished) break;
        bool distinct = true;
        for (const Eigen::Vector3d& x : starts)
            distinct = distinct && (s.second - x).norm() > 1e-3 * ((x - crit.origin()).norm() + crit.scale());
        if (distinct) starts.push_back(s.second);
    }
    for (const auto& s : samples)
        if (s.first < out.value) out.value = s.first, out.point = s.second;
    for (const Eigen::Vector3d& x0 : starts) {
        const Eigen::Vector3d m = (x0 - crit.origin()).normalized();
        const Eigen::Vector3d e1 = m.unitOrthogonal(), e2 = m.cross(e1);
        const auto toX = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
            return crit.origin() + std::exp(p[2]) * (m + p[0] * e1 + p[1] * e2).normalized();
        };
        const auto g = [&](const Eigen::Vector3d& p) {
            ++out.evaluations;
            return std::abs(p[2]) < 800.0 ? crit.feasibleValue(toX(p)) : std::numeric_limits<double>::infinity();
        };
        Eigen::Vector3d p(0.0, 0.0, std::log((x0 - crit.origin()).norm()));
        double fp = g(p), step = 1e-2;
        for (int r = 0; r < search.restarts; ++r) {
            double fr = 0.0;
            const Eigen::Vector3d q = nelderMead(g, p, Eigen::Vector3d(step, step, 10.0 * step), 4000, 1e-15, 1e-14, &fr);
            if (fr < fp) p = q, fp = fr;
            step *= 0.1;
        }
        if (fp < out.value) out.value = fp, out.point = toX(p);
    }
    return out;
}

}  // namespace fisheyetri_test

#endif
