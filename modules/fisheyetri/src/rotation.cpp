// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Rotation vector <-> rotation matrix (Rodrigues' formula).
#include "rotation.hpp"

#include <algorithm>
#include <cmath>

namespace cv {
namespace fisheyetri {
namespace detail {

Matx33d rotationFromVector(const Vec3d& r) {
    const double theta = std::sqrt(r.dot(r));
    if (theta < 1e-300) return Matx33d::eye();
    const Vec3d k = r * (1.0 / theta);
    const double c = std::cos(theta), s = std::sin(theta), v = 1.0 - c;
    // R = c I + (1 - c) k k^T + s [k]_x
    return Matx33d(c + v * k[0] * k[0], v * k[0] * k[1] - s * k[2], v * k[0] * k[2] + s * k[1],
                   v * k[1] * k[0] + s * k[2], c + v * k[1] * k[1], v * k[1] * k[2] - s * k[0],
                   v * k[2] * k[0] - s * k[1], v * k[2] * k[1] + s * k[0], c + v * k[2] * k[2]);
}

Vec3d vectorFromRotation(const Matx33d& R) {
    // The skew part of R is sin(theta) [k]_x; its trace is 1 + 2 cos(theta).
    const Vec3d w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
    const double s = 0.5 * std::sqrt(w.dot(w));
    const double c = std::max(-1.0, std::min(1.0, 0.5 * (R(0, 0) + R(1, 1) + R(2, 2) - 1.0)));
    const double theta = std::atan2(s, c);
    if (c > 0.0 || s > 1e-5) {
        // theta / sin(theta) is 1 + theta^2 / 6 + ... near 0: the quotient stays accurate.
        const double scale = s > 1e-300 ? theta / (2.0 * s) : 0.5;
        return w * scale;
    }
    // Near pi the skew part vanishes and R = c I + (1 - c) k k^T: k_i^2 = (R_ii - c) / (1 - c) and
    // k_i k_j = (R_ij + R_ji) / (2 (1 - c)). The largest component fixes the others' signs, the
    // skew part (what is left of it) the overall sign.
    const double v = 1.0 - c;
    const Vec3d d((R(0, 0) - c) / v, (R(1, 1) - c) / v, (R(2, 2) - c) / v);
    const int i = d[0] >= d[1] ? (d[0] >= d[2] ? 0 : 2) : (d[1] >= d[2] ? 1 : 2);
    Vec3d k;
    k[i] = std::sqrt(std::max(d[i], 0.0));
    for (int j = 0; j < 3; ++j)
        if (j != i) k[j] = (R(i, j) + R(j, i)) / (2.0 * v * k[i]);
    k *= 1.0 / std::sqrt(k.dot(k));
    if (k.dot(w) < 0.0) k = -k;
    return k * theta;
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
