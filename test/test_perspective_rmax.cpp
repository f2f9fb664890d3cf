// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// perspective::rMaxOf, computed once per camera, on a grid tabulated once: the same r_max, bit for
// bit, as the scan that took its grid points by pow() per call.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "model_samples.hpp"
#include "models/models.hpp"

namespace ft = cv::fisheyetri;
namespace pd = cv::fisheyetri::detail::perspective;

namespace {

bool monotoneAt(const pd::Params& p, double r) {
    const double s = r * r;
    const double num = 1.0 + s * (p.k1 + s * (p.k2 + s * p.k3));
    const double den = 1.0 + s * (p.k4 + s * (p.k5 + s * p.k6));
    if (!(den > 0.0)) return false;
    const double dnum = p.k1 + s * (2.0 * p.k2 + s * 3.0 * p.k3);
    const double dden = p.k4 + s * (2.0 * p.k5 + s * 3.0 * p.k6);
    return num / den + 2.0 * s * ((dnum * den - num * dden) / (den * den)) > 0.0;
}

// The scan as it was: grid points r0 ratio^i by pow() at every step.
double referenceRMax(const pd::Params& p) {
    const int steps = 2000;
    const double r0 = 1e-4, ratio = std::pow(1e8, 1.0 / steps);
    if (!monotoneAt(p, r0)) return r0;
    double prev = r0;
    for (int i = 1; i <= steps; ++i) {
        const double r = r0 * std::pow(ratio, i);
        if (!monotoneAt(p, r)) {
            double lo = prev, hi = r;
            for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; ++it) {
                const double mid = 0.5 * (lo + hi);
                (monotoneAt(p, mid) ? lo : hi) = mid;
            }
            return lo;
        }
        prev = r;
    }
    return std::numeric_limits<double>::infinity();
}

}  // namespace

// Every perspective model, 300 calibrations each from the LiftDomain ranges plus strong radial
// terms (r_max inside the image), and the undistorted models (r_max = inf by the shortcut).
TEST(PerspectiveRMax, TheTabulatedScanGivesTheSameRMaxBitForBit) {
    std::mt19937 rng(2708);
    std::uniform_real_distribution<double> strong(-1.5, -0.3);
    int finite = 0;
    for (ft::CameraModel model : {ft::MODEL_PINHOLE, ft::MODEL_SIMPLE_PINHOLE, ft::MODEL_SIMPLE_RADIAL, ft::MODEL_RADIAL,
                                  ft::MODEL_OPENCV, ft::MODEL_FULL_OPENCV}) {
        for (int k = 0; k < 300; ++k) {
            std::vector<double> v = model_samples::drawParams(model, rng);
            const int k1 = model == ft::MODEL_SIMPLE_RADIAL || model == ft::MODEL_RADIAL ? 3 : 4;
            if (k % 2 && static_cast<int>(v.size()) > k1) v[k1] = strong(rng);
            double a[ft::kMaxModelParams] = {};
            for (size_t i = 0; i < v.size(); ++i) a[i] = v[i];
            const pd::Params p = pd::Params::from(model, a, 0.0);
            const double want = referenceRMax(p), got = pd::rMaxOf(p);
            ASSERT_TRUE(got == want || (std::isinf(got) && std::isinf(want))) << ft::modelToString(model) << " " << got
                                                                              << " vs " << want;
            finite += std::isfinite(want);
        }
    }
    EXPECT_GT(finite, 300);  // the strong terms put r_max inside the scan
}
