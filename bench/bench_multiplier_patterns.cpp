// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Study (issue 28): do certificate 1's weighted multipliers need all n(n-1)/2 pairs? For a
// pattern P of pairs, the weighted least-norm multipliers restricted to P (minimize
// sum_{ij in P} |d_ij|^2 l_ij^2 subject to the 2n stationarity equations, built as
// certificate_weighted.cpp builds them, only P's columns; l_ij = 0 outside P), decided by
// lagrangianBoundWithMultipliers() (sound for every symmetric l: certificate.hpp). Prints, per
// pattern and track-length bin, the points it certifies against the full pattern, the points it
// proves that the full one does not, the median proven tau and KKT residual, the median
// lambda_min(L) of the (uncertified, floating-point) Lagrangian's matrix, the full pattern's
// median lambda_min(L) at the points a pattern loses (are they marginal?), the pairs, and the
// flops of a sparse Cholesky of the normal equations in the views' order along the centres'
// principal direction (structural fill counted from the dense factor; the full pattern's is
// (2n)^3 / 3). The solve here is dense: it is a study, not the fast path.
//
//   bench_multiplier_patterns [tracks=400] [seed=1] [--lens wide|fisheye|both] [--rays FILE]
//                             [--consensus DEG] [--nearly-collinear] [--max-views N=40]
//
// The point: METHOD_AUTO's (triangulateRays, its defaults; maxAngularError = DEG when given),
// on its inliers' rays (makeProblem() normalized): the local optimum the certificates are asked
// about. --nearly-collinear keeps the tracks whose inlier centres are nearly collinear
// (nearlyCollinearCentres(): where METHOD_AUTO tries the weighted multipliers).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "internal.hpp"
#include "certificate_weighted.hpp"
#include "forward_tracks.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

cv::Mat asMat(const std::vector<Eigen::Vector3d>& v) {
    cv::Mat m(static_cast<int>(v.size()), 3, CV_64F);
    for (int i = 0; i < m.rows; ++i)
        for (int k = 0; k < 3; ++k) m.at<double>(i, k) = v[i](k);
    return m;
}

/** A pattern: which pairs (i < j) of n views, in the views' order along the track. */
struct Pattern {
    std::string name;
    std::function<bool(int i, int j, int n, std::mt19937_64& rng)> has;
    bool random = false;
};

std::vector<Pattern> patterns() {
    std::vector<Pattern> p;
    p.push_back({"full", [](int, int, int, std::mt19937_64&) { return true; }});
    for (int b : {2, 3, 4, 6, 8})
        p.push_back({"band" + std::to_string(b), [b](int i, int j, int, std::mt19937_64&) { return j - i <= b; }});
    for (int k : {1, 2, 3, 4})
        p.push_back({"hubs" + std::to_string(k), [k](int i, int j, int n, std::mt19937_64&) {
                         return i < k || j < k || i >= n - k || j >= n - k;
                     }});
    for (int b : {1, 2, 3, 4, 6, 8})
        for (int k : {1, 2, 3, 4})
            p.push_back({"band" + std::to_string(b) + "+hubs" + std::to_string(k), [b, k](int i, int j, int n, std::mt19937_64&) {
                             return j - i <= b || i < k || j < k || i >= n - k || j >= n - k;
                         }});
    p.push_back({"offsets2^k", [](int i, int j, int, std::mt19937_64&) {
                     const int d = j - i;
                     return (d & (d - 1)) == 0;
                 }});
    for (int k : {1, 2, 3})
        p.push_back({"offsets2^k+hubs" + std::to_string(k), [k](int i, int j, int n, std::mt19937_64&) {
                         const int d = j - i;
                         return (d & (d - 1)) == 0 || i < k || j < k || i >= n - k || j >= n - k;
                     }});
    p.push_back({"offsets3^k+hubs2", [](int i, int j, int n, std::mt19937_64&) {
                     int d = j - i;
                     while (d % 3 == 0) d /= 3;
                     return d == 1 || i < 2 || j < 2 || i >= n - 2 || j >= n - 2;
                 }});
    // Hubs spread along the track (h views, evenly spaced, paired with every view) beside a band.
    for (int b : {2, 4, 6})
        for (int h : {4, 6, 8})
            p.push_back({"band" + std::to_string(b) + "+spread" + std::to_string(h), [b, h](int i, int j, int n, std::mt19937_64&) {
                             const auto hub = [&](int v) {
                                 for (int q = 0; q < h; ++q)
                                     if (v == static_cast<int>(std::lround(q * (n - 1.0) / (h - 1)))) return true;
                                 return false;
                             };
                             return j - i <= b || hub(i) || hub(j);
                         }});
    // Hubs growing with log2 n (O(n log n) pairs).
    p.push_back({"band4+hubslog2n", [](int i, int j, int n, std::mt19937_64&) {
                     const int k = std::max(1, static_cast<int>(std::ceil(std::log2(n))) - 2);
                     return j - i <= 4 || i < k || j < k || i >= n - k || j >= n - k;
                 }});
    p.push_back({"long|i-j|>=n/2", [](int i, int j, int n, std::mt19937_64&) { return 2 * (j - i) >= n; }});
    for (int d : {4, 6, 8})
        p.push_back({"random-deg" + std::to_string(d),
                     [d](int, int, int n, std::mt19937_64& rng) {
                         // each pair with probability d / (n - 1): expected degree d
                         return std::uniform_real_distribution<double>(0, 1)(rng) < static_cast<double>(d) / (n - 1);
                     },
                     true});
    return p;
}

struct Outcome {
    bool valid = false, certified = false;
    double tau = 0, kkt = 0, lambdaMin = 0, flops = 0;
    int pairs = 0;
};

/** The weighted least-norm multipliers restricted to `mask` (n x n, upper triangle), decided. */
Outcome solvePattern(const detail::Rays& rays, const Eigen::Vector3d& x, const std::vector<char>& mask) {
    Outcome o;
    const int n = rays.size(), m = 2 * n;
    std::vector<Eigen::Vector3d> u(n), e1(n), e2(n);
    for (int i = 0; i < n; ++i) {
        const Eigen::Vector3d d = x - rays.centers[i];
        if (!(d.norm() > 0)) return o;
        u[i] = d.normalized();
        const Eigen::Vector3d t = std::abs(u[i].x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
        e1[i] = u[i].cross(t).normalized();
        e2[i] = u[i].cross(e1[i]);
    }
    std::vector<std::pair<int, int>> cols;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (mask[static_cast<size_t>(i) * n + j]) cols.emplace_back(i, j);
    o.pairs = static_cast<int>(cols.size());
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, cols.size());
    std::vector<double> len(cols.size());
    for (size_t c = 0; c < cols.size(); ++c) {
        const int i = cols[c].first, j = cols[c].second;
        const Eigen::Vector3d dij = rays.centers[j] - rays.centers[i];
        len[c] = dij.norm();
        if (!(len[c] > 0)) continue;
        const Eigen::Vector3d vi = dij.cross(u[j]) / len[c], vj = (-dij).cross(u[i]) / len[c];
        A(2 * i, c) = e1[i].dot(vi), A(2 * i + 1, c) = e2[i].dot(vi);
        A(2 * j, c) = e1[j].dot(vj), A(2 * j + 1, c) = e2[j].dot(vj);
    }
    Eigen::VectorXd b(m);
    for (int i = 0; i < n; ++i) b.segment<2>(2 * i) = -Eigen::Vector2d(e1[i].dot(rays.bearings[i]), e2[i].dot(rays.bearings[i]));
    Eigen::MatrixXd N = A * A.transpose();
    N.diagonal().array() += 1e-12 * N.trace() / m;
    // Structural fill of a Cholesky of N (exact zeros stay exact zeros in a dense one), in two
    // orders of the views: along the track, and by ascending degree (hubs last: an arrowhead).
    std::vector<int> degree(n, 0);
    for (const auto& c : cols) ++degree[c.first], ++degree[c.second];
    std::vector<int> natural(n), byDegree(n);
    std::iota(natural.begin(), natural.end(), 0);
    byDegree = natural;
    std::stable_sort(byDegree.begin(), byDegree.end(), [&](int a, int b) { return degree[a] < degree[b]; });
    o.flops = std::numeric_limits<double>::infinity();
    for (const std::vector<int>* order : {&natural, &byDegree}) {
        std::vector<int> pos(n);
        for (int i = 0; i < n; ++i) pos[(*order)[i]] = i;
        std::vector<char> nz(static_cast<size_t>(m) * m, 0);
        for (const auto& c : cols) {
            const int bi = pos[c.first], bj = pos[c.second];
            for (int pp : {2 * bi, 2 * bi + 1, 2 * bj, 2 * bj + 1})
                for (int qq : {2 * bi, 2 * bi + 1, 2 * bj, 2 * bj + 1}) nz[static_cast<size_t>(pp) * m + qq] = 1;
        }
        for (int i = 0; i < n; ++i)  // the diagonal blocks (every view is in a pair, or its block is the regularization)
            for (int pp : {2 * i, 2 * i + 1})
                for (int qq : {2 * i, 2 * i + 1}) nz[static_cast<size_t>(pp) * m + qq] = 1;
        double flops = 0;
        for (int k = 0; k < m; ++k) {  // symbolic elimination: fill (i, j) when both are below k in column k
            std::vector<int> below;
            for (int i = k + 1; i < m; ++i)
                if (nz[static_cast<size_t>(i) * m + k]) below.push_back(i);
            flops += static_cast<double>(below.size()) * (below.size() + 3) / 2.0;
            for (int i : below)
                for (int j : below) nz[static_cast<size_t>(i) * m + j] = 1;
        }
        o.flops = std::min(o.flops, flops);
    }
    Eigen::LDLT<Eigen::MatrixXd> ldlt(N);
    if (ldlt.info() != Eigen::Success) return o;
    const Eigen::VectorXd y = ldlt.solve(b);
    if (!y.allFinite()) return o;
    const Eigen::VectorXd mij = A.transpose() * y;
    std::vector<double> l(static_cast<size_t>(n) * n, 0.0);
    for (size_t c = 0; c < cols.size(); ++c)
        if (len[c] > 0) l[static_cast<size_t>(cols[c].first) * n + cols[c].second] = mij(c) / len[c];
    detail::CertificateStats st;
    const detail::CertificateBound cb = detail::lagrangianBoundWithMultipliers(rays, x, l.data(), detail::CertificateOptions(), &st);
    o.valid = true;
    o.certified = cb.certified;
    o.tau = st.lambdaLowerBound;
    o.kkt = st.kktResidual;
    // lambda_min of L (floating point, no proof): L_ii = cos_i I, L_ij = -l_ij [d_ij]_x, with
    // cos_i = u_i.w_i + sum_j l_ij u_i.(d_ij x u_j) (the radial part of L u* = w).
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    for (int i = 0; i < n; ++i) {
        double cosi = u[i].dot(rays.bearings[i]);
        for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            const double lij = l[static_cast<size_t>(std::min(i, j)) * n + std::max(i, j)];
            if (lij == 0.0) continue;
            const Eigen::Vector3d d = rays.centers[j] - rays.centers[i];
            cosi += lij * u[i].dot(d.cross(u[j]));
            Eigen::Matrix3d X;
            X << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
            L.block<3, 3>(3 * i, 3 * j) = -lij * X;
        }
        L.block<3, 3>(3 * i, 3 * i) = cosi * Eigen::Matrix3d::Identity();
    }
    o.lambdaMin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(L, Eigen::EigenvaluesOnly).eigenvalues()(0);
    return o;
}

double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

struct Cell {
    int points = 0, certified = 0, both = 0, only = 0, fullOnly = 0;
    double pairs = 0, flops = 0;
    std::vector<double> tau, kkt, lambdaMin;
    std::vector<double> lostFullLambdaMin;  // the full pattern's lambda_min(L) at the points this one loses
};

}  // namespace

int main(int argc, char** argv) {
    int tracks = 400;
    uint64_t seed = 1;
    double consensusDeg = 0.0;
    bool collinearOnly = false;
    int maxViews = 40;  // the regime of issue 28 (and the dense study's cost: O(n^3) per pattern)
    std::string lensArg = "both", raysFile;
    int positional = 0;
    for (int a = 1; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--consensus") && a + 1 < argc) consensusDeg = std::atof(argv[++a]);
        else if (!std::strcmp(argv[a], "--lens") && a + 1 < argc) lensArg = argv[++a];
        else if (!std::strcmp(argv[a], "--rays") && a + 1 < argc) raysFile = argv[++a];
        else if (!std::strcmp(argv[a], "--nearly-collinear")) collinearOnly = true;
        else if (!std::strcmp(argv[a], "--max-views") && a + 1 < argc) maxViews = std::atoi(argv[++a]);
        else if (positional == 0) tracks = std::atoi(argv[a]), ++positional;
        else seed = std::strtoull(argv[a], nullptr, 10), ++positional;
    }
    ft::TriangulationParams pu;
    pu.method = ft::METHOD_AUTO;
    pu.maxAngularError = consensusDeg * M_PI / 180.0;
    const forward_tracks::Settings settings;
    std::vector<forward_tracks::Track> input;
    if (!raysFile.empty()) {
        if (!forward_tracks::readRaysFile(raysFile, &input)) {
            std::fprintf(stderr, "bench_multiplier_patterns: cannot read %s\n", raysFile.c_str());
            return 1;
        }
        std::printf("tracks from %s: %zu\n", raysFile.c_str(), input.size());
    } else {
        for (int lens : {forward_tracks::WIDE_ANGLE, forward_tracks::FISHEYE}) {
            if (lensArg == "wide" && lens != forward_tracks::WIDE_ANGLE) continue;
            if (lensArg == "fisheye" && lens != forward_tracks::FISHEYE) continue;
            for (int k = 0; k < tracks; ++k) input.push_back(forward_tracks::makeTrack(settings, lens, seed, k));
        }
        std::printf("synthetic forward tracks: %zu (lens %s, seed %llu, n = %d..%d)\n", input.size(), lensArg.c_str(),
                    static_cast<unsigned long long>(seed), settings.minViews, settings.maxViews);
    }
    const std::vector<Pattern> pats = patterns();
    std::vector<std::pair<int, int>> bins = {{3, 4}, {5, 9}, {10, 15}, {16, 25}, {26, 40}, {41, 1 << 30}};
    std::vector<std::vector<Cell>> cells(pats.size(), std::vector<Cell>(bins.size() + 1));
    // The full pattern restricted to all pairs should reproduce weightedLagrangianBoundAt().
    int fullAgrees = 0, fullDisagrees = 0;
    // The physics hint: the share of sum m_ij^2 of the full weighted multipliers on pairs |i-j| <= 2.
    std::vector<double> shortShare;
    for (size_t k = 0; k < input.size(); ++k) {
        const forward_tracks::Track& t = input[k];
        if (static_cast<int>(t.centers.size()) > maxViews) continue;
        const ft::TriangulationResult ru = ft::triangulateRays(asMat(t.centers), asMat(t.bearings), pu);
        if (ru.status != ft::STATUS_OK && ru.status != ft::STATUS_NOT_CERTIFIED) continue;
        // The inliers' rays in their order along the centres' principal direction.
        detail::Rays world;
        for (size_t i = 0; i < t.centers.size(); ++i)
            if (ru.inliers.empty() || ru.inliers[i]) world.centers.push_back(t.centers[i]), world.bearings.push_back(t.bearings[i]);
        const int n = world.size();
        if (n < 3 || n > maxViews) continue;
        if (collinearOnly && !detail::nearlyCollinearCentres(world)) continue;
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (const auto& c : world.centers) mean += c;
        mean /= n;
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        for (const auto& c : world.centers) S += (c - mean) * (c - mean).transpose();
        const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvectors().col(2);
        std::vector<int> order(n);
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return axis.dot(world.centers[a]) < axis.dot(world.centers[b]); });
        detail::Rays sorted;
        for (int i : order) sorted.centers.push_back(world.centers[i]), sorted.bearings.push_back(world.bearings[i]);
        detail::PointProblem p;
        if (!detail::makeProblem(sorted, pu.minDistanceRel, pu.maxDistanceRel, &p)) continue;
        const Eigen::Vector3d x = (Eigen::Vector3d(ru.point[0], ru.point[1], ru.point[2]) - p.normalization.origin) / p.normalization.scale;
        const size_t bin = std::find_if(bins.begin(), bins.end(), [&](const std::pair<int, int>& b) { return n >= b.first && n <= b.second; }) - bins.begin();
        std::mt19937_64 rng(seed * 7919 + k);
        bool fullCertified = false;
        double fullLambdaMin = 0.0;
        for (size_t q = 0; q < pats.size(); ++q) {
            std::vector<char> mask(static_cast<size_t>(n) * n, 0);
            for (int i = 0; i < n; ++i)
                for (int j = i + 1; j < n; ++j) mask[static_cast<size_t>(i) * n + j] = pats[q].has(i, j, n, rng);
            const Outcome o = solvePattern(p.rays, x, mask);
            if (q == 0) {
                fullCertified = o.certified;
                fullLambdaMin = o.lambdaMin;
                const bool reference = detail::weightedLagrangianBoundAt(p.rays, x, detail::CertificateOptions()).certified;
                (reference == o.certified ? fullAgrees : fullDisagrees)++;
                std::vector<double> l;
                if (detail::weightedMultipliersAt(p.rays, x, &l)) {
                    double all = 0, near = 0;
                    for (int i = 0; i < n; ++i)
                        for (int j = i + 1; j < n; ++j) {
                            const double mm = std::pow(l[static_cast<size_t>(i) * n + j] * (p.rays.centers[j] - p.rays.centers[i]).norm(), 2);
                            all += mm;
                            if (j - i <= 2) near += mm;
                        }
                    if (all > 0) shortShare.push_back(near / all);
                }
            }
            for (Cell* c : {&cells[q][bin], &cells[q][bins.size()]}) {
                ++c->points;
                c->certified += o.certified;
                c->both += o.certified && fullCertified;
                c->only += o.certified && !fullCertified;
                c->fullOnly += !o.certified && fullCertified;
                c->pairs += o.pairs;
                c->flops += o.flops;
                if (o.certified) c->tau.push_back(o.tau), c->kkt.push_back(o.kkt);
                if (o.valid) c->lambdaMin.push_back(o.lambdaMin);
                if (!o.certified && fullCertified) c->lostFullLambdaMin.push_back(fullLambdaMin);
            }
        }
    }
    std::printf("full pattern here vs weightedLagrangianBoundAt(): %d agree, %d differ\n", fullAgrees, fullDisagrees);
    std::printf("full weighted multipliers: median share of sum m_ij^2 on pairs |i-j| <= 2: %.3f (%zu points)\n",
                median(shortShare), shortShare.size());
    for (size_t bi = 0; bi <= bins.size(); ++bi) {
        const int points = cells[0][bi].points;
        if (points == 0) continue;
        if (bi < bins.size())
            std::printf("\nn %d..%d: %d points, full pattern certifies %d\n", bins[bi].first, std::min(bins[bi].second, 9999), points,
                        cells[0][bi].certified);
        else
            std::printf("\nall n: %d points, full pattern certifies %d\n", points, cells[0][bi].certified);
        std::printf("  %-18s %8s %8s %7s %6s %6s %10s %10s %11s %9s %12s %13s\n", "pattern", "cert", "of-full", "share%", "+only", "-lost",
                    "med-tau", "med-kkt", "med-lmin(L)", "pairs", "chol-flops", "lost:full-lmin");
        for (size_t q = 0; q < pats.size(); ++q) {
            const Cell& c = cells[q][bi];
            const double share = cells[0][bi].certified ? 100.0 * c.both / cells[0][bi].certified : std::nan("");
            std::printf("  %-18s %8d %8d %7.2f %6d %6d %10.2e %10.2e %11.2e %9.1f %12.3g %13.2e\n", pats[q].name.c_str(), c.certified,
                        c.both, share, c.only, c.fullOnly, median(c.tau), median(c.kkt), median(c.lambdaMin), c.pairs / double(c.points),
                        c.flops / c.points, median(c.lostFullLambdaMin));
        }
    }
    return 0;
}
