// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The lens models behind Camera: names, parameter lists with their valid ranges, and the
// dispatch from (model, parameters) to each model's project / lift / valid region / largest ray
// angle. Parameters are passed in the model's own order (camera.hpp lists them), as the
// kMaxModelParams-array a Camera keeps (UNIFIED: the skew of K after its nine), with the derived
// limit of modelLimitOf: that array and that number are the camera's prepared form, read by every
// project and lift without rebuilding anything.
#ifndef FISHEYETRI_SRC_MODELS_MODELS_HPP
#define FISHEYETRI_SRC_MODELS_MODELS_HPP

#include <Eigen/Core>

#include "opencv2/fisheyetri/types.hpp"
#include "double_sphere.hpp"
#include "equirectangular.hpp"
#include "eucm.hpp"
#include "fov.hpp"
#include "kannala_brandt.hpp"
#include "perspective.hpp"
#include "ucm.hpp"
#include "unified.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** A parameter's name and valid interval (open or closed at each end; infinite ends are open). */
struct ParamRange {
    const char* name;
    double lo, hi;
    bool loOpen, hiOpen;
};

struct ModelSpec {
    CameraModel model;
    const char* name;
    int count;                           //!< the parameters of the CameraModel table
    ParamRange params[kMaxModelParams];  //!< their ranges, then those of the optional ones
    int optional;                        //!< trailing parameters a constructor may add (UNIFIED: the skew), 0 by default
};

/** The spec of a model; throws StsBadArg naming `where` for a value outside the enum. */
const ModelSpec& modelSpec(CameraModel model, const char* where);

/** Throws StsBadArg naming `where`, the model and the parameter when a parameter is outside its
 * range. p holds n values (modelSpec(model).count, or up to count + optional). */
void checkModelParams(CameraModel model, const double* p, const char* where, int n = -1);

/** The K, D, xi a camera of this model reports (Camera::K, D, xi): UNIFIED's own; for the others
 * fx, fy, cx, cy in K (EQUIRECTANGULAR: pixels per radian at the image centre, and the centre),
 * D = 0, xi = 0. */
void summaryOf(CameraModel model, const double* p, Matx33d* K, Vec4d* D, double* xi);

/** The derived quantity a model needs at run time, computed once per camera: theta_max for
 * OPENCV_FISHEYE, r_max for the perspective family, r_fold for UNIFIED, 0 otherwise. */
double modelLimitOf(CameraModel model, const double* p);

/** Calls op(the model's Params) through one switch; Op is a generic lambda. Inline, with
 * projectWithModel and liftWithModel, so that a Camera's lift or projection is one call into the
 * model's own file. */
template <class Op>
CV_ALWAYS_INLINE auto withModel(CameraModel model, const double* p, double limit, Op op) -> decltype(op(ucm::Params::from(p))) {
    switch (model) {
        case MODEL_UNIFIED: return op(unified::Params::from(p, limit));
        case MODEL_UCM: return op(ucm::Params::from(p));
        case MODEL_EUCM: return op(eucm::Params::from(p));
        case MODEL_DOUBLE_SPHERE: return op(double_sphere::Params::from(p));
        case MODEL_OPENCV_FISHEYE: return op(kannala_brandt::Params::from(p, limit));
        case MODEL_FOV: return op(fov::Params::from(p));
        case MODEL_EQUIRECTANGULAR: return op(equirectangular::Params::from(p));
        default: return op(perspective::Params::from(model, p, limit));
    }
}

CV_ALWAYS_INLINE int projectWithModel(CameraModel model, const double* p, double limit, const Eigen::Vector3d& X_cam,
                                      Eigen::Vector2d* pixel) {
    return withModel(model, p, limit, [&](const auto& q) { return project(q, X_cam, pixel); });
}

/** projectWithModel with the projection's Jacobian d pixel / d X_cam (2 x 3), from the model's own
 * file (set when LIFT_OK; the status and the pixel are projectWithModel's, bit for bit). */
CV_ALWAYS_INLINE int projectJacobianWithModel(CameraModel model, const double* p, double limit, const Eigen::Vector3d& X_cam,
                                              Eigen::Vector2d* pixel, ProjectionJacobian* J) {
    return withModel(model, p, limit, [&](const auto& q) { return projectJacobian(q, X_cam, pixel, J); });
}

/** The model's projectionJacobian (d pixel / d X_cam, 2 x 3) at a point of its valid region, not
 * tested (a bearing the lift returned): the covariance path's, without a projection. */
CV_ALWAYS_INLINE ProjectionJacobian projectionJacobianWithModel(CameraModel model, const double* p, double limit,
                                                                const Eigen::Vector3d& X_cam) {
    return withModel(model, p, limit, [&](const auto& q) { return projectionJacobian(q, X_cam); });
}

/** The pixel must be finite (Camera::liftPixel checks it, with the image size, before). */
CV_ALWAYS_INLINE int liftWithModel(CameraModel model, const double* p, double limit, const Eigen::Vector2d& pixel,
                         Eigen::Vector3d* bearing) {
    return withModel(model, p, limit, [&](const auto& q) { return lift(q, pixel, bearing); });
}

bool inValidRegionOfModel(CameraModel model, const double* p, double limit, const Eigen::Vector3d& X_cam);
double maxRayAngleOfModel(CameraModel model, const double* p, double limit);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
