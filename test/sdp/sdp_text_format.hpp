// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// A plain text format for SDPs, shared by the test harness, the pytest and the benchmark.
//
//   fisheyetri-sdp 1
//   psd B n_1 ... n_B          PSD block sizes
//   lp n                       LP block size (its block index is B)
//   m M
//   b b_1 ... b_M
//   c NNZ                      then NNZ lines "block row col value" of C (upper triangle)
//   a k NNZ                    for k = 0..M-1: then NNZ lines "block row col value" of A_k
//
// Off-diagonal entries stand for both symmetric positions (value at (r,c) and at (c,r)).
#ifndef FISHEYETRI_TEST_SDP_TEXT_FORMAT_HPP
#define FISHEYETRI_TEST_SDP_TEXT_FORMAT_HPP

#include "sdp/sdp.hpp"

#include <iosfwd>
#include <string>

namespace sdptext {

/// Parse a problem; throws std::runtime_error naming the offending token on a format error.
cv::fisheyetri::sdp::Problem read(std::istream& in);
/// Write a problem with 17 significant digits.
void write(std::ostream& out, const cv::fisheyetri::sdp::Problem& pb);
/// Read a problem from a file (throws std::runtime_error if it cannot be opened or parsed).
cv::fisheyetri::sdp::Problem readFile(const std::string& path);

}  // namespace sdptext

#endif  // FISHEYETRI_TEST_SDP_TEXT_FORMAT_HPP
