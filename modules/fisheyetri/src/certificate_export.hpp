// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Certificate 1 as an exported Certificate (world frame), for TriangulationParams::exportCertificates.
#ifndef FISHEYETRI_SRC_CERTIFICATE_EXPORT_HPP
#define FISHEYETRI_SRC_CERTIFICATE_EXPORT_HPP

#include "auto_method.hpp"
#include "opencv2/fisheyetri/certificate.hpp"
#include <string>
#include <vector>

#include "certificate_inverse_depth.hpp"
#include "problem.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Certificate 1 at the normalized point x of `problem` as a Certificate in the world frame of
 * `worldRays` (the rays makeProblem() normalized): the minimum-Frobenius multipliers of the
 * normalized frame, l scaled by 1 / scale (so that L is the same matrix), and the bound, tau and
 * mu recomputed in the world frame by the same rigorous computation that verifyCertificate()
 * repeats (so it accepts what is exported). Returns false, leaving *out untouched, when that
 * bound does not prove x optimal (certificate 1's decision; for example a point proven by the
 * baseline-weighted multipliers only) or some cos theta_i < 1/2 (then mu_i = cos_i - 1 would not
 * be exact). */
bool exportLagrangianCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                                 Certificate* out);

/** Certificate 2 (the convexity region, convexityCertificate()) at x as a Certificate of kind 2
 * in the world frame: the centres, the unit bearings the solve used, the point and the bound,
 * recomputed on the world-frame data by the computation verifyCertificate() repeats. Returns
 * false, leaving *out untouched, when that computation does not certify x (for example a point
 * certified by the inverse-depth certificate: exportInverseDepthCertificate()). */
bool exportConvexityCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                                Certificate* out);

/** Certificate 1 proven by the baseline-weighted multipliers (certificate_weighted.hpp) at x as
 * a Certificate of kind CERTIFICATE_WEIGHTED in the world frame: the weighted multipliers of the
 * normalized frame (weightedMultipliersAt(), the ones the solve's decision used), l scaled by
 * 1 / scale, and the bound, tau and mu recomputed in the world frame by the computation
 * verifyCertificate() repeats. Returns false, leaving *out untouched, when that bound does not
 * prove x optimal, n < 3 or some cos theta_i < 1/2 (as exportLagrangianCertificate()). */
bool exportWeightedCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                               Certificate* out);

/** The same with the weighted multipliers restricted to band `band` + `hubs` hubs
 * (sparseWeightedMultipliersAt(), certificate_sparse.hpp: the ones METHOD_AUTO's sparse-first
 * attempt decided, AutoStats::sparseMultipliers), zero outside the pattern; kind
 * CERTIFICATE_WEIGHTED (any symmetric l is a valid one). */
bool exportSparseWeightedCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x, int band,
                                     int hubs, Certificate* out);

/** The inverse-depth certificate (certificate_inverse_depth.hpp) at x as a Certificate of kind
 * CERTIFICATE_INVERSE_DEPTH in the world frame: centres, the unit bearings the solve used, the
 * point, the bound and the flattened proof (certificate.hpp), recomputed on the world-frame data
 * (its frame is the data's: the decision is the normalized frame's up to round-off). Returns
 * false, leaving *out untouched, when that computation does not certify x. */
bool exportInverseDepthCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                                   Certificate* out);

/** The proof of an inverse-depth bound in the layout of Certificate::proof (certificate.hpp). */
std::vector<double> flattenInverseDepthProof(const InverseDepthProof& proof);

/** The SDP step's certificate (kind CERTIFICATE_SDP, certificate.hpp (S1)-(S7)) from the data of the
 * stage whose bound the decision used (SdpStats::certificate): the world rays (centres as given,
 * the unit bearings the solve used), the world point, the bound and `data` flattened. Returns false,
 * leaving *out untouched, when there are no data (no stage raised the bound above 0) or they are not
 * on snapped data. */
bool exportSdpCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                          const SdpCertificateData& data, Certificate* out);

/** SdpCertificateData in the layout of Certificate::proof, and back (false when malformed). */
std::vector<double> flattenSdpCertificate(const PointProblem& problem, const SdpCertificateData& data);
bool parseSdpCertificate(const std::vector<double>& proof, int n, double* minDistanceRel, double* maxDistanceRel,
                         Normalization* normalization, SdpCertificateData* data, std::string* why);

/** The export of TriangulationParams::exportCertificates for a point certified by `certifiedBy`
 * (1 or 2; nothing for the others): the function above that fits (for 2: the convexity region,
 * else the inverse-depth certificate). */
bool exportCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x, int certifiedBy,
                       Certificate* out);

/** The same for METHOD_AUTO's report: certifiedBy 1 with stats.weightedMultipliers exports the
 * weighted certificate (with stats.sparseMultipliers the sparse pattern's multipliers first,
 * exportSparseWeightedCertificate(), then exportWeightedCertificate(); where the world-frame bound
 * does not prove x, the minimum-Frobenius one when that does), the others as above. */
bool exportCertificate(const PointProblem& problem, const Rays& worldRays, const Eigen::Vector3d& x,
                       const AutoStats& stats, Certificate* out);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
