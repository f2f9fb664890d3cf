// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// One lifted inlier ray's terms of the covariance's sums (issue 27), inline in the batch loop.
#ifndef FISHEYETRI_SRC_UNCERTAINTY_LIFTED_RAY_HPP
#define FISHEYETRI_SRC_UNCERTAINTY_LIFTED_RAY_HPP

#include <cmath>
#include <initializer_list>
#include <limits>

#include <Eigen/Core>

#include "opencv2/fisheyetri/camera.hpp"

#include "../camera_access.hpp"
#include "../models/models.hpp"
#include "point_covariance.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** R w: the world bearing w in `camera`'s frame, of w's length. */
inline Eigen::Vector3d cameraBearing(const Camera& camera, const Eigen::Vector3d& w) {
    const Matx33d& R = camera.R_cam_from_world;
    return Eigen::Vector3d(R(0, 0) * w.x() + R(0, 1) * w.y() + R(0, 2) * w.z(),
                           R(1, 0) * w.x() + R(1, 1) * w.y() + R(1, 2) * w.z(),
                           R(2, 0) * w.x() + R(2, 1) * w.y() + R(2, 2) * w.z());
}

/** A lifted ray's projection Jacobian at R w (rows j0, j1) with its Gram entries and determinant:
 * the first half of addLiftedRay(), independent of the sums (views' halves can overlap). */
struct LiftedJacobian {
    Eigen::Vector3d j0, j1;
    double ga, gb, gc, det;
    const Matx33d* R;
};

CV_ALWAYS_INLINE void liftedJacobian(const Camera& camera, const Eigen::Vector3d& w, LiftedJacobian* J) {
    // b = R w, of w's length (the lift's bearing to round-off; any length would do: see below).
    const Eigen::Vector3d b = cameraBearing(camera, w);
    const ProjectionJacobian Jc = projectionJacobianWithModel(CameraAccess::model(camera), CameraAccess::params(camera),
                                                              CameraAccess::limit(camera), b);
    // liftFactor's Gram matrix here, so that its determinant shares add()'s division.
    J->j0 = Jc.row(0).transpose(), J->j1 = Jc.row(1).transpose();
    J->ga = J->j0.dot(J->j0), J->gb = J->j0.dot(J->j1), J->gc = J->j1.dot(J->j1);
    J->det = J->ga * J->gc - J->gb * J->gb;
    J->R = &camera.R_cam_from_world;
}

/** The second half: adds the ray (c, w) with its Jacobian J to the sums (false when J's Gram
 * matrix is singular or not finite: the noise unknown). */
CV_ALWAYS_INLINE bool addLiftedJacobian(const LiftedJacobian& J, const Eigen::Vector3d& c, const Eigen::Vector3d& w,
                                        CovarianceSum* sum) {
    const double det = J.det;
    if (!(det != 0.0) || !std::isfinite(det)) return false;
    const Matx33d& R = *J.R;
    return sum->add(c, w, det, [&](double /*t*/, double m, Eigen::Vector3d* g0, Eigen::Vector3d* g1) {
        // The projection's Jacobian at b is |w|^-1 times that at b / |w|, so the columns of
        // Jc^T (Jc Jc^T)^-1 are |w| times the unit bearing's G / pixelSigma; the sum wants
        // G / r = (t |w|) G: scale t, with m = t / det (pixelSigma^2 is applied once, by finish()).
        const double ma = m * J.ga, mb = m * J.gb, mc = m * J.gc;
        const Eigen::Vector3d h0 = mc * J.j0 - mb * J.j1, h1 = ma * J.j1 - mb * J.j0;
        // Camera -> world: R^T h.
        *g0 = Eigen::Vector3d(R(0, 0) * h0.x() + R(1, 0) * h0.y() + R(2, 0) * h0.z(),
                              R(0, 1) * h0.x() + R(1, 1) * h0.y() + R(2, 1) * h0.z(),
                              R(0, 2) * h0.x() + R(1, 2) * h0.y() + R(2, 2) * h0.z());
        *g1 = Eigen::Vector3d(R(0, 0) * h1.x() + R(1, 0) * h1.y() + R(2, 0) * h1.z(),
                              R(0, 1) * h1.x() + R(1, 1) * h1.y() + R(2, 1) * h1.z(),
                              R(0, 2) * h1.x() + R(1, 2) * h1.y() + R(2, 2) * h1.z());
        return true;
    });
}

/** Four lifted rays side by side, one lane each (structure of arrays): their projection
 * Jacobians at R w (camera frame, rows j0 j1), rotations R, bearings w and centres c, so that the
 * sums' arithmetic (add()) runs on all four at once in SIMD packets (two lanes per SSE2 packet:
 * two independent packets per quantity, whose dependency chains overlap; two lanes were fewer
 * instructions but slower): the same formula as addLiftedJacobian() with CovarianceSum::add(). */
struct LiftedLanes {
    static constexpr int kLanes = 4;
    using Lane = Eigen::Array<double, kLanes, 1>;
    Lane j0x, j0y, j0z, j1x, j1y, j1z;
    Lane r00, r01, r02, r10, r11, r12, r20, r21, r22;
    Lane wx, wy, wz, cx, cy, cz;
    /** MODEL_UNIFIED lanes' parameters (their Jacobians are formed in add(), on all lanes at once,
     * when every lane is UNIFIED: bench_auto's and bench_observations' rigs). */
    Lane fx, fy, skew, xi, k1, k2, p1, p2;
    unsigned unified = 0;  // bit i: lane i is UNIFIED, its Jacobian not formed yet
    const Camera* camera[kLanes] = {};
    /** The running sums of H's and M's six unique entries, lane by lane. */
    Lane H[6], M[6];
    LiftedLanes() {
        for (int e = 0; e < 6; ++e) H[e].setZero(), M[e].setZero();
    }
    /** Lane i <- the ray (c, w) lifted by `camera`: the first half, its Jacobian at R w (for a
     * UNIFIED camera its parameters, the Jacobian left to add()). */
    CV_ALWAYS_INLINE void set(int i, const Camera& cam, const Eigen::Vector3d& c, const Eigen::Vector3d& w) {
        const Matx33d& R = cam.R_cam_from_world;
        r00[i] = R(0, 0), r01[i] = R(0, 1), r02[i] = R(0, 2);
        r10[i] = R(1, 0), r11[i] = R(1, 1), r12[i] = R(1, 2);
        r20[i] = R(2, 0), r21[i] = R(2, 1), r22[i] = R(2, 2);
        wx[i] = w.x(), wy[i] = w.y(), wz[i] = w.z();
        cx[i] = c.x(), cy[i] = c.y(), cz[i] = c.z();
        camera[i] = &cam;
        if (CameraAccess::model(cam) == MODEL_UNIFIED) {
            const double* p = CameraAccess::params(cam);
            fx[i] = p[0], fy[i] = p[1], xi[i] = p[4], k1[i] = p[5], k2[i] = p[6], p1[i] = p[7], p2[i] = p[8];
            skew[i] = p[unified::kSkewSlot];
            unified |= 1u << i;
        } else
            setJacobian(i, cam, w);
    }
    /** Lane i's Jacobian, one view at a time (its lens model's projectionJacobian at R w). */
    void setJacobian(int i, const Camera& cam, const Eigen::Vector3d& w) {
        const Eigen::Vector3d b = cameraBearing(cam, w);
        const ProjectionJacobian Jc = projectionJacobianWithModel(CameraAccess::model(cam), CameraAccess::params(cam),
                                                                  CameraAccess::limit(cam), b);
        j0x[i] = Jc(0, 0), j0y[i] = Jc(0, 1), j0z[i] = Jc(0, 2);
        j1x[i] = Jc(1, 0), j1y[i] = Jc(1, 1), j1z[i] = Jc(1, 2);
    }
    /** Lanes count..kLanes <- lane 0 (finite values for the lanes that are not summed). */
    void pad(int count) {
        const auto copy = [count](std::initializer_list<Lane*> lanes) {
            for (Lane* a : lanes)
                for (int i = count; i < kLanes; ++i) (*a)[i] = (*a)[0];
        };
        copy({&r00, &r01, &r02, &r10, &r11, &r12, &r20, &r21, &r22, &wx, &wy, &wz, &cx, &cy, &cz});
        if (unified & 1u) copy({&fx, &fy, &skew, &xi, &k1, &k2, &p1, &p2});  // the Jacobian follows in add()
        else copy({&j0x, &j0y, &j0z, &j1x, &j1y, &j1z});
        for (int i = count; i < kLanes; ++i) {
            camera[i] = camera[0];
            if (unified & 1u) unified |= 1u << i;
        }
    }
    /** The Jacobians of the UNIFIED lanes: all at once when every lane is, else one by one. */
    CV_ALWAYS_INLINE void formJacobians(const Lane& ww) {
        constexpr unsigned all = (1u << kLanes) - 1;
        if (unified == all) {
            // b = R w (cameraBearing()'s arithmetic), then the Jacobian, on every lane (|b|^2 = ww:
            // R is a rotation).
            const Lane bx = r00 * wx + r01 * wy + r02 * wz, by = r10 * wx + r11 * wy + r12 * wz,
                       bz = r20 * wx + r21 * wy + r22 * wz;
            Lane J[6];
            unified::projectionJacobianLanes(fx, fy, skew, xi, k1, k2, p1, p2, bx, by, bz, ww, J);
            j0x = J[0], j0y = J[1], j0z = J[2], j1x = J[3], j1y = J[4], j1z = J[5];
        } else
            for (int i = 0; i < kLanes; ++i)
                if (unified & (1u << i)) setJacobian(i, *camera[i], Eigen::Vector3d(wx[i], wy[i], wz[i]));
        unified = 0;
    }
    /** The second half on lanes 0..count (the others padded: pad()): adds their terms of H and M
     * to the lanes' sums at the point x. False when a lane's Gram determinant is zero or not
     * finite (its noise unknown) or x is on its centre: the sums are then invalid. */
    CV_ALWAYS_INLINE bool add(int count, const Eigen::Vector3d& x) {
        const Lane ww = wx * wx + wy * wy + wz * wz;
        if (unified) formJacobians(ww);
        // The Gram matrix Jc Jc^T (its determinant is the division's other factor).
        const Lane ga = j0x * j0x + j0y * j0y + j0z * j0z, gb = j0x * j1x + j0y * j1y + j0z * j1z,
                   gc = j1x * j1x + j1y * j1y + j1z * j1z;
        const Lane det = ga * gc - gb * gb;
        const Lane dx = x.x() - cx, dy = x.y() - cy, dz = x.z() - cz;
        const Lane r2 = dx * dx + dy * dy + dz * dz;
        // The padded lanes (copies of lane 0) pass or fail with it: the tests may read them all.
        const bool ok = ((det.abs() > 0.0) && (det.abs() < std::numeric_limits<double>::infinity()) && (r2 > 0.0)).all();
        // CovarianceSum::add(): t = 1 / (|d| |w|), 1 / r^2 = t^2 |w|^2, H_i's scale hs = t / r^2,
        // q = w - 1.5 (d.w) d / r^2; one square root and one division per lane (inv = t / det).
        // A padded lane's inv is zeroed (its t, hs and factor then are: it adds zeros).
        Lane inv = ((r2 * ww).sqrt() * det).inverse();
        if (count < kLanes) inv *= laneMask(count);
        const Lane t = inv * det;
        const Lane invR2 = t * t * ww;
        const Lane hs = invR2 * t;
        const Lane dw = dx * wx + dy * wy + dz * wz;
        const Lane s = 1.5 * dw * invR2;
        {
            const Lane qx = wx - s * dx, qy = wy - s * dy, qz = wz - s * dz;
            H[0] += hs * (dw + 2.0 * dx * qx);
            H[1] += hs * (dx * qy + qx * dy);
            H[2] += hs * (dx * qz + qx * dz);
            H[3] += hs * (dw + 2.0 * dy * qy);
            H[4] += hs * (dy * qz + qy * dz);
            H[5] += hs * (dw + 2.0 * dz * qz);
        }
        // addLiftedJacobian()'s factor: (h0 h1) = Jc^T (Jc Jc^T)^-1 t / det scaled, rotated to
        // the world (R^T h), then p = P g.
        const Lane ma = inv * ga, mb = inv * gb, mc = inv * gc;
        Lane p0x, p0y, p0z, p1x, p1y, p1z;
        {
            const Lane h0x = mc * j0x - mb * j1x, h0y = mc * j0y - mb * j1y, h0z = mc * j0z - mb * j1z;
            const Lane g0x = r00 * h0x + r10 * h0y + r20 * h0z, g0y = r01 * h0x + r11 * h0y + r21 * h0z,
                       g0z = r02 * h0x + r12 * h0y + r22 * h0z;
            const Lane e0 = invR2 * (dx * g0x + dy * g0y + dz * g0z);
            p0x = g0x - e0 * dx, p0y = g0y - e0 * dy, p0z = g0z - e0 * dz;
        }
        {
            const Lane h1x = ma * j1x - mb * j0x, h1y = ma * j1y - mb * j0y, h1z = ma * j1z - mb * j0z;
            const Lane g1x = r00 * h1x + r10 * h1y + r20 * h1z, g1y = r01 * h1x + r11 * h1y + r21 * h1z,
                       g1z = r02 * h1x + r12 * h1y + r22 * h1z;
            const Lane e1 = invR2 * (dx * g1x + dy * g1y + dz * g1z);
            p1x = g1x - e1 * dx, p1y = g1y - e1 * dy, p1z = g1z - e1 * dz;
        }
        M[0] += p0x * p0x + p1x * p1x;
        M[1] += p0x * p0y + p1x * p1y;
        M[2] += p0x * p0z + p1x * p1z;
        M[3] += p0y * p0y + p1y * p1y;
        M[4] += p0y * p0z + p1y * p1z;
        M[5] += p0z * p0z + p1z * p1z;
        return ok;
    }
    /** 1 on lanes 0..count, 0 on the others. */
    static Lane laneMask(int count) {
        Lane m;
        for (int i = 0; i < kLanes; ++i) m[i] = i < count ? 1.0 : 0.0;
        return m;
    }
    /** The lanes' sums into `sum` (n rays in all). */
    void addTo(CovarianceSum* sum, int n) const {
        double h[6], m[6];
        for (int e = 0; e < 6; ++e) h[e] = H[e].sum(), m[e] = M[e].sum();
        sum->addTerms(h, m, n);
    }
};

/** Adds the inlier ray (c, w) lifted by `camera` to the sandwich's sums: its noise through the
 * pseudo-inverse of the projection's Jacobian at R w (liftedBearingNoise()'s G, not stored). False
 * when that Jacobian's Gram matrix is singular (the noise unknown). */
CV_ALWAYS_INLINE bool addLiftedRay(const Camera& camera, const Eigen::Vector3d& c, const Eigen::Vector3d& w,
                                   CovarianceSum* sum) {
    LiftedJacobian J;
    liftedJacobian(camera, w, &J);
    return addLiftedJacobian(J, c, w, sum);
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
