// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Pixels -> world-frame rays.
#include "lift_pixels.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

bool liftToRays(const std::vector<Camera>& cameras, const std::vector<Vec2d>& pixels, Rays* rays,
                std::vector<int>* viewStatus) {
    const int n = static_cast<int>(cameras.size());
    rays->centers.clear();
    rays->bearings.clear();
    rays->centers.reserve(n);
    rays->bearings.reserve(n);
    if (viewStatus) viewStatus->assign(n, LIFT_OK);
    bool allLifted = true;
    for (int i = 0; i < n; ++i) {
        Vec3d b;
        const int status = cameras[i].liftPixel(pixels[i], b);
        if (viewStatus) (*viewStatus)[i] = status;
        if (status != LIFT_OK) {
            allLifted = false;
            continue;
        }
        const Vec3d w = cameras[i].R_world_from_cam() * b;
        const Vec3d c = cameras[i].center();
        rays->bearings.emplace_back(w[0], w[1], w[2]);
        rays->centers.emplace_back(c[0], c[1], c[2]);
    }
    return allLifted;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
