// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Helpers shared by the GoogleTest suites: misuse must throw a cv::Exception that names it.
#ifndef FISHEYETRI_TEST_UTIL_HPP
#define FISHEYETRI_TEST_UTIL_HPP

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace fisheyetri_test {

/** Runs f and expects a cv::Exception whose message contains every needle. */
template <class F>
void expectThrowMentioningAll(F f, const std::vector<std::string>& needles) {
    try {
        f();
        ADD_FAILURE() << "no exception; expected one mentioning '" << needles[0] << "'";
    } catch (const cv::Exception& e) {
        for (const std::string& n : needles) EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what();
    }
}

/** The same with one needle. */
template <class F>
void expectThrowMentioning(F f, const std::string& needle) {
    expectThrowMentioningAll(f, std::vector<std::string>{needle});
}

}  // namespace fisheyetri_test

#endif
