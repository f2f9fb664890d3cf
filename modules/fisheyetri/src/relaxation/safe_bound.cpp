// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#include "safe_bound.hpp"

#include "../rigorous_pd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

struct Item {
    int k, row, col;
    double value;
    double radius;  // |exact - value| (ProblemRadius; 0 without one)
};

// X as one list of blocks: the PSD blocks, then the LP block as a diagonal (kept as a vector).
struct Primal {
    std::vector<Eigen::MatrixXd> X;
    Eigen::VectorXd xLp;
};

// b - A(X) for every k (off-diagonal pairs count twice), accumulated in long double: its error is
// then within ~ (terms + 2) 2^-63 of sum |terms| (errorScale gets that sum per k, if given).
Eigen::VectorXd residualOf(const sdp::Problem& problem, const Primal& p, Eigen::VectorXd* errorScale = nullptr) {
    const int B = problem.lpBlock(), K = problem.numConstraints();
    Eigen::VectorXd out(K);
    if (errorScale) errorScale->setZero(K);
    for (int k = 0; k < K; ++k) {
        long double s = problem.b[k], m = std::abs(problem.b[k]);
        for (const sdp::Entry& e : problem.A[k]) {
            const long double x = e.block == B ? p.xLp[e.row] : p.X[e.block](e.row, e.col) * (e.row == e.col ? 1.0 : 2.0);
            const long double v = static_cast<long double>(e.value) * x;
            s -= v;
            m += std::abs(v);
        }
        out[k] = static_cast<double>(s);
        if (errorScale) (*errorScale)[k] = static_cast<double>(m) * (problem.A[k].size() + 2.0);
    }
    return out;
}

// gamma_n = n u / (1 - n u) rounded up (Higham, Lemma 3.1): a sum of n floating-point products
// is within gamma_n of the sum of their magnitudes.
double gammaOf(double n) { return gammaUpper(n); }

// Per block j of X' (exact doubles), an upper bound on -<Z, X'_j> for every psd Z with Z_aa <= g_a
// and v^T Z v <= directional(v): X'_j + sum_i s_i v_i v_i^T + diag(t) proven positive semi-definite,
// then <Z, X'_j> >= -sum_i s_i v_i^T Z v_i - sum_a t_a Z_aa. The diagonal t of a stored sum
// M = X + sum_i s_i v_i v_i^T + g I whose floating-point Cholesky runs to completion
// (choleskyProvesShiftedPd, which leaves the factor R^T in place):
//  - R^T R = M + dM with |dM_ab| <= gamma_(m+2) d_a d_b, d_a = |column a of R| (Demmel; Higham
//    Thm 10.3, rigorous_pd.hpp), so for any x and weights w_a > 0, by Cauchy-Schwarz,
//    x^T dM x <= gamma (sum_a d_a |x_a|)^2 <= gamma (sum_a d_a^2 / w_a) (sum_a w_a x_a^2):
//    dM <= diag(gamma S w), S = sum_a d_a^2 / w_a; with w_a = d_a / sqrt(g_a), sum_a t_a g_a is
//    gamma (sum_a d_a sqrt(g_a))^2, the least over w (the uniform shift pays gamma tr M sum_a g_a);
//  - the stored sum's rounding E (|E_ab| <= e_ab = gamma_(k+4) (|X_ab| + sum_i s_i |v_ia v_ib| + g)):
//    E >= -diag(sum_b e_ab w_b / w_a) (weighted Gershgorin: |x_a x_b| <= (x_a^2 w_b / w_a + x_b^2 w_a / w_b) / 2);
//  - so X + sum_i s_i v_i v_i^T + diag(g + gamma S w_a + sum_b e_ab w_b / w_a) >= 0, each rounded up,
//    and doubled (a margin for a verifier's own proof of the exported completion).
// +inf when no factorization succeeds.
template <class Directional>
double provenEigenvalueTerm(const Eigen::MatrixXd& X, const Eigen::VectorXd& gBound, double tbar, Directional directional,
                            EigenvalueShift* chosen) {
    const double inf = std::numeric_limits<double>::infinity();
    const int m = static_cast<int>(X.rows());
    std::vector<double> B(static_cast<size_t>(m) * m), e(static_cast<size_t>(m) * m);
    // The charge sum_a t_a g_a of a diagonal t (rounded up).
    const auto chargeOf = [&](const Eigen::VectorXd& t) {
        double sum = 0.0;
        for (int a = 0; a < m; ++a) sum += t[a] * gBound[a];
        return inflated(sum, m + 1.0);
    };
    // The proven error diagonal T of a factorization of M - diag(c), M = X + sum_i s_i v_i v_i^T + g I:
    // M - diag(c) + diag(T) >= 0 (empty when the factorization fails).
    const auto errorOf = [&](const std::vector<double>& s, const Eigen::MatrixXd& V, double g, const Eigen::VectorXd& c) {
        const int k = static_cast<int>(s.size());
        const double gk = gammaUpper(k + 5.0);
        for (int a = 0; a < m; ++a)
            for (int b = 0; b < m; ++b) {
                double value = X(a, b), magnitude = std::abs(X(a, b));
                for (int i = 0; i < k; ++i) {
                    value += s[i] * V(a, i) * V(b, i);
                    magnitude += s[i] * std::abs(V(a, i) * V(b, i));
                }
                bool rounded = k > 0;
                if (a == b) {
                    value += g;
                    magnitude += g;
                    if (c.size() == m) {
                        value -= c[a];
                        magnitude += c[a];
                    }
                    rounded = rounded || g != 0.0 || (c.size() == m && c[a] != 0.0);
                }
                B[static_cast<size_t>(a) * m + b] = value;
                e[static_cast<size_t>(a) * m + b] = rounded ? inflated(gk * inflated(magnitude, k * 3.0 + 3.0), 2.0) : 0.0;
            }
        const double delta = choleskyProvesShiftedPd(B.data(), m, 0.0, 0.0);
        if (!std::isfinite(delta)) return Eigen::VectorXd();
        // d_a = |row a of R^T| (rounded up), w_a = d_a / sqrt(g_a) (any positive weights are valid).
        Eigen::VectorXd d(m), w(m), T(m);
        for (int a = 0; a < m; ++a) {
            double sq = 0.0;
            for (int b = 0; b <= a; ++b) sq += B[static_cast<size_t>(a) * m + b] * B[static_cast<size_t>(a) * m + b];
            d[a] = inflated(std::sqrt(inflated(sq, m)), 2.0);
            w[a] = d[a] / std::sqrt(std::max(gBound[a], 1e-300));
            if (!(w[a] > 0.0) || !std::isfinite(w[a])) return Eigen::VectorXd();
        }
        double S = 0.0;
        for (int a = 0; a < m; ++a) S += inflated(d[a] * d[a], 1.0) / w[a];
        S = inflated(S, m + 2.0);
        const double gamma = gammaUpper(m + 2.0);
        for (int a = 0; a < m; ++a) {
            double row = 0.0;
            for (int b = 0; b < m; ++b) row += e[static_cast<size_t>(a) * m + b] * w[b];
            T[a] = inflated(inflated(gamma * S * w[a], 3.0) + inflated(inflated(row, m + 1.0) / w[a], 1.0), 2.0);
            if (!std::isfinite(T[a])) return Eigen::VectorXd();
        }
        return T;
    };
    // The proven diagonal t of X + sum_i s_i v_i v_i^T + g I + diag(t) >= 0 (empty when the
    // factorization fails). First M - diag(c) with c = 4 T0 (T0 M's own error diagonal): if its
    // error T1 <= c, then M >= diag(c - T1) >= 0, so t = g (with a margin c - T1 for a verifier's
    // proof); else t = 2 (g + T0) (doubled as that margin).
    const auto shiftOf = [&](const std::vector<double>& s, const Eigen::MatrixXd& V, double g) {
        const Eigen::VectorXd T0 = errorOf(s, V, g, Eigen::VectorXd());
        if (T0.size() != m) return Eigen::VectorXd();
        const Eigen::VectorXd down = 4.0 * T0;
        const Eigen::VectorXd T1 = errorOf(s, V, g, down);
        Eigen::VectorXd t(m);
        if (T1.size() == m && (T1.array() <= down.array()).all()) {
            t.setConstant(g);  // M = X + sum_i s_i v_i v_i^T + g I itself is proven psd
            return t;
        }
        for (int a = 0; a < m; ++a) t[a] = 2.0 * inflated(g + T0[a], 1.0);
        return t;
    };
    // The computed eigenvalues are within ~ m eps ||X|| of the true ones: the margin below which an
    // eigenvector is shifted (a heuristic only: what is used is proven).
    const std::vector<double> none;
    const Eigen::MatrixXd empty(m, 0);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(X, Eigen::EigenvaluesOnly);
    if (eig.info() != Eigen::Success) return inf;
    double margin = 16.0 * m * std::numeric_limits<double>::epsilon() *
                    std::max(std::abs(eig.eigenvalues()[0]), std::abs(eig.eigenvalues()[m - 1]));
    if (eig.eigenvalues()[0] >= margin) {
        const Eigen::VectorXd t = shiftOf(none, empty, 0.0);  // X itself
        if (t.size() == m) {
            *chosen = EigenvalueShift{t, {}, Eigen::MatrixXd(m, 0)};
            return chargeOf(t);
        }
    }
    eig.compute(X);
    if (eig.info() != Eigen::Success) return inf;
    const Eigen::VectorXd& ev = eig.eigenvalues();
    margin = 16.0 * m * std::numeric_limits<double>::epsilon() * std::max(std::abs(ev[0]), std::abs(ev[m - 1]));
    const double step = std::max(margin, 1e-300);
    double best = inf;
    // The whole form: X + g I, g from the computed lambda_min's shortfall upwards.
    {
        const double g0 = std::max(0.0, margin - ev[0]);
        for (int r = 0; r < 8 && !std::isfinite(best); ++r) {
            const double g = r == 0 && ev[0] >= margin ? 0.0 : g0 + step * std::ldexp(1.0, 2 * r);
            const Eigen::VectorXd t = shiftOf(none, empty, g);
            if (t.size() == m) {
                best = chargeOf(t);
                *chosen = EigenvalueShift{t, {}, Eigen::MatrixXd(m, 0)};
            }
        }
    }
    // The directional form: the eigenvectors below the margin, each shifted to the margin.
    std::vector<double> s;
    std::vector<int> low;
    for (int i = 0; i < m && ev[i] < margin; ++i) {
        s.push_back(margin - ev[i]);
        low.push_back(i);
    }
    if (s.empty()) return best;
    Eigen::MatrixXd V(m, static_cast<int>(low.size()));
    for (size_t i = 0; i < low.size(); ++i) V.col(static_cast<int>(i)) = eig.eigenvectors().col(low[i]);
    for (int r = 0; r < 8; ++r) {
        const double g = r == 0 ? 0.0 : step * std::ldexp(1.0, 2 * (r - 1));
        const Eigen::VectorXd t = shiftOf(s, V, g);
        if (t.size() != m) continue;
        double term = chargeOf(t);
        for (size_t i = 0; i < s.size(); ++i) {
            const Eigen::VectorXd v = V.col(static_cast<int>(i));
            double sq = 0.0;
            for (int a = 0; a < m; ++a) sq += v[a] * v[a];
            term += s[i] * std::min(directional(v), inflated(tbar * inflated(sq, m), 1.0));
        }
        term = inflated(term, 3.0 * s.size() + 3.0);
        if (term < best) {
            best = term;
            *chosen = EigenvalueShift{t, s, V};
        }
        return best;
    }
    return best;
}

}  // namespace

double safeDualUpperBound(const sdp::Problem& problem, const sdp::Solution& solution, const Eigen::VectorXd& momentBound,
                          SafeBoundTerms* terms, sdp::Solution* evaluated, bool repair, const ProblemRadius* radius) {
    const double inf = std::numeric_limits<double>::infinity();
    const double eps = std::numeric_limits<double>::epsilon();
    SafeBoundTerms local;
    SafeBoundTerms& t = terms ? *terms : local;
    t = SafeBoundTerms();
    const int B = problem.lpBlock(), K = problem.numConstraints();
    if (static_cast<int>(solution.X.size()) != B || solution.xLp.size() != problem.lpSize || momentBound.size() != K) return inf;
    if (!momentBound.allFinite() || !solution.xLp.allFinite()) return inf;
    if (radius) {
        if (static_cast<int>(radius->A.size()) != K || radius->C.size() != problem.C.size() || radius->b.size() != K) return inf;
        for (int k = 0; k < K; ++k)
            if (radius->A[k].size() != problem.A[k].size()) return inf;
    }
    const auto radiusA = [&](int k, size_t e) { return radius ? radius->A[k][e] : 0.0; };
    const auto radiusC = [&](size_t e) { return radius ? radius->C[e] : 0.0; };
    for (const auto& Xj : solution.X)
        if (!Xj.allFinite()) return inf;

    // Entries of all A_k per block (the LP block is block B).
    std::vector<std::vector<Item>> byBlock(B + 1);
    for (int k = 0; k < K; ++k)
        for (size_t q = 0; q < problem.A[k].size(); ++q) {
            const sdp::Entry& e = problem.A[k][q];
            byBlock[e.block].push_back({k, e.row, e.col, e.value, radiusA(k, q)});
        }

    Primal p{solution.X, solution.xLp};
    for (auto& Xj : p.X) Xj = 0.5 * (Xj + Xj.transpose()).eval();
    Eigen::VectorXd r = residualOf(problem, p);
    t.residualBefore = r.lpNorm<Eigen::Infinity>();

    // The X-scaled repair, twice (the second pass mops up the first one's round-off).
    for (int pass = 0; pass < 4 && repair; ++pass) {
        Eigen::MatrixXd G = Eigen::MatrixXd::Zero(K, K);
        std::vector<Eigen::MatrixXd> T(B);
        for (int j = 0; j < B; ++j) T[j].resize(p.X[j].rows(), p.X[j].cols());
        // G(k, l) = <A_l, X A_k X>, one k at a time: T_j = X_j A_kj X_j.
        for (int k = 0; k < K; ++k) {
            std::vector<int> touched;
            for (const sdp::Entry& e : problem.A[k]) {
                if (e.block == B) continue;
                if (std::find(touched.begin(), touched.end(), e.block) == touched.end()) {
                    touched.push_back(e.block);
                    T[e.block].setZero();
                }
                const Eigen::MatrixXd& X = p.X[e.block];
                if (e.row == e.col) T[e.block].noalias() += e.value * X.col(e.row) * X.col(e.row).transpose();
                else {
                    T[e.block].noalias() += e.value * X.col(e.row) * X.col(e.col).transpose();
                    T[e.block].noalias() += e.value * X.col(e.col) * X.col(e.row).transpose();
                }
            }
            for (int j : touched)
                for (const Item& it : byBlock[j]) G(k, it.k) += it.value * T[j](it.row, it.col) * (it.row == it.col ? 1.0 : 2.0);
        }
        {
            // LP block: <A_l, diag(x) A_k diag(x)> = sum_p a_l(p) a_k(p) x_p^2.
            std::vector<std::vector<std::pair<int, double>>> atRow(problem.lpSize);
            for (const Item& it : byBlock[B]) atRow[it.row].push_back({it.k, it.value});
            for (int q = 0; q < problem.lpSize; ++q) {
                const double x2 = p.xLp[q] * p.xLp[q];
                for (const auto& a : atRow[q])
                    for (const auto& b : atRow[q]) G(a.first, b.first) += a.second * b.second * x2;
            }
        }
        G = 0.5 * (G + G.transpose()).eval();
        // A relative ridge, raised until the factorization succeeds (G is singular when some A_k
        // lives in the kernel of X).
        const Eigen::VectorXd diag = G.diagonal();
        Eigen::LLT<Eigen::MatrixXd> llt;
        bool factored = false;
        for (double ridge = 1e-15; ridge <= 1e-6 && !factored; ridge *= 100.0) {
            for (int k = 0; k < K; ++k) G(k, k) = diag[k] * (1.0 + ridge) + 1e-300;
            llt.compute(G);
            factored = llt.info() == Eigen::Success;
        }
        if (!factored) break;
        const Eigen::VectorXd w = llt.solve(r);
        if (!w.allFinite()) break;
        // S = sum_k w_k A_k per block; X' = X + X S X; x' = x + x^2 s.
        std::vector<Eigen::MatrixXd> S(B);
        for (int j = 0; j < B; ++j) S[j] = Eigen::MatrixXd::Zero(p.X[j].rows(), p.X[j].cols());
        Eigen::VectorXd sLp = Eigen::VectorXd::Zero(problem.lpSize);
        for (int k = 0; k < K; ++k)
            for (const sdp::Entry& e : problem.A[k]) {
                if (e.block == B) {
                    sLp[e.row] += w[k] * e.value;
                } else {
                    S[e.block](e.row, e.col) += w[k] * e.value;
                    if (e.row != e.col) S[e.block](e.col, e.row) += w[k] * e.value;
                }
            }
        Primal q = p;
        for (int j = 0; j < B; ++j) {
            q.X[j].noalias() += p.X[j] * S[j] * p.X[j];
            q.X[j] = 0.5 * (q.X[j] + q.X[j].transpose()).eval();
        }
        q.xLp.array() += p.xLp.array().square() * sLp.array();
        const Eigen::VectorXd rq = residualOf(problem, q);
        if (!rq.allFinite() || !(rq.lpNorm<Eigen::Infinity>() < r.lpNorm<Eigen::Infinity>())) break;
        const bool stalled = !(rq.lpNorm<Eigen::Infinity>() < 0.1 * r.lpNorm<Eigen::Infinity>());
        p = std::move(q);
        r = rq;
        t.repaired = true;
        if (stalled) break;
    }
    // a priori bound of each diagonal entry of Z* = C - A^T y*: |C_pp| + sum_k |A_k,pp| Ybar_k.
    std::vector<Eigen::VectorXd> diagBound(B + 1);
    for (int j = 0; j < B; ++j) diagBound[j] = Eigen::VectorXd::Zero(p.X[j].rows());
    diagBound[B] = Eigen::VectorXd::Zero(problem.lpSize);
    // With the data's radii: |C~_pp| <= |C_pp| + r, likewise A; each entry a sum of at most K + 2
    // products and radii, rounded up (inflated), then Tbar_j = sum_p of them, rounded up.
    for (size_t q = 0; q < problem.C.size(); ++q) {
        const sdp::Entry& e = problem.C[q];
        if (e.row == e.col) diagBound[e.block][e.row] += std::abs(e.value) + radiusC(q);
    }
    for (const Item& itemB : byBlock[B]) diagBound[B][itemB.row] += (std::abs(itemB.value) + itemB.radius) * momentBound[itemB.k];
    for (int j = 0; j < B; ++j)
        for (const Item& it : byBlock[j])
            if (it.row == it.col) diagBound[j][it.row] += (std::abs(it.value) + it.radius) * momentBound[it.k];
    std::vector<double> traceBound(B, 0.0);
    for (int j = 0; j <= B; ++j)
        for (int p = 0; p < diagBound[j].size(); ++p) {
            diagBound[j][p] = inflated(diagBound[j][p], 3.0 * K + 6.0);
            if (j < B) traceBound[j] += diagBound[j][p];
        }
    for (int j = 0; j < B; ++j) traceBound[j] = inflated(traceBound[j], diagBound[j].size());

    // An upper bound on v^T Z*_j v = v^T C_j v - sum_k y*_k v^T A_kj v over the box, for any vector
    // v: |v^T C_j v| + sum_k |v^T A_kj v| Ybar_k, each sum inflated by gamma_(terms) times the sum
    // of its terms' magnitudes (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed.,
    // Sec. 3.1) and the total once more. Below tr Z* |v|^2 where Z*'s large diagonal entries (the
    // degree-4 moments of a loose box) lie off v: the directions where a projected Gram matrix
    // leaves the cone are the optimum's kernel, t(z*), mostly of low degree.
    // With the data's radii: |v^T A~ v - v^T A v| <= sum_e r_e |v_a v_b| (x2 off the diagonal).
    std::vector<double> coef(K, 0.0), coefScale(K, 0.0), coefRadius(K, 0.0);
    const auto directionBound = [&](int j, const Eigen::VectorXd& v) {
        std::fill(coef.begin(), coef.end(), 0.0);
        std::fill(coefScale.begin(), coefScale.end(), 0.0);
        std::fill(coefRadius.begin(), coefRadius.end(), 0.0);
        for (const Item& it : byBlock[j]) {
            const double vv = v[it.row] * v[it.col] * (it.row == it.col ? 1.0 : 2.0);
            const double term = it.value * vv;
            coef[it.k] += term;
            coefScale[it.k] += std::abs(term);
            coefRadius[it.k] += it.radius * std::abs(vv);
        }
        double c = 0.0, cScale = 0.0, cRadius = 0.0, cTerms = 0.0;
        for (size_t q = 0; q < problem.C.size(); ++q) {
            const sdp::Entry& e = problem.C[q];
            if (e.block == j) {
                const double vv = v[e.row] * v[e.col] * (e.row == e.col ? 1.0 : 2.0);
                const double term = e.value * vv;
                c += term;
                cScale += std::abs(term);
                cRadius += radiusC(q) * std::abs(vv);
                cTerms += 1.0;
            }
        }
        double bound = std::abs(c) + gammaOf(cTerms + 4.0) * (cScale + cRadius) + cRadius;
        for (int k = 0; k < K; ++k) {
            if (coefScale[k] == 0.0 && coefRadius[k] == 0.0) continue;
            const double ak = std::abs(coef[k]) + gammaOf(static_cast<double>(problem.A[k].size()) + 4.0) * (coefScale[k] + coefRadius[k]) +
                              coefRadius[k];
            bound += ak * momentBound[k];
        }
        return inflated(bound, 2.0 * K + 8.0);
    };

    // The bound of one primal point; +inf if it cannot be evaluated.
    auto evaluate = [&](const Primal& x, SafeBoundTerms* out) {
        out->eigenvalueTerm = 0.0;
        out->shifts.assign(B, EigenvalueShift());
        for (int j = 0; j < B; ++j) {
            // <Z*, X> >= -sum_i s_i v_i^T Z* v_i - t tr Z* with X + sum_i s_i v_i v_i^T + t I proven psd
            // (provenEigenvalueTerm), v^T Z* v at most directionBound(v) and at most Tbar_j |v|^2;
            // or, with no vector, <Z*, X> >= -t Tbar_j for X + t I proven psd. The smaller holds.
            const double term = provenEigenvalueTerm(x.X[j], diagBound[j], traceBound[j], [&](const Eigen::VectorXd& v) { return directionBound(j, v); }, &out->shifts[j]);
            if (!std::isfinite(term)) return inf;
            out->eigenvalueTerm += term;
        }
        for (int q = 0; q < problem.lpSize; ++q) out->eigenvalueTerm += std::max(0.0, -x.xLp[q]) * diagBound[B][q];
        out->eigenvalueTerm = inflated(out->eigenvalueTerm, B + problem.lpSize + 2.0);
        // r as computed is within errorScale_k 2^-63 of the exact one (long double), plus its
        // rounding to double; the exact data's residual is within rb_k + sum_e rA_e |x_e| of it.
        Eigen::VectorXd errorScale;
        const Eigen::VectorXd rx = residualOf(problem, x, &errorScale);
        out->residualAfter = rx.lpNorm<Eigen::Infinity>();
        const double longEps = std::ldexp(1.0, -62);
        out->residualTerm = 0.0;
        for (int k = 0; k < K; ++k) {
            double dataTerm = 0.0;
            if (radius) {
                dataTerm = radius->b[k];
                for (size_t q = 0; q < problem.A[k].size(); ++q) {
                    const sdp::Entry& e = problem.A[k][q];
                    const double xe = e.block == B ? x.xLp[e.row] : x.X[e.block](e.row, e.col) * (e.row == e.col ? 1.0 : 2.0);
                    dataTerm += radius->A[k][q] * std::abs(xe);
                }
                dataTerm = inflated(dataTerm, 2.0 * problem.A[k].size() + 2.0);
            }
            out->residualTerm += (std::abs(rx[k]) * (1.0 + eps) + longEps * errorScale[k] + dataTerm) * momentBound[k];
        }
        out->residualTerm = inflated(out->residualTerm, 4.0 + K);
        double primal = 0.0, magnitude = 0.0, dataTerm = 0.0;
        for (size_t q = 0; q < problem.C.size(); ++q) {
            const sdp::Entry& e = problem.C[q];
            const double xe = e.block == B ? x.xLp[e.row] : x.X[e.block](e.row, e.col) * (e.row == e.col ? 1.0 : 2.0);
            const double v = e.value * xe;
            primal += v;
            magnitude += std::abs(v);
            dataTerm += radiusC(q) * std::abs(xe);
        }
        out->primal = primal;
        // The sum of |C| products is within gamma_(|C| + 1) of their magnitudes; <C~ - C, X'> within
        // the radii's sum.
        out->roundoffTerm = inflated(gammaOf(problem.C.size() + 2.0) * inflated(magnitude, problem.C.size()) +
                                         inflated(dataTerm, 2.0 * problem.C.size() + 2.0), 2.0);
        // The last sum's rounding: 8u of the magnitudes covers its 3 roundings and this one.
        const double sum = primal + out->residualTerm + out->eigenvalueTerm + out->roundoffTerm;
        const double upper = sum + 8.0 * kUnitRoundoff * (std::abs(primal) + out->residualTerm + out->eigenvalueTerm + out->roundoffTerm);
        return std::isfinite(upper) ? upper : inf;
    };
    double best = evaluate(p, &t);
    // The primal whose bound is returned (exported certificates, certificate.hpp (S5)).
    const auto keep = [&](const Primal& x) {
        if (!evaluated) return;
        evaluated->X = x.X;
        evaluated->xLp = x.xLp;
    };
    keep(p);
    if (!repair) return best;

    // Second candidate: the rest of r projected away in the plain Frobenius metric, X'' = X' +
    // sum_k w_k A_k with (<A_k, A_l>) w = r'. Its Gram matrix is well conditioned, so r'' is at
    // round-off, but the correction may leave the cone by ~ |r'|: the eigenvalue term pays for it.
    // Better when X' is nearly singular where r' lives. The smaller of the two bounds holds.
    {
        Eigen::MatrixXd G0 = Eigen::MatrixXd::Zero(K, K);
        for (int j = 0; j <= B; ++j) {
            std::vector<Item> items = byBlock[j];
            for (Item& it : items)
                if (it.row > it.col) std::swap(it.row, it.col);
            std::sort(items.begin(), items.end(), [](const Item& x, const Item& y) {
                return x.row != y.row ? x.row < y.row : x.col < y.col;
            });
            for (size_t a = 0; a < items.size();) {
                size_t b = a;
                while (b < items.size() && items[b].row == items[a].row && items[b].col == items[a].col) ++b;
                const double weight = (j < B && items[a].row != items[a].col) ? 2.0 : 1.0;
                for (size_t u = a; u < b; ++u)
                    for (size_t v = a; v < b; ++v) G0(items[u].k, items[v].k) += weight * items[u].value * items[v].value;
                a = b;
            }
        }
        const Eigen::VectorXd diag = G0.diagonal();
        for (int k = 0; k < K; ++k) G0(k, k) = diag[k] * (1.0 + 1e-13) + 1e-300;
        Eigen::LLT<Eigen::MatrixXd> llt(G0);
        if (llt.info() == Eigen::Success) {
            Primal q = p;
            for (int pass = 0; pass < 2; ++pass) {
                const Eigen::VectorXd rq = residualOf(problem, q);
                const Eigen::VectorXd w = llt.solve(rq);
                if (!w.allFinite()) break;
                for (int k = 0; k < K; ++k)
                    for (const sdp::Entry& e : problem.A[k]) {
                        if (e.block == B) {
                            q.xLp[e.row] += w[k] * e.value;
                        } else {
                            q.X[e.block](e.row, e.col) += w[k] * e.value;
                            if (e.row != e.col) q.X[e.block](e.col, e.row) += w[k] * e.value;
                        }
                    }
            }
            SafeBoundTerms projected = t;
            const double upper = evaluate(q, &projected);
            if (upper < best) {
                best = upper;
                t = projected;
                keep(q);
            }
        }
    }
    return best;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
