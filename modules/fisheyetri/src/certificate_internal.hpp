// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1's pieces shared by its dense pair loop (certificate.cpp) and its decision on a
// sparse multiplier pattern (certificate_pattern.cpp): internal, not installed.
#ifndef FISHEYETRI_SRC_CERTIFICATE_INTERNAL_HPP
#define FISHEYETRI_SRC_CERTIFICATE_INTERNAL_HPP

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "certificate.hpp"
#include "rigorous_pd.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {
namespace cert1 {

/** Per-thread buffers of certificate 1: they grow to the largest n seen and are then reused, so
 * no allocation happens per point. */
struct Workspace {
    std::vector<Eigen::Vector3d> u, q, v, kkt;
    std::vector<double> r, cosine, radius, l, lr, A, rho, vNorm, qNorm, zWork;
    void reserve(int n);
};

/** This thread's workspace, reserved for n views (at least 8). */
Workspace& workspace(int n);

/** u_i, r_i, cos(theta_i), q_i = (u_i x w_i) / r_i into ws and F(u*) = (1/2n) sum ||u_i - w_i||^2;
 * false when x is a centre. cmin: min_i cos_i. */
bool bearingsAt(const Rays& rays, const Eigen::Vector3d& x, Workspace& ws, double* F, double* cmin);

/** What a certificate proved: its bound and its decision, with its stats. */
struct Outcome {
    bool certified = false;
    double residual = std::numeric_limits<double>::quiet_NaN();  //!< f at x, when computed
    double residualLowerBound = -std::numeric_limits<double>::infinity();
    double lambdaLowerBound = 0.0;
    double kktResidual = std::numeric_limits<double>::infinity();
    int shiftProof = CertificateStats::NONE;
};

/** An Outcome as the CertificateBound the *BoundAt() entry points return, with its stats. */
CertificateBound boundOf(const Outcome& o, CertificateStats* stats);

/** The pair loop's sums (certificate.hpp, "Rigorous decision" (1)-(3)): sum_i ||fl(r_i)||^2,
 * max_i (1 + R_i), fl(e), the sums behind e's error bound, and min_i (cos_i - R_i (1 + gamma)). */
struct PairSums {
    double r2 = 0.0, coupling = 0.0, e = 0.0, eScale = 0.0, eTerms = 0.0;
    double gershgorin = std::numeric_limits<double>::infinity();
};

/** The KKT residual r_i = cos_i u_i - w_i - sum_{j != i} l_ij (d_ij x u_j) into kkt, the
 * block-Gershgorin radii R_i = sum_{j != i} |l_ij| |d_ij| into radius, and the feasibility error e
 * of u* (norms and coplanarity, zero in exact arithmetic), in one pass over the pairs i < j:
 * d_ji = -d_ij and d_ji x u_i = -(d_ij x u_i) bit for bit, so every r_i, R_i, e and eScale sums
 * the same terms in the same order as a loop over j != i.
 *
 * forPartners(i, pair) calls pair(j, l_ij) for i's partners j > i in ascending j; pair returns
 * |l_ij| |fl(d_ij)| (the comparison matrix's entry before rounding up, the same bits), which the
 * caller stores. The dense loop (certificate.cpp) passes every j > i; a pattern
 * (certificate_pattern.cpp) its pairs alone. Skipping a pair with l_ij = 0 changes no bit of a
 * magnitude: its terms are signed zeros (l times a finite number, |l| times a norm), and adding a
 * signed zero to x returns x (up to the sign of a zero x); every component of r, every R_i, and
 * e, eScale, eTerms receive the remaining terms in the same order (each one's terms are a
 * subsequence of the same traversal of the pairs in lexicographic order), and the sums use r only
 * through r_i^2 and e only through |e|. */
template <class ForPartners>
PairSums pairTerms(const Rays& rays, const Workspace& ws, int n, ForPartners&& forPartners, Eigen::Vector3d* kkt,
                   double* radius) {
    for (int i = 0; i < n; ++i) {
        kkt[i] = ws.cosine[i] * ws.u[i] - rays.bearings[i];
        radius[i] = 0.0;
    }
    // eTerms sums the computed terms' |.| of e (each ~ u |l||d|: e vanishes in exact arithmetic),
    // which bounds e's summation error (rigorousErrors()).
    PairSums s;
    double e = 0.0, eScale = 0.0, eTerms = 0.0;
    for (int i = 0; i < n; ++i) {
        forPartners(i, [&](int j, double l) {
            const Eigen::Vector3d dij = rays.centers[j] - rays.centers[i];
            const Eigen::Vector3d du = dij.cross(ws.u[j]);
            kkt[i] -= l * du;
            kkt[j] += l * dij.cross(ws.u[i]);  // - l (d_ji x u_i)
            const double lr = std::abs(l) * dij.norm();
            radius[i] += lr;
            radius[j] += lr;
            // det[u_i, u_j, d_ij] = u_i.(u_j x d_ij) = -u_i.(d_ij x u_j), bit for bit.
            const double t = l * -ws.u[i].dot(du);
            e += t;
            eTerms += std::abs(t);
            eScale += lr;
            return lr;
        });
        const double t = 0.5 * (ws.cosine[i] - 1.0) * (ws.u[i].squaredNorm() - 1.0);
        e += t;
        eTerms += std::abs(t);
        eScale += std::abs(ws.cosine[i] - 1.0);
    }
    s.e = e;
    s.eScale = eScale;
    s.eTerms = eTerms;
    // Block Gershgorin with the radii rounded up: R_i exact <= R_i (1 + gamma_{n+4}).
    const double radiusUp = 1.0 + gammaUpper(n + 7.0);
    for (int i = 0; i < n; ++i) {
        s.r2 += kkt[i].squaredNorm();
        s.coupling = std::max(s.coupling, 1.0 + radius[i]);
        s.gershgorin = std::min(s.gershgorin, ws.cosine[i] - radius[i] * radiusUp);
    }
    return s;
}

/** Power steps of the Collatz-Wielandt bound before the comparison matrix's Cholesky: on the forward
 * tracks of bench_forward it proves 119 of the 119 shifts that the Cholesky proves with 8 (118
 * with 4, 111 with 2); it leaves the loop as soon as the shift is reached. */
constexpr int kCollatzWielandtSteps = 8;

/** The matrices of the shift proofs (certificate.hpp, "Rigorous decision" (1), (1a)), built and
 * factored by the dense pair loop or on a pattern; the decision (shiftDecision()) is the same. */
class ShiftMatrices {
public:
    virtual ~ShiftMatrices() = default;
    /** The comparison matrix M - tau I: diagonal cos_i - tau, off the diagonal -m_ij, m_ij =
     * |l_ij| ||fl(d_ij)|| rounded up (inflated(., 8)). */
    virtual void comparisonAt(double tau) = 0;
    /** zMatrixLowerBound() of M (diagonal cos_i) toward target, kCollatzWielandtSteps steps. */
    virtual double collatzWielandt(double target) = 0;
    /** choleskyShiftedPdDelta() of M - tau I (entry error 0, diagonal error gamma_1). */
    virtual double comparisonDelta() = 0;
    /** choleskyProvesShiftedPd() of M - tau I; afterwards comparisonAt() must run again. */
    virtual double comparisonCholesky() = 0;
    /** choleskyProvesShiftedPd() of the 3n x 3n L - tau I (entry error gamma_2, diagonal gamma_1). */
    virtual double lagrangianCholesky(double tau) = 0;
};

/** From the pair sums on: the error bounds (2), (3), the shift proof (1) (block Gershgorin, then
 * the comparison matrix (1a), (1b), then the Cholesky of L - tau I) and the decision (4), (5),
 * into out (whose residual the caller set). boundAlone: no multipliers asked back (the order of
 * the shifts, (1)). Returns whether a shift was proved (tau > 0). */
bool shiftDecision(int n, double F, double cmin, const PairSums& sums, const CertificateOptions& options, bool boundAlone,
                   ShiftMatrices& matrices, Outcome* out);

}  // namespace cert1
}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
