// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The library's read access to a Camera's prepared model (its model, parameter array and derived
// limit), for the internal paths that call the model's own file directly.
#ifndef FISHEYETRI_SRC_CAMERA_ACCESS_HPP
#define FISHEYETRI_SRC_CAMERA_ACCESS_HPP

#include "opencv2/fisheyetri/camera.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

struct CameraAccess {
    static CameraModel model(const Camera& c) { return c.model_; }
    static const double* params(const Camera& c) { return c.modelParams_.val; }
    static double limit(const Camera& c) { return c.modelLimit_; }
};

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
