// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// METHOD_SDP pipeline (Chesi TAC 2014 Theorems 1-2) on the embedded solver.
#include "sdp_method.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "local_refine.hpp"
#include "rigorous_pd.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

Candidate describe(const PointProblem& problem, const Eigen::Vector3d& point) {
    Candidate c;
    c.point = point;
    c.valid = point.allFinite();
    if (!c.valid) return c;
    c.residual = residual(problem.rays, point);
    c.feasible = problem.isFeasible(point);
    return c;
}

}  // namespace

double lowerBoundFromSolution(const RelaxationFrame& frame, double objectiveConstant, const sdp::Problem& problem,
                              const sdp::Solution& solution, const Eigen::VectorXd& momentBound, SafeBoundTerms* terms,
                              sdp::Solution* evaluated, double* upperOut, bool repair, const ProblemRadius* radius) {
    // U of the exact relaxation (the data's radii charged) plus the radius of o_0, rounded up: then
    // tau^2 (o_0 - U) <= tau^2 (o~_0 - U~) for the exact o~_0 and the exact relaxation's U~.
    double upper = safeDualUpperBound(problem, solution, momentBound, terms, evaluated, repair, radius);
    if (radius) upper = upper + inflated(radius->objectiveConstant, 1.0) + 4.0 * kUnitRoundoff * std::abs(upper);
    if (upperOut) *upperOut = upper;
    // tau^2 (o_0 - U) carries 3 roundings: rounded down (rigorous_pd.hpp).
    const double raw = frame.tau * frame.tau * (objectiveConstant - upper);
    const double bound = raw >= 0.0 ? deflated(raw, 3.0) : inflated(raw, 3.0);
    return std::isfinite(bound) ? bound : -std::numeric_limits<double>::infinity();
}

Candidate candidateFromMoments(const PointProblem& problem, const RelaxationFrame& frame,
                               const MomentRelaxation& relaxation, const sdp::Solution& solution) {
    const Eigen::VectorXd z = relaxation.firstMoments(solution.y);
    return describe(problem, frame.x0 + frame.sigma * z.head<3>());
}

Candidate candidateFromEigenvector(const PointProblem& problem, const RelaxationFrame& frame,
                                   const sdp::Solution& solution) {
    if (solution.X.empty()) return Candidate();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(solution.X[0]);
    if (eig.info() != Eigen::Success) return Candidate();
    const Eigen::VectorXd v = eig.eigenvectors().col(0);
    // Gram basis of clique 0: 1, then the variables (delta first), so t(z) = (1, delta, ...).
    Eigen::Vector3d delta;
    for (int k = 0; k < 3; ++k) delta[k] = v[1 + k] / v[0];
    return describe(problem, frame.x0 + frame.sigma * delta);
}

bool certifies(double residual, bool feasible, double residualLowerBound, const SdpOptions& options) {
    if (!feasible || !std::isfinite(residual) || !std::isfinite(residualLowerBound)) return false;
    // Rounded toward failure: the computed f is within gamma_{2n+8} of the exact one (residual():
    // n terms of at most 8 roundings; gamma_4096 covers n <= 2044 and is 4.5e-13, far below
    // certRelTol), the difference one more rounding.
    const double g = gammaUpper(4096.0);
    const double gap = inflated(residual * (1.0 + g) - residualLowerBound, 1.0);
    return gap <= std::max(deflated(options.certRelTol * residual * (1.0 - g), 1.0), deflated(options.certAbsTol, 0.0));
}

SdpTriangulator::Shape& SdpTriangulator::shapeFor(int n, bool sparse, const RelaxationOptions& relaxation) {
    std::unique_ptr<Shape>& shape =
        shapes_[std::make_tuple(n, sparse, static_cast<int>(relaxation.cheirality), relaxation.boxLocalizers, relaxation.ballRows)];
    if (!shape) {
        shape.reset(new Shape());
        shape->relaxation.reset(new MomentRelaxation(n, sparse, relaxation));
    }
    return *shape;
}

namespace {

// sdpIterationWork()'s fixed terms (see there).
constexpr double kIterationOverhead = 2e5;
constexpr double kBlockOverhead = 1.5e5;
constexpr double kBlockOverheadPerEntry = 5e3;

}  // namespace

double defaultSdpWorkBudget() {
    // 2.5e9 units: at most ~0.5 s of CPU on the machine of bench/sdp_work_study (0.06-0.2 ns per
    // unit across the shapes), so that a whole point, with its local solves and polishes, stays
    // within about a second (bench/bench_pathological).
#ifdef FISHEYETRI_SDP_WORK_BUDGET
    return FISHEYETRI_SDP_WORK_BUDGET;
#else
    return 2.5e9;
#endif
}

double sdpIterationWork(const sdp::Problem& problem) {
    const double m = problem.numConstraints();
    const int blocks = static_cast<int>(problem.psdBlockSizes.size());
    // Per block (the LP block last): entries, and constraints touching it (lastCon: the last one counted).
    std::vector<double> nnz(blocks + 1, 0.0), touching(blocks + 1, 0.0);
    std::vector<int> lastCon(blocks + 1, -1);
    for (int k = 0; k < problem.numConstraints(); ++k)
        for (const sdp::Entry& e : problem.A[k]) {
            const int b = std::min(std::max(e.block, 0), blocks);
            nnz[b] += 1.0;
            if (lastCon[b] != k) lastCon[b] = k, touching[b] += 1.0;
        }
    // Fixed costs per iteration and per block (the step lengths' eigenvalues, the factorizations and
    // Eigen's dynamic-size overhead), which dominate the small relaxations: fitted to the CPU time
    // per iteration of every shape (bench/sdp_work_study).
    double work = m * m * m / 3.0 + m * m + kIterationOverhead;
    for (int b = 0; b < blocks; ++b) {
        const double s = problem.psdBlockSizes[b];
        work += nnz[b] * (s * s + touching[b]) + 10.0 * s * s * s + kBlockOverhead + kBlockOverheadPerEntry * s * s;
    }
    work += nnz[blocks] * (2.0 + touching[blocks]) + 10.0 * problem.lpSize;
    return work;
}

namespace {

// FNV-1a over the bits of the solver's input.
unsigned long long hashOf(const sdp::Problem& problem) {
    unsigned long long h = 1469598103934665603ull;
    const auto mix = [&](double v) {
        unsigned long long bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        for (int i = 0; i < 8; ++i) {
            h ^= (bits >> (8 * i)) & 0xffull;
            h *= 1099511628211ull;
        }
    };
    for (const auto& Ak : problem.A)
        for (const sdp::Entry& e : Ak) mix(e.value);
    for (int k = 0; k < problem.b.size(); ++k) mix(problem.b[k]);
    for (const sdp::Entry& e : problem.C) mix(e.value);
    return h;
}

}  // namespace

bool SdpTriangulator::solveStage(const PointProblem& problem, const Frames& frames, const RelaxationOptions& relaxation,
                                 const SdpOptions& options, double* workLeft, Estimate* out, SdpStats* stats) {
    const Rays& rays = problem.rays;
    const RelaxationFrame& frame = frames.solverFrame;
    Shape& shape = shapeFor(rays.size(), options.sparse, relaxation);
    // The iterations the work left pays for (the structure, so the work of an iteration, is fixed
    // per shape: known before the build from the second point on).
    sdp::Settings settings = options.settings;
    const auto affordable = [&]() {
        if (!(options.workBudget > 0.0)) return true;
        const double iterations = std::floor(std::max(*workLeft, 0.0) / shape.iterationWork);
        if (iterations < std::min(settings.maxIterations, kMinBudgetedIterations)) return false;
        settings.maxIterations = static_cast<int>(std::min<double>(settings.maxIterations, iterations));
        return true;
    };
    if (shape.iterationWork >= 0.0 && !affordable()) return false;
    // The snapped data (identical bits in two frames of a similarity, so the identical
    // interior-point path and bound; Frames::givenBound() carries the bound to the data as given).
    const double constant = shape.relaxation->build(*frames.solverRays, frames.solverFrame, &shape.problem, &shape.radius);
    stats->solverInputHash = hashOf(shape.problem);
    if (shape.iterationWork < 0.0) {
        shape.iterationWork = sdpIterationWork(shape.problem);
        if (!affordable()) return false;
    }
    stats->info = sdp::solve(shape.problem, settings, shape.workspace, &shape.solution);
    ++stats->stages;
    const double work = shape.iterationWork * stats->info.iterations;
    stats->work += work;
    *workLeft -= work;
    if (settings.maxIterations < options.settings.maxIterations && stats->info.iterations >= settings.maxIterations &&
        stats->info.status == sdp::MAX_ITERATIONS)
        stats->budgetSpent = true;  // cut by the work budget
    out->iterations = stats->info.iterations;
    out->converged = stats->info.status == sdp::SOLVED || stats->info.status == sdp::SOLVED_INACCURATE;
    if (!out->converged) return true;

    // Every stage's bound is valid, however inexact its solve (safe_bound.hpp): keep the largest.
    {
        sdp::Solution evaluated;
        double upper = 0.0;
        const double snappedBound =
            lowerBoundFromSolution(frame, constant, shape.problem, shape.solution, shape.relaxation->momentBounds(*frames.solverRays, frame),
                                   &stats->bound, options.keepCertificate ? &evaluated : nullptr, &upper, true, &shape.radius);
        const double bound = frames.givenBound(snappedBound);
        if (options.keepCertificate && bound > out->residualLowerBound) {
            // The stage whose bound becomes the point's (read only: what the decision used).
            SdpCertificateData& c = stats->certificate;
            c.valid = true;
            c.sparse = options.sparse;
            c.relaxation = relaxation;
            c.snapped = frames.snapped;
            c.snapDistance = frames.snapDistance;
            c.unitSlack = frames.unitSlack;
            c.snappedRays = frames.snapped ? *frames.solverRays : Rays();
            c.givenLow = frames.givenLow;
            c.frame = frame;
            c.objectiveConstant = constant;
            c.upper = upper;
            c.snappedBound = snappedBound;
            c.bound = bound;
            c.primal = std::move(evaluated);
            c.shifts = stats->bound.shifts;
        }
        out->residualLowerBound = std::max(out->residualLowerBound, bound);
    }

    stats->fromMoments = candidateFromMoments(problem, frame, *shape.relaxation, shape.solution);
    stats->fromEigenvector = candidateFromEigenvector(problem, frame, shape.solution);
    {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(shape.solution.Z[0], Eigen::EigenvaluesOnly);
        const Eigen::VectorXd ev = eig.eigenvalues();
        const double top = std::max(ev.maxCoeff(), 1e-300);
        stats->momentRank = static_cast<int>((ev.array() > 1e-6 * top).count());
    }
    // Best feasible point: the one so far, or a polished candidate if better.
    Candidate best = describe(problem, out->point);
    for (const Candidate* c : {&stats->fromMoments, &stats->fromEigenvector}) {
        if (!c->valid) continue;
        Candidate polished = *c;
        if (options.polish && c->feasible)
            polished = describe(problem, refineLocal(problem, c->point, options.polishOptions).point);
        if (polished.feasible && (!best.feasible || polished.residual < best.residual)) best = polished;
    }
    out->point = best.point;
    out->residual = best.residual;
    out->feasible = best.feasible;
    out->exact = certifies(best.residual, best.feasible, out->residualLowerBound, options);
    return true;
}

Eigen::Matrix3d canonicalRotationOf(const Rays& rays) {
    const int n = rays.size();
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& w : rays.bearings) m += w;
    // e1: the mean bearing (the viewing direction), or the first bearing when the bearings cancel.
    Eigen::Vector3d e1 = m.norm() > 1e-3 * n ? m.normalized() : Eigen::Vector3d(rays.bearings[0].normalized());
    // e2: the first centre (in view order, which a similarity keeps) whose part across e1 is at
    // least a quarter of the largest; then the bearings the same way; then any axis across e1.
    const auto across = [&](const std::vector<Eigen::Vector3d>& v, Eigen::Vector3d* out) {
        double largest = 0.0;
        for (const Eigen::Vector3d& a : v) largest = std::max(largest, (a - e1.dot(a) * e1).norm());
        if (!(largest > 1e-9)) return false;
        for (const Eigen::Vector3d& a : v) {
            const Eigen::Vector3d p = a - e1.dot(a) * e1;
            if (p.norm() >= 0.25 * largest) {
                *out = p.normalized();
                return true;
            }
        }
        return false;
    };
    Eigen::Vector3d e2;
    if (!across(rays.centers, &e2) && !across(rays.bearings, &e2)) {
        int k = 0;
        e1.cwiseAbs().minCoeff(&k);
        e2 = e1.cross(Eigen::Vector3d::Unit(k)).normalized();
    }
    e2 = (e2 - e1.dot(e2) * e1).normalized();  // one Gram-Schmidt pass more: orthonormal to round-off
    Eigen::Matrix3d R;
    R.col(0) = e1;
    R.col(1) = e2;
    R.col(2) = e1.cross(e2).normalized();
    return R;
}

double roundToGrid(double v, int e) { return std::ldexp(std::round(std::ldexp(v, -e)), e); }

void snapToSolverGrid(const Rays& rays, const Eigen::Vector3d& x0, double sigma, Rays* snappedRays, Eigen::Vector3d* snappedX0) {
    const int n = rays.size();
    snappedRays->centers.resize(n);
    snappedRays->bearings.resize(n);
    for (int i = 0; i < n; ++i) {
        Eigen::Vector3d c, w;
        for (int k = 0; k < 3; ++k) {
            c[k] = roundToGrid(rays.centers[i][k], kSolverGridExponent);
            w[k] = roundToGrid(rays.bearings[i][k], kSolverGridExponent);
        }
        snappedRays->centers[i] = c;
        // A unit bearing has a coordinate >= 1/sqrt(3), far above the grid: w is not 0.
        snappedRays->bearings[i] = w.normalized();
    }
    const int e = kSolverCentreGridExponent + (sigma > 0.0 && std::isfinite(sigma) ? std::ilogb(sigma) : 0);
    for (int k = 0; k < 3; ++k) (*snappedX0)[k] = roundToGrid(x0[k], e);
}

SdpTriangulator::Frames SdpTriangulator::framesFor(const PointProblem& problem, const Eigen::Vector3d& x0, bool snap) {
    Frames f;
    f.solverRays = &problem.rays;
    f.solverFrame = makeFrame(problem.rays, x0, problem.minDistance, problem.maxDistance);
    if (!snap) return f;
    const int n = problem.size();
    const double eps = std::numeric_limits<double>::epsilon();
    Eigen::Vector3d xs;
    snapToSolverGrid(problem.rays, x0, f.solverFrame.sigma, &snapped_, &xs);
    // |c'_i - c_i| <= sqrt(3) h / 2 (each coordinate rounded to the nearest multiple of h).
    const double h = std::ldexp(1.0, kSolverGridExponent), dc = 0.8660254037844387 * h * (1.0 + 1e-12);
    const double epsSolver = problem.minDistance - dc;
    if (!xs.allFinite() || !(epsSolver > 0.0) || !isFeasible(problem.rays, xs, problem.minDistance, problem.maxDistance) ||
        !isFeasible(snapped_, xs, epsSolver, problem.maxDistance))
        return f;
    // The data as given at xs: its sublevel set {f <= f(xs)} holds the global minimizer x*, and
    // its distance bounds hold at x* and at xs (makeFrame()).
    const RelaxationFrame given = makeFrame(problem.rays, xs, problem.minDistance, problem.maxDistance);
    if (!std::isfinite(given.f0)) return f;
    // d_i >= |w_i - w'_i| + |u_i(x) - u'_i(x)| at x* and xs, u = (x - c) / |x - c|, with
    // |u - u'| <= 2 |c - c'| / |x - c| and |x - c_i| >= l_i (the distance bounds).
    double sumD2 = 0.0, maxD = 0.0, unitSlack = 0.0;
    std::vector<double> givenLow(n);
    for (int i = 0; i < n; ++i) {
        const double l = std::max(given.dLow[i], given.dLowTight[i]);
        givenLow[i] = l;
        const double d = ((snapped_.bearings[i] - problem.rays.bearings[i]).norm() + 8.0 * eps + 2.0 * dc / l) * (1.0 + 1e-12);
        sumD2 += d * d;
        maxD = std::max(maxD, d);
        unitSlack = std::max(unitSlack, std::abs(problem.rays.bearings[i].squaredNorm() - 1.0));
    }
    // x* is feasible for the snapped data with eps - dc: |x* - c'| >= |x* - c| - dc, and
    // w'.u' >= w.u - d_i >= 1 - n f(xs) - d_i > 0 (each term 1 - w.u of f(x*) <= f(xs) is <= n f(xs)).
    if (!(1.0 - n * given.f0 * (1.0 + 1e-9) - maxD > 0.0) || !std::isfinite(sumD2)) return f;
    // D = sqrt(mean d_i^2), rounded up to a power of two (equal in two frames unless D sits within
    // round-off of one). With g(x) = (1/2n) sum |w_i - u_i(x)|^2 (the relaxation's objective) and g'
    // the snapped data's, the triangle inequality in R^n gives |sqrt(g(x)) - sqrt(g'(x))| <= D / sqrt(2).
    const double D = std::ldexp(1.0, std::ilogb(std::sqrt(sumD2 / n) * (1.0 + 1e-12)) + 1);
    // The level of the solver's distance bounds: g'(x*) <= (sqrt(g(x*)) + D/sqrt2)^2, g(x*) <= f(x*) +
    // slack <= f(xs) + slack <= g(xs) + 2 slack <= (sqrt(g'(xs)) + D/sqrt2)^2 + 2 slack, and f' <= g' + slack'
    // (slack: the bearings' |1 - |w|^2| / 2, at most a few eps): all on the snapped data, equal in two frames.
    double gs = 0.0;
    for (int i = 0; i < n; ++i) gs += (snapped_.bearings[i] - (xs - snapped_.centers[i]).normalized()).squaredNorm();
    gs = gs / (2.0 * n) * (1.0 + 1e-12);
    const double tiny = 64.0 * eps;
    const double level = std::pow(std::sqrt(gs) + 1.4142135623730951 * D + std::sqrt(2.0 * tiny), 2.0) * (1.0 + 1e-12) + tiny;
    RelaxationFrame solver = makeFrame(snapped_, xs, epsSolver, problem.maxDistance, level);
    if (!std::isfinite(solver.f0)) return f;
    f.solverRays = &snapped_;
    f.solverFrame = solver;
    f.snapDistance = D;
    f.givenLow = std::move(givenLow);
    // |1 - |w|^2| / 2 (f = g - that, term by term); the computed |w|^2 is within 3 eps of the true
    // one, so 8 eps covers every bearing unit to 8 eps (all of makeProblem()'s), the same in every frame.
    f.unitSlack = unitSlack <= 8.0 * eps ? 8.0 * eps : 0.5 * unitSlack + 4.0 * eps;
    f.snapped = true;
    return f;
}

double SdpTriangulator::Frames::givenBound(double snappedBound) const {
    if (!snapped) return snappedBound;
    if (!(snappedBound > 0.0)) return std::min(snappedBound, 0.0);
    // sqrt(g(x*)) >= sqrt(g'(x*)) - D / sqrt2 >= sqrt(L') - D / sqrt2, and f >= g - slack; each
    // operation rounded toward the bound (rigorous_pd.hpp).
    const double root = deflated(deflated(std::sqrt(snappedBound), 1.0) - inflated(0.7071067811865476 * snapDistance, 2.0), 1.0);
    if (!(root > 0.0)) return -unitSlack;
    return deflated(deflated(root * root, 1.0) - unitSlack, 1.0);
}

void SdpTriangulator::canonicalize(const PointProblem& problem, const Eigen::Matrix3d& R) {
    canonical_.rays.centers.resize(problem.size());
    canonical_.rays.bearings.resize(problem.size());
    for (int i = 0; i < problem.size(); ++i) {
        canonical_.rays.centers[i] = R.transpose() * problem.rays.centers[i];
        canonical_.rays.bearings[i] = (R.transpose() * problem.rays.bearings[i]).normalized();
    }
    canonical_.normalization = problem.normalization;
    canonical_.minDistance = problem.minDistance;
    canonical_.maxDistance = problem.maxDistance;
}

namespace {

bool sameVectors(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (!(a[i].array() == b[i].array()).all()) return false;
    return true;
}

}  // namespace

double SdpTriangulator::recheck(const PointProblem& problem, const SdpCertificateData& data, std::string* why) {
    const double none = -std::numeric_limits<double>::infinity();
    const auto reject = [&](const char* text) {
        if (why) *why = text;
        return none;
    };
    const int n = problem.size();
    if (n < 2 || !data.x0c.allFinite()) return reject("fewer than two views or a non-finite x0c");
    if (!data.sparse && n > kMaxDenseSdpViews) return reject("a dense relaxation beyond its view limit");
    // (S1) the canonical frame, recomputed from the certificate's rays.
    const Eigen::Matrix3d R = canonicalRotationOf(problem.rays);
    if (!(R.array() == data.R.array()).all()) return reject("R is not the canonical rotation of the rays");
    canonicalize(problem, R);
    // (S2)-(S3) the snapping and the frame, recomputed from x0c.
    const Frames frames = framesFor(canonical_, data.x0c, true);
    if (!frames.snapped || !data.snapped) return reject("the data do not snap at x0c (or the certificate is not snapped)");
    if (!sameVectors(frames.solverRays->centers, data.snappedRays.centers) ||
        !sameVectors(frames.solverRays->bearings, data.snappedRays.bearings))
        return reject("the snapped rays are not the rays' snapping");
    if (!(frames.snapDistance == data.snapDistance) || !(frames.unitSlack == data.unitSlack) || frames.givenLow != data.givenLow)
        return reject("D, unitSlack or l_i is not the one recomputed");
    const RelaxationFrame& f = frames.solverFrame;
    const RelaxationFrame& g = data.frame;
    if (!(f.x0.array() == g.x0.array()).all() || !(f.tau == g.tau) || !(f.sigma == g.sigma) || !(f.minDistance == g.minDistance) ||
        !(f.maxDistance == g.maxDistance) || !(f.f0 == g.f0) || f.dLow != g.dLow || f.dHigh != g.dHigh ||
        f.dLowTight != g.dLowTight || f.dHighTight != g.dHighTight)
        return reject("the solver frame (x0, tau, sigma, eps, rho, f0 or the distance bounds) is not the one recomputed");
    // (S4) the relaxation, rebuilt.
    MomentRelaxation relaxation(n, data.sparse, data.relaxation);
    sdp::Problem sdpProblem;
    ProblemRadius radius;
    const double constant = relaxation.build(*frames.solverRays, f, &sdpProblem, &radius);
    if (!(constant == data.objectiveConstant)) return reject("o_0 is not the relaxation's");
    const int B = sdpProblem.lpBlock();
    if (static_cast<int>(data.primal.X.size()) != B || data.primal.xLp.size() != sdpProblem.lpSize)
        return reject("the primal's blocks are not the relaxation's");
    for (int j = 0; j < B; ++j) {
        const Eigen::MatrixXd& X = data.primal.X[j];
        if (X.rows() != sdpProblem.psdBlockSizes[j] || X.cols() != X.rows()) return reject("the primal's blocks are not the relaxation's");
        if (!X.allFinite() || !(X.array() == X.transpose().array()).all()) return reject("a primal block is not finite and symmetric");
    }
    // (S5)-(S6) the primal's bound, evaluated anew (no repair), then (S7).
    double upper = 0.0;
    SafeBoundTerms terms;
    const double snappedBound = lowerBoundFromSolution(f, constant, sdpProblem, data.primal, relaxation.momentBounds(*frames.solverRays, f),
                                                       &terms, nullptr, &upper, false, &radius);
    if (!(std::isfinite(upper) && data.upper >= upper)) return reject("U is below the primal's bound");
    if (terms.shifts.size() != data.shifts.size()) return reject("the primal's completions are not the ones recomputed");
    for (size_t j = 0; j < terms.shifts.size(); ++j) {
        const EigenvalueShift &a = terms.shifts[j], &b = data.shifts[j];
        if (a.t.size() != b.t.size() || !(a.t.array() == b.t.array()).all() || a.s != b.s || a.V.rows() != b.V.rows() || a.V.cols() != b.V.cols() || !(a.V.array() == b.V.array()).all())
            return reject("the primal's completions are not the ones recomputed");
    }
    return frames.givenBound(snappedBound);
}

Estimate SdpTriangulator::solve(const PointProblem& problem, const Eigen::Vector3d& x0, const SdpOptions& options,
                                SdpStats* stats) {
    SdpStats localStats;
    SdpStats& st = stats ? *stats : localStats;
    if (problem.size() < 1 || !x0.allFinite()) return solveInFrame(problem, x0, options, &st);
    // The canonical frame: x' = R^T x (the rays are already centred at the centres' mean and
    // scaled by makeProblem()). The relaxation, its interior-point path and the polish run there,
    // so that a rotation of the world reaches the solver as round-off only.
    const Eigen::Matrix3d R = canonicalRotationOf(problem.rays);
    canonicalize(problem, R);
    const Eigen::Vector3d x0c = R.transpose() * x0;
    snapping_ = true;
    const Estimate e = solveInFrame(canonical_, x0c, options, &st);
    snapping_ = false;
    if (st.certificate.valid) {
        st.certificate.R = R;
        st.certificate.x0c = x0c;
    }
    for (Candidate* c : {&st.fromMoments, &st.fromEigenvector}) {
        if (!c->valid) continue;
        c->point = R * c->point;
        c->residual = residual(problem.rays, c->point);
        c->feasible = problem.isFeasible(c->point);
    }
    // Back in the caller's frame: the point (x0 itself when no candidate beat it), f and the
    // decision evaluated on the caller's rays; the bound is the canonical relaxation's.
    Estimate out = e;
    out.point = e.point == x0c ? x0 : Eigen::Vector3d(R * e.point);
    out.residual = residual(problem.rays, out.point);
    out.feasible = problem.isFeasible(out.point);
    if (!(out.feasible && out.residual <= residual(problem.rays, x0)) && e.point != x0c) {
        out.point = x0;
        out.residual = residual(problem.rays, x0);
        out.feasible = problem.isFeasible(x0);
    }
    out.exact = certifies(out.residual, out.feasible, out.residualLowerBound, options);
    // A near miss, f - f_lower within kNearMissFactor times the test's threshold, is solved once
    // more on another interior-point path, and the better bound kept (each bound holds: the
    // decision is still the safe bound's). Whether a run ends accurate enough to certify depends
    // on round-off: the same instance in two frames of a similarity changed its exact flag 4 times
    // in 3 10^4 instances (test_properties.cpp), each a run that ended less accurate in one frame
    // only. The second run: at tolerance certRelTol / 10 when sdpTolerance is looser than that
    // (the bound's gap then depends on where the path stops); else with the other search direction
    // (NT for HKM), whose round-off differs.
    const double threshold = std::max(options.certRelTol * out.residual, options.certAbsTol);
    const double refined = std::max(1e-12, 0.1 * options.certRelTol);
    if (!retried_ && !out.exact && out.feasible && std::isfinite(out.residualLowerBound) &&
        out.residual - out.residualLowerBound <= kNearMissFactor * threshold) {
        SdpOptions other = options;
        if (options.settings.tolerance > refined) {
            other.settings.tolerance = refined;
        } else {
            other.settings.direction =
                options.settings.direction == sdp::Direction::HKM ? sdp::Direction::NT : sdp::Direction::HKM;
            other.settings.ntFallback = false;
        }
        SdpStats retry;
        retried_ = true;
        const Estimate again = solve(problem, x0, other, &retry);
        retried_ = false;
        st.nearMissRetried = true;
        if (again.exact || (std::isfinite(again.residualLowerBound) && again.residualLowerBound > out.residualLowerBound &&
                            again.residual <= out.residual)) {
            retry.nearMissRetried = true;
            st = retry;
            return again;
        }
    }
    return out;
}

Estimate SdpTriangulator::solveInFrame(const PointProblem& problem, const Eigen::Vector3d& x0, const SdpOptions& options,
                                       SdpStats* stats) {
    SdpStats localStats;
    SdpStats& st = stats ? *stats : localStats;
    st = SdpStats();
    Estimate out = estimateAt(problem, x0);
    out.converged = false;
    // f is a mean of 1 - cos >= 0: 0 is a bound before any relaxation (it certifies noise-free
    // points, f <= certAbsTol, whatever the solver's accuracy).
    out.residualLowerBound = 0.0;
    // One frame for all stages: the box localizers' bounds hold on the sublevel set of f(x0).
    const Frames frames = framesFor(problem, x0, snapping_);
    const RelaxationFrame& frame = frames.solverFrame;
    st.snapped = frames.snapped;
    // A dense relaxation whose first stage would spend the work budget in fewer than
    // kTypicalStageIterations iterations (n >= 10 at the default) cannot certify within it: the
    // sparse one instead, as tight except with outliers (README) and far cheaper.
    if (!options.sparse && options.workBudget > 0.0) {
        Shape& dense = shapeFor(problem.size(), false, options.relaxation);
        if (dense.iterationWork < 0.0) {
            dense.relaxation->build(*frames.solverRays, frame, &dense.problem);
            dense.iterationWork = sdpIterationWork(dense.problem);
        }
        if (dense.iterationWork * kTypicalStageIterations > options.workBudget) {
            SdpOptions sparse = options;
            sparse.sparse = true;
            const Estimate e = solveInFrame(problem, x0, sparse, &st);
            st.denseOverBudget = true;
            return e;
        }
    }
    // The stages share options.iterationBudget: each gets what is left (at most its own cap).
    SdpOptions stageOptions = options;
    int left = options.iterationBudget > 0 ? options.iterationBudget : std::numeric_limits<int>::max();
    // And SdpOptions::workBudget (each iteration weighted by its stage's work).
    double workLeft = options.workBudget;
    const auto stage = [&](const RelaxationOptions& relaxation) {
        if (left <= 0) {
            st.budgetSpent = true;  // the point stays uncertified
            return;
        }
        stageOptions.settings.maxIterations = std::min(options.settings.maxIterations, left);
        if (!solveStage(problem, frames, relaxation, stageOptions, &workLeft, &out, &st)) {
            st.budgetSpent = true;  // the work left does not pay for this stage: uncertified
            left = 0;
            return;
        }
        left -= st.info.iterations;
        st.totalIterations += st.info.iterations;
        // A stage that spent its whole cap without converging stalled: the tighter stages are
        // larger problems on the same data. (An early NUMERICAL_ERROR is cheap, and a later
        // stage may still certify the point.)
        const bool converged = st.info.status == sdp::SOLVED || st.info.status == sdp::SOLVED_INACCURATE;
        if (options.stopAfterStall && !converged && st.info.iterations >= stageOptions.settings.maxIterations) {
            st.stalled = true;
            left = 0;
        }
    };
    if (!(options.sparse && options.sparseTightenedOnly)) stage(options.relaxation);
    if (!out.exact && (options.tighten || (options.sparse && options.sparseTightenedOnly))) stage(options.tightened);
    if (!out.exact && options.tightenFurther) stage(options.further);
    return out;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
