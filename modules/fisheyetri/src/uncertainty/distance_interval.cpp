// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Profile of the bearing likelihood over the inverse distance, and its level crossings.
#include "distance_interval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace cv {
namespace fisheyetri {
namespace detail {

double chiSquare3Quantile(double q) {
    thread_local double lastQ = -1.0, lastX = 0.0;
    if (q == lastQ) return lastX;
    const auto cdf = [](double x) { return std::erf(std::sqrt(0.5 * x)) - std::sqrt(2.0 * x / M_PI) * std::exp(-0.5 * x); };
    double lo = 0.0, hi = 200.0;
    for (int k = 0; k < 200 && hi - lo > 1e-12 * hi; ++k) {
        const double mid = 0.5 * (lo + hi);
        (cdf(mid) < q ? lo : hi) = mid;
    }
    lastQ = q;
    lastX = 0.5 * (lo + hi);
    return lastX;
}

namespace {

const double kInf = std::numeric_limits<double>::infinity();

// S and its Gauss-Newton pieces in the normalized frame: x = cbar + s d / lambda, so that the
// direction from c_i is q_i = d + lambda a_i, a_i = (cbar - c_i) / s.
class Profile {
public:
    Profile(const Rays& rays, const std::vector<BearingNoise>& noise) : n_(rays.size()) {
        Eigen::Vector3d cbar = Eigen::Vector3d::Zero();
        for (const Eigen::Vector3d& c : rays.centers) cbar += c;
        cbar /= n_;
        scale_ = 0.0;
        for (const Eigen::Vector3d& c : rays.centers) scale_ = std::max(scale_, (c - cbar).norm());
        cbar_ = cbar;
        a_.resize(n_);
        w_.resize(n_);
        Tt_.resize(n_);
        for (int i = 0; i < n_; ++i) {
            a_[i] = (cbar - rays.centers[i]) / scale_;
            w_[i] = rays.bearings[i].normalized();
            // Whitening by the noise factor's pseudo-inverse G^+ = (G^T G)^-1 G^T (2 x 3, its rows
            // on the tangent plane of w): a tangent displacement G e maps to e, of identity
            // covariance. (For a lifted bearing G^+ is the projection's Jacobian over pixelSigma.)
            const Eigen::Matrix<double, 3, 2>& G = noise[i].G;
            const Eigen::Matrix2d GtG = G.transpose() * G;
            Tt_[i] = GtG.inverse() * G.transpose();
        }
    }
    double scale() const { return scale_; }
    const Eigen::Vector3d& cbar() const { return cbar_; }

    // S at (d, lambda); with J (2n x 3 over d's tangent basis E and lambda) and z when asked.
    double value(const Eigen::Vector3d& d, double lambda, const Eigen::Matrix<double, 3, 2>* E,
                 Eigen::Matrix3d* JtJ, Eigen::Vector3d* Jtz) const {
        double S = 0.0;
        ++evaluations;
        if (JtJ) JtJ->setZero(), Jtz->setZero();
        for (int i = 0; i < n_; ++i) {
            const Eigen::Vector3d q = d + lambda * a_[i];
            const double wq = w_[i].dot(q);
            if (!(wq > 1e-12 * q.norm())) return kInf;  // behind view i (or at 90 degrees)
            const Eigen::Vector2d z = Tt_[i] * q / wq;
            S += z.squaredNorm();
            if (JtJ) {
                // dz/dq = (G^T T^T - z w^T) / (w.q); dq / d(alpha, beta, lambda) = [E a_i].
                const Eigen::Matrix<double, 2, 3> dzdq = (Tt_[i] - z * w_[i].transpose()) / wq;
                Eigen::Matrix<double, 2, 3> J;
                J.leftCols<2>() = dzdq * (*E);
                J.col(2) = dzdq * a_[i];
                *JtJ += J.transpose() * J;
                *Jtz += J.transpose() * z;
            }
        }
        return S;
    }

    // Levenberg-Marquardt on S over d (and lambda >= 0 unless fixed); returns min S found.
    double minimize(Eigen::Vector3d* d, double* lambda, bool fixLambda, Eigen::Matrix3d* info = nullptr) const {
        double S = value(*d, *lambda, nullptr, nullptr, nullptr);
        if (!std::isfinite(S)) return kInf;
        double mu = 1e-6;
        for (int it = 0; it < 50; ++it) {
            const Eigen::Matrix<double, 3, 2> E = tangentBasis(*d);
            Eigen::Matrix3d JtJ;
            Eigen::Vector3d Jtz;
            value(*d, *lambda, &E, &JtJ, &Jtz);
            if (fixLambda) {
                JtJ.row(2).setZero();
                JtJ.col(2).setZero();
                JtJ(2, 2) = 1.0;
                Jtz[2] = 0.0;
            }
            if (info) *info = JtJ;
            bool accepted = false;
            for (int tries = 0; tries < 12 && !accepted; ++tries) {
                Eigen::Matrix3d Aug = JtJ;
                for (int k = 0; k < 3; ++k) Aug(k, k) += mu * std::max(JtJ(k, k), 1e-300);
                const Eigen::Vector3d step = -Aug.ldlt().solve(Jtz);
                const Eigen::Vector3d dn = (*d + E * step.head<2>()).normalized();
                const double ln = fixLambda ? *lambda : std::max(0.0, *lambda + step[2]);
                const double Sn = value(dn, ln, nullptr, nullptr, nullptr);
                if (Sn <= S) {
                    const double drop = S - Sn;
                    *d = dn;
                    *lambda = ln;
                    S = Sn;
                    mu = std::max(1e-12, mu * 0.1);
                    accepted = true;
                    if (drop <= 1e-10 * (1.0 + S)) return S;
                } else mu *= 10.0;
            }
            if (!accepted) return S;
        }
        return S;
    }

    mutable int evaluations = 0;  //!< value() calls (the cost)

private:
    int n_;
    double scale_ = 1.0;
    Eigen::Vector3d cbar_;
    std::vector<Eigen::Vector3d> a_, w_;
    std::vector<Eigen::Matrix<double, 2, 3>> Tt_;
};

}  // namespace

DistanceInterval distanceInterval(const Rays& rays, const std::vector<BearingNoise>& noise, const Eigen::Vector3d& start,
                                  bool startAtInfinity, double confidence) {
    DistanceInterval out;
    const int n = rays.size();
    if (n < 2 || static_cast<int>(noise.size()) != n || !start.allFinite()) return out;
    const Profile profile(rays, noise);
    const double s = profile.scale();
    if (!(s > 0.0)) return out;
    const Eigen::Vector3d rel = (start - profile.cbar()) / s;
    if (!(rel.norm() > 0.0)) return out;
    Eigen::Vector3d dHat = rel.normalized();
    double lHat = startAtInfinity ? 0.0 : 1.0 / rel.norm();
    Eigen::Matrix3d info;
    const double Smin = profile.minimize(&dHat, &lHat, false, &info);
    out.profiles = 1;
    if (!std::isfinite(Smin)) return out;
    const double level = Smin + chiSquare3Quantile(confidence);
    // The quadratic model's half-width in lambda: S - Smin = dl^2 / [(J^T J)^-1]_ll on the profile.
    const Eigen::Matrix3d cov = info.ldlt().solve(Eigen::Matrix3d::Identity());
    double half = std::sqrt(std::max(0.0, cov(2, 2)) * (level - Smin));
    if (!(half > 0.0) || !std::isfinite(half)) half = std::max(1e-6, 0.1 * lHat);
    // g(lambda) = profile - level (<= 0 inside), warm-started along the way.
    Eigen::Vector3d dWarm = dHat;
    const auto g = [&](double lambda) {
        Eigen::Vector3d d = dWarm;
        double l = lambda;
        const double v = profile.minimize(&d, &l, true);
        ++out.profiles;
        if (std::isfinite(v)) dWarm = d;
        return v - level;
    };
    // Root in (inside, outside) by the Illinois rule; returns the outside end of the final bracket.
    const auto crossing = [&](double in, double gIn, double outL, double gOut) {
        // Stops when the outside end is within 0.02 of the level (S units; the level is ~8 above
        // the minimum) or the bracket within 1e-3: the end kept is outside the region either way.
        for (int k = 0; k < 40 && gOut > 0.02 && std::abs(outL - in) > 1e-3 * std::max(std::abs(outL), std::abs(in)); ++k) {
            double m = std::isfinite(gOut) ? in - gIn * (outL - in) / (gOut - gIn) : 0.5 * (in + outL);
            if (!(std::abs(m - in) > 1e-3 * std::abs(outL - in) && std::abs(outL - m) > 1e-3 * std::abs(outL - in)))
                m = 0.5 * (in + outL);
            const double gm = g(m);
            if (gm <= 0.0) {
                in = m, gIn = gm;
                gOut *= 0.5;  // Illinois: the stale end's value halved
            } else outL = m, gOut = gm;
        }
        return outL;
    };
    // Far end (small lambda): open when the point at infinity is inside the region.
    dWarm = dHat;
    const double g0 = lHat > 0.0 ? g(0.0) : Smin - level;
    double lambdaFar = 0.0;
    if (g0 > 0.0) {
        dWarm = dHat;
        double inner = lHat, outer = std::max(0.0, lHat - half);
        double gOuter = outer > 0.0 ? g(outer) : g0;
        double gInner = Smin - level;
        while (gOuter <= 0.0 && outer > 0.0) {
            inner = outer, gInner = gOuter;
            outer = std::max(0.0, lHat - 2.0 * (lHat - outer));
            gOuter = outer > 0.0 ? g(outer) : g0;
        }
        lambdaFar = gOuter <= 0.0 ? 0.0 : crossing(inner, gInner, outer, gOuter);
    }
    // Near end (large lambda), expanding the step until outside (or the point reaches cbar).
    dWarm = dHat;
    double inner = lHat, gInner = Smin - level, step = half;
    double outer = lHat + step, gOuter = g(outer);
    const double lambdaMax = 1e8;
    while (gOuter <= 0.0 && outer < lambdaMax) {
        inner = outer, gInner = gOuter;
        step *= 2.0;
        outer = lHat + step;
        gOuter = g(outer);
    }
    const double lambdaNear = gOuter <= 0.0 ? kInf : crossing(inner, gInner, outer, gOuter);
    out.lo = std::isinf(lambdaNear) ? 0.0 : s / lambdaNear;
    out.hi = lambdaFar > 0.0 ? s / lambdaFar : kInf;
    out.minimum = Smin;
    out.evaluations = profile.evaluations;
    out.valid = true;
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
