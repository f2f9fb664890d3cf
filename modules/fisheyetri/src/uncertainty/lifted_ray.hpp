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
#include "lifted_lanes.hpp"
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

/** Four lifted rays side by side, one lane each (LanesData: structure of arrays): their
 * projection Jacobians at R w, rotations R, bearings w and centres c, so that the sums' arithmetic
 * (add(): lifted_lanes.hpp's kernel, AVX when the CPU has it, else SSE2) runs on all four at once:
 * the same formula as addLiftedJacobian() with CovarianceSum::add(). */
struct LiftedLanes {
    static constexpr int kLanes = LanesData::kLanes;
    LanesData d;
    /** The lanes whose Jacobians the kernel forms from their parameters, on all lanes at once,
     * when every lane is of one family: MODEL_UNIFIED (bench_auto's and bench_observations' rigs)
     * or the perspective family with a polynomial radial term (COLMAP's SIMPLE_RADIAL, PINHOLE,
     * OPENCV...). Bit i: lane i, its Jacobian not formed yet. */
    unsigned unified = 0, perspective = 0;
    const Camera* camera[kLanes] = {};
    LiftedLanes() {
        for (int e = 0; e < 6; ++e)
            for (int i = 0; i < kLanes; ++i) d.H[e][i] = 0.0, d.M[e][i] = 0.0;
    }
    /** Lane i <- the ray (c, w) lifted by `camera`: the first half, its Jacobian at R w (for a
     * UNIFIED or polynomial perspective camera its parameters, the Jacobian left to add()). */
    CV_ALWAYS_INLINE void set(int i, const Camera& cam, const Eigen::Vector3d& c, const Eigen::Vector3d& w) {
        const Matx33d& R = cam.R_cam_from_world;
        d.r00[i] = R(0, 0), d.r01[i] = R(0, 1), d.r02[i] = R(0, 2);
        d.r10[i] = R(1, 0), d.r11[i] = R(1, 1), d.r12[i] = R(1, 2);
        d.r20[i] = R(2, 0), d.r21[i] = R(2, 1), d.r22[i] = R(2, 2);
        d.wx[i] = w.x(), d.wy[i] = w.y(), d.wz[i] = w.z();
        d.cx[i] = c.x(), d.cy[i] = c.y(), d.cz[i] = c.z();
        camera[i] = &cam;
        const CameraModel model = CameraAccess::model(cam);
        const double* p = CameraAccess::params(cam);
        if (model == MODEL_UNIFIED) {
            d.fx[i] = p[0], d.fy[i] = p[1], d.xi[i] = p[4], d.k1[i] = p[5], d.k2[i] = p[6], d.p1[i] = p[7],
            d.p2[i] = p[8];
            d.skew[i] = p[unified::kSkewSlot];
            unified |= 1u << i;
            return;
        }
        if (perspectiveFamily(model)) {
            const perspective::Params q = perspective::Params::from(model, p, CameraAccess::limit(cam));
            if (perspective::polynomialRadial(q)) {
                d.fx[i] = q.f.fx, d.fy[i] = q.f.fy, d.k1[i] = q.k1, d.k2[i] = q.k2, d.k3[i] = q.k3, d.p1[i] = q.p1,
                d.p2[i] = q.p2;
                perspective |= 1u << i;
                return;
            }
        }
        setJacobian(i, cam, w);
    }
    /** The models withModel() sends to perspective.cpp. */
    static bool perspectiveFamily(CameraModel model) {
        return model == MODEL_PINHOLE || model == MODEL_SIMPLE_PINHOLE || model == MODEL_SIMPLE_RADIAL ||
               model == MODEL_RADIAL || model == MODEL_OPENCV || model == MODEL_FULL_OPENCV;
    }
    /** Lane i's Jacobian, one view at a time (its lens model's projectionJacobian at R w). */
    void setJacobian(int i, const Camera& cam, const Eigen::Vector3d& w) {
        const Eigen::Vector3d b = cameraBearing(cam, w);
        const ProjectionJacobian Jc = projectionJacobianWithModel(CameraAccess::model(cam), CameraAccess::params(cam),
                                                                  CameraAccess::limit(cam), b);
        d.j0x[i] = Jc(0, 0), d.j0y[i] = Jc(0, 1), d.j0z[i] = Jc(0, 2);
        d.j1x[i] = Jc(1, 0), d.j1y[i] = Jc(1, 1), d.j1z[i] = Jc(1, 2);
    }
    /** Lanes count..kLanes <- lane 0 (finite values for the lanes that are not summed). */
    void pad(int count) {
        const auto copy = [count](std::initializer_list<double*> lanes) {
            for (double* a : lanes)
                for (int i = count; i < kLanes; ++i) a[i] = a[0];
        };
        copy({d.r00, d.r01, d.r02, d.r10, d.r11, d.r12, d.r20, d.r21, d.r22, d.wx, d.wy, d.wz, d.cx, d.cy, d.cz});
        if (unified & 1u) copy({d.fx, d.fy, d.skew, d.xi, d.k1, d.k2, d.p1, d.p2});  // the Jacobian follows in add()
        else if (perspective & 1u) copy({d.fx, d.fy, d.k1, d.k2, d.k3, d.p1, d.p2});
        else copy({d.j0x, d.j0y, d.j0z, d.j1x, d.j1y, d.j1z});
        for (int i = count; i < kLanes; ++i) {
            camera[i] = camera[0];
            if (unified & 1u) unified |= 1u << i;
            if (perspective & 1u) perspective |= 1u << i;
        }
    }
    /** The second half on lanes 0..count (the others padded: pad()): adds their terms of H and M
     * to the lanes' sums at the point x. False when a lane's Gram determinant is zero or not
     * finite (its noise unknown) or x is on its centre: the sums are then invalid. */
    CV_ALWAYS_INLINE bool add(int count, const Eigen::Vector3d& x) {
        constexpr unsigned all = (1u << kLanes) - 1;
        const LanesJacobians jacobians =
            unified == all ? kJacobiansUnified : perspective == all ? kJacobiansPerspective : kJacobiansGiven;
        const unsigned pending = unified | perspective;
        if (pending && jacobians == kJacobiansGiven)  // a mixed group: those lanes' Jacobians one by one
            for (int i = 0; i < kLanes; ++i)
                if (pending & (1u << i)) setJacobian(i, *camera[i], Eigen::Vector3d(d.wx[i], d.wy[i], d.wz[i]));
        unified = perspective = 0;
        return addLanes(&d, count, x.data(), jacobians);
    }
    /** The lanes' sums into `sum` (n rays in all), each added up as Eigen's Array4d::sum() does
     * on SSE2 ((l0 + l2) + (l1 + l3): the same bytes as before the kernel moved). */
    void addTo(CovarianceSum* sum, int n) const {
        double h[6], m[6];
        for (int e = 0; e < 6; ++e) {
            h[e] = (d.H[e][0] + d.H[e][2]) + (d.H[e][1] + d.H[e][3]);
            m[e] = (d.M[e][0] + d.M[e][2]) + (d.M[e][1] + d.M[e][3]);
        }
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
