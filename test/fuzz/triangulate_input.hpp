// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The byte format of the triangulate fuzz target (decoder and, for corpus seeds, encoder).
#ifndef FISHEYETRI_TEST_FUZZ_TRIANGULATE_INPUT_HPP
#define FISHEYETRI_TEST_FUZZ_TRIANGULATE_INPUT_HPP

#include <string>
#include <vector>

#include "opencv2/fisheyetri.hpp"

namespace fisheyetri_fuzz {

/**
 * Layout: entry byte (entry point: triangulate, triangulatePoints, triangulateRays,
 * triangulateObservations; fuzz_triangulate.cpp), method byte, views byte (n = 2 + b % 15, so n <= 16), tracks byte
 * (1 + b % 4), params flags byte (bit k set: field k read as a raw double, else its default),
 * then per camera 17 raw doubles (fx, skew, cx, fy, cy, k1, k2, p1, p2, xi, rvec[3], tvec[3]),
 * width and height bytes (x 16; 0 = unknown), then tracks * n * 2 raw doubles (pixels; NaN
 * unseen). Iteration caps are kept small (the slow settings are bench_pathological's business).
 */
struct Decoded {
    size_t entryPoint = 0;
    std::vector<cv::fisheyetri::Camera> cameras;
    std::vector<cv::Vec2d> allPixels;  // numTracks * n
    int numTracks = 1;
    cv::fisheyetri::TriangulationParams params;
    std::vector<cv::Vec2d> pixels(int track) const {
        const size_t n = cameras.size();
        return std::vector<cv::Vec2d>(allPixels.begin() + track * n, allPixels.begin() + (track + 1) * n);
    }
    cv::Mat trackMatrix() const;
};

/** False when a camera cannot be built (its constructor threw, as documented). */
bool decodeTriangulateInput(const uint8_t* data, size_t size, size_t numEntryPoints, Decoded* out);

/** The bytes that decode to these cameras, pixels (tracks * n) and method, default params. */
std::string encodeTriangulateInput(int entryPoint, int method, const std::vector<cv::fisheyetri::Camera>& cameras,
                                   const std::vector<cv::Vec2d>& pixels, int tracks);

}  // namespace fisheyetri_fuzz

#endif
