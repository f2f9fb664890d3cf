// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#include "certificate_export.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "certificate.hpp"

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
    if (!std::isfinite(b.residualLowerBound) || !(stats.lambdaLowerBound > 0.0)) return false;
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

}  // namespace detail

bool verifyCertificate(const Certificate& c, double* lowerBound) {
    if (lowerBound) *lowerBound = -std::numeric_limits<double>::infinity();
    const int n = static_cast<int>(c.centers.size());
    if (c.kind != 1 || n < 2 || static_cast<int>(c.bearings.size()) != n || static_cast<int>(c.mu.size()) != n ||
        c.l.size() != static_cast<size_t>(n) * n)
        return false;
    const double eps = std::numeric_limits<double>::epsilon();
    detail::Rays rays;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d ci(c.centers[i][0], c.centers[i][1], c.centers[i][2]);
        const Eigen::Vector3d wi(c.bearings[i][0], c.bearings[i][1], c.bearings[i][2]);
        if (!ci.allFinite() || !wi.allFinite() || !std::isfinite(c.mu[i])) return false;
        // The rigorous bound takes the bearings unit to 8 eps (certificate.hpp, (4)).
        if (!(std::abs(wi.squaredNorm() - 1.0) <= 16.0 * eps)) return false;
        rays.centers.push_back(ci);
        rays.bearings.push_back(wi);
        for (int j = 0; j < n; ++j) {
            const double lij = c.l[static_cast<size_t>(i) * n + j];
            if (!std::isfinite(lij) || lij != c.l[static_cast<size_t>(j) * n + i] || (i == j && lij != 0.0)) return false;
        }
    }
    const Eigen::Vector3d x(c.point[0], c.point[1], c.point[2]);
    if (!x.allFinite() || !(c.tau > 0.0) || std::isnan(c.lowerBound)) return false;
    std::vector<double> cosine;
    detail::CertificateStats stats;
    const detail::CertificateBound b =
        detail::lagrangianBoundWithTerms(rays, x, c.l.data(), detail::exportOptions(), &stats, &cosine, nullptr);
    if (!std::isfinite(b.residualLowerBound) || static_cast<int>(cosine.size()) != n) return false;
    if (lowerBound) *lowerBound = b.residualLowerBound;
    // The certificate's L is the one proven: 1 + mu_i = cos_i as the bound computed them.
    for (int i = 0; i < n; ++i)
        if (!(cosine[i] >= 0.5) || cosine[i] - 1.0 != c.mu[i]) return false;
    return c.tau <= stats.lambdaLowerBound && c.lowerBound <= b.residualLowerBound;
}

}  // namespace fisheyetri
}  // namespace cv
