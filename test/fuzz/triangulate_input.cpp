// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Decoder / encoder of the triangulate fuzz target's bytes (layout in triangulate_input.hpp).
#include "triangulate_input.hpp"

#include <algorithm>
#include <cmath>

#include "harness.hpp"

namespace ft = cv::fisheyetri;

namespace fisheyetri_fuzz {

cv::Mat Decoded::trackMatrix() const {
    const int n = static_cast<int>(cameras.size());
    cv::Mat m(numTracks, 2 * n, CV_64F);
    for (int p = 0; p < numTracks; ++p)
        for (int v = 0; v < n; ++v) {
            m.at<double>(p, 2 * v) = allPixels[p * n + v][0];
            m.at<double>(p, 2 * v + 1) = allPixels[p * n + v][1];
        }
    return m;
}

bool decodeTriangulateInput(const uint8_t* data, size_t size, size_t numEntryPoints, Decoded* out) {
    Bytes in(data, size);
    out->entryPoint = in.byte() % numEntryPoints;
    const int method = in.byte() % 5;  // 4 is not a method: the misuse path
    const int n = 2 + in.byte() % 15;
    out->numTracks = 1 + in.byte() % 4;
    const uint8_t flags = in.byte();
    ft::TriangulationParams& p = out->params;
    p.method = method;
    // METHOD_SDP's dense relaxation grows fast with n (seconds per point at 16 views):
    // beyond 8 views the fuzzer runs the sparse one, as METHOD_AUTO does.
    if (method == ft::METHOD_SDP && n > 8) p.sdpSparse = true;
    // Raw values: TriangulationParams::check() refuses what is out of range (a cv::Exception).
    if (flags & 1) p.minDistanceRel = in.real();
    if (flags & 2) p.maxDistanceRel = in.real();
    if (flags & 4) p.degenerateTol = in.real();
    if (flags & 8) p.localXtolRel = in.real();
    if (flags & 16) p.localMaxIterations = static_cast<int>(in.byte()) * 4;  // 0..1020: check() refuses < 10
    if (flags & 32) p.certRelTol = in.real();
    if (flags & 64) p.sdpMaxIterations = 1 + in.byte() % 100;  // the SDP's cost; bench_pathological has 500
    if (flags & 128) p.sdpTolerance = in.real();
    out->cameras.clear();
    for (int i = 0; i < n; ++i) {
        double v[17];
        for (double& x : v) x = in.real();
        const int w = 16 * in.byte(), h = 16 * in.byte();
        try {
            out->cameras.emplace_back(cv::Matx33d(v[0], v[1], v[2], 0, v[3], v[4], 0, 0, 1),
                                      cv::Vec4d(v[5], v[6], v[7], v[8]), v[9], cv::Vec3d(v[10], v[11], v[12]),
                                      cv::Vec3d(v[13], v[14], v[15]), cv::Size(w, h));
        } catch (const cv::Exception&) {
            return false;
        }
        (void)v[16];
    }
    out->allPixels.resize(static_cast<size_t>(out->numTracks) * n);
    for (cv::Vec2d& uv : out->allPixels) {
        uv[0] = in.real();
        uv[1] = in.real();
    }
    return true;
}

std::string encodeTriangulateInput(int entryPoint, int method, const std::vector<ft::Camera>& cameras,
                                   const std::vector<cv::Vec2d>& pixels, int tracks) {
    std::string s;
    s.push_back(static_cast<char>(entryPoint));
    s.push_back(static_cast<char>(method));
    s.push_back(static_cast<char>(cameras.size() - 2));
    s.push_back(static_cast<char>(tracks - 1));
    s.push_back(0);  // default params
    for (const ft::Camera& c : cameras) {
        const cv::Vec3d r = c.rvec();
        const double v[17] = {c.K()(0, 0), c.K()(0, 1), c.K()(0, 2), c.K()(1, 1), c.K()(1, 2), c.D()[0], c.D()[1], c.D()[2], c.D()[3],
                              c.xi(), r[0], r[1], r[2], c.t_cam_from_world[0], c.t_cam_from_world[1],
                              c.t_cam_from_world[2], 0.0};
        for (double x : v) putReal(&s, x);
        s.push_back(static_cast<char>(std::min(255, c.imageSize.width / 16)));
        s.push_back(static_cast<char>(std::min(255, c.imageSize.height / 16)));
    }
    for (const cv::Vec2d& uv : pixels) {
        putReal(&s, uv[0]);
        putReal(&s, uv[1]);
    }
    return s;
}

}  // namespace fisheyetri_fuzz
