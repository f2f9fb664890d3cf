// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Shared pieces of the lens models: the affine pixel map and the validity weight w(alpha).
#ifndef FISHEYETRI_SRC_MODELS_PIXEL_HPP
#define FISHEYETRI_SRC_MODELS_PIXEL_HPP

#include <Eigen/Core>

namespace cv {
namespace fisheyetri {
namespace detail {

/** Focal lengths and principal point: normalized m <-> pixel u = f m + c (no skew). */
struct Focal {
    double fx, fy, cx, cy;
    Eigen::Vector2d toPixel(double mx, double my) const { return Eigen::Vector2d(fx * mx + cx, fy * my + cy); }
    Eigen::Vector2d toNormalized(const Eigen::Vector2d& pixel) const {
        return Eigen::Vector2d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy);
    }
};

/** w(alpha) of the UCM / EUCM / DS valid regions (Usenko et al. 2018): alpha/(1-alpha)
 * for alpha <= 1/2, (1-alpha)/alpha above (where the projection folds). */
inline double alphaWeight(double alpha) { return alpha <= 0.5 ? alpha / (1.0 - alpha) : (1.0 - alpha) / alpha; }

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv

#endif
