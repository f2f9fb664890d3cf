// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Rotation vectors <-> matrices (src/rotation.cpp) against cv::Rodrigues (calib3d, the reference),
// from angle 0 to pi.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "rotation.hpp"

namespace ftd = cv::fisheyetri::detail;

namespace {

// Random axes at angles spread over [0, pi]: the ends (1e-12, 1e-7, pi - 1e-9, pi) and both sides
// of 90 degrees included.
std::vector<cv::Vec3d> rotationVectors() {
    std::mt19937_64 gen(7);
    std::normal_distribution<double> normal;
    const double angles[] = {0.0, 1e-12, 1e-7, 1e-3, 0.3, 1.0, 2.0, 1.5, 1.6, 3.0, 3.14, CV_PI - 1e-3, CV_PI - 1e-6, CV_PI - 1e-9, CV_PI};
    std::vector<cv::Vec3d> out;
    for (double angle : angles)
        for (int k = 0; k < 50; ++k) {
            cv::Vec3d axis(normal(gen), normal(gen), normal(gen));
            out.push_back(axis * (angle / cv::norm(axis)));
        }
    return out;
}

}  // namespace

TEST(Rotation, MatrixOfAVectorIsCvRodrigues) {
    for (const cv::Vec3d& r : rotationVectors()) {
        cv::Matx33d theirs;
        cv::Rodrigues(r, theirs);
        EXPECT_LE(cv::norm(ftd::rotationFromVector(r) - theirs, cv::NORM_INF), 1e-15) << r;
    }
}

// The vector of a matrix is the vector the matrix was made from (up to the sign at angle pi,
// where r and -r are the same rotation), to 1e-12: from the skew part the error is about
// eps / sin(angle) (1e-13 at 1e-3 from pi), and below sin(angle) = 1e-5 the symmetric part takes
// over. cv::Rodrigues agrees within its own accuracy: about 1e-8 near pi, and it returns 0 for
// angles below about 1e-5 (ours keeps them).
TEST(Rotation, VectorOfAMatrixIsTheVectorItWasMadeFrom) {
    for (const cv::Vec3d& r : rotationVectors()) {
        cv::Matx33d R;
        cv::Rodrigues(r, R);
        const cv::Vec3d ours = ftd::vectorFromRotation(R);
        const bool atPi = cv::norm(r) > CV_PI - 1e-5;
        const double err = atPi ? std::min(cv::norm(ours - r), cv::norm(ours + r)) : cv::norm(ours - r);
        EXPECT_LE(err, 1e-12) << r << " ours " << ours;
        cv::Vec3d theirs;
        cv::Rodrigues(R, theirs);
        EXPECT_LE(std::min(cv::norm(ours - theirs), cv::norm(ours + theirs)), 2e-7) << r << " cv " << theirs;
        EXPECT_LE(cv::norm(ftd::rotationFromVector(ours) - R, cv::NORM_INF), 1e-12) << r;
    }
}
