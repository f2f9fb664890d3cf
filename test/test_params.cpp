// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// TriangulationParams::check() at every public entry point, and the settings -> solver options map.
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"
#include "params.hpp"

namespace ft = cv::fisheyetri;
namespace detail = cv::fisheyetri::detail;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

struct BadSetting {
    std::string field;
    std::function<void(ft::TriangulationParams&)> set;
};

// One or more invalid values of every field (sdpSparse, a bool, has none).
std::vector<BadSetting> badSettings() {
    using P = ft::TriangulationParams;
    return {
        {"method", [](P& p) { p.method = -1; }},
        {"method", [](P& p) { p.method = 4; }},
        {"minDistanceRel", [](P& p) { p.minDistanceRel = -1e-9; }},
        {"minDistanceRel", [](P& p) { p.minDistanceRel = kNan; }},
        {"minDistanceRel", [](P& p) { p.minDistanceRel = kInf; }},
        {"minDistanceRel", [](P& p) { p.minDistanceRel = 0.0; }},
        {"minDistanceRel", [](P& p) { p.minDistanceRel = 0.5; }},
        {"maxDistanceRel", [](P& p) { p.maxDistanceRel = kInf; }},
        {"maxDistanceRel", [](P& p) { p.maxDistanceRel = kNan; }},
        {"maxDistanceRel", [](P& p) { p.maxDistanceRel = 2.0; }},
        {"maxDistanceRel", [](P& p) { p.maxDistanceRel = 1e300; }},
        {"degenerateTol", [](P& p) { p.degenerateTol = -1.0; }},
        {"degenerateTol", [](P& p) { p.degenerateTol = 1.0; }},
        {"degenerateTol", [](P& p) { p.degenerateTol = kNan; }},
        {"localXtolRel", [](P& p) { p.localXtolRel = 0.0; }},
        {"localXtolRel", [](P& p) { p.localXtolRel = 0.5; }},
        {"localXtolRel", [](P& p) { p.localXtolRel = kNan; }},
        {"localMaxIterations", [](P& p) { p.localMaxIterations = 0; }},
        {"localMaxIterations", [](P& p) { p.localMaxIterations = 1; }},
        {"certRelTol", [](P& p) { p.certRelTol = -1.0; }},
        {"certRelTol", [](P& p) { p.certRelTol = kNan; }},
        {"certRelTol", [](P& p) { p.certRelTol = kInf; }},
        {"certAbsTol", [](P& p) { p.certAbsTol = -1e-20; }},
        {"certAbsTol", [](P& p) { p.certAbsTol = kInf; }},
        {"sdpMaxIterations", [](P& p) { p.sdpMaxIterations = 0; }},
        {"sdpMaxIterations", [](P& p) { p.sdpMaxIterations = 1000000; }},
        {"sdpTolerance", [](P& p) { p.sdpTolerance = 0.0; }},
        {"sdpTolerance", [](P& p) { p.sdpTolerance = 1e-13; }},
        {"sdpTolerance", [](P& p) { p.sdpTolerance = 1e-2; }},
        {"sdpTolerance", [](P& p) { p.sdpTolerance = kNan; }},
    };
}

const cv::Matx33d kK(300, 0, 600, 0, 200, 400, 0, 0, 1);

std::vector<ft::Camera> twoCameras() {
    return {ft::Camera(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0)),
            ft::Camera(kK, cv::noArray(), 0.5, cv::Vec3d(0, 0, 0), cv::Vec3d(-1, 0, 0))};
}

// The message of the cv::Exception that f throws ("" and a failure when it throws none).
std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const cv::Exception& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "a std::exception that is not a cv::Exception: " << e.what();
        return "";
    }
    ADD_FAILURE() << "no exception";
    return "";
}

}  // namespace

TEST(Params, DefaultsAreValid) { EXPECT_NO_THROW(ft::TriangulationParams().check()); }

TEST(Params, EveryPublicEntryPointRejectsEveryInvalidSettingNamingIt) {
    const std::vector<ft::Camera> cams = twoCameras();
    const std::vector<cv::Vec2d> pixels{{610, 400}, {580, 400}};
    const cv::Mat tracks = (cv::Mat_<double>(1, 4) << 610, 400, 580, 400);
    const std::vector<cv::Vec3d> centers{{0, 0, 0}, {1, 0, 0}};
    const std::vector<cv::Vec3d> bearings{{0.1, 0, 1}, {-0.1, 0, 1}};
    const std::vector<std::pair<std::string, std::function<void(const ft::TriangulationParams&)>>> entryPoints = {
        {"triangulate", [&](const ft::TriangulationParams& p) { ft::triangulate(cams, pixels, p); }},
        {"triangulatePoints", [&](const ft::TriangulationParams& p) { ft::triangulatePoints(cams, tracks, p); }},
        {"triangulateRays", [&](const ft::TriangulationParams& p) { ft::triangulateRays(centers, bearings, p); }},
    };
    int cases = 0;
    for (const auto& entry : entryPoints) {
        for (const BadSetting& bad : badSettings()) {
            ft::TriangulationParams p;
            bad.set(p);
            const std::string msg = messageOf([&] { entry.second(p); });
            EXPECT_NE(msg.find(bad.field), std::string::npos) << entry.first << ": " << msg;
            EXPECT_NE(msg.find(entry.first), std::string::npos) << entry.first << ": " << msg;
            ++cases;
        }
    }
    EXPECT_EQ(3 * static_cast<int>(badSettings().size()), cases);
    EXPECT_EQ(30u, badSettings().size());
}

// Regression: an sdpTolerance above the solver's inaccurate level (1e-6) made METHOD_SDP throw
// std::invalid_argument from the solver; under METHOD_AUTO only for the points reaching the SDP,
// even inside triangulatePoints.
TEST(Params, LooseSdpToleranceRunsTheSdpAndStillGivesAValidBound) {
    ft::SyntheticSettings s;
    s.numCameras = 3;
    s.imageNoise = 1.0;
    s.calibrationError = 0.5;
    ft::TriangulationParams p;
    p.method = ft::METHOD_SDP;
    p.sdpTolerance = 1e-4;
    int solved = 0;
    for (int k = 0; k < 5; ++k) {
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, static_cast<uint64_t>(k));
        ft::TriangulationResult r;
        ASSERT_NO_THROW(r = ft::triangulate(inst.cameras, inst.imagePoints, p));
        ASSERT_GE(r.solver.status, 0) << "the SDP did not run";
        solved += r.solver.status == 0 || r.solver.status == 1;  // SOLVED, SOLVED_INACCURATE
        if (std::isfinite(r.residualLowerBound)) {
            ft::TriangulationParams strict;
            strict.method = ft::METHOD_SDP;
            const ft::TriangulationResult ref = ft::triangulate(inst.cameras, inst.imagePoints, strict);
            EXPECT_LE(r.residualLowerBound, ref.residual * (1.0 + 1e-9)) << "k " << k;
        }
    }
    EXPECT_EQ(5, solved);
    // AUTO inside triangulatePoints, on tracks whose certificates fail (two wrong views of five),
    // so that the SDP fallback runs with the loose tolerance: no exception per track.
    s.numCameras = 5;
    s.imageNoise = 2.0;
    s.outlier = true;
    s.outlierNoise = 150.0;
    p.method = ft::METHOD_AUTO;
    int sdpRan = 0;
    for (int k = 0; k < 60 && sdpRan < 2; ++k) {
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, static_cast<uint64_t>(k));
        cv::Mat tracks(1, 10, CV_64F);
        for (int v = 0; v < 5; ++v) {
            tracks.at<double>(0, 2 * v) = inst.imagePoints[v][0];
            tracks.at<double>(0, 2 * v + 1) = inst.imagePoints[v][1];
        }
        std::vector<ft::TriangulationResult> out;
        ASSERT_NO_THROW(out = ft::triangulatePoints(inst.cameras, tracks, p)) << "k " << k;
        sdpRan += out[0].solver.status >= 0;
    }
    EXPECT_GE(sdpRan, 1) << "no track reached the SDP fallback: the regression is not exercised";
}

// Regression: the SDP candidates were polished with default local settings, whatever the caller set.
TEST(Params, TheCallersLocalSettingsReachEveryLocalSolve) {
    ft::TriangulationParams p;
    p.localXtolRel = 3e-7;
    p.localMaxIterations = 17;
    p.sdpTolerance = 2e-9;
    p.sdpMaxIterations = 55;
    p.certRelTol = 2e-6;
    p.sdpSparse = true;
    const detail::SolverOptions o = detail::solverOptionsOf(p);
    for (const detail::LocalOptions* lo : {&o.local, &o.sdp.polishOptions, &o.automatic.local.nlopt, &o.automatic.sdp.polishOptions}) {
        EXPECT_EQ(3e-7, lo->xtolRel);
        EXPECT_EQ(17, lo->maxIterations);
    }
    for (const detail::SdpOptions* so : {&o.sdp, &o.automatic.sdp}) {
        EXPECT_EQ(2e-9, so->settings.tolerance);
        EXPECT_EQ(55, so->settings.maxIterations);
        EXPECT_EQ(2e-6, so->certRelTol);
        EXPECT_TRUE(so->sparse);
        EXPECT_TRUE(so->settings.isValid());
    }
    // Every valid tolerance gives valid solver settings (the solver would throw otherwise).
    for (double tol : {1e-12, 1e-9, 1e-6, 1e-5, 1e-3}) {
        p.sdpTolerance = tol;
        std::string why;
        EXPECT_TRUE(detail::solverOptionsOf(p).sdp.settings.isValid(&why)) << tol << ": " << why;
    }
}

// Regression: METHOD_SDP with the dense relaxation threw std::invalid_argument beyond 21 views.
TEST(Params, SdpBeyondTheDenseLimitRunsSparseAndBeyondTheSparseLimitIsNotCertified) {
    ft::TriangulationParams p;
    p.method = ft::METHOD_SDP;
    ft::SyntheticSettings s;
    s.imageNoise = 1.0;
    s.numCameras = 22;
    const ft::SyntheticInstance wide = ft::makeSyntheticInstance(s, 1);
    ft::TriangulationResult r;
    ASSERT_NO_THROW(r = ft::triangulate(wide.cameras, wide.imagePoints, p));
    EXPECT_GE(r.solver.status, 0) << "the (sparse) relaxation did not run";
    EXPECT_TRUE(r.status == ft::STATUS_OK || r.status == ft::STATUS_NOT_CERTIFIED) << ft::statusToString(r.status);
    s.numCameras = 65;
    const ft::SyntheticInstance many = ft::makeSyntheticInstance(s, 1);
    ASSERT_NO_THROW(r = ft::triangulate(many.cameras, many.imagePoints, p));
    EXPECT_EQ(-1, r.solver.status);
    EXPECT_EQ(ft::STATUS_NOT_CERTIFIED, r.status);
    EXPECT_FALSE(r.exact);
}

// The settings table states the ranges check() enforced before it was a table, word for word (the
// message's "it must be ..." part), and check() takes and refuses each end as the table says: a
// closed end is valid and the next value outside it (the next double, or the next int) is not, an
// open end is not valid; a double field also refuses NaN and infinities.
TEST(Params, CheckEnforcesEachRangeEndOfTheSettingsTableAndItsMessagesSayIt) {
    const std::vector<std::pair<std::string, std::string>> stated = {
        {"method", "METHOD_ALGEBRAIC, METHOD_LOCAL, METHOD_SDP or METHOD_AUTO"},
        {"minDistanceRel", "in [1e-12, 1e-2]"},
        {"maxDistanceRel", "in [10, 1e12]"},
        {"degenerateTol", "in [0, 1)"},
        {"localXtolRel", "in (0, 1e-2]"},
        {"localMaxIterations", "in [10, 100000]"},
        {"sdpSparse", ""},
        {"certRelTol", "in [0, 1)"},
        {"certAbsTol", "in [0, 1)"},
        {"sdpMaxIterations", "in [1, 500]"},
        {"sdpTolerance", "in [1e-12, 1e-3]"},
        {"maxAngularError", "in [0, pi/2) radians (0 = outlier handling off)"},
        {"minTriangulationAngle", "in [0, pi) radians"},
        {"consensusMaxProofViews", "in [0, 64]"},
        {"inlierRule", "INLIERS_MAX_CONSENSUS, INLIERS_AT_POINT or INLIERS_AT_POINT_MSAC"},
    };
    const auto& table = ft::triangulationParamFields();
    ASSERT_GE(table.size(), stated.size());
    for (size_t i = 0; i < stated.size(); ++i) {
        EXPECT_EQ(stated[i].first, table[i].name);
        EXPECT_EQ(stated[i].second, table[i].rangeText()) << table[i].name;
    }
    using P = ft::TriangulationParams;
    int probes = 0;
    for (const ft::ParamField& f : table) {
        // Sets the field to v and says whether check() takes it (its message names the field and its range).
        auto takes = [&](double v) {
            P p;
            std::visit([&](auto m) { p.*m = static_cast<std::decay_t<decltype(p.*m)>>(v); }, f.member);
            ++probes;
            try {
                p.check("probe");
                return true;
            } catch (const cv::Exception& e) {
                const std::string msg = e.what();
                EXPECT_NE(msg.find("probe: " + f.name), std::string::npos) << msg;
                EXPECT_NE(msg.find(f.rangeText()), std::string::npos) << msg;
                return false;
            }
        };
        EXPECT_NO_THROW(P().check()) << f.name;
        EXPECT_TRUE(f.accepts(P())) << f.name << ": the default is out of its range";
        if (f.typeName() == "bool") continue;
        if (f.isEnum()) {
            for (const ft::ParamChoice& c : f.choices) EXPECT_TRUE(takes(c.value)) << f.name << " " << c.name;
            EXPECT_FALSE(takes(-1)) << f.name;
            EXPECT_FALSE(takes(f.choices.back().value + 1)) << f.name;
            continue;
        }
        const bool isInt = f.typeName() == "int";
        const double below = isInt ? f.low.value - 1 : std::nextafter(f.low.value, -kInf);
        const double above = isInt ? f.high.value + 1 : std::nextafter(f.high.value, kInf);
        EXPECT_EQ(!f.low.open, takes(f.low.value)) << f.name << " at " << f.low.text;
        EXPECT_FALSE(takes(below)) << f.name << " below " << f.low.text;
        EXPECT_EQ(!f.high.open, takes(f.high.value)) << f.name << " at " << f.high.text;
        EXPECT_FALSE(takes(above)) << f.name << " above " << f.high.text;
        if (!isInt) {
            EXPECT_FALSE(takes(kNan)) << f.name;
            EXPECT_FALSE(takes(kInf)) << f.name;
            EXPECT_FALSE(takes(-kInf)) << f.name;
        }
    }
    EXPECT_GT(probes, 50);
}

// The former messages keep their words: the value with 17 digits, then the range.
TEST(Params, CheckMessagesReadAsBeforeTheTable) {
    ft::TriangulationParams p;
    p.maxAngularError = kNan;
    const std::string a = messageOf([&] { p.check("triangulateRays"); });
    EXPECT_NE(a.find("triangulateRays: maxAngularError = nan is out of range; it must be in [0, pi/2) radians (0 = "
                     "outlier handling off)"),
              std::string::npos)
        << a;
    p = ft::TriangulationParams();
    p.method = 42;
    const std::string m = messageOf([&] { p.check("triangulate"); });
    EXPECT_NE(m.find("triangulate: method 42 is not available (use METHOD_ALGEBRAIC, METHOD_LOCAL, METHOD_SDP or "
                     "METHOD_AUTO)"),
              std::string::npos)
        << m;
    p = ft::TriangulationParams();
    p.localMaxIterations = 1;
    const std::string l = messageOf([&] { p.check("triangulate"); });
    EXPECT_NE(l.find("triangulate: localMaxIterations = 1 is out of range; it must be in [10, 100000]"), std::string::npos)
        << l;
}

TEST(Params, SettingNumbersAreWrittenAsTheMessagesWriteThem) {
    EXPECT_EQ("1e-2", ft::formatSettingNumber(1e-2));
    EXPECT_EQ("1e-12", ft::formatSettingNumber(1e-12));
    EXPECT_EQ("1e12", ft::formatSettingNumber(1e12));
    EXPECT_EQ("1e6", ft::formatSettingNumber(1e6));
    EXPECT_EQ("100000", ft::formatSettingNumber(1e5));
    EXPECT_EQ("10", ft::formatSettingNumber(10));
    EXPECT_EQ("0", ft::formatSettingNumber(0));
    EXPECT_EQ("0.5", ft::formatSettingNumber(0.5));
    EXPECT_EQ("0.1", ft::formatSettingNumber(0.1));
    EXPECT_EQ("1.5707963267948966", ft::formatSettingNumber(M_PI / 2));
}
