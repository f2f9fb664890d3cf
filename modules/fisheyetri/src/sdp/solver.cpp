// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Infeasible primal-dual interior-point method with Mehrotra predictor-corrector
// (Mehrotra 1992; Todd-Toh-Tutuncu 1998 for SDP; Helmberg-Rendl-Vanderbei-Wolkowicz 1996).
#include "direction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#ifdef FISHEYETRI_SDP_PROFILE
#include <time.h>
#endif

namespace cv {
namespace fisheyetri {
namespace sdp {
namespace detail {

namespace {

// Build with -DFISHEYETRI_SDP_PROFILE to print, at exit, the time spent in each phase of the
// iteration (for the benchmark's profile; off in normal builds, where PROF is a no-op).
#ifdef FISHEYETRI_SDP_PROFILE
struct PhaseTimes {
    const char* names[8] = {"residuals", "operators", "schur", "cholesky", "newton", "steps", "factor-iterate", "other"};
    double t[8] = {};
    ~PhaseTimes() {
        double total = 0.0;
        for (double v : t) total += v;
        for (int i = 0; i < 8; ++i)
            if (t[i] > 0.0)
                std::fprintf(stderr, "sdp profile %-15s %9.3f ms %5.1f%%\n", names[i], t[i] * 1e3,
                             100.0 * t[i] / total);
    }
} g_phaseTimes;
// Thread CPU time (the machine may be shared: wall time would count other processes' slices).
double threadSeconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}
struct PhaseTimer {
    int phase;
    double t0 = threadSeconds();
    explicit PhaseTimer(int p) : phase(p) {}
    ~PhaseTimer() { g_phaseTimes.t[phase] += threadSeconds() - t0; }
};
#define PROF(phase, stmt) do { PhaseTimer _pt(phase); stmt; } while (0)
#else
#define PROF(phase, stmt) do { stmt; } while (0)
#endif

/// Objectives, relative residuals and gap of the current iterate in the user's units, plus the
/// scaled quantities of the infeasibility tests.
struct Measures {
    double pobj = 0, dobj = 0, pres = 0, dres = 0, gap = 0;
    double pobjScaled = 0, dobjScaled = 0;
    double normAX = 0;     ///< ||A(X)|| (scaled)
    double normATyZ = 0;   ///< ||A^T y + Z|| (scaled)
    bool finite = true;
};

// rp = b - A(X), Rd = C - Z - A^T y and the measures of the current (scaled) iterate.
Measures computeResiduals(Impl& w) {
    Measures ms;
    applyA(w, &PsdBlockWork::X, &LpWork::x, w.tmp);
    ms.normAX = w.tmp.norm();
    w.rp = w.b - w.tmp;
    applyAT(w, w.y, &PsdBlockWork::Rd, &LpWork::rd);
    double rd2 = 0.0, aty2 = 0.0, pobj = 0.0;
    for (PsdBlockWork& bw : w.blocks) {
        aty2 += (bw.Rd + bw.Z).squaredNorm();
        bw.Rd = bw.C - bw.Z - bw.Rd;
        rd2 += bw.Rd.squaredNorm();
        pobj += bw.C.cwiseProduct(bw.X).sum();
    }
    aty2 += (w.lp.rd + w.lp.z).squaredNorm();
    w.lp.rd = w.lp.c - w.lp.z - w.lp.rd;
    rd2 += w.lp.rd.squaredNorm();
    pobj += w.lp.c.dot(w.lp.x);
    const double dobj = w.b.dot(w.y);
    const double s = w.scaleB * w.scaleC;
    ms.pobjScaled = pobj;
    ms.dobjScaled = dobj;
    ms.normATyZ = std::sqrt(aty2);
    ms.pobj = s * pobj;
    ms.dobj = s * dobj;
    ms.pres = w.scaleB * w.rp.cwiseProduct(w.rowScale).norm() / (1.0 + w.normB);
    ms.dres = w.scaleC * std::sqrt(rd2) / (1.0 + w.normC);
    ms.gap = std::abs(ms.pobj - ms.dobj) / (1.0 + std::abs(ms.pobj) + std::abs(ms.dobj));
    ms.finite = std::isfinite(ms.pobj) && std::isfinite(ms.dobj) && std::isfinite(ms.pres) &&
                std::isfinite(ms.dres) && std::isfinite(ms.normATyZ) && std::isfinite(ms.normAX);
    return ms;
}

// Cholesky factors of X and Z, and Z^{-1}; false if an iterate is not positive definite.
bool factorIterate(Impl& w) {
    for (PsdBlockWork& bw : w.blocks) {
        if (!bw.X.allFinite() || !bw.Z.allFinite()) return false;
        bw.cholX.compute(bw.X);
        if (bw.cholX.info() != Eigen::Success) return false;
        bw.cholZ.compute(bw.Z);
        if (bw.cholZ.info() != Eigen::Success) return false;
        bw.Zinv.setIdentity();
        bw.cholZ.solveInPlace(bw.Zinv);
    }
    return (w.lp.n == 0) || (w.lp.x.minCoeff() > 0.0 && w.lp.z.minCoeff() > 0.0 &&
                             w.lp.x.allFinite() && w.lp.z.allFinite());
}

// Infeasible starting point of SDPT3 (Toh-Todd-Tutuncu 1999, sec. 4): X_j = xi_j I, Z_j = eta_j I,
// xi_j = max(10, sqrt(n_j), sqrt(n_j) max_k (1 + |b_k|) / (1 + ||A_k^j||_F)),
// eta_j = max(10, sqrt(n_j), max_k ||A_k^j||_F, ||C_j||_F), y = 0.
void initialPoint(Impl& w) {
    const Structure& s = w.s;
    for (size_t j = 0; j < s.blocks.size(); ++j) {
        const PsdBlockPattern& bp = s.blocks[j];
        PsdBlockWork& bw = w.blocks[j];
        const double sq = std::sqrt(static_cast<double>(bp.n));
        double xi = std::max(10.0, sq), eta = std::max({10.0, sq, bw.C.norm()});
        for (size_t p = 0; p < bp.cons.size(); ++p) {
            double a2 = 0.0;
            for (int e = bp.start[p]; e < bp.start[p + 1]; ++e) {
                const double v = w.values[bp.slotOffset + e];
                a2 += (bp.row[e] == bp.col[e] ? 1.0 : 2.0) * v * v;
            }
            const double a = std::sqrt(a2);
            xi = std::max(xi, sq * (1.0 + std::abs(w.b[bp.cons[p]])) / (1.0 + a));
            eta = std::max(eta, a);
        }
        bw.X.setIdentity();
        bw.X *= xi;
        bw.Z.setIdentity();
        bw.Z *= eta;
    }
    if (s.lpSize > 0) {
        const double sq = std::sqrt(static_cast<double>(s.lpSize));
        double xi = std::max(10.0, sq), eta = std::max({10.0, sq, w.lp.c.norm()});
        for (int k = 0; k < s.m; ++k) {
            double a2 = 0.0;
            for (int e = s.lp.rowStart[k]; e < s.lp.rowStart[k + 1]; ++e) {
                const double v = w.values[s.lp.slotOffset + e];
                a2 += v * v;
            }
            if (s.lp.rowStart[k + 1] == s.lp.rowStart[k]) continue;
            const double a = std::sqrt(a2);
            xi = std::max(xi, sq * (1.0 + std::abs(w.b[k])) / (1.0 + a));
            eta = std::max(eta, a);
        }
        w.lp.x.setConstant(xi);
        w.lp.z.setConstant(eta);
    }
    w.y.setZero();
}

// Factor the Schur complement with a ridge relative to each diagonal entry, M_ii (1 + delta),
// raised x10 on failure (up to 1e-4). A ridge delta * max_i M_ii (as before) is far larger than
// the small diagonal entries of the badly scaled Schur complements near the optimum, and one
// step of iterative refinement does not remove it: it left a primal residual floor of ~4e-9 on
// the moment relaxations of bench/sdp (every problem SOLVED_INACCURATE after ~60 iterations, now
// SOLVED in ~25). M is overwritten (only its factor is used afterwards).
bool factorSchur(Impl& w, double regularization) {
    w.schurDiag = w.M.diagonal();
    double delta = regularization;
    for (;;) {
        w.M.diagonal() = w.schurDiag * (1.0 + delta);
        w.cholM.compute(w.M);
        if (w.cholM.info() == Eigen::Success) return true;
        if (delta >= 1e-4) return false;
        delta = delta > 0.0 ? delta * 10.0 : 1e-16;
    }
}

// Maximal primal and dual step lengths along the given directions, capped at @p cap.
void maxSteps(Impl& w, BlockMember dX, BlockMember dZ, LpMember dx, LpMember dz, double cap,
              double* ap, double* ad) {
    double a = std::min(cap, maxStepLp(w.lp.x, w.lp.*dx));
    double b = std::min(cap, maxStepLp(w.lp.z, w.lp.*dz));
    for (PsdBlockWork& bw : w.blocks) {
        // The running minimum as the cap: a block that does not limit it costs one Cholesky.
        a = std::min(a, maxStepPsd(bw, bw.X, bw.*dX, bw.cholX, a));
        b = std::min(b, maxStepPsd(bw, bw.Z, bw.*dZ, bw.cholZ, b));
    }
    *ap = a;
    *ad = b;
}

double innerXZ(const Impl& w) {
    double s = w.lp.x.dot(w.lp.z);
    for (const PsdBlockWork& bw : w.blocks) s += bw.X.cwiseProduct(bw.Z).sum();
    return s;
}

// <X + ap dXa, Z + ad dZa> without forming the sums.
double predictedXZ(const Impl& w, double ap, double ad) {
    double s = (w.lp.x + ap * w.lp.dxa).dot(w.lp.z + ad * w.lp.dza);
    for (const PsdBlockWork& bw : w.blocks)
        s += (bw.X + ap * bw.dXa).cwiseProduct(bw.Z + ad * bw.dZa).sum();
    return s;
}

void saveIterate(Impl& w) {
    for (PsdBlockWork& bw : w.blocks) {
        bw.Xprev = bw.X;
        bw.Zprev = bw.Z;
    }
    w.lp.xprev = w.lp.x;
    w.lp.zprev = w.lp.z;
    w.y_prev = w.y;
}

// Keep (save) or bring back (restore) the best iterate.
void copyBest(Impl& w, bool save) {
    for (PsdBlockWork& bw : w.blocks) {
        if (save) {
            bw.Xbest = bw.X;
            bw.Zbest = bw.Z;
        } else {
            bw.X = bw.Xbest;
            bw.Z = bw.Zbest;
        }
    }
    if (save) {
        w.lp.xbest = w.lp.x;
        w.lp.zbest = w.lp.z;
        w.y_best = w.y;
    } else {
        w.lp.x = w.lp.xbest;
        w.lp.z = w.lp.zbest;
        w.y = w.y_best;
    }
}

// X = Xprev + ap dX, Z = Zprev + ad dZ, y = y_prev + ad dy.
void takeStep(Impl& w, double ap, double ad) {
    for (PsdBlockWork& bw : w.blocks) {
        bw.X = bw.Xprev + ap * bw.dX;
        bw.Z = bw.Zprev + ad * bw.dZ;
    }
    w.lp.x = w.lp.xprev + ap * w.lp.dx;
    w.lp.z = w.lp.zprev + ad * w.lp.dz;
    w.y = w.y_prev + ad * w.dy;
}

// Certificate tests on the iterate (Borchers 1999, CSDP sec. 4): (P) is infeasible if
// b^T y > 0 and ||A^T y + Z|| <= tol * b^T y; (D) is infeasible if <C, X> < 0 and
// ||A(X)|| <= tol * (-<C, X>).
Status certificate(const Measures& ms, double tol) {
    if (ms.dobjScaled > 0.0 && ms.normATyZ <= tol * ms.dobjScaled) return PRIMAL_INFEASIBLE;
    if (ms.pobjScaled < 0.0 && ms.normAX <= tol * -ms.pobjScaled) return DUAL_INFEASIBLE;
    return NOT_RUN;
}

// Unscaled solution (certificates normalized as documented in Status) into *sol.
void writeSolution(const Impl& w, Status status, const Measures& ms, Solution* sol) {
    double sx = w.scaleB, sz = w.scaleC;
    if (status == PRIMAL_INFEASIBLE) sz /= ms.dobj;
    if (status == DUAL_INFEASIBLE) sx /= -ms.pobj;
    const size_t nb = w.blocks.size();
    sol->X.resize(nb);
    sol->Z.resize(nb);
    for (size_t j = 0; j < nb; ++j) {
        sol->X[j] = sx * w.blocks[j].X;
        sol->Z[j] = sz * w.blocks[j].Z;
    }
    sol->xLp = sx * w.lp.x;
    sol->zLp = sz * w.lp.z;
    sol->y = sz * w.y.cwiseQuotient(w.rowScale);
    // No finite iterate at all (data near the largest double overflow the unscaling): zeros, as
    // sdp.hpp documents for NUMERICAL_ERROR, never NaN or infinity.
    bool finite = sol->xLp.allFinite() && sol->zLp.allFinite() && sol->y.allFinite();
    for (size_t j = 0; j < nb; ++j) finite = finite && sol->X[j].allFinite() && sol->Z[j].allFinite();
    if (!finite) {
        for (size_t j = 0; j < nb; ++j) sol->X[j].setZero(), sol->Z[j].setZero();
        sol->xLp.setZero(), sol->zLp.setZero(), sol->y.setZero();
    }
}

Info runIpm(Impl& w, const Settings& st, Solution* sol) {
    Info info;
    initialPoint(w);
    saveIterate(w);
    copyBest(w, true);
    bool breakdown = !factorIterate(w);
    bool stalled = false;
    Status status = NOT_RUN;
    Measures ms;
    double bestScore = std::numeric_limits<double>::infinity();
    int bestIter = 0;
    // Iterations without improvement of max(pres, dres, gap) that count as a stall.
    const int kStallIterations = 5;
    const double nu = static_cast<double>(w.totalDim);
    int iter = 0;
    Direction dir = st.direction;
    bool mayFallBack = st.direction == Direction::HKM && st.ntFallback;
    // Best score of the current run (HKM, then possibly NT), for the stall test.
    double runBestScore = std::numeric_limits<double>::infinity();
    // HKM stalled short of the tolerance: solve again from the start with the NT direction
    // (once); the best iterate over both runs is kept.
    auto fallBackToNt = [&]() {
        if (!mayFallBack) return false;
        mayFallBack = false;
        dir = Direction::NT;
        initialPoint(w);
        saveIterate(w);
        runBestScore = std::numeric_limits<double>::infinity();
        bestIter = iter;
        return factorIterate(w);
    };
    while (!breakdown) {
        PROF(0, ms = computeResiduals(w));
        if (!ms.finite) {
            breakdown = true;
            break;
        }
        if (st.verbose)
            std::fprintf(stderr, "sdp %3d  p %+.10e  d %+.10e  pres %.2e  dres %.2e  gap %.2e\n",
                         iter, ms.pobj, ms.dobj, ms.pres, ms.dres, ms.gap);
        if (ms.pres <= st.tolerance && ms.dres <= st.tolerance && ms.gap <= st.tolerance) {
            status = SOLVED;
            break;
        }
        const double score = std::max({ms.pres, ms.dres, ms.gap});
        if (score < bestScore) {
            bestScore = score;
            copyBest(w, true);
        }
        if (score < runBestScore) {
            runBestScore = score;
            bestIter = iter;
        } else if (iter - bestIter >= kStallIterations &&
                   (runBestScore <= st.inaccurateTolerance ||
                    innerXZ(w) <= st.tolerance * (1.0 + std::abs(ms.pobjScaled) +
                                                  std::abs(ms.dobjScaled)))) {
            // No progress although either an acceptable iterate exists or complementarity has
            // collapsed while a residual is stuck (degenerate problems): stop or fall back.
            if (fallBackToNt()) continue;
            stalled = true;
            break;
        }
        status = certificate(ms, st.infeasibilityTolerance);
        if (status != NOT_RUN || iter >= st.maxIterations) break;
        ++iter;

        const double mu = innerXZ(w) / nu;
        PROF(1, setOperators(w, dir));
        PROF(2, assembleSchur(w));
        bool factored = false;
        PROF(3, factored = w.M.allFinite() && factorSchur(w, st.schurRegularization));
        if (!factored) {
            breakdown = true;
            break;
        }

        // Predictor (affine scaling) direction.
        setPredictorRhs(w);
        PROF(4, solveNewton(w, &PsdBlockWork::dXa, &PsdBlockWork::dZa, w.dya, &LpWork::dxa, &LpWork::dza));
        double ap, ad;
        PROF(5, maxSteps(w, &PsdBlockWork::dXa, &PsdBlockWork::dZa, &LpWork::dxa, &LpWork::dza, 1.0,
                         &ap, &ad));
        const double muAff = std::max(predictedXZ(w, ap, ad), 0.0) / nu;
        // Fraction to the boundary, adaptive as in SDPT3 (Toh-Todd-Tutuncu 1999): close to the
        // boundary only when the predictor could go far.
        const double tau = std::min(st.stepFraction, 0.9 + 0.09 * std::min(ap, ad));
        double sigma = std::pow(muAff / mu, st.centeringExponent);
        if (!std::isfinite(sigma)) sigma = 1.0;
        sigma = std::min(1.0, std::max(0.0, sigma));

        // Corrector direction with the same factorization.
        PROF(4, setCorrectorRhs(w, dir, sigma * mu));
        PROF(4, solveNewton(w, &PsdBlockWork::dX, &PsdBlockWork::dZ, w.dy, &LpWork::dx, &LpWork::dz));
        PROF(5, maxSteps(w, &PsdBlockWork::dX, &PsdBlockWork::dZ, &LpWork::dx, &LpWork::dz,
                         1.0 / tau, &ap, &ad));
        ap = std::min(1.0, tau * ap);
        ad = std::min(1.0, tau * ad);
        if (st.verbose)
            std::fprintf(stderr, "         mu %.2e  sigma %.2e  alpha p %.3f  d %.3f\n", mu, sigma,
                         ap, ad);
        if (!(ap >= st.minStep || ad >= st.minStep)) {
            if (fallBackToNt()) continue;
            stalled = true;
            break;
        }

        saveIterate(w);
        bool ok = false;
        for (int tries = 0; tries < 8 && !ok; ++tries) {
            PROF(6, takeStep(w, ap, ad); ok = factorIterate(w));
            ap *= 0.5;
            ad *= 0.5;
        }
        if (!ok) {
            takeStep(w, 0.0, 0.0);
            breakdown = !factorIterate(w);
            ms = computeResiduals(w);
            stalled = true;
            break;
        }
    }

    if (status == NOT_RUN) {
        // Infeasibility is judged on the last iterate (certificates grow along the iterations);
        // anything else returns the best iterate.
        const double looseTol = std::sqrt(st.infeasibilityTolerance);
        const Status cert = ms.finite ? certificate(ms, looseTol) : NOT_RUN;
        if (bestScore <= st.inaccurateTolerance || cert == NOT_RUN) {
            copyBest(w, false);
            ms = computeResiduals(w);
            const double worst = std::max({ms.pres, ms.dres, ms.gap});
            if (ms.finite && worst <= st.tolerance) status = SOLVED;
            else if (ms.finite && worst <= st.inaccurateTolerance) status = SOLVED_INACCURATE;
            else if (breakdown || stalled || !ms.finite) status = NUMERICAL_ERROR;
            else status = MAX_ITERATIONS;
        } else {
            status = cert;
        }
    }
    if (!ms.finite) {
        initialPoint(w);
        ms = computeResiduals(w);
    }
    info.status = status;
    info.iterations = iter;
    // Data near the largest double can overflow even the initial point's figures (fuzz_sdp,
    // test/fuzz/corpus/sdp/finding_nan_info): Info then carries the sentinels of sdp.hpp, not NaN.
    const double inf = std::numeric_limits<double>::infinity();
    const auto orSentinel = [](double v, double sentinel) { return std::isnan(v) ? sentinel : v; };
    info.primalObjective = orSentinel(ms.pobj, inf);
    info.dualObjective = orSentinel(ms.dobj, -inf);
    info.primalResidual = orSentinel(ms.pres, inf);
    info.dualResidual = orSentinel(ms.dres, inf);
    info.gap = orSentinel(ms.gap, inf);
    if (sol) writeSolution(w, status, ms, sol);
    return info;
}

}  // namespace
}  // namespace detail

Info solve(const Problem& problem, const Settings& settings, Workspace& workspace,
           Solution* solution) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string why;
    if (!settings.isValid(&why)) throw std::invalid_argument("sdp::solve: invalid settings: " + why);
    detail::validateProblem(problem);
    if (!workspace.matches(problem)) workspace.setup(problem);
    Workspace::Impl& w = *workspace.impl_;
    detail::loadScaledData(problem, settings.scaling, w);
    Info info = detail::runIpm(w, settings, solution);
    info.solveTime =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return info;
}

Info solve(const Problem& problem, const Settings& settings, Solution* solution) {
    Workspace workspace;
    return solve(problem, settings, workspace, solution);
}

}  // namespace sdp
}  // namespace fisheyetri
}  // namespace cv
