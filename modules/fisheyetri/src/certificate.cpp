// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificates 1 (Lagrangian dual) and 2 (convexity region).
#include "certificate.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "certificate_internal.hpp"
#include "linalg.hpp"
#include "rigorous_pd.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.14159265358979323846;

using cert1::Outcome;
using cert1::Workspace;
using cert1::boundOf;
using cert1::workspace;

/** Lower triangle of L - tau I (row-major, m = 3n): diagonal blocks cos_i I, block (j, i) for
 * j > i equal to L_ij^T = l_ij [d_ij]_x, d_ij = c_j - c_i. Returns max |entry|. */
double fillL(const Rays& rays, const Workspace& ws, int n, double tau, double* A) {
    const int m = 3 * n;
    std::fill(A, A + static_cast<size_t>(m) * m, 0.0);
    double amax = 0.0;
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) A[static_cast<size_t>(3 * i + k) * m + 3 * i + k] = ws.cosine[i] - tau;
        amax = std::max(amax, std::abs(ws.cosine[i]));
        for (int j = i + 1; j < n; ++j) {
            const double lij = ws.l[static_cast<size_t>(i) * n + j];
            const Eigen::Vector3d d = (rays.centers[j] - rays.centers[i]) * lij;
            // l [d]_x = [[0, -d3, d2], [d3, 0, -d1], [-d2, d1, 0]] as block (j, i).
            double* b0 = A + static_cast<size_t>(3 * j) * m + 3 * i;
            double* b1 = b0 + m;
            double* b2 = b1 + m;
            b0[1] = -d.z(); b0[2] = d.y();
            b1[0] = d.z();  b1[2] = -d.x();
            b2[0] = -d.y(); b2[1] = d.x();
            amax = std::max(amax, d.cwiseAbs().maxCoeff());
        }
    }
    return amax;
}

/** A lower bound on lambda_min(L) from the n x n comparison matrix M (M_ii = cos_i, M_ij =
 * -m_ij with m_ij >= ||L_ij||_2 = |l_ij| |d_ij|): for every v = (v_i), with z_i = |v_i|,
 * v^T L v >= sum_i cos_i z_i^2 - sum_{i != j} ||L_ij|| z_i z_j >= z^T M z >= lambda_min(M) |v|^2
 * (larger magnitudes only lower z^T M z for z >= 0). The stored m_ij is the computed
 * |l_ij| ||fl(c_j - c_i)|| rounded up past its at most 8 roundings (inflated()), so M holds it
 * exactly off the diagonal (entry error 0); the diagonal cos_i - tau carries one rounding.
 * choleskyProvesShiftedPd() on M - tau I then proves lambda_min(L) >= lambda_min(M) >= tau -
 * delta, rounded down; 0 when it proves nothing. It sits between block Gershgorin (M's row sums)
 * and the Cholesky of the 3n x 3n L, at about 1/27 of the latter's cost. The matrices are the
 * dense pair loop's or a pattern's (cert1::ShiftMatrices). */
double comparisonMatrixBound(cert1::ShiftMatrices& matrices, double cmin, double tauReq, bool smallestFirst,
                             bool collatzWielandt, int* proof) {
    // smallestFirst (the bound alone): the certifying shift only, as for the 3n x 3n Cholesky
    // (lagrangianBound()); else 1/4 of min cos first.
    const double tauCert = std::max(4.0 * tauReq, 1e-9);
    smallestFirst = smallestFirst && tauCert < 0.25 * cmin;
    const double taus[2] = {smallestFirst ? tauCert : 0.25 * cmin, smallestFirst ? -1.0 : tauCert};
    for (double tau : taus) {
        if (!(tau > 0.0) || !(tau < cmin)) continue;
        matrices.comparisonAt(tau);
        // First the Collatz-Wielandt bound of the Z-matrix M (zMatrixLowerBound(), O(n^2) per power
        // step): when it proves lambda_min(M) >= tau, the bound is the one the Cholesky below would
        // prove on success, tau - delta (choleskyShiftedPdDelta(): the same bits), which is below
        // tau, so it holds; else the Cholesky as before.
        if (collatzWielandt && matrices.collatzWielandt(tau) >= tau) {
            const double delta = matrices.comparisonDelta();
            *proof = CertificateStats::COLLATZ_WIELANDT;
            if (delta < tau) return deflated(tau - delta, 1.0);
        }
        const double delta = matrices.comparisonCholesky();
        *proof = CertificateStats::COMPARISON_CHOLESKY;
        if (delta < tau) return deflated(tau - delta, 1.0);
    }
    return 0.0;
}

/** The shift proofs' matrices of the dense pair loop: the n x n comparison matrix and the 3n x 3n
 * L - tau I in ws.A (row-major, lower triangle), the views in their own order. */
class DenseShiftMatrices : public cert1::ShiftMatrices {
public:
    DenseShiftMatrices(const Rays& rays, Workspace& ws, int n) : rays_(rays), ws_(ws), n_(n) {}
    void comparisonAt(double tau) override {
        const int n = n_;
        double* M = ws_.A.data();
        for (int i = 0; i < n; ++i) {
            M[static_cast<size_t>(i) * n + i] = ws_.cosine[i] - tau;
            if (filled_) continue;
            // m_ij = |l_ij| ||fl(d_ij)|| as the pair loop computed it (ws.lr, the same bits), rounded up.
            for (int j = 0; j < i; ++j) M[static_cast<size_t>(i) * n + j] = -inflated(ws_.lr[static_cast<size_t>(j) * n + i], 8.0);
        }
        filled_ = true;  // M's off-diagonal holds -m_ij (the Cholesky overwrites it)
    }
    double collatzWielandt(double target) override {
        return zMatrixLowerBound(ws_.A.data(), ws_.cosine.data(), n_, target, cert1::kCollatzWielandtSteps, ws_.zWork.data());
    }
    double comparisonDelta() override { return choleskyShiftedPdDelta(ws_.A.data(), n_, 0.0, gammaUpper(1.0)); }
    double comparisonCholesky() override {
        filled_ = false;
        return choleskyProvesShiftedPd(ws_.A.data(), n_, 0.0, gammaUpper(1.0));
    }
    double lagrangianCholesky(double tau) override {
        filled_ = false;
        fillL(rays_, ws_, n_, tau, ws_.A.data());
        return choleskyProvesShiftedPd(ws_.A.data(), 3 * n_, gammaUpper(2.0), gammaUpper(1.0));
    }

private:
    const Rays& rays_;
    Workspace& ws_;
    int n_;
    bool filled_ = false;
};

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/** min of sin over [lo, hi]: 0 unless the interval lies inside (0, pi) (sin is concave there). */
double sinMin(double lo, double hi) {
    if (!(lo > 0.0) || !(hi < kPi)) return 0.0;
    return std::min(std::sin(lo), std::sin(hi));
}

/** max of sin over [lo, hi] clipped to [0, pi]. */
double sinMax(double lo, double hi) {
    lo = std::max(lo, 0.0);
    hi = std::min(hi, kPi);
    if (lo <= 0.5 * kPi && hi >= 0.5 * kPi) return 1.0;
    return std::max(std::sin(lo), std::sin(hi));
}

Estimate withOutcome(const PointProblem& problem, const Eigen::Vector3d& x, const Outcome& o, CertificateStats* stats) {
    Estimate e;
    e.point = x;
    e.residual = std::isnan(o.residual) ? residual(problem.rays, x) : o.residual;
    e.feasible = problem.isFeasible(x);
    e.converged = true;
    e.residualLowerBound = o.residualLowerBound;
    e.exact = o.certified && e.feasible;
    if (stats) {
        stats->lambdaLowerBound = o.lambdaLowerBound;
        stats->kktResidual = o.kktResidual;
        stats->shiftProof = o.shiftProof;
    }
    return e;
}

/** Upper bounds of certificate 1's exact ||r|| and |e| (header: "Rigorous decision"). */
struct ErrorBounds {
    double rnorm = 0.0, eAbs = 0.0;
};

ErrorBounds rigorousErrors(int n, double r2, double coupling, double e, double eScale, double eTerms) {
    ErrorBounds b;
    // ||r||: each of the 3n components of r carries at most n + 6 roundings, relative to
    // |cos_i u_i| + |w_i| + sum_j |l_ij| |d_ij| |u_j| <= (2 + R_i)(1 + gamma_8) <= (1 + coupling)(1 + gamma_8);
    // the computed norm sqrt(r2) carries 3n + 2.
    const double perComponent = inflated(gammaUpper(n + 6.0) * (1.0 + coupling), 10.0);
    b.rnorm = inflated(inflated(std::sqrt(r2), 3.0 * n + 2.0) + std::sqrt(3.0 * n) * perComponent, 2.0);
    // |e|: each of the N = n(n+1)/2 terms is within gamma_10 of 2 |l_ij| |d_ij| (resp. |cos_i - 1|),
    // their shares of eScale (itself a sum of N positive terms); the recursive sum adds at most
    // gamma_N times the computed terms' sum of |.|, eTerms.
    const double N = 0.5 * n * (n + 1.0);
    b.eAbs = inflated(std::abs(e) + 2.0 * gammaUpper(10.0) * inflated(eScale, N) + gammaUpper(N) * inflated(eTerms, N), 3.0);
    return b;
}

/** The decision and bound of certificate 1 from its error-bounded terms, with directed rounding
 * (header: "Rigorous decision"). */
struct Decision {
    bool certified = false;
    double lowerBound = -std::numeric_limits<double>::infinity();
};

Decision rigorousDecision(int n, double F, double eAbs, double rnorm, double tauLb, const CertificateOptions& options) {
    Decision d;
    const double Fup = inflated(F, n + 5.0), Fdown = deflated(F, n + 5.0);
    const double slack = inflated(eAbs / n + rnorm * rnorm / (2.0 * n * tauLb), 6.0);
    // f >= F(u*) + e/n - ||r||^2 / (2 n tau) for every x, to the (1 +- gamma_16) of the bearings'
    // norms: the bound of f, rounded down.
    double lower = Fdown - slack;
    lower = lower - gammaUpper(17.0) * std::abs(lower) - 1e-300;
    d.lowerBound = lower;
    // f(x*) <= (1 + gamma_16) (F(u*) + gamma_7 sqrt(2 F) + gamma_7^2) (u* = fl((x - c_i) / r_i)).
    const double g7 = gammaUpper(7.0);
    const double fAt = inflated(Fup + g7 * std::sqrt(2.0 * Fup) + g7 * g7, 17.0);
    const double fAtLow = std::max(0.0, deflated(Fdown - inflated(g7 * std::sqrt(2.0 * Fup) + g7 * g7, 3.0), 17.0));
    const double gap = inflated(fAt - lower, 1.0);
    d.certified = gap <= deflated(options.relTol * fAtLow, 2.0) + deflated(options.absTol, 0.0);
    return d;
}

/** The factored path of certificate 1 takes tracks of at least this many views; below it the
 * pair loop is as cheap (bench_forward --rays, callgrind). */
constexpr int kFactoredMinViews = 6;

/** Certificate 1 with multipliers in factored form, in O(n) (header: "Factored path"): the
 * multipliers are the exact reals l_ij = q_i.v_j + v_i.q_j - v_i^T Ns v_j of ws.q, ws.v and Ns (Ns
 * exactly symmetric), never formed; ws.u, ws.cosine are those of x. Writes out's bound when it
 * proves one (tau > 0) and returns whether it certifies; the caller runs the pair loop (whose
 * multipliers are the rounded l_ij) when it does not. terms: what it computed, for the tests. */
bool factoredBound(const Rays& rays, Workspace& ws, int n, const Eigen::Matrix3d& Ns, double F,
                   const CertificateOptions& options, bool overViews, Outcome* out, FactoredTerms* terms = nullptr) {
    const Eigen::Vector3d* v = ws.v.data();
    const Eigen::Vector3d* q = ws.q.data();
    const Eigen::Vector3d* u = ws.u.data();
    // A^v = sum_j a_j v_j^T and A^q = sum_j a_j q_j^T for a_j = m_j = c_j x u_j (M*) and a_j = u_j
    // (U*); the magnitudes of their absolute evaluations; the separable radius sums.
    Eigen::Vector3d cbar = Eigen::Vector3d::Zero();
    for (int j = 0; j < n; ++j) cbar += rays.centers[j];
    cbar *= 1.0 / n;  // any point works: |d_ij| <= |c_i - cbar| + |c_j - cbar| for every cbar
    Eigen::Matrix3d Mv = Eigen::Matrix3d::Zero(), Mq = Eigen::Matrix3d::Zero(), Uv = Eigen::Matrix3d::Zero(),
                    Uq = Eigen::Matrix3d::Zero();
    double sMv = 0.0, sMq = 0.0, sUv = 0.0, sUq = 0.0, V0 = 0.0, V1 = 0.0, Q0 = 0.0, Q1 = 0.0;
    // (F2'): B = sum_j b_j b_j^T, b_j = (v_j, q_j); T >= tr B; the centred centres' sums.
    Eigen::Matrix<double, 6, 6> B = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Vector3d Esum = Eigen::Vector3d::Zero();
    double T = 0.0, S = 0.0, rhoSum = 0.0, rho2Sum = 0.0;
    for (int j = 0; j < n; ++j) {
        const Eigen::Vector3d& c = rays.centers[j];
        const Eigen::Vector3d m = c.cross(u[j]);
        Mv.noalias() += m * v[j].transpose();
        Mq.noalias() += m * q[j].transpose();
        Uv.noalias() += u[j] * v[j].transpose();
        Uq.noalias() += u[j] * q[j].transpose();
        // Norms as upper bounds of the exact ones (a computed norm carries 5 roundings at most).
        const double nu = inflated(u[j].norm(), 5.0), nv = inflated(v[j].norm(), 5.0), nq = inflated(q[j].norm(), 5.0);
        const double nc = inflated(c.norm(), 5.0);
        const double rho = inflated((c - cbar).norm(), 6.0);  // fl(c - cbar): one more rounding
        ws.vNorm[j] = nv;
        ws.qNorm[j] = nq;
        ws.rho[j] = rho;
        sMv += nc * nu * nv;
        sMq += nc * nu * nq;
        sUv += nu * nv;
        sUq += nu * nq;
        if (overViews) {
            Eigen::Matrix<double, 6, 1> bj;
            bj << v[j], q[j];
            B.noalias() += bj * bj.transpose();
            const Eigen::Vector3d ej = c - cbar;
            Esum += ej;
            S += ej.squaredNorm();
            T += nv * nv + nq * nq;
            rhoSum += rho;
            rho2Sum += rho * rho;
        }
        V0 += nv;
        V1 += nv * rho;
        Q0 += nq;
        Q1 += nq * rho;
    }
    // Exact upper bounds of the positive sums (n terms of at most 3 roundings each).
    sMv = inflated(1.5 * sMv, n + 3.0);  // 1.5 > sqrt(2): |abs(c x u)| <= sqrt(2) |c| |u|
    sMq = inflated(1.5 * sMq, n + 3.0);
    sUv = inflated(sUv, n + 3.0);
    sUq = inflated(sUq, n + 3.0);
    V0 = inflated(V0, n + 1.0);
    V1 = inflated(V1, n + 3.0);
    Q0 = inflated(Q0, n + 1.0);
    Q1 = inflated(Q1, n + 3.0);
    const double nsF = inflated(Ns.norm(), 12.0);  // ||Ns||_F: 9 squares, a sqrt
    T = inflated(T, n + 3.0);
    rhoSum = inflated(rhoSum, n);
    rho2Sum = inflated(rho2Sum, n + 2.0);
    const double sqrtT = inflated(std::sqrt(T), 1.0);
    const double g4 = gammaUpper(4.0);
    double r2 = 0.0, E2 = 0.0, radiusSum = 0.0, cosSum = 0.0, gershgorin = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d& c = rays.centers[i];
        // r_i = cos_i u_i - w_i - sum_j l_ij (d_ij x u_j)
        //     = cos_i u_i - w_i - (M^v P_i + M^q v_i) + c_i x (U^v P_i + U^q v_i),  P_i = q_i - Ns v_i.
        const Eigen::Vector3d P = q[i] - Ns * v[i];
        const Eigen::Vector3d a = Mv * P + Mq * v[i];
        const Eigen::Vector3d b = Uv * P + Uq * v[i];
        const Eigen::Vector3d ri = ws.cosine[i] * u[i] - rays.bearings[i] - a + c.cross(b);
        r2 += ri.squaredNorm();
        if (terms) terms->kkt[i] = ri;
        // |abs(P_i)| <= |q_i| + ||Ns||_F |v_i| =: pi; the absolute evaluation of r_i has norm
        // E_i <= |cos_i||u_i| + |w_i| + sMv pi + sMq |v_i| + sqrt(2) |c_i| (sUv pi + sUq |v_i|).
        const double nv = ws.vNorm[i];
        const double pi = ws.qNorm[i] + nsF * nv;
        const double Ei = std::abs(ws.cosine[i]) * inflated(u[i].norm(), 5.0) + inflated(rays.bearings[i].norm(), 5.0) +
                          sMv * pi + sMq * nv + 1.5 * inflated(c.norm(), 5.0) * (sUv * pi + sUq * nv);
        E2 += Ei * Ei;
        // |l_ij| <= |P_i||v_j| + |v_i||q_j|, |d_ij| <= rho_i + rho_j: the block-Gershgorin radius
        // R_i = sum_{j != i} |l_ij| |d_ij| <= |P_i| (rho_i V0 + V1) + |v_i| (rho_i Q0 + Q1).
        const double Pn = inflated(P.norm(), 5.0) + inflated(g4 * pi, 3.0);  // |P_i exact|
        const double rhoi = ws.rho[i];
        const double Rsep = inflated(Pn * (rhoi * V0 + V1) + nv * (rhoi * Q0 + Q1), 6.0);
        // (F2'): R_i <= sqrt(sum_j l_ij^2) sqrt(D_i) + gamma_1 Rsep_i, sum_j l_ij^2 = a_i^T B a_i
        // with a_i = (P_i, v_i), D_i = sum_j |e_j - e_i|^2, e_j = fl(c_j - cbar) (header).
        double Ri = Rsep;
        if (overViews) {
            Eigen::Matrix<double, 6, 1> ai;
            ai << P, v[i];
            const double quad = ai.dot(B * ai);
            const double aNorm2 = inflated(Pn * Pn + nv * nv, 3.0);
            const double quadUp = std::max(0.0, quad) + inflated(gammaUpper(n + 13.0) * aNorm2 * T, 3.0);
            const double lNorm = inflated(inflated(std::sqrt(inflated(quadUp, 1.0)), 1.0) + inflated(sqrtT * g4 * pi, 3.0), 1.0);
            const Eigen::Vector3d ei = c - cbar;
            const double Di = n * ei.squaredNorm() - 2.0 * ei.dot(Esum) + S;
            const double DiUp = std::max(0.0, Di) + inflated(gammaUpper(n + 8.0) * (n * rhoi * rhoi + 2.0 * rhoi * rhoSum + rho2Sum), 6.0);
            const double Rcs = inflated(lNorm * inflated(std::sqrt(inflated(DiUp, 1.0)), 1.0) + gammaUpper(1.0) * Rsep, 3.0);
            Ri = std::min(Rsep, Rcs);
        }
        radiusSum += Ri;
        if (terms) terms->radius[i] = Ri;
        cosSum += std::abs(ws.cosine[i] - 1.0);
        gershgorin = std::min(gershgorin, ws.cosine[i] - Ri);
    }
    if (!std::isfinite(r2) || !std::isfinite(E2)) return false;
    const double tauLb = gershgorin > 0.0 ? deflated(gershgorin, 1.0) : 0.0;
    // ||r|| <= ||fl(r)|| + gamma_{n+10} sqrt(sum_i E_i^2) (each component of fl(r) within
    // gamma_{n+10} of its absolute evaluation). E_i is a positive expression of rounded-up bounds
    // with at most 9 roundings, E_i^2 19, their sum n + 18 (counted n + 20); the sqrt one more.
    const double Eup = inflated(std::sqrt(inflated(E2, n + 20.0)), 1.0);
    const double rnorm = inflated(inflated(std::sqrt(r2), 3.0 * n + 2.0) + inflated(gammaUpper(n + 10.0) * Eup, 1.0), 1.0);
    // |e| <= (2 gamma_7 + gamma_7^2) (sum_{i<j} |l_ij||d_ij| + (1/2) sum_i |cos_i - 1|), and
    // sum_{i<j} |l_ij||d_ij| = (1/2) sum_i R_i.
    const double g7 = gammaUpper(7.0);
    const double eAbs = inflated((2.0 * g7 + g7 * g7) * 0.5 * (inflated(radiusSum, n) + inflated(cosSum, n + 1.0)), 4.0);
    if (terms) {
        terms->kktError = inflated(gammaUpper(n + 10.0) * Eup, 1.0);
        terms->kktNorm = rnorm;
        terms->feasibilityError = eAbs;
        terms->tau = tauLb;
    }
    if (!(tauLb > 0.0)) return false;
    const double budget = options.relTol * F + options.absTol - eAbs / n;
    const double tauReq = budget > 0.0 ? rnorm * rnorm / (2.0 * n * budget) : std::numeric_limits<double>::infinity();
    if (!(tauLb > std::max(1e-9, tauReq))) return false;
    const Decision d = rigorousDecision(n, F, eAbs, rnorm, tauLb, options);
    out->kktResidual = rnorm;
    out->lambdaLowerBound = tauLb;
    out->shiftProof = CertificateStats::FACTORED_GERSHGORIN;
    out->residualLowerBound = d.lowerBound;
    out->certified = d.certified;
    return d.certified;
}

using cert1::bearingsAt;

/** The minimum-Frobenius multipliers' factors v_i = (U^T U)^{-1} u_i into ws.v and Ns =
 * fl((U^T Q + Q^T U) / 2), exactly symmetric (fl(a + b) = fl(b + a); the halving is exact). */
bool minimumFrobeniusFactors(Workspace& ws, int n, Eigen::Matrix3d* Ns) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero(), N = Eigen::Matrix3d::Zero();
    for (int i = 0; i < n; ++i) {
        M.noalias() += ws.u[i] * ws.u[i].transpose();  // U^T U
        N.noalias() += ws.u[i] * ws.q[i].transpose();  // U^T Q
    }
    const Chol3 chol(M);  // G = (U^T U)^{-1} applied through its Cholesky factor
    if (!chol.ok) return false;
    *Ns = 0.5 * (N + N.transpose());
    for (int i = 0; i < n; ++i) {
        ws.v[i] = chol.solve(ws.u[i]);
        if (!ws.v[i].allFinite()) return false;
    }
    return true;
}

Outcome lagrangianBound(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options,
                        const double* givenMultipliers = nullptr, std::vector<double>* cosineOut = nullptr,
                        std::vector<double>* multipliersOut = nullptr) {
    Outcome out;
    const int n = rays.size();
    if (n < 2 || !x.allFinite()) return out;
    Workspace& ws = workspace(n);
    double F = 0.0, cmin = 1.0;
    if (!bearingsAt(rays, x, ws, &F, &cmin)) return out;
    out.residual = F;
    if (!(cmin > 0.0)) return out;  // a ray at 90 degrees or more: L_ii <= 0

    // Coplanarity multipliers l_ij (symmetric, stored in the upper triangle of ws.l).
    if (givenMultipliers) {
        // lagrangianBoundWithMultipliers(): the bound holds for any multipliers (their KKT
        // residual r enters the slack), so the caller's choice needs no check.
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j) {
                const double l = givenMultipliers[static_cast<size_t>(i) * n + j];
                if (!std::isfinite(l)) return out;
                ws.l[static_cast<size_t>(i) * n + j] = l;
            }
    } else if (n == 2) {
        const Eigen::Vector3d a = ws.u[0].cross(ws.u[1]);
        const double s = a.squaredNorm();
        if (!(s > 1e-300)) return out;
        ws.l[1] = (a.dot(ws.u[0].cross(ws.q[0])) - a.dot(ws.u[1].cross(ws.q[1]))) / (2.0 * s);
    } else {
        Eigen::Matrix3d Ns;
        if (!minimumFrobeniusFactors(ws, n, &Ns)) return out;
        const Eigen::Vector3d* v = ws.v.data();
        // Long tracks: the O(n) factored path first; the pair loop below when it proves too little.
        // (F2) first; (F2') costs a 6x6 accumulation per view and runs only when (F2) is not enough.
        if (n >= kFactoredMinViews && options.factored && !multipliersOut &&
            (factoredBound(rays, ws, n, Ns, F, options, false, &out) || factoredBound(rays, ws, n, Ns, F, options, true, &out))) {
            if (cosineOut) cosineOut->assign(ws.cosine.begin(), ws.cosine.begin() + n);
            return out;
        }
        const double F0 = out.residual;
        out = Outcome();  // the pair loop's outcome alone, as before the factored path
        out.residual = F0;
        for (int i = 0; i < n; ++i) {
            const Eigen::Vector3d Nv = Ns * v[i];
            for (int j = i + 1; j < n; ++j)
                ws.l[static_cast<size_t>(i) * n + j] = ws.q[i].dot(v[j]) + v[i].dot(ws.q[j]) - Nv.dot(v[j]);
        }
    }
    // The pair loop (cert1::pairTerms()) over every pair i < j; ws.lr keeps |l_ij| |d_ij| for the
    // comparison matrix.
    const cert1::PairSums sums = cert1::pairTerms(
        rays, ws, n,
        [&ws, n](int i, auto&& pair) {
            for (int j = i + 1; j < n; ++j)
                ws.lr[static_cast<size_t>(i) * n + j] = pair(j, ws.l[static_cast<size_t>(i) * n + j]);
        },
        ws.kkt.data(), ws.radius.data());
    // The bound alone (no multipliers asked back: METHOD_AUTO's calls) tries the shift that
    // certifies first and stops when it fails (header, (1)).
    const bool boundAlone = !cosineOut && !multipliersOut;
    DenseShiftMatrices matrices(rays, ws, n);
    if (!cert1::shiftDecision(n, F, cmin, sums, options, boundAlone, matrices, &out)) return out;
    // The multipliers the bound used (lagrangianBoundWithTerms(): the exported certificates).
    if (cosineOut) cosineOut->assign(ws.cosine.begin(), ws.cosine.begin() + n);
    if (multipliersOut) {
        multipliersOut->assign(static_cast<size_t>(n) * n, 0.0);
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                (*multipliersOut)[static_cast<size_t>(i) * n + j] = (*multipliersOut)[static_cast<size_t>(j) * n + i] =
                    ws.l[static_cast<size_t>(i) * n + j];
    }
    return out;
}

Outcome convexityBound(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options) {
    Outcome out;
    const int n = rays.size();
    if (n < 2 || !x.allFinite()) return out;
    Eigen::Vector3d g;
    const double f = residual(rays, x, &g);
    out.residual = f;
    // cos(alpha) = 1 - n f*; sin(alpha) = sqrt(n f (2 - n f)).
    const double nf = n * f * (1.0 + 4.0 * n * kEps);  // rounded up
    if (!(nf < 0.5)) return out;
    const double cosA = 1.0 - nf, sinA = std::sqrt(nf * (2.0 - nf)), alpha = std::atan2(sinA, cosA);
    Eigen::Matrix3d Hlb = Eigen::Matrix3d::Zero(), Habs = Eigen::Matrix3d::Zero();
    double D = std::numeric_limits<double>::infinity(), gScale = 0.0;
    for (int i = 0; i < n; ++i) {
        double rhi = std::numeric_limits<double>::infinity(), rlo = 0.0;
        for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            const Eigen::Vector3d cij = rays.centers[i] - rays.centers[j];
            const double dist = cij.norm();
            const double beta = angle(rays.bearings[i], rays.bearings[j]);
            const double delta = angle(cij, rays.bearings[j]);
            const double sy_min = sinMin(beta - 2.0 * alpha, beta + 2.0 * alpha);
            const double sy_max = sinMax(beta - 2.0 * alpha, beta + 2.0 * alpha);
            const double sj_min = sinMin(delta - alpha, delta + alpha);
            const double sj_max = sinMax(delta - alpha, delta + alpha);
            if (sy_min > 0.0) rhi = std::min(rhi, dist * sj_max / sy_min);
            if (sy_max > 0.0) rlo = std::max(rlo, dist * sj_min / sy_max);
        }
        if (!std::isfinite(rhi) || !(rlo > 0.0)) return out;
        // round-off margin on the radii
        rhi *= 1.0 + 1e-12;
        rlo *= 1.0 - 1e-12;
        const Eigen::Vector3d& w = rays.bearings[i];
        const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
        const Eigen::Matrix3d P = I - w * w.transpose();
        const Eigen::Matrix3d a = (0.5 * cosA) * (P - sinA * I) / (rhi * rhi);
        const Eigen::Matrix3d b = (2.0 * sinA * sinA / cosA) * (w * w.transpose() + sinA * I) / (rlo * rlo);
        Hlb += a - b;
        Habs += a.cwiseAbs() + b.cwiseAbs();
        D = std::min(D, rhi - rlo + 2.0 * rhi * sinA);
        gScale += 1.0 / (x - rays.centers[i]).norm();
    }
    Hlb /= n;
    Habs /= n;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(Hlb, Eigen::EigenvaluesOnly);
    const double lmin = eig.eigenvalues()(0);
    if (!(lmin > 0.0)) return out;
    // Rigorous: Hlb as computed is within gamma_{n+12} Habs (entrywise) of the exact sum of its
    // terms, so lambda_min(exact) >= tau - delta - gamma_{n+12} max_i sum_j Habs_ij, with tau - delta
    // proved by the Cholesky of Hlb - tau I (choleskyProvesShiftedPd(), tau = lmin / 2).
    const double tau = 0.5 * lmin;
    double B[9] = {Hlb(0, 0) - tau, 0.0, 0.0, Hlb(1, 0), Hlb(1, 1) - tau, 0.0, Hlb(2, 0), Hlb(2, 1), Hlb(2, 2) - tau};
    const double delta = choleskyProvesShiftedPd(B, 3, 0.0, gammaUpper(1.0));
    const double sumError = inflated(gammaUpper(n + 12.0) * Habs.rowwise().sum().maxCoeff(), 6.0);
    const double lambdaLb = deflated(tau - delta - sumError, 2.0);
    if (!(lambdaLb > 0.0)) return out;
    out.lambdaLowerBound = lambdaLb;
    // ||grad f|| rounded up: each term (w - (u.w) u) / r carries at most 12 roundings relative to
    // 2 / r per component (u unit to round-off, |w| = 1), the sum n more.
    const double gErr = inflated(gammaUpper(n + 12.0) * 2.0 * std::sqrt(3.0) * gScale / n, n + 4.0);
    const double gNorm = inflated(g.norm(), 4.0) + gErr;
    // f (as computed) is within gamma_{n+8} f of the exact criterion at x, counted twice (the
    // bound and the decision's f).
    const double fErr = 2.0 * gammaUpper(n + 8.0) * f;
    const double slack = inflated(gNorm * D * (1.0 + 1e-12) + fErr, 4.0);
    out.residualLowerBound = f - slack;
    out.residualLowerBound -= kUnitRoundoff * std::abs(out.residualLowerBound);
    out.kktResidual = gNorm;
    out.certified = slack <= deflated(options.relTol * f, n + 8.0) + deflated(options.absTol, 0.0);
    return out;
}

}  // namespace

namespace cert1 {

void Workspace::reserve(int n) {
    if (static_cast<int>(u.size()) >= n) return;
    rho.resize(n);
    vNorm.resize(n);
    qNorm.resize(n);
    u.resize(n);
    q.resize(n);
    v.resize(n);
    kkt.resize(n);
    r.resize(n);
    cosine.resize(n);
    radius.resize(n);
    l.resize(static_cast<size_t>(n) * n);
    lr.resize(static_cast<size_t>(n) * n);
    zWork.resize(static_cast<size_t>(3) * n);
    A.resize(static_cast<size_t>(9) * n * n);
}

Workspace& workspace(int n) {
    thread_local Workspace ws;
    ws.reserve(std::max(n, 8));
    return ws;
}

bool bearingsAt(const Rays& rays, const Eigen::Vector3d& x, Workspace& ws, double* F, double* cmin) {
    const int n = rays.size();
    *F = 0.0;
    *cmin = 1.0;
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        const double r = d.norm();
        if (!(r > 0.0)) return false;
        const Eigen::Vector3d u = d / r;
        const Eigen::Vector3d& w = rays.bearings[i];
        ws.u[i] = u;
        ws.r[i] = r;
        ws.cosine[i] = u.dot(w);
        ws.q[i] = u.cross(w) * (1.0 / r);  // only the multipliers use q: any rounding is sound
        *F += 0.5 * (u - w).squaredNorm();
        *cmin = std::min(*cmin, ws.cosine[i]);
    }
    *F /= n;
    return true;
}

CertificateBound boundOf(const Outcome& o, CertificateStats* stats) {
    CertificateBound b;
    b.certified = o.certified;
    b.residualLowerBound = o.residualLowerBound;
    if (stats) {
        stats->lambdaLowerBound = o.lambdaLowerBound;
        stats->kktResidual = o.kktResidual;
        stats->shiftProof = o.shiftProof;
    }
    return b;
}

bool shiftDecision(int n, double F, double cmin, const PairSums& sums, const CertificateOptions& options, bool boundAlone,
                   ShiftMatrices& matrices, Outcome* out) {
    const ErrorBounds eb = rigorousErrors(n, sums.r2, sums.coupling, sums.e, sums.eScale, sums.eTerms);
    const double rnorm = eb.rnorm, eAbs = eb.eAbs;
    out->kktResidual = rnorm;

    // lambda_min(L) >= min_i (cos_i - R_i) (block Gershgorin, Feingold-Varga: every eigenvalue
    // satisfies |cos_i - lambda| <= R_i for some i, the diagonal blocks being cos_i I), the
    // difference rounded down. When that is not enough, tau from a Cholesky of L - tau I that
    // proves lambda_min(L) >= tau - delta (choleskyProvesShiftedPd(): the stored entries carry 2
    // roundings off the diagonal, d_ij = c_j - c_i and the product by l_ij, and 1 on it): first a
    // comfortable 1/4 of min cos, then the smallest tau the slack budget allows.
    const double budget = options.relTol * F + options.absTol - eAbs / n;
    const double tauReq = budget > 0.0 ? rnorm * rnorm / (2.0 * n * budget) : std::numeric_limits<double>::infinity();
    double tauLb = sums.gershgorin > 0.0 ? deflated(sums.gershgorin, 1.0) : 0.0;
    bool proved = tauLb > std::max(1e-9, tauReq);
    int proof = CertificateStats::GERSHGORIN;
    if (!proved && n > 2) {
        tauLb = comparisonMatrixBound(matrices, cmin, tauReq, boundAlone, options.cheapShiftProofs, &proof);
        // The bound alone: the comparison matrix's proof at the certifying shift tau_c is taken on
        // the terms of the 3n x 3n Cholesky's below (any tau_c - delta > 0 goes to the decision),
        // which at the same shift proves at most tau_c - delta_3n < tau_c - delta_n: at the floor
        // tau_c = 1e-9 (tau_req <= 2.5e-10) the bound 1e-9 - delta_n fell below the 1e-9 the
        // Gershgorin test asks for, and the 3n x 3n Cholesky ran for a smaller bound.
        proved = tauLb > std::max(1e-9, tauReq) || (options.cheapShiftProofs && boundAlone && tauLb > tauReq && tauLb > 0.0);
    }
    if (!proved) {
        tauLb = 0.0;
        // The bound alone (no multipliers asked back: METHOD_AUTO's calls) takes the smallest shift
        // that certifies first, and when it fails stops: a larger shift cannot succeed where it
        // failed (lambda_min(L) < tau_2 < tau_1; only round-off in the last bits could differ), so
        // one 3n x 3n Cholesky instead of two. A certified point's bound is then that of tau_2
        // (within the tolerance, by construction). The exported certificates keep the comfortable
        // 1/4 of min cos first (their checkers recompute the slack).
        const double tauCert = std::max(4.0 * tauReq, 1e-9);
        const bool smallestFirst = boundAlone && tauCert < 0.25 * cmin;
        const double taus[2] = {smallestFirst ? tauCert : 0.25 * cmin, smallestFirst ? -1.0 : tauCert};
        for (double tau : taus) {
            if (!(tau > 0.0) || !(tau < cmin)) continue;
            const double delta = matrices.lagrangianCholesky(tau);
            if (delta < tau) {
                tauLb = deflated(tau - delta, 1.0);
                proof = CertificateStats::FULL_CHOLESKY;
                break;
            }
        }
    }
    if (!(tauLb > 0.0)) return false;
    out->lambdaLowerBound = tauLb;
    out->shiftProof = proof;
    const Decision d = rigorousDecision(n, F, eAbs, rnorm, tauLb, options);
    out->residualLowerBound = d.lowerBound;
    out->certified = d.certified;
    return true;
}

}  // namespace cert1

Estimate lagrangianCertificate(const PointProblem& problem, const Eigen::Vector3d& x, const CertificateOptions& options,
                               CertificateStats* stats) {
    return withOutcome(problem, x, lagrangianBound(problem.rays, x, options), stats);
}

CertificateBound lagrangianBoundFactored(const Rays& rays, const Eigen::Vector3d& x, const std::vector<Eigen::Vector3d>* q,
                                         const std::vector<Eigen::Vector3d>* v, const Eigen::Matrix3d* Ns,
                                         const CertificateOptions& options, CertificateStats* stats, FactoredTerms* terms) {
    CertificateBound b;
    const int n = rays.size();
    if (n < 3 || !x.allFinite()) return b;
    if ((q && static_cast<int>(q->size()) != n) || (v && static_cast<int>(v->size()) != n)) return b;
    Workspace& ws = workspace(n);
    double F = 0.0, cmin = 1.0;
    if (!bearingsAt(rays, x, ws, &F, &cmin) || !(cmin > 0.0)) return b;
    Eigen::Matrix3d S;
    if (!minimumFrobeniusFactors(ws, n, &S)) return b;
    for (int i = 0; i < n; ++i) {
        if (q) ws.q[i] = (*q)[i];
        if (v) ws.v[i] = (*v)[i];
        if (!ws.q[i].allFinite() || !ws.v[i].allFinite()) return b;
    }
    if (Ns) S = 0.5 * (*Ns + Ns->transpose());  // exactly symmetric
    if (!S.allFinite()) return b;
    if (terms) {
        terms->u.assign(ws.u.begin(), ws.u.begin() + n);
        terms->q.assign(ws.q.begin(), ws.q.begin() + n);
        terms->v.assign(ws.v.begin(), ws.v.begin() + n);
        terms->cosine.assign(ws.cosine.begin(), ws.cosine.begin() + n);
        terms->Ns = S;
        terms->kkt.assign(n, Eigen::Vector3d::Zero());
        terms->radius.assign(n, 0.0);
    }
    Outcome o;
    if (!factoredBound(rays, ws, n, S, F, options, false, &o, terms)) factoredBound(rays, ws, n, S, F, options, true, &o, terms);
    return boundOf(o, stats);
}

CertificateBound lagrangianBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options) {
    return boundOf(lagrangianBound(rays, x, options), nullptr);
}

CertificateBound lagrangianBoundWithMultipliers(const Rays& rays, const Eigen::Vector3d& x, const double* multipliers,
                                                const CertificateOptions& options, CertificateStats* stats) {
    return lagrangianBoundWithTerms(rays, x, multipliers, options, stats, nullptr, nullptr);
}

Estimate convexityCertificate(const PointProblem& problem, const Eigen::Vector3d& x, const CertificateOptions& options,
                              CertificateStats* stats) {
    return withOutcome(problem, x, convexityBound(problem.rays, x, options), stats);
}

CertificateBound convexityBoundAt(const Rays& rays, const Eigen::Vector3d& x, const CertificateOptions& options,
                                  CertificateStats* stats) {
    return boundOf(convexityBound(rays, x, options), stats);
}

CertificateBound lagrangianBoundWithTerms(const Rays& rays, const Eigen::Vector3d& x, const double* multipliers,
                                          const CertificateOptions& options, CertificateStats* stats,
                                          std::vector<double>* cosine, std::vector<double>* l) {
    return boundOf(lagrangianBound(rays, x, options, multipliers, cosine, l), stats);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
