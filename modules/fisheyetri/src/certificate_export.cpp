// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#include "certificate_export.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "certificate.hpp"
#include "certificate_inverse_depth.hpp"
#include "certificate_weighted.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

// The decision's tolerance of the exported and re-checked bound: the library's defaults.
const CertificateOptions& exportOptions() {
    static const CertificateOptions o;
    return o;
}

}  // namespace

bool exportLagrangianCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                                 Certificate* out) {
    const int n = problem.size();
    if (n < 2 || worldRays.size() != n || !x.allFinite()) return false;
    std::vector<double> cosine, l;
    CertificateStats stats;
    const CertificateBound normalized = lagrangianBoundWithTerms(problem.rays, x, nullptr, exportOptions(), &stats, &cosine, &l);
    if (!std::isfinite(normalized.residualLowerBound) || l.size() != static_cast<size_t>(n) * n) return false;
    // The world frame: c = origin + scale c_n, so d_ij = scale d_ij(n) and l / scale keeps L.
    Rays world;
    world.centers = worldRays.centers;
    world.bearings = problem.rays.bearings;  // the unit bearings the solve used
    const double scale = problem.normalization.scale;
    for (double& v : l) v /= scale;
    const Eigen::Vector3d xw = problem.toWorld(x);
    std::vector<double> cosineWorld, lWorld;
    const CertificateBound b = lagrangianBoundWithTerms(world, xw, l.data(), exportOptions(), &stats, &cosineWorld, &lWorld);
    // Only a bound that proves x optimal (the certificate 1 decision again, in the world frame):
    // where the solver used other multipliers (certificate_weighted.hpp) and these do not prove x,
    // nothing is exported rather than a weaker bound.
    if (!b.certified || !std::isfinite(b.residualLowerBound) || !(stats.lambdaLowerBound > 0.0)) return false;
    for (double c : cosineWorld)
        if (!(c >= 0.5)) return false;
    Certificate c;
    c.kind = 1;
    for (int i = 0; i < n; ++i) {
        c.centers.emplace_back(world.centers[i].x(), world.centers[i].y(), world.centers[i].z());
        c.bearings.emplace_back(world.bearings[i].x(), world.bearings[i].y(), world.bearings[i].z());
        c.mu.push_back(cosineWorld[i] - 1.0);  // exact for cos in [1/2, 1] (Sterbenz)
    }
    c.point = Vec3d(xw.x(), xw.y(), xw.z());
    c.l = lWorld;
    c.tau = stats.lambdaLowerBound;
    c.lowerBound = b.residualLowerBound;
    *out = std::move(c);
    return true;
}

bool exportConvexityCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                                Certificate* out) {
    const int n = problem.size();
    if (n < 2 || worldRays.size() != n || !x.allFinite()) return false;
    Rays world;
    world.centers = worldRays.centers;
    world.bearings = problem.rays.bearings;  // the unit bearings the solve used
    const Eigen::Vector3d xw = problem.toWorld(x);
    const CertificateBound b = convexityBoundAt(world, xw, exportOptions());
    if (!b.certified || !std::isfinite(b.residualLowerBound)) return false;
    Certificate c;
    c.kind = 2;
    for (int i = 0; i < n; ++i) {
        c.centers.emplace_back(world.centers[i].x(), world.centers[i].y(), world.centers[i].z());
        c.bearings.emplace_back(world.bearings[i].x(), world.bearings[i].y(), world.bearings[i].z());
    }
    c.point = Vec3d(xw.x(), xw.y(), xw.z());
    c.lowerBound = b.residualLowerBound;
    *out = std::move(c);
    return true;
}

// ---------------------------------------------------------------- the inverse-depth certificate

std::vector<double> flattenInverseDepthProof(const InverseDepthProof& p) {
    std::vector<double> v;
    v.push_back(p.reference);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) v.push_back(p.M(r, c));
    v.push_back(p.threshold);
    v.insert(v.end(), p.zHat, p.zHat + 3);
    v.insert(v.end(), p.scale, p.scale + 3);
    v.push_back(static_cast<double>(p.steps.size()));
    for (const InverseDepthProof::Step& s : p.steps) {
        for (int j = 0; j < 3; ++j) v.push_back(s.lo[j]), v.push_back(s.hi[j]);
        for (int j = 0; j < 3; ++j) v.push_back(s.zc(j));
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) v.push_back(s.K(r, c));
        v.push_back(s.lambda);
    }
    for (int j = 0; j < 3; ++j) v.push_back(p.lo[j]), v.push_back(p.hi[j]);
    v.push_back(static_cast<double>(p.leaves.size()));
    for (const std::array<double, 6>& b : p.leaves) v.insert(v.end(), b.begin(), b.end());
    return v;
}

bool exportInverseDepthCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                                   Certificate* out) {
    const int n = problem.size();
    if (n < 3 || worldRays.size() != n || !x.allFinite()) return false;
    Rays world;
    world.centers = worldRays.centers;
    world.bearings = problem.rays.bearings;  // the unit bearings the solve used
    const Eigen::Vector3d xw = problem.toWorld(x);
    InverseDepthProof proof;
    const CertificateBound b = inverseDepthBoundAt(world, xw, exportOptions(), nullptr, &proof);
    if (!b.certified || !std::isfinite(b.residualLowerBound)) return false;
    Certificate c;
    c.kind = CERTIFICATE_INVERSE_DEPTH;
    for (int i = 0; i < n; ++i) {
        c.centers.emplace_back(world.centers[i].x(), world.centers[i].y(), world.centers[i].z());
        c.bearings.emplace_back(world.bearings[i].x(), world.bearings[i].y(), world.bearings[i].z());
    }
    c.point = Vec3d(xw.x(), xw.y(), xw.z());
    c.lowerBound = b.residualLowerBound;
    c.proof = flattenInverseDepthProof(proof);
    *out = std::move(c);
    return true;
}

// ---- The weighted-multiplier certificate (kind CERTIFICATE_WEIGHTED, certificate.hpp (W1)-(W2)).

bool exportWeightedCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                               Certificate* out) {
    const int n = problem.size();
    if (n < 3 || worldRays.size() != n || !x.allFinite()) return false;
    std::vector<double> l;
    if (!weightedMultipliersAt(problem.rays, x, &l)) return false;
    // The world frame: d_ij = scale d_ij(normalized), so l / scale keeps L (as for kind 1).
    Rays world;
    world.centers = worldRays.centers;
    world.bearings = problem.rays.bearings;  // the unit bearings the solve used
    const double scale = problem.normalization.scale;
    for (double& v : l) v /= scale;
    const Eigen::Vector3d xw = problem.toWorld(x);
    std::vector<double> cosineWorld, lWorld;
    CertificateStats stats;
    const CertificateBound b = lagrangianBoundWithTerms(world, xw, l.data(), exportOptions(), &stats, &cosineWorld, &lWorld);
    if (!b.certified || !std::isfinite(b.residualLowerBound) || !(stats.lambdaLowerBound > 0.0)) return false;
    for (double c : cosineWorld)
        if (!(c >= 0.5)) return false;
    Certificate c;
    c.kind = CERTIFICATE_WEIGHTED;
    for (int i = 0; i < n; ++i) {
        c.centers.emplace_back(world.centers[i].x(), world.centers[i].y(), world.centers[i].z());
        c.bearings.emplace_back(world.bearings[i].x(), world.bearings[i].y(), world.bearings[i].z());
        c.mu.push_back(cosineWorld[i] - 1.0);  // exact for cos in [1/2, 1] (Sterbenz)
    }
    c.point = Vec3d(xw.x(), xw.y(), xw.z());
    c.l = lWorld;
    c.tau = stats.lambdaLowerBound;
    c.lowerBound = b.residualLowerBound;
    *out = std::move(c);
    return true;
}

bool exportCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x, int certifiedBy,
                       Certificate* out) {
    if (certifiedBy == 1) return exportLagrangianCertificate(problem, worldRays, x, out);
    if (certifiedBy == 2)
        return exportConvexityCertificate(problem, worldRays, x, out) || exportInverseDepthCertificate(problem, worldRays, x, out);
    return false;
}

bool exportCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                       const AutoStats& stats, Certificate* out) {
    if (stats.certifiedBy == CERTIFIED_LAGRANGIAN && stats.weightedMultipliers)
        return exportWeightedCertificate(problem, worldRays, x, out) || exportLagrangianCertificate(problem, worldRays, x, out);
    return exportCertificate(problem, worldRays, x, stats.certifiedBy, out);
}

}  // namespace detail

bool verifyCertificate(const Certificate& c, double* lowerBound) { return verifyCertificate(c, lowerBound, nullptr); }

namespace {

// The certificate's rays and point for kinds 2 and 5: at least minViews views, finite, the
// bearings unit to 16 eps (the bounds' margins take them unit to 8 eps, as certificate 1's), a
// finite point and a lowerBound that is not NaN; false with the reason otherwise.
bool certificateRays(const Certificate& c, int minViews, detail::Rays* rays, Eigen::Vector3d* point, std::string& why) {
    const auto reject = [&](std::string text) {
        why = std::move(text);
        return false;
    };
    const int n = static_cast<int>(c.centers.size());
    if (n < minViews) return reject(minViews == 2 ? "fewer than two centres" : "fewer than three centres");
    if (static_cast<int>(c.bearings.size()) != n)
        return reject("sizes: " + std::to_string(n) + " centres, " + std::to_string(c.bearings.size()) + " bearings");
    const double eps = std::numeric_limits<double>::epsilon();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d ci(c.centers[i][0], c.centers[i][1], c.centers[i][2]);
        const Eigen::Vector3d wi(c.bearings[i][0], c.bearings[i][1], c.bearings[i][2]);
        if (!ci.allFinite() || !wi.allFinite()) return reject("a non-finite centre or bearing at view " + std::to_string(i));
        if (!(std::abs(wi.squaredNorm() - 1.0) <= 16.0 * eps)) return reject("bearing " + std::to_string(i) + " is not unit");
        rays->centers.push_back(ci);
        rays->bearings.push_back(wi);
    }
    *point = Eigen::Vector3d(c.point[0], c.point[1], c.point[2]);
    if (!point->allFinite()) return reject("the point is not finite");
    if (std::isnan(c.lowerBound)) return reject("lowerBound is NaN");
    return true;
}

// Kind 2: the convexity region on the certificate's rays at its point (certificate.hpp).
bool verifyConvexity(const Certificate& c, double* lowerBound, std::string& why) {
    const auto reject = [&](std::string text) {
        why = std::move(text);
        return false;
    };
    detail::Rays rays;
    Eigen::Vector3d x;
    if (!certificateRays(c, 2, &rays, &x, why)) return false;
    const detail::CertificateBound b = detail::convexityBoundAt(rays, x, detail::exportOptions());
    if (!std::isfinite(b.residualLowerBound))
        return reject("no bound follows: no convexity region at this point (cone radii or the Hessian bound)");
    if (lowerBound) *lowerBound = b.residualLowerBound;
    if (!(c.lowerBound <= b.residualLowerBound))
        return reject(format("lowerBound %.17g above the proven %.17g", c.lowerBound, b.residualLowerBound));
    return true;
}

// Kind CERTIFICATE_INVERSE_DEPTH: the certificate recomputed on the certificate's rays at its
// point; its proof must be the one recomputed (the proof is a function of the data).
bool verifyInverseDepth(const Certificate& c, double* lowerBound, std::string& why) {
    const auto reject = [&](std::string text) {
        why = std::move(text);
        return false;
    };
    detail::Rays rays;
    Eigen::Vector3d x;
    if (!certificateRays(c, 3, &rays, &x, why)) return false;
    detail::InverseDepthProof proof;
    const detail::CertificateBound b = detail::inverseDepthBoundAt(rays, x, detail::exportOptions(), nullptr, &proof);
    if (!std::isfinite(b.residualLowerBound))
        return reject("no bound follows: no inverse-depth region at this point (its enclosure or the Hessian bound)");
    if (lowerBound) *lowerBound = b.residualLowerBound;
    const std::vector<double> expected = detail::flattenInverseDepthProof(proof);
    if (c.proof.size() != expected.size()) return reject("the proof is not the one recomputed (its length)");
    for (size_t t = 0; t < expected.size(); ++t)
        if (!(c.proof[t] == expected[t])) return reject("the proof is not the one recomputed (entry " + std::to_string(t) + ")");
    if (!(c.lowerBound <= b.residualLowerBound))
        return reject(format("lowerBound %.17g above the proven %.17g", c.lowerBound, b.residualLowerBound));
    return true;
}

}  // namespace

bool verifyCertificate(const Certificate& c, double* lowerBound, std::string* reason) {
    if (lowerBound) *lowerBound = -std::numeric_limits<double>::infinity();
    std::string ignored;
    std::string& why = reason ? *reason : ignored;
    why.clear();
    const auto reject = [&](std::string text) {
        why = std::move(text);
        return false;
    };
    if (c.kind == 2) return verifyConvexity(c, lowerBound, why);
    if (c.kind == CERTIFICATE_INVERSE_DEPTH) return verifyInverseDepth(c, lowerBound, why);
    const int n = static_cast<int>(c.centers.size());
    // CERTIFICATE_WEIGHTED: kind 1's inequalities (C1)-(C2) verbatim with its multipliers ((W1)-(W2)).
    if (c.kind != 1 && c.kind != CERTIFICATE_WEIGHTED) return reject(c.kind == 0 ? "kind 0: no certificate" : "kind " + std::to_string(c.kind) + " is not a kind this library verifies");
    if (n < 2) return reject("fewer than two centres");
    if (static_cast<int>(c.bearings.size()) != n || static_cast<int>(c.mu.size()) != n ||
        c.l.size() != static_cast<size_t>(n) * n)
        return reject("sizes: " + std::to_string(n) + " centres, " + std::to_string(c.bearings.size()) + " bearings, " +
                      std::to_string(c.mu.size()) + " mu, " + std::to_string(c.l.size()) + " l entries (need n, n, n, n * n)");
    const double eps = std::numeric_limits<double>::epsilon();
    detail::Rays rays;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d ci(c.centers[i][0], c.centers[i][1], c.centers[i][2]);
        const Eigen::Vector3d wi(c.bearings[i][0], c.bearings[i][1], c.bearings[i][2]);
        if (!ci.allFinite() || !wi.allFinite() || !std::isfinite(c.mu[i]))
            return reject("a non-finite centre, bearing or mu at view " + std::to_string(i));
        // The rigorous bound takes the bearings unit to 8 eps (certificate.hpp, (4)).
        if (!(std::abs(wi.squaredNorm() - 1.0) <= 16.0 * eps)) return reject("bearing " + std::to_string(i) + " is not unit");
        rays.centers.push_back(ci);
        rays.bearings.push_back(wi);
        for (int j = 0; j < n; ++j) {
            const double lij = c.l[static_cast<size_t>(i) * n + j];
            if (!std::isfinite(lij) || lij != c.l[static_cast<size_t>(j) * n + i] || (i == j && lij != 0.0))
                return reject("l is not finite, symmetric with a zero diagonal");
        }
    }
    const Eigen::Vector3d x(c.point[0], c.point[1], c.point[2]);
    if (!x.allFinite()) return reject("the point is not finite");
    if (!(c.tau > 0.0)) return reject("tau <= 0");
    if (std::isnan(c.lowerBound)) return reject("lowerBound is NaN");
    std::vector<double> cosine;
    detail::CertificateStats stats;
    const detail::CertificateBound b =
        detail::lagrangianBoundWithTerms(rays, x, c.l.data(), detail::exportOptions(), &stats, &cosine, nullptr);
    if (!std::isfinite(b.residualLowerBound) || static_cast<int>(cosine.size()) != n)
        return reject("no bound follows: L is not proven positive definite at this point");
    if (lowerBound) *lowerBound = b.residualLowerBound;
    // The certificate's L is the one proven: 1 + mu_i = cos_i as the bound computed them.
    for (int i = 0; i < n; ++i)
        if (!(cosine[i] >= 0.5) || cosine[i] - 1.0 != c.mu[i])
            return reject("mu_" + std::to_string(i) + " is not cos theta_" + std::to_string(i) + "(point) - 1 (or that cos < 1/2)");
    if (!(c.tau <= stats.lambdaLowerBound))
        return reject(format("tau %.17g above the proven lambda_min bound %.17g", c.tau, stats.lambdaLowerBound));
    if (!(c.lowerBound <= b.residualLowerBound))
        return reject(format("lowerBound %.17g above the proven %.17g", c.lowerBound, b.residualLowerBound));
    return true;
}

}  // namespace fisheyetri
}  // namespace cv
