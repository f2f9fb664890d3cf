// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Pixels in calibrated cameras -> world-frame rays (the input of every method).
#ifndef FISHEYETRI_SRC_LIFT_PIXELS_HPP
#define FISHEYETRI_SRC_LIFT_PIXELS_HPP

#include <vector>

#include "opencv2/fisheyetri/camera.hpp"
#include "rays.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

/** Lifts pixel i in camera i to the world-frame ray (c_i, w_i = R_i^T b_i). viewStatus (if not
 * null) receives each pixel's LiftStatus; rays holds only the lifted views. Returns true when
 * every pixel was lifted. */
bool liftToRays(const std::vector<Camera>& cameras, const std::vector<Vec2d>& pixels, Rays* rays,
                std::vector<int>* viewStatus = nullptr);

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
