// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The lens models behind Camera: names, parameter lists with their valid ranges, and the
// dispatch from (model, parameters) to each model's project / lift / valid region / largest ray
// angle. Parameters are passed in the model's own order (camera.hpp lists them).
#ifndef FISHEYETRI_SRC_MODELS_MODELS_HPP
#define FISHEYETRI_SRC_MODELS_MODELS_HPP

#include <Eigen/Core>

#include "opencv2/fisheyetri/camera.hpp"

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
    int count;
    ParamRange params[kMaxModelParams];
};

/** The spec of a model; throws StsBadArg naming `where` for a value outside the enum. */
const ModelSpec& modelSpec(CameraModel model, const char* where);

/** Throws StsBadArg naming `where`, the model and the parameter when a parameter is outside its
 * range. p holds modelSpec(model).count values. */
void checkModelParams(CameraModel model, const double* p, const char* where);

/** The derived quantity a model needs at run time, computed once per camera: theta_max for
 * OPENCV_FISHEYE, r_max for the perspective family, 0 otherwise. */
double modelLimitOf(CameraModel model, const double* p);

int projectWithModel(CameraModel model, const double* p, double limit, const Eigen::Vector3d& X_cam, Eigen::Vector2d* pixel);
int liftWithModel(CameraModel model, const double* p, double limit, const Eigen::Vector2d& pixel, Eigen::Vector3d* bearing);
bool inValidRegionOfModel(CameraModel model, const double* p, double limit, const Eigen::Vector3d& X_cam);
double maxRayAngleOfModel(CameraModel model, const double* p, double limit);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
