// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The covariance's per-view arithmetic on four views side by side (issue 27): the lanes' data and
// their kernel, AVX when the CPU has it (chosen at run time), SSE2 otherwise, the same bytes out.
#ifndef FISHEYETRI_SRC_UNCERTAINTY_LIFTED_LANES_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_LIFTED_LANES_HPP

namespace cv {
namespace fisheyetri {
namespace detail {

/** Four lifted inlier rays, one lane each (structure of arrays, plain doubles, so that the kernel's
 * translation unit needs no Eigen): their projection Jacobians at R w (camera frame, rows j0 j1),
 * rotations R, bearings w, centres c, the lens parameters of a group of one family (MODEL_UNIFIED:
 * fx fy skew xi k1 k2 p1 p2; the perspective family: fx fy k1 k2 k3 p1 p2), and the running sums
 * of H's and M's six unique entries lane by lane (point_covariance.hpp's CovarianceSum::add()). */
struct LanesData {
    static constexpr int kLanes = 4;
    alignas(32) double j0x[kLanes], j0y[kLanes], j0z[kLanes], j1x[kLanes], j1y[kLanes], j1z[kLanes];
    alignas(32) double r00[kLanes], r01[kLanes], r02[kLanes], r10[kLanes], r11[kLanes], r12[kLanes], r20[kLanes],
        r21[kLanes], r22[kLanes];
    alignas(32) double wx[kLanes], wy[kLanes], wz[kLanes], cx[kLanes], cy[kLanes], cz[kLanes];
    alignas(32) double fx[kLanes], fy[kLanes], skew[kLanes], xi[kLanes], k1[kLanes], k2[kLanes], k3[kLanes],
        p1[kLanes], p2[kLanes];
    alignas(32) double H[6][kLanes], M[6][kLanes];
};

/** Where the kernel takes the lanes' projection Jacobians from: j0 j1 as given, or formed on the
 * lanes from every lane's parameters (all MODEL_UNIFIED: unified::projectionJacobianLanes; all of
 * the perspective family with a polynomial radial term: perspective::projectionJacobianLanes). */
enum LanesJacobians { kJacobiansGiven = 0, kJacobiansUnified = 1, kJacobiansPerspective = 2 };

/** The kernel: adds lanes 0..count's terms of H and M at the point x[0..3) to d's sums (lanes
 * count..kLanes are copies of lane 0, their terms zeroed by a mask on the division's result), the
 * Jacobians from `jacobians`. False when a lane's Gram determinant is zero or not finite, or x is
 * on its centre (the sums are then invalid). Each lane's arithmetic is the same sequence of IEEE
 * operations on every instruction set (no fused multiply-add): the same bytes out. */
bool addLanes(LanesData* d, int count, const double* x, LanesJacobians jacobians);

/** Which kernel addLanes() runs: kLanesAvx when the CPU (and OS) support AVX, else kLanesSse2. */
enum LanesKernel { kLanesSse2 = 0, kLanesAvx = 1 };
LanesKernel lanesKernel();
/** Tests and benchmarks: run `kernel` from now on (false, nothing changed, when the CPU lacks it). */
bool setLanesKernel(LanesKernel kernel);
/** The kernel `kernel` itself (tests: the two on the same data; false when the CPU lacks it,
 * *ok untouched). */
bool addLanesWith(LanesKernel kernel, LanesData* d, int count, const double* x, LanesJacobians jacobians, bool* ok);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
