// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#include "certificate_export.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "certificate.hpp"
#include "certificate_inverse_depth.hpp"
#include "certificate_sparse.hpp"
#include "certificate_weighted.hpp"
#include "multiplier_pattern.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

// The decision's tolerance of the exported and re-checked bound: the library's defaults.
const CertificateOptions& exportOptions() {
    static const CertificateOptions o;
    return o;
}

// The rays a certificate states, in the world frame of the call: the caller's centres and the unit
// bearings the solve used (a rotation of the world's, exact as the solve saw them).
Rays certificateWorldRays(const PointProblem& problem, const Rays& worldRays) {
    Rays world;
    world.centers = worldRays.centers;
    world.bearings = problem.rays.bearings;
    return world;
}

// Writes the rays into the certificate's centers and bearings (n x 3 each).
void fillRays(const Rays& world, Certificate* c) {
    const int n = world.size();
    c->centers.reserve(n);
    c->bearings.reserve(n);
    for (int i = 0; i < n; ++i) {
        c->centers.emplace_back(world.centers[i].x(), world.centers[i].y(), world.centers[i].z());
        c->bearings.emplace_back(world.bearings[i].x(), world.bearings[i].y(), world.bearings[i].z());
    }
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
    const Rays world = certificateWorldRays(problem, worldRays);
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
    fillRays(world, &c);
    for (int i = 0; i < n; ++i) c.mu.push_back(cosineWorld[i] - 1.0);  // exact for cos in [1/2, 1] (Sterbenz)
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
    const Rays world = certificateWorldRays(problem, worldRays);
    const Eigen::Vector3d xw = problem.toWorld(x);
    const CertificateBound b = convexityBoundAt(world, xw, exportOptions());
    if (!b.certified || !std::isfinite(b.residualLowerBound)) return false;
    Certificate c;
    c.kind = 2;
    fillRays(world, &c);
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
    const Rays world = certificateWorldRays(problem, worldRays);
    const Eigen::Vector3d xw = problem.toWorld(x);
    InverseDepthProof proof;
    const CertificateBound b = inverseDepthBoundAt(world, xw, exportOptions(), nullptr, &proof);
    if (!b.certified || !std::isfinite(b.residualLowerBound)) return false;
    Certificate c;
    c.kind = CERTIFICATE_INVERSE_DEPTH;
    fillRays(world, &c);
    c.point = Vec3d(xw.x(), xw.y(), xw.z());
    c.lowerBound = b.residualLowerBound;
    c.proof = flattenInverseDepthProof(proof);
    *out = std::move(c);
    return true;
}

// ---- The weighted-multiplier certificate (kind CERTIFICATE_WEIGHTED, certificate.hpp (W1)-(W2)).

namespace {

/** exportWeightedCertificate() with the normalized frame's multipliers l (n x n, symmetric). */
bool exportWeightedCertificateWith(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                                   std::vector<double> l, Certificate* out) {
    const int n = problem.size();
    // The world frame: d_ij = scale d_ij(normalized), so l / scale keeps L (as for kind 1).
    const Rays world = certificateWorldRays(problem, worldRays);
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
    fillRays(world, &c);
    for (int i = 0; i < n; ++i) c.mu.push_back(cosineWorld[i] - 1.0);  // exact for cos in [1/2, 1] (Sterbenz)
    c.point = Vec3d(xw.x(), xw.y(), xw.z());
    c.l = lWorld;
    c.tau = stats.lambdaLowerBound;
    c.lowerBound = b.residualLowerBound;
    *out = std::move(c);
    return true;
}

}  // namespace

bool exportWeightedCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                               Certificate* out) {
    const int n = problem.size();
    if (n < 3 || worldRays.size() != n || !x.allFinite()) return false;
    std::vector<double> l;
    if (!weightedMultipliersAt(problem.rays, x, &l)) return false;
    return exportWeightedCertificateWith(problem, worldRays, x, std::move(l), out);
}

bool exportSparseWeightedCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x, int band,
                                     int hubs, Certificate* out) {
    const int n = problem.size();
    if (n < 3 || worldRays.size() != n || !x.allFinite()) return false;
    std::vector<double> l;
    if (!sparseWeightedMultipliersAt(problem.rays, x, bandPlusHubsPattern(problem.rays, band, hubs), &l)) return false;
    return exportWeightedCertificateWith(problem, worldRays, x, std::move(l), out);
}

// ---- The SDP step's certificate (kind CERTIFICATE_SDP, certificate.hpp (S1)-(S7)).

std::vector<double> flattenSdpCertificate(const PointProblem& problem, const SdpCertificateData& d) {
    const int n = problem.size();
    std::vector<double> v;
    const auto push3 = [&](const Eigen::Vector3d& a) { v.insert(v.end(), {a[0], a[1], a[2]}); };
    v.insert(v.end(), {2.0, static_cast<double>(n), d.sparse ? 1.0 : 0.0, static_cast<double>(static_cast<int>(d.relaxation.cheirality)),
                       d.relaxation.boxLocalizers ? 1.0 : 0.0, d.relaxation.ballRows ? 1.0 : 0.0, problem.minDistance, problem.maxDistance});
    push3(problem.normalization.origin);
    v.push_back(problem.normalization.scale);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) v.push_back(d.R(r, c));
    push3(d.x0c);
    v.insert(v.end(), {d.snapped ? 1.0 : 0.0, d.snapDistance, d.unitSlack});
    if (d.snapped) {
        for (const Eigen::Vector3d& c : d.snappedRays.centers) push3(c);
        for (const Eigen::Vector3d& w : d.snappedRays.bearings) push3(w);
        v.insert(v.end(), d.givenLow.begin(), d.givenLow.end());
    }
    const RelaxationFrame& f = d.frame;
    push3(f.x0);
    v.insert(v.end(), {f.tau, f.sigma, f.minDistance, f.maxDistance, f.f0});
    for (const std::vector<double>* b : {&f.dLow, &f.dHigh, &f.dLowTight, &f.dHighTight}) v.insert(v.end(), b->begin(), b->end());
    v.insert(v.end(), {d.objectiveConstant, d.upper, d.snappedBound});
    v.push_back(static_cast<double>(d.primal.X.size()));
    for (const Eigen::MatrixXd& X : d.primal.X) v.push_back(static_cast<double>(X.rows()));
    for (const Eigen::MatrixXd& X : d.primal.X)
        for (int r = 0; r < X.rows(); ++r)
            for (int c = 0; c < X.cols(); ++c) v.push_back(X(r, c));
    v.push_back(static_cast<double>(d.primal.xLp.size()));
    for (int q = 0; q < d.primal.xLp.size(); ++q) v.push_back(d.primal.xLp[q]);
    // The completions (S5): per PSD block the diagonal t (s_j), k, then k times (s_i, v_i).
    for (const EigenvalueShift& e : d.shifts) {
        for (int a = 0; a < e.t.size(); ++a) v.push_back(e.t[a]);
        v.push_back(static_cast<double>(e.s.size()));
        for (size_t i = 0; i < e.s.size(); ++i) {
            v.push_back(e.s[i]);
            for (int a = 0; a < e.V.rows(); ++a) v.push_back(e.V(a, static_cast<int>(i)));
        }
    }
    return v;
}

bool parseSdpCertificate(const std::vector<double>& p, int n, double* minDistanceRel, double* maxDistanceRel,
                         Normalization* normalization, SdpCertificateData* d, std::string* why) {
    size_t at = 0;
    bool ok = true;
    const auto next = [&]() {
        if (at >= p.size()) {
            ok = false;
            return 0.0;
        }
        return p[at++];
    };
    const auto next3 = [&]() {
        Eigen::Vector3d a;
        for (int k = 0; k < 3; ++k) a[k] = next();
        return a;
    };
    const auto count = [&](double limit) {
        const double c = next();
        if (!(c >= 0.0 && c <= limit && c == std::floor(c))) ok = false;
        return ok ? static_cast<int>(c) : 0;
    };
    const auto fail = [&](const char* text) {
        if (why) *why = text;
        return false;
    };
    if (!(next() == 2.0)) return fail("the proof is not of layout 2");
    if (!(next() == n)) return fail("the proof's view count is not the certificate's");
    const double sparse = next(), cheirality = next(), box = next(), ball = next();
    if (!((sparse == 0.0 || sparse == 1.0) && (cheirality == 0.0 || cheirality == 1.0 || cheirality == 2.0) &&
          (box == 0.0 || box == 1.0) && (ball == 0.0 || ball == 1.0)))
        return fail("the proof's relaxation flags are malformed");
    d->sparse = sparse == 1.0;
    d->relaxation.cheirality = static_cast<CheiralityMultiplier>(static_cast<int>(cheirality));
    d->relaxation.boxLocalizers = box == 1.0;
    d->relaxation.ballRows = ball == 1.0;
    *minDistanceRel = next();
    *maxDistanceRel = next();
    normalization->origin = next3();
    normalization->scale = next();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) d->R(r, c) = next();
    d->x0c = next3();
    const double snapped = next();
    d->snapped = snapped == 1.0;
    d->snapDistance = next();
    d->unitSlack = next();
    if (!ok || !(snapped == 0.0 || snapped == 1.0)) return fail("the proof is truncated or malformed (its frame)");
    if (d->snapped) {
        d->snappedRays.centers.resize(n);
        d->snappedRays.bearings.resize(n);
        for (int i = 0; i < n; ++i) d->snappedRays.centers[i] = next3();
        for (int i = 0; i < n; ++i) d->snappedRays.bearings[i] = next3();
        d->givenLow.resize(n);
        for (int i = 0; i < n; ++i) d->givenLow[i] = next();
    }
    RelaxationFrame& f = d->frame;
    f.x0 = next3();
    f.tau = next();
    f.sigma = next();
    f.minDistance = next();
    f.maxDistance = next();
    f.f0 = next();
    for (std::vector<double>* b : {&f.dLow, &f.dHigh, &f.dLowTight, &f.dHighTight}) {
        b->resize(n);
        for (int i = 0; i < n; ++i) (*b)[i] = next();
    }
    d->objectiveConstant = next();
    d->upper = next();
    d->snappedBound = next();
    const int B = count(4096.0);
    if (!ok) return fail("the proof is truncated or malformed (the solver frame)");
    std::vector<int> sizes(B);
    for (int j = 0; j < B; ++j) sizes[j] = count(4096.0);
    if (!ok) return fail("the proof's block sizes are malformed");
    d->primal.X.assign(B, Eigen::MatrixXd());
    for (int j = 0; j < B; ++j) {
        if (static_cast<double>(sizes[j]) * sizes[j] > static_cast<double>(p.size() - std::min(at, p.size())))
            return fail("the proof is truncated (the primal)");
        d->primal.X[j].resize(sizes[j], sizes[j]);
        for (int r = 0; r < sizes[j]; ++r)
            for (int c = 0; c < sizes[j]; ++c) d->primal.X[j](r, c) = next();
    }
    const int lp = count(1e6);
    if (!ok || static_cast<size_t>(lp) + at > p.size()) return fail("the proof's LP block is malformed or truncated");
    d->primal.xLp.resize(lp);
    for (int q = 0; q < lp; ++q) d->primal.xLp[q] = next();
    d->shifts.assign(B, EigenvalueShift());
    for (int j = 0; j < B && ok; ++j) {
        EigenvalueShift& e = d->shifts[j];
        if (static_cast<double>(sizes[j]) + 1.0 > static_cast<double>(p.size() - std::min(at, p.size())))
            return fail("the proof's completions are truncated or malformed");
        e.t.resize(sizes[j]);
        for (int a = 0; a < sizes[j]; ++a) e.t[a] = next();
        const int k = count(sizes[j]);
        if (!ok || static_cast<double>(k) * (sizes[j] + 1) > static_cast<double>(p.size() - std::min(at, p.size())))
            return fail("the proof's completions are truncated or malformed");
        e.s.resize(k);
        e.V.resize(sizes[j], k);
        for (int i = 0; i < k; ++i) {
            e.s[i] = next();
            for (int a = 0; a < sizes[j]; ++a) e.V(a, i) = next();
        }
    }
    if (!ok || at != p.size()) return fail("the proof is malformed: truncated or with trailing numbers");
    d->valid = ok;
    return ok || fail("the proof is truncated");
}

bool exportSdpCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                          const SdpCertificateData& data, Certificate* out) {
    const int n = problem.size();
    if (!data.valid || !data.snapped || n < 2 || worldRays.size() != n || !x.allFinite() || !(data.bound > 0.0)) return false;
    Certificate c;
    c.kind = CERTIFICATE_SDP;
    fillRays(certificateWorldRays(problem, worldRays), &c);
    const Eigen::Vector3d xw = problem.toWorld(x);
    c.point = Vec3d(xw.x(), xw.y(), xw.z());
    c.lowerBound = data.bound;
    c.proof = flattenSdpCertificate(problem, data);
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
    if (stats.certifiedBy == CERTIFIED_SDP) return exportSdpCertificate(problem, worldRays, x, stats.sdpCertificate, out);
    if (stats.certifiedBy == CERTIFIED_LAGRANGIAN && stats.weightedMultipliers)
        return (stats.sparseMultipliers &&
                exportSparseWeightedCertificate(problem, worldRays, x, stats.sparseBand, stats.sparseHubs, out)) ||
               exportWeightedCertificate(problem, worldRays, x, out) || exportLagrangianCertificate(problem, worldRays, x, out);
    return exportCertificate(problem, worldRays, x, stats.certifiedBy, out);
}

}  // namespace detail

bool verifyCertificate(const Certificate& c, double* lowerBound) { return verifyCertificate(c, lowerBound, nullptr); }

namespace {

// Sets the reason and returns false: how every check below refuses a certificate.
bool reject(std::string& why, std::string text) {
    why = std::move(text);
    return false;
}

// The certificate's rays and point for kinds 2 and 5: at least minViews views, finite, the
// bearings unit to 16 eps (the bounds' margins take them unit to 8 eps, as certificate 1's), a
// finite point and a lowerBound that is not NaN; false with the reason otherwise.
bool certificateRays(const Certificate& c, int minViews, detail::Rays* rays, Eigen::Vector3d* point, std::string& why) {
    const int n = static_cast<int>(c.centers.size());
    if (n < minViews) return reject(why, minViews == 2 ? "fewer than two centres" : "fewer than three centres");
    if (static_cast<int>(c.bearings.size()) != n)
        return reject(why, "sizes: " + std::to_string(n) + " centres, " + std::to_string(c.bearings.size()) + " bearings");
    const double eps = std::numeric_limits<double>::epsilon();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d ci(c.centers[i][0], c.centers[i][1], c.centers[i][2]);
        const Eigen::Vector3d wi(c.bearings[i][0], c.bearings[i][1], c.bearings[i][2]);
        if (!ci.allFinite() || !wi.allFinite()) return reject(why, "a non-finite centre or bearing at view " + std::to_string(i));
        if (!(std::abs(wi.squaredNorm() - 1.0) <= 16.0 * eps)) return reject(why, "bearing " + std::to_string(i) + " is not unit");
        rays->centers.push_back(ci);
        rays->bearings.push_back(wi);
    }
    *point = Eigen::Vector3d(c.point[0], c.point[1], c.point[2]);
    if (!point->allFinite()) return reject(why, "the point is not finite");
    if (std::isnan(c.lowerBound)) return reject(why, "lowerBound is NaN");
    return true;
}

// Kind 2: the convexity region on the certificate's rays at its point (certificate.hpp).
bool verifyConvexity(const Certificate& c, double* lowerBound, std::string& why) {
    detail::Rays rays;
    Eigen::Vector3d x;
    if (!certificateRays(c, 2, &rays, &x, why)) return false;
    const detail::CertificateBound b = detail::convexityBoundAt(rays, x, detail::exportOptions());
    if (!std::isfinite(b.residualLowerBound))
        return reject(why, "no bound follows: no convexity region at this point (cone radii or the Hessian bound)");
    if (lowerBound) *lowerBound = b.residualLowerBound;
    if (!(c.lowerBound <= b.residualLowerBound))
        return reject(why, format("lowerBound %.17g above the proven %.17g", c.lowerBound, b.residualLowerBound));
    return true;
}

// Kind CERTIFICATE_INVERSE_DEPTH: the certificate recomputed on the certificate's rays at its
// point; its proof must be the one recomputed (the proof is a function of the data).
bool verifyInverseDepth(const Certificate& c, double* lowerBound, std::string& why) {
    detail::Rays rays;
    Eigen::Vector3d x;
    if (!certificateRays(c, 3, &rays, &x, why)) return false;
    detail::InverseDepthProof proof;
    const detail::CertificateBound b = detail::inverseDepthBoundAt(rays, x, detail::exportOptions(), nullptr, &proof);
    if (!std::isfinite(b.residualLowerBound))
        return reject(why, "no bound follows: no inverse-depth region at this point (its enclosure or the Hessian bound)");
    if (lowerBound) *lowerBound = b.residualLowerBound;
    const std::vector<double> expected = detail::flattenInverseDepthProof(proof);
    if (c.proof.size() != expected.size()) return reject(why, "the proof is not the one recomputed (its length)");
    for (size_t t = 0; t < expected.size(); ++t)
        if (!(c.proof[t] == expected[t])) return reject(why, "the proof is not the one recomputed (entry " + std::to_string(t) + ")");
    if (!(c.lowerBound <= b.residualLowerBound))
        return reject(why, format("lowerBound %.17g above the proven %.17g", c.lowerBound, b.residualLowerBound));
    return true;
}

// Kind CERTIFICATE_SDP: the relaxation rebuilt from the certificate's rays (certificate.hpp (S1)-(S7)),
// the primal's bound evaluated anew and carried back.
bool verifySdp(const Certificate& c, double* lowerBound, std::string& why) {
    detail::Rays rays;
    Eigen::Vector3d x;
    if (!certificateRays(c, 2, &rays, &x, why)) return false;
    const int n = rays.size();
    double minRel = 0.0, maxRel = 0.0;
    detail::Normalization normalization;
    detail::SdpCertificateData data;
    if (!detail::parseSdpCertificate(c.proof, n, &minRel, &maxRel, &normalization, &data, &why)) return false;
    detail::PointProblem problem;
    if (!(minRel > 0.0 && maxRel > minRel && std::isfinite(maxRel)) || !detail::makeProblem(rays, minRel, maxRel, &problem))
        return reject(why, "the distance settings are invalid or the rays are degenerate");
    if (!(problem.normalization.origin.array() == normalization.origin.array()).all() ||
        !(problem.normalization.scale == normalization.scale))
        return reject(why, "the normalization is not the rays'");
    detail::SdpTriangulator triangulator;
    std::string because;
    const double bound = triangulator.recheck(problem, data, &because);
    if (!std::isfinite(bound)) return reject(why, "no bound follows: " + because);
    if (lowerBound) *lowerBound = bound;
    if (!(c.lowerBound <= bound)) return reject(why, format("lowerBound %.17g above the proven %.17g", c.lowerBound, bound));
    return true;
}

}  // namespace

bool verifyCertificate(const Certificate& c, double* lowerBound, std::string* reason) {
    if (lowerBound) *lowerBound = -std::numeric_limits<double>::infinity();
    std::string ignored;
    std::string& why = reason ? *reason : ignored;
    why.clear();
    if (c.kind == 2) return verifyConvexity(c, lowerBound, why);
    if (c.kind == CERTIFICATE_INVERSE_DEPTH) return verifyInverseDepth(c, lowerBound, why);
    if (c.kind == CERTIFICATE_SDP) return verifySdp(c, lowerBound, why);
    const int n = static_cast<int>(c.centers.size());
    // CERTIFICATE_WEIGHTED: kind 1's inequalities (C1)-(C2) verbatim with its multipliers ((W1)-(W2)).
    if (c.kind != 1 && c.kind != CERTIFICATE_WEIGHTED) return reject(why, c.kind == 0 ? "kind 0: no certificate" : "kind " + std::to_string(c.kind) + " is not a kind this library verifies");
    if (n < 2) return reject(why, "fewer than two centres");
    if (static_cast<int>(c.bearings.size()) != n || static_cast<int>(c.mu.size()) != n ||
        c.l.size() != static_cast<size_t>(n) * n)
        return reject(why, "sizes: " + std::to_string(n) + " centres, " + std::to_string(c.bearings.size()) + " bearings, " +
                      std::to_string(c.mu.size()) + " mu, " + std::to_string(c.l.size()) + " l entries (need n, n, n, n * n)");
    const double eps = std::numeric_limits<double>::epsilon();
    detail::Rays rays;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d ci(c.centers[i][0], c.centers[i][1], c.centers[i][2]);
        const Eigen::Vector3d wi(c.bearings[i][0], c.bearings[i][1], c.bearings[i][2]);
        if (!ci.allFinite() || !wi.allFinite() || !std::isfinite(c.mu[i]))
            return reject(why, "a non-finite centre, bearing or mu at view " + std::to_string(i));
        // The rigorous bound takes the bearings unit to 8 eps (certificate.hpp, (4)).
        if (!(std::abs(wi.squaredNorm() - 1.0) <= 16.0 * eps)) return reject(why, "bearing " + std::to_string(i) + " is not unit");
        rays.centers.push_back(ci);
        rays.bearings.push_back(wi);
        for (int j = 0; j < n; ++j) {
            const double lij = c.l[static_cast<size_t>(i) * n + j];
            if (!std::isfinite(lij) || lij != c.l[static_cast<size_t>(j) * n + i] || (i == j && lij != 0.0))
                return reject(why, "l is not finite, symmetric with a zero diagonal");
        }
    }
    const Eigen::Vector3d x(c.point[0], c.point[1], c.point[2]);
    if (!x.allFinite()) return reject(why, "the point is not finite");
    if (!(c.tau > 0.0)) return reject(why, "tau <= 0");
    if (std::isnan(c.lowerBound)) return reject(why, "lowerBound is NaN");
    std::vector<double> cosine;
    detail::CertificateStats stats;
    const detail::CertificateBound b =
        detail::lagrangianBoundWithTerms(rays, x, c.l.data(), detail::exportOptions(), &stats, &cosine, nullptr);
    if (!std::isfinite(b.residualLowerBound) || static_cast<int>(cosine.size()) != n)
        return reject(why, "no bound follows: L is not proven positive definite at this point");
    if (lowerBound) *lowerBound = b.residualLowerBound;
    // The certificate's L is the one proven: 1 + mu_i = cos_i as the bound computed them.
    for (int i = 0; i < n; ++i)
        if (!(cosine[i] >= 0.5) || cosine[i] - 1.0 != c.mu[i])
            return reject(why, "mu_" + std::to_string(i) + " is not cos theta_" + std::to_string(i) + "(point) - 1 (or that cos < 1/2)");
    if (!(c.tau <= stats.lambdaLowerBound))
        return reject(why, format("tau %.17g above the proven lambda_min bound %.17g", c.tau, stats.lambdaLowerBound));
    if (!(c.lowerBound <= b.residualLowerBound))
        return reject(why, format("lowerBound %.17g above the proven %.17g", c.lowerBound, b.residualLowerBound));
    return true;
}

}  // namespace fisheyetri
}  // namespace cv
