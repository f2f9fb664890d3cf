// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// A user's program against the installed library: two fisheye cameras, one point, one call.
// Exits 0 when the point comes back certified (STATUS_OK, exact) within 1e-9 of the truth.
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/fisheyetri.hpp>

int main() {
    namespace ft = cv::fisheyetri;
    const cv::Matx33d K(400, 0, 320, 0, 400, 240, 0, 0, 1);
    const cv::Vec4d D(0, 0, 0, 0);
    const double xi = 1.2;  // a field of view beyond 180 degrees
    std::vector<ft::Camera> cams{ft::Camera(K, D, xi), ft::Camera(K, D, xi, cv::Vec3d(0, 0.1, 0), cv::Vec3d(-1, 0, 0))};
    const cv::Vec3d X(0.3, -0.2, 4.0);
    std::vector<cv::Point2d> pixels;
    for (const ft::Camera& c : cams) {
        cv::Vec2d uv;
        if (c.projectCam(c.R_cam_from_world * X + c.t_cam_from_world, uv) != ft::LIFT_OK) return 2;
        pixels.emplace_back(uv[0], uv[1]);
    }
    const ft::TriangulationResult r = ft::triangulate(cams, pixels);
    const double err = cv::norm(r.point - X);
    std::printf("status %s, exact %d, certified by step %d, error %.3g\n", ft::statusToString(r.status),
                int(r.exact), r.certifiedBy, err);
    return r.status == ft::STATUS_OK && r.exact && err < 1e-9 ? 0 : 1;
}
