// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Exported certificates (TriangulationParams::exportCertificates, certificate.hpp): every exported
// certificate of held-out sets is accepted by verifyCertificate() and by an independent checker
// (test/certificate_checker.py: exact rational arithmetic from the header's inequalities, no
// library code), tampered ones are rejected by both, and the two agree on every certificate.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"

#include "algebraic.hpp"
#include "auto_method.hpp"
#include "certificate_export.hpp"
#include "forward_tracks.hpp"
#include "lift_pixels.hpp"

namespace ft = cv::fisheyetri;

namespace {

std::string number(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string json(const ft::Certificate& c) {
    std::ostringstream s;
    const size_t n = c.centers.size();
    const auto vec3 = [&](const cv::Vec3d& v) { return "[" + number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]) + "]"; };
    s << "{\"kind\": " << c.kind << ", \"centers\": [";
    for (size_t i = 0; i < n; ++i) s << (i ? ", " : "") << vec3(c.centers[i]);
    s << "], \"bearings\": [";
    for (size_t i = 0; i < n; ++i) s << (i ? ", " : "") << vec3(c.bearings[i]);
    s << "], \"point\": " << vec3(c.point) << ", \"mu\": [";
    for (size_t i = 0; i < c.mu.size(); ++i) s << (i ? ", " : "") << number(c.mu[i]);
    s << "], \"l\": [";
    for (size_t i = 0; i < n && c.l.size() == n * n; ++i) {  // kind 2: mu and l are empty
        s << (i ? ", " : "") << "[";
        for (size_t j = 0; j < n; ++j) s << (j ? ", " : "") << number(c.l[i * n + j]);
        s << "]";
    }
    s << "], \"tau\": " << number(c.tau) << ", \"lowerBound\": " << number(c.lowerBound);
    if (!c.proof.empty()) {  // kind CERTIFICATE_INVERSE_DEPTH
        s << ", \"proof\": [";
        for (size_t i = 0; i < c.proof.size(); ++i) s << (i ? ", " : "") << number(c.proof[i]);
        s << "]";
    }
    s << "}";
    return s.str();
}

// The checker's verdict on each certificate ("accept" or "reject ..."); empty when python3 is missing.
std::vector<std::string> independentVerdicts(const std::vector<ft::Certificate>& certificates, bool bounds = false) {
    // One file per process and test: ctest runs tests in parallel, and other checkouts share /tmp.
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string path = ::testing::TempDir() + "fisheyetri_certificates_" + std::to_string(::getpid()) + "_" +
                             (test ? test->name() : "none") + ".json";
    {
        std::ofstream f(path);
        f << "{\"certificates\": [\n";
        for (size_t k = 0; k < certificates.size(); ++k) f << (k ? ",\n" : "") << json(certificates[k]);
        f << "\n]}\n";
    }
    const std::string out = path + ".out";
    const std::string cmd = std::string("python3 '") + FISHEYETRI_CERTIFICATE_CHECKER + "' " + (bounds ? "--bounds " : "") + "'" +
                            path + "' > '" + out + "'";
    if (std::system(cmd.c_str()) != 0) return {};
    std::vector<std::string> lines;
    std::ifstream f(out);
    for (std::string line; std::getline(f, line);) lines.push_back(line);
    if (!std::getenv("FISHEYETRI_KEEP_CERTIFICATES")) {  // set: the files stay for a look with the checker
        std::remove(path.c_str());
        std::remove(out.c_str());
    } else {
        std::printf("[ certificate export ] kept %s\n", path.c_str());
    }
    return lines;
}

}  // namespace

TEST(CertificateExport, HeldOutCertificatesAreAcceptedByBothCheckersAndTamperedOnesRejected) {
    std::vector<ft::Certificate> certificates;  // valid, then tampered
    std::vector<int> expected;                  // 1 accept, 0 reject, -1 either (agreement only)
    int certified = 0, exported = 0, notExported = 0;
    // Held-out sets: the protocol's generator with seeds the other suites do not use, n 2..8, in a
    // world frame far from the origin at several scales.
    for (uint64_t k = 0; k < 60; ++k) {
        ft::SyntheticSettings s;
        s.numCameras = 2 + static_cast<int>(k % 7);
        s.imageNoise = 0.5 + (k % 3);
        s.calibrationError = 0.5;
        s.seed = 9001;
        ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        const double scale = std::pow(10.0, static_cast<double>(k % 5) - 2.0);
        const cv::Vec3d shift(1e3 * scale, -2e3 * scale, 5e2 * scale);
        for (ft::Camera& c : inst.cameras) c.t_cam_from_world = scale * c.t_cam_from_world - c.R_cam_from_world * shift;
        ft::TriangulationParams params;
        params.exportCertificates = true;
        const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints, params);
        if (r.certifiedBy != 1) {
            EXPECT_EQ(0, r.certificate.kind) << "instance " << k;
            continue;
        }
        ++certified;
        if (r.certificate.kind != 1) {
            ++notExported;
            continue;
        }
        ++exported;
        const ft::Certificate& c = r.certificate;
        ASSERT_EQ(c.centers.size(), inst.cameras.size());
        EXPECT_LE(c.lowerBound, r.residual) << "instance " << k;
        EXPECT_LE(r.residual - c.lowerBound, 1e-9 * r.residual + 1e-15) << "instance " << k << ": the bound certifies";
        EXPECT_LE(cv::norm(c.point - r.point), 0.0) << "instance " << k;
        double recomputed = 0.0;
        EXPECT_TRUE(ft::verifyCertificate(c, &recomputed)) << "instance " << k;
        EXPECT_EQ(c.lowerBound, recomputed) << "instance " << k;
        certificates.push_back(c);
        expected.push_back(1);
        // Tampered: a bound above f at the point; tau above every diagonal entry of L (L - tau I
        // has a negative diagonal); mu_0 lowered by 0.5; l_01 doubled (either verdict, both agree).
        ft::Certificate t = c;
        t.lowerBound = r.residual * (1.0 + 1e-6) + 1e-12;
        certificates.push_back(t), expected.push_back(0);
        t = c;
        t.tau = 2.0;
        certificates.push_back(t), expected.push_back(0);
        t = c;
        t.mu[0] -= 0.5;
        certificates.push_back(t), expected.push_back(0);
        t = c;
        const size_t n = c.centers.size();
        t.l[1] *= 2.0, t.l[n] *= 2.0;
        certificates.push_back(t), expected.push_back(-1);
    }
    std::printf("[ certificate export ] 60 held-out points, %d certified by certificate 1, %d exported (%d not: a cos < 1/2 "
                "or no world-frame bound), %zu certificates checked with the tampered ones\n",
                certified, exported, notExported, certificates.size());
    EXPECT_GT(exported, 30);
    EXPECT_EQ(0, notExported);
    const std::vector<std::string> verdicts = independentVerdicts(certificates);
    if (verdicts.empty()) GTEST_SKIP() << "python3 not available: the independent checker did not run";
    ASSERT_EQ(verdicts.size(), certificates.size());
    int agree = 0;
    for (size_t k = 0; k < certificates.size(); ++k) {
        const bool independent = verdicts[k] == "accept";
        const bool library = ft::verifyCertificate(certificates[k]);
        EXPECT_EQ(independent, library) << "certificate " << k << ": independent '" << verdicts[k] << "'";
        if (expected[k] >= 0) {
            EXPECT_EQ(expected[k] == 1, independent) << "certificate " << k << ": " << verdicts[k];
            EXPECT_EQ(expected[k] == 1, library) << "certificate " << k;
        }
        agree += independent == library;
    }
    std::printf("[ certificate export ] independent checker and verifyCertificate agree on %d of %zu\n", agree,
                certificates.size());
}

TEST(CertificateExport, NothingIsExportedByDefault) {
    ft::SyntheticSettings s;
    s.numCameras = 3;
    s.imageNoise = 1.0;
    const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, 0);
    const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints);
    EXPECT_TRUE(r.exact);
    EXPECT_EQ(0, r.certificate.kind);
    EXPECT_TRUE(r.certificate.centers.empty());
    EXPECT_FALSE(ft::verifyCertificate(r.certificate));
}

// Kind 2 (the convexity region, certificate.hpp (K1)-(K4)): certificate 2 exported at the
// certified optima of held-out scenes (seed 9002, small noise, where its region exists), in world
// frames far from the origin; both checkers accept every one and reject the tampered ones.
TEST(CertificateExport, ConvexityCertificatesAreAcceptedByBothCheckersAndTamperedOnesRejected) {
    namespace detail = cv::fisheyetri::detail;
    std::vector<ft::Certificate> certificates;
    std::vector<int> expected;  // 1 accept, 0 reject, -1 either (agreement only)
    int tried = 0, exported = 0;
    for (uint64_t k = 0; k < 80; ++k) {
        ft::SyntheticSettings s;
        s.numCameras = 2 + static_cast<int>(k % 5);
        s.imageNoise = 0.05 * static_cast<double>(1 + k % 4);
        s.seed = 9002;
        ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        const double scale = std::pow(10.0, static_cast<double>(k % 5) - 2.0);
        const cv::Vec3d shift(-7e2 * scale, 3e3 * scale, 1e3 * scale);
        for (ft::Camera& c : inst.cameras) c.t_cam_from_world = scale * c.t_cam_from_world - c.R_cam_from_world * shift;
        const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints);
        if (!r.exact) continue;
        detail::Rays world;
        ASSERT_TRUE(detail::liftToRays(inst.cameras, inst.imagePoints, &world));
        detail::PointProblem problem;
        ASSERT_TRUE(detail::makeProblem(world, 1e-6, 1e6, &problem));
        const Eigen::Vector3d xw(r.point[0], r.point[1], r.point[2]);
        const Eigen::Vector3d x = (xw - problem.normalization.origin) / problem.normalization.scale;
        ++tried;
        ft::Certificate c;
        if (!detail::exportConvexityCertificate(problem, world, x, &c)) continue;
        ++exported;
        ASSERT_EQ(2, c.kind);
        ASSERT_EQ(c.centers.size(), inst.cameras.size());
        EXPECT_TRUE(c.mu.empty() && c.l.empty());
        EXPECT_LE(c.lowerBound, r.residual) << "instance " << k;
        EXPECT_LE(r.residual - c.lowerBound, 1e-9 * r.residual + 1e-14) << "instance " << k << ": the bound certifies";
        double recomputed = 0.0;
        std::string reason;
        EXPECT_TRUE(ft::verifyCertificate(c, &recomputed, &reason)) << "instance " << k << ": " << reason;
        EXPECT_EQ(c.lowerBound, recomputed) << "instance " << k;
        certificates.push_back(c), expected.push_back(1);
        // Tampered: a bound above f at the point; a bearing turned by 0.1 rad (f at the point
        // grows past the region: no bound, or a lower one); the point moved by 10% of its distance
        // from the first centre (either verdict, both agree); kind 1 without its multipliers.
        ft::Certificate t = c;
        t.lowerBound = r.residual * (1.0 + 1e-6) + 1e-12;
        certificates.push_back(t), expected.push_back(0);
        t = c;
        const cv::Vec3d w0 = t.bearings[0], side = cv::normalize(w0.cross(cv::Vec3d(0.3, -0.5, 0.8)));
        t.bearings[0] = cv::normalize(std::cos(0.1) * w0 + std::sin(0.1) * side);
        certificates.push_back(t), expected.push_back(-1);
        t = c;
        t.point = c.point + 0.1 * (c.point - c.centers[0]);
        certificates.push_back(t), expected.push_back(-1);
        t = c;
        t.kind = 1;
        certificates.push_back(t), expected.push_back(0);
    }
    std::printf("[ certificate export ] kind 2: %d certified held-out points, %d with a convexity certificate, %zu "
                "certificates checked with the tampered ones\n", tried, exported, certificates.size());
    EXPECT_GE(exported, 15);
    const std::vector<std::string> verdicts = independentVerdicts(certificates);
    if (verdicts.empty()) GTEST_SKIP() << "python3 not available: the independent checker did not run";
    ASSERT_EQ(verdicts.size(), certificates.size());
    int agree = 0, validAccepted = 0, tamperedRejected = 0, tamperedTotal = 0;
    for (size_t k = 0; k < certificates.size(); ++k) {
        const bool independent = verdicts[k] == "accept";
        std::string reason;
        const bool library = ft::verifyCertificate(certificates[k], nullptr, &reason);
        EXPECT_EQ(independent, library) << "certificate " << k << ": independent '" << verdicts[k] << "', library '"
                                        << reason << "'";
        if (expected[k] >= 0) {
            EXPECT_EQ(expected[k] == 1, independent) << "certificate " << k << ": " << verdicts[k];
            EXPECT_EQ(expected[k] == 1, library) << "certificate " << k << ": " << reason;
        }
        if (expected[k] == 1) validAccepted += independent && library;
        if (expected[k] != 1) ++tamperedTotal, tamperedRejected += !independent && !library;
        agree += independent == library;
    }
    std::printf("[ certificate export ] kind 2: valid accepted by both %d of %d; tampered rejected by both %d of %d; "
                "agreement %d of %zu\n", validAccepted, exported, tamperedRejected, tamperedTotal, agree, certificates.size());
}

// Kind CERTIFICATE_INVERSE_DEPTH (certificate.hpp (I1)-(I6)): the inverse-depth certificate
// exported at the local optima of held-out forward-motion tracks on an exactly straight path
// (seed 9011, 3-12 views, both lenses; where the multipliers of certificate 1 cannot prove them),
// moved into world frames at scales 10^-2..10^2 far from the origin. Both checkers accept every
// exported one; they reject the tampered ones (a bound above f, a box of the bisection dropped,
// an ellipsoid step's lambda quadrupled, the first step's box narrowed, a bearing turned).
TEST(CertificateExport, InverseDepthCertificatesAreAcceptedByBothCheckersAndTamperedOnesRejected) {
    namespace detail = cv::fisheyetri::detail;
    forward_tracks::Settings settings;
    settings.jitter = 0.0;
    settings.minViews = 3;
    settings.maxViews = 12;
    std::vector<ft::Certificate> certificates;
    std::vector<int> expected;  // 1 accept, 0 reject
    int tried = 0, exported = 0;
    for (int k = 0; k < 24; ++k) {
        const forward_tracks::Track track = forward_tracks::makeTrack(settings, k % 2, 9011, k);
        const double scale = std::pow(10.0, static_cast<double>(k % 5) - 2.0);
        const Eigen::Vector3d shift(-7e2 * scale, 3e3 * scale, 1e3 * scale);
        detail::Rays world;
        for (size_t i = 0; i < track.centers.size(); ++i) {
            world.centers.push_back(scale * track.centers[i] + shift);
            world.bearings.push_back(track.bearings[i]);
        }
        detail::PointProblem problem;
        if (!detail::makeProblem(world, 1e-6, 1e6, &problem)) continue;
        const detail::Estimate x0 = detail::solveAlgebraic(problem, 1e-12);
        detail::AutoOptions o;
        o.useSdp = o.useConvexity = o.useInverseDepth = false;
        const detail::Estimate e = detail::solveAuto(problem, x0.point, o, nullptr);
        if (!e.feasible) continue;
        ++tried;
        ft::Certificate c;
        if (!detail::exportInverseDepthCertificate(problem, world, e.point, &c)) continue;
        ++exported;
        ASSERT_EQ(ft::CERTIFICATE_INVERSE_DEPTH, c.kind);
        ASSERT_EQ(c.centers.size(), track.centers.size());
        const double f = e.residual;
        EXPECT_LE(c.lowerBound, f * (1.0 + 1e-12)) << "track " << k;
        EXPECT_LE(f - c.lowerBound, 1e-9 * f + 1e-14) << "track " << k << ": the bound certifies";
        double recomputed = 0.0;
        std::string reason;
        EXPECT_TRUE(ft::verifyCertificate(c, &recomputed, &reason)) << "track " << k << ": " << reason;
        EXPECT_EQ(c.lowerBound, recomputed) << "track " << k;
        certificates.push_back(c), expected.push_back(1);
        // The proof's layout (certificate.hpp): 18 numbers, m steps of 19, the final box, q, q boxes.
        const int m = static_cast<int>(c.proof[17]);
        const size_t leavesAt = 18 + 19 * static_cast<size_t>(m) + 7;
        ASSERT_GE(c.proof.size(), leavesAt + 6);
        ft::Certificate t = c;
        t.lowerBound = f * (1.0 + 1e-6) + 1e-12;
        certificates.push_back(t), expected.push_back(0);
        t = c;  // a box of the bisection dropped (or, with one box, halved): Z is not covered
        if (c.proof[leavesAt - 1] > 1.0) {
            t.proof.resize(t.proof.size() - 6);
            t.proof[leavesAt - 1] -= 1.0;
        } else {
            t.proof[leavesAt + 1] = 0.5 * t.proof[leavesAt] + 0.5 * t.proof[leavesAt + 1];
        }
        certificates.push_back(t), expected.push_back(0);
        if (m > 0) {
            t = c;  // lambda of the first step quadrupled (it was at most half the proven one)
            t.proof[18 + 18] *= 4.0;
            certificates.push_back(t), expected.push_back(0);
            t = c;  // the first step's box narrowed in rho: it no longer contains Z0
            t.proof[18 + 5] *= 0.5;
            certificates.push_back(t), expected.push_back(0);
        }
        t = c;  // a bearing turned by 0.1 rad
        const cv::Vec3d w0 = t.bearings[0], side = cv::normalize(w0.cross(cv::Vec3d(0.3, -0.5, 0.8)));
        t.bearings[0] = cv::normalize(std::cos(0.1) * w0 + std::sin(0.1) * side);
        certificates.push_back(t), expected.push_back(0);
    }
    std::printf("[ certificate export ] inverse depth: %d held-out local optima, %d exported, %zu certificates checked with the "
                "tampered ones\n", tried, exported, certificates.size());
    EXPECT_GE(exported, 12);
    const std::vector<std::string> verdicts = independentVerdicts(certificates);
    if (verdicts.empty()) GTEST_SKIP() << "python3 not available: the independent checker did not run";
    ASSERT_EQ(verdicts.size(), certificates.size());
    int agree = 0, validAccepted = 0, tamperedRejected = 0, valid = 0;
    for (size_t k = 0; k < certificates.size(); ++k) {
        const bool independent = verdicts[k] == "accept";
        std::string reason;
        const bool library = ft::verifyCertificate(certificates[k], nullptr, &reason);
        EXPECT_EQ(independent, library) << "certificate " << k << ": independent '" << verdicts[k] << "', library '" << reason << "'";
        EXPECT_EQ(expected[k] == 1, independent) << "certificate " << k << ": " << verdicts[k];
        EXPECT_EQ(expected[k] == 1, library) << "certificate " << k << ": " << reason;
        agree += independent == library;
        valid += expected[k] == 1;
        validAccepted += expected[k] == 1 && independent && library;
        tamperedRejected += expected[k] == 0 && !independent && !library;
    }
    std::printf("[ certificate export ] inverse depth: %d of %d valid accepted by both, %d of %zu tampered rejected by both, "
                "agreement %d of %zu\n", validAccepted, valid, tamperedRejected, certificates.size() - valid, agree, certificates.size());
}

// ---- Kind CERTIFICATE_WEIGHTED (certificate 1 with the baseline-weighted multipliers,
// certificate.hpp (W1)-(W2)): held-out forward-motion tracks (bench/forward_tracks.hpp, seed 9401,
// not used by the other suites; 10-16 views, the 0.2% wobble where the weighted multipliers prove
// what the minimum-Frobenius ones do not), shifted and scaled world frames; every point METHOD_AUTO
// certifies with the weighted multipliers is exported as kind 4, both checkers accept each one and
// reject its tamperings (the bound, the multipliers l and mu, a bearing, the point), and agree.
namespace {

struct WeightedSet {
    std::vector<ft::Certificate> certificates;
    std::vector<int> expected;  // 1 accept, 0 reject
    int tracks = 0, certified = 0, weighted = 0, kind1 = 0, missed = 0;  // missed: certifiedBy 1, nothing exported
};

WeightedSet weightedHeldOutSet(int tracks) {
    WeightedSet set;
    forward_tracks::Settings s;
    s.minViews = 10;
    s.maxViews = 16;
    for (int k = 0; k < tracks; ++k) {
        const forward_tracks::Track t = forward_tracks::makeTrack(s, k % 2, 9401, k);
        const int n = static_cast<int>(t.centers.size());
        const double scale = std::pow(10.0, static_cast<double>(k % 5) - 2.0);
        const Eigen::Vector3d shift(3e2, -1e3, 2e2);
        cv::Mat C(n, 3, CV_64F), W(n, 3, CV_64F);
        for (int i = 0; i < n; ++i)
            for (int a = 0; a < 3; ++a) C.at<double>(i, a) = scale * (t.centers[i](a) + shift(a)), W.at<double>(i, a) = t.bearings[i](a);
        ft::TriangulationParams params;
        params.exportCertificates = true;
        const ft::TriangulationResult r = ft::triangulateRays(C, W, params);
        ++set.tracks;
        if (!r.exact) continue;
        ++set.certified;
        if (r.certificate.kind == 1) ++set.kind1;
        if (r.certifiedBy == 1 && r.certificate.kind == 0) ++set.missed;  // certifiedBy 2 here: the inverse-depth certificate
        if (r.certificate.kind != ft::CERTIFICATE_WEIGHTED) continue;
        ++set.weighted;
        const ft::Certificate& c = r.certificate;
        EXPECT_EQ(1, r.certifiedBy) << "track " << k;
        EXPECT_LE(c.lowerBound, r.residual) << "track " << k;
        EXPECT_LE(r.residual - c.lowerBound, 1e-9 * r.residual + 1e-15) << "track " << k << ": the bound certifies";
        double recomputed = 0.0;
        std::string reason;
        EXPECT_TRUE(ft::verifyCertificate(c, &recomputed, &reason)) << "track " << k << ": " << reason;
        EXPECT_EQ(c.lowerBound, recomputed) << "track " << k;
        set.certificates.push_back(c), set.expected.push_back(1);
        // Tampered, each decisive: the bound above f at the point; every l_0j (j > 0) scaled by 3;
        // mu_0 lowered by 0.5; tau = 2 (above every diagonal entry of L); bearing 0 turned by 0.1
        // rad; the point moved by 10% of its distance from the first centre.
        ft::Certificate t2 = c;
        t2.lowerBound = r.residual * (1.0 + 1e-6) + 1e-12;
        set.certificates.push_back(t2), set.expected.push_back(0);
        t2 = c;
        for (int j = 1; j < n; ++j) t2.l[j] *= 3.0, t2.l[static_cast<size_t>(j) * n] *= 3.0;
        set.certificates.push_back(t2), set.expected.push_back(0);
        t2 = c;
        t2.mu[0] -= 0.5;
        set.certificates.push_back(t2), set.expected.push_back(0);
        t2 = c;
        t2.tau = 2.0;
        set.certificates.push_back(t2), set.expected.push_back(0);
        t2 = c;
        const cv::Vec3d w0 = t2.bearings[0], side = cv::normalize(w0.cross(cv::Vec3d(0.3, -0.5, 0.8)));
        t2.bearings[0] = cv::normalize(std::cos(0.1) * w0 + std::sin(0.1) * side);
        set.certificates.push_back(t2), set.expected.push_back(0);
        t2 = c;
        t2.point = c.point + 0.1 * (c.point - c.centers[0]);
        set.certificates.push_back(t2), set.expected.push_back(0);
    }
    return set;
}

}  // namespace

TEST(CertificateExport, WeightedCertificatesAreAcceptedByBothCheckersAndTamperedOnesRejected) {
    const WeightedSet set = weightedHeldOutSet(60);
    std::printf("[ certificate export ] kind 4: %d held-out forward tracks, %d certified, %d exported as the weighted "
                "certificate (%d as kind 1, %d certified by 1 without one), %zu certificates checked with the tampered ones\n",
                set.tracks, set.certified, set.weighted, set.kind1, set.missed, set.certificates.size());
    ASSERT_GE(set.weighted, 10) << "too few weighted certificates for the held-out set to mean anything";
    EXPECT_EQ(0, set.missed) << "points certified by certificate 1 without an exported certificate";
    const std::vector<std::string> verdicts = independentVerdicts(set.certificates);
    if (verdicts.empty()) GTEST_SKIP() << "python3 not available: the independent checker did not run";
    ASSERT_EQ(verdicts.size(), set.certificates.size());
    int agree = 0, validAccepted = 0, tamperedRejected = 0, tamperedTotal = 0;
    for (size_t k = 0; k < set.certificates.size(); ++k) {
        const bool independent = verdicts[k] == "accept";
        std::string reason;
        const bool library = ft::verifyCertificate(set.certificates[k], nullptr, &reason);
        EXPECT_EQ(independent, library) << "certificate " << k << ": independent '" << verdicts[k] << "', library '" << reason << "'";
        EXPECT_EQ(set.expected[k] == 1, independent) << "certificate " << k << ": " << verdicts[k];
        EXPECT_EQ(set.expected[k] == 1, library) << "certificate " << k << ": " << reason;
        if (set.expected[k] == 1) validAccepted += independent && library;
        else ++tamperedTotal, tamperedRejected += !independent && !library;
        agree += independent == library;
    }
    std::printf("[ certificate export ] kind 4: valid accepted by both %d of %d; tampered rejected by both %d of %d; "
                "agreement %d of %zu\n", validAccepted, set.weighted, tamperedRejected, tamperedTotal, agree, set.certificates.size());
}

// ---- The SDP step's certificate (kind CERTIFICATE_SDP, certificate.hpp (S1)-(S7)).

namespace {

// Offsets in Certificate::proof of kind CERTIFICATE_SDP (certificate.hpp's layout, snapped data).
size_t sdpDHighOffset(size_t n) { return 35 + 8 * n; }
size_t sdpUpperOffset(size_t n) { return 36 + 11 * n; }
size_t sdpFirstBlockOffset(const ft::Certificate& c) {
    const size_t n = c.centers.size();
    const size_t blocks = static_cast<size_t>(c.proof[38 + 11 * n]);
    return 39 + 11 * n + blocks;
}

}  // namespace

// METHOD_SDP on held-out points of the papers' protocol cells (sdp_method_study's generator, seed
// 9301, which no other suite uses; n 2..6, 0.5-2 px, calibration error 0-1 px, every fifth instance
// with an outlier view), moved into world frames at scales 10^-2..10^2 far from the origin: every
// certified point with a stage bound exports kind CERTIFICATE_SDP, verifyCertificate() recomputes
// exactly its bound, and rejects the tampered ones (the bound raised, U lowered, a primal entry
// perturbed, a bearing turned 0.1 rad, the box shrunk: dHigh_0 x 0.9, the proof truncated).
TEST(CertificateExport, SdpCertificatesAreVerifiedAndTamperedOnesRejected) {
    int certified = 0, exported = 0, trivial = 0, tampered = 0, rejected = 0;
    std::vector<ft::Certificate> all;  // valid, then its tampered ones (for the independent checker)
    std::vector<int> expectedValid;
    for (uint64_t k = 0; k < 40; ++k) {
        ft::SyntheticSettings s;
        s.numCameras = 2 + static_cast<int>(k % 5);
        s.imageNoise = k % 2 ? 2.0 : 0.5;
        s.calibrationError = (k / 2) % 2 ? 1.0 : 0.0;
        s.outlier = k % 5 == 4;
        s.seed = 9301;
        ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, k);
        const double scale = std::pow(10.0, static_cast<double>(k % 5) - 2.0);
        const cv::Vec3d shift(1e3 * scale, -2e3 * scale, 5e2 * scale);
        for (ft::Camera& c : inst.cameras) c.t_cam_from_world = scale * c.t_cam_from_world - c.R_cam_from_world * shift;
        ft::TriangulationParams params;
        params.method = ft::METHOD_SDP;
        params.exportCertificates = true;
        const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints, params);
        ft::TriangulationParams plain = params;
        plain.exportCertificates = false;
        const ft::TriangulationResult r0 = ft::triangulate(inst.cameras, inst.imagePoints, plain);
        // Read only: the same decision, point and bound with the export off.
        EXPECT_EQ(r0.exact, r.exact) << "instance " << k;
        EXPECT_EQ(r0.residualLowerBound, r.residualLowerBound) << "instance " << k;
        EXPECT_LE(cv::norm(r0.point - r.point), 0.0) << "instance " << k;
        if (!r.exact) {
            EXPECT_EQ(0, r.certificate.kind) << "instance " << k;
            continue;
        }
        ++certified;
        if (r.certificate.kind == 0) {
            // Certified by the bound 0 (f <= certAbsTol): no stage raised it.
            EXPECT_LE(r.residualLowerBound, 0.0) << "instance " << k;
            ++trivial;
            continue;
        }
        ASSERT_EQ(ft::CERTIFICATE_SDP, r.certificate.kind) << "instance " << k;
        ++exported;
        const ft::Certificate& c = r.certificate;
        const size_t n = c.centers.size();
        EXPECT_EQ(c.lowerBound, r.residualLowerBound) << "instance " << k << ": the bound the decision used";
        EXPECT_LE(cv::norm(c.point - r.point), 0.0) << "instance " << k;
        double recomputed = 0.0;
        std::string why;
        EXPECT_TRUE(ft::verifyCertificate(c, &recomputed, &why)) << "instance " << k << ": " << why;
        EXPECT_EQ(c.lowerBound, recomputed) << "instance " << k;
        all.push_back(c), expectedValid.push_back(1);
        std::vector<ft::Certificate> bad;
        ft::Certificate t = c;
        t.lowerBound = std::nextafter(c.lowerBound, 1.0);  // the bound raised by one ulp
        bad.push_back(t);
        t = c;
        t.proof[sdpUpperOffset(n)] *= 1.0 - 1e-12;  // U lowered
        bad.push_back(t);
        t = c;
        t.proof[sdpFirstBlockOffset(c)] += 1e-6;  // X'_0(0, 0) perturbed: its residual raises U
        bad.push_back(t);
        t = c;
        const double a = 0.1;  // bearing 0 turned 0.1 rad about the world z axis
        t.bearings[0] = cv::Vec3d(std::cos(a) * c.bearings[0][0] - std::sin(a) * c.bearings[0][1],
                                  std::sin(a) * c.bearings[0][0] + std::cos(a) * c.bearings[0][1], c.bearings[0][2]);
        bad.push_back(t);
        t = c;
        t.proof[sdpDHighOffset(n)] *= 0.9;  // the box shrunk: dHigh_0
        bad.push_back(t);
        t = c;
        t.proof.pop_back();  // truncated
        bad.push_back(t);
        // The check each tampering must fail (verifyCertificate's reason).
        const char* const expectedReason[] = {"above the proven", "U is below", "U is below", "no bound follows: R is not",
                                              "the solver frame", "malformed"};
        for (size_t b = 0; b < bad.size(); ++b) {
            ++tampered;
            std::string reason;
            const bool accepted = ft::verifyCertificate(bad[b], nullptr, &reason);
            EXPECT_FALSE(accepted) << "instance " << k << " tampering " << b;
            EXPECT_NE(std::string::npos, reason.find(expectedReason[b])) << "instance " << k << " tampering " << b << ": " << reason;
            rejected += !accepted;
            all.push_back(bad[b]), expectedValid.push_back(0);
        }
    }
    std::printf("[ certificate export ] METHOD_SDP, 40 held-out points: %d certified, %d exported as kind 3 (%d certified by "
                "the bound 0, none exported), all verified; %d of %d tampered rejected\n",
                certified, exported, trivial, rejected, tampered);
    EXPECT_GE(exported, 30);
    EXPECT_EQ(certified, exported + trivial);
    // The independent checker (test/certificate_checker.py, check_sdp: the relaxation rebuilt in exact
    // rationals from the proof's data, U of (S5) computed exactly). Its bound L_v must certify each
    // valid point at the SDP tolerance and lie within 1e-6 relative of the exported bound; each
    // certificate with the bound raised by 1e-6 relative, a bearing turned, or X'_0(0, 0) perturbed must
    // be rejected by it. Its strict verdict (lowerBound <= L_v) is counted against verifyCertificate's.
    std::vector<ft::Certificate> checked;
    std::vector<int> role;  // 0 valid, 1 must be rejected by the checker, 2 counted only
    for (size_t k = 0; k < all.size(); ++k) {
        checked.push_back(all[k]);
        role.push_back(expectedValid[k] ? 0 : 2);
        if (expectedValid[k]) {
            ft::Certificate t = all[k];
            t.lowerBound = all[k].lowerBound * (1.0 + 1e-6);
            checked.push_back(t), role.push_back(1);
        }
    }
    // Roles 1 among the tampered of the library's list: a bearing turned (3), X' perturbed (2).
    for (size_t k = 0; k < checked.size(); ++k)
        if (role[k] == 2) {
            const size_t b = k % 8;  // per instance: valid, raised, then the six tamperings
            if (b == 2 + 3 || b == 2 + 2) role[k] = 1;
        }
    const std::vector<std::string> lines = independentVerdicts(checked, true);
    if (lines.empty()) GTEST_SKIP() << "python3 not available: the independent checker did not run";
    ASSERT_EQ(lines.size(), checked.size());
    int agree = 0, agreeDecided = 0, decided = 0, strictValid = 0, certifiedValid = 0, mustReject = 0, rejectedByChecker = 0;
    double worstGap = 0.0;
    for (size_t k = 0; k < checked.size(); ++k) {
        const size_t tab = lines[k].rfind('\t');
        ASSERT_NE(std::string::npos, tab) << lines[k];
        const std::string verdict = lines[k].substr(0, tab);
        const double proven = std::strtod(lines[k].c_str() + tab + 1, nullptr);
        const bool independent = verdict == "accept";
        const bool library = ft::verifyCertificate(checked[k]);
        agree += independent == library;
        if (role[k] != 2) {
            ++decided;
            agreeDecided += independent == library;
        }
        if (role[k] == 0) {
            strictValid += independent;
            if (!independent) std::printf("[ certificate export ] valid certificate %zu: %s\n", k, verdict.c_str());
            const double lb = checked[k].lowerBound;
            ASSERT_TRUE(std::isfinite(proven)) << "certificate " << k << ": " << verdict;
            worstGap = std::max(worstGap, (lb - proven) / lb);
            EXPECT_LE(lb - proven, 1e-6 * lb) << "certificate " << k << ": " << verdict;
            certifiedValid += lb - proven <= 1e-6 * lb;
        } else if (role[k] == 1) {
            ++mustReject;
            EXPECT_FALSE(independent) << "certificate " << k;
            rejectedByChecker += !independent;
        }
    }
    std::printf("[ certificate export ] kind 3, independent checker: %d of %d valid within 1e-6 of their bound (worst "
                "relative gap %.3g), %d strictly accepted (lowerBound <= its bound); %d of %d tampered rejected; strict "
                "verdicts agree with verifyCertificate on %d of the %d valid and must-reject ones (%d of all %zu: the other "
                "tamperings, a bound one ulp up, U's field lowered, the box shrunk, break the library's bit-equal rebuild, not "
                "the inequalities the checker proves)\n",
                certifiedValid, exported, worstGap, strictValid, rejectedByChecker, mustReject, agreeDecided, decided, agree,
                checked.size());
    // The library's U is an upper bound of the exact relaxation's (safe_bound.hpp): the checker's exact
    // U is never above it, so it accepts every valid certificate strictly.
    EXPECT_EQ(exported, strictValid);
    EXPECT_EQ(decided, agreeDecided);
}
