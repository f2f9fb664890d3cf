// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Writes the generated seed corpora: triangulate (the synthetic protocol through the encoder of
// triangulate_input.hpp), sdp (small problems), omnidir_xml / omnidir_json / omnidir_yaml (a rig
// written by writeOmnidirCalibration). Usage: fisheyetri_fuzz_make_corpus test/fuzz/corpus
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "harness.hpp"
#include "opencv2/fisheyetri.hpp"
#include "triangulate_input.hpp"

namespace ft = cv::fisheyetri;

namespace {

void put(const std::string& dir, const std::string& name, const std::string& bytes) {
    std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
}

std::string bytesOf(std::initializer_list<int> v) {
    std::string s;
    for (int b : v) s.push_back(static_cast<char>(b));
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
        return 2;
    }
    const std::string root = argv[1];
    const double nan = std::numeric_limits<double>::quiet_NaN();
    // triangulate: perspective-ish and wide lenses, outliers, n = 2..16, every entry point and method.
    struct Cell { int n; double xi, fov, noise, ce; bool outlier; const char* name; };
    const char* const kEntryNames[] = {"one_", "points_", "rays_", "observations_"};
    const Cell cells[] = {{2, 0.5, 90, 1, 0.5, false, "n2"},        {3, 0.5, 90, 0, 0, false, "n3_exact"},
                          {4, 1.5, 130, 2, 1, false, "n4_wide"},    {5, 0.5, 90, 1, 0.5, true, "n5_outlier"},
                          {8, 0.8, 100, 3, 2, false, "n8_noisy"},   {16, 0.5, 60, 1, 0.5, false, "n16"}};
    for (const Cell& c : cells) {
        ft::SyntheticSettings s;
        s.numCameras = c.n, s.xi = c.xi, s.maxRayAngleDeg = c.fov, s.imageNoise = c.noise;
        s.calibrationError = c.ce, s.outlier = c.outlier, s.seed = 15;
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 0);
        for (int entry = 0; entry < 4; ++entry)  // triangulate, triangulatePoints, triangulateRays, triangulateObservations
            for (int method = 0; method < 4; ++method) {
                if (method == ft::METHOD_SDP && c.n > 5) continue;
                std::vector<cv::Vec2d> px = inst.imagePoints;
                int tracks = 1;
                if (entry == 1 || entry == 3) {  // a second track: the same pixels, the first view unseen
                    std::vector<cv::Vec2d> second = inst.imagePoints;
                    second[0] = cv::Vec2d(nan, nan);
                    px.insert(px.end(), second.begin(), second.end());
                    tracks = 2;
                }
                put(root + "/triangulate",
                    std::string("seed_") + c.name + "_" + kEntryNames[entry] + ft::methodToString(method),
                    fisheyetri_fuzz::encodeTriangulateInput(entry, method, inst.cameras, px, tracks));
            }
    }
    // sdp (layout in fuzz_sdp.cpp; value byte v means v / 8).
    put(root + "/sdp", "seed_lp", bytesOf({0, 2, 0, 2, 0, 0, 8, 0, 1, 8, 1, 0, 0, 8, 0, 1, 8, 8, 0, 49}));
    put(root + "/sdp", "seed_psd2", bytesOf({1, 1, 0, 0, 2, 0, 0, 0, 8, 0, 1, 1, 8, 0, 0, 0, 1, 8, 8, 0, 49}));
    put(root + "/sdp", "seed_mixed",
        bytesOf({2, 2, 1, 1, 2, 3, 0, 0, 0, 8, 1, 1, 1, 8, 2, 0, 8, 1, 0, 0, 0, 8, 2, 0, 8, 1, 1, 0, 1, 4, 0, 1, 1,
                 8, 1, 0, 0, 8, 16, 8, 4, 6, 49}));
    // omnidir FileStorage in its three formats, with extrinsic_parameters.
    ft::SyntheticSettings s;
    s.numCameras = 3;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 1);
    std::vector<ft::Camera> rig = inst.cameras;
    for (auto& cam : rig)
        cam = ft::Camera(rig[0].K(), rig[0].D(), rig[0].xi(), cam.R_cam_from_world, cam.t_cam_from_world, cv::Size(1200, 800));
    ft::writeOmnidirCalibration(root + "/omnidir_xml/seed_rig.xml", rig);
    ft::writeOmnidirCalibration(root + "/omnidir_json/seed_rig.json", rig);
    ft::writeOmnidirCalibration(root + "/omnidir_yaml/seed_rig.yml", rig);
    return 0;
}
