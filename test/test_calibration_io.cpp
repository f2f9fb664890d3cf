// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Calibration readers: cv::omnidir FileStorage (round trip), Kalibr camchain, basalt JSON.
// Fixtures in test/data/ (see test/data/NOTICE.md).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "opencv2/fisheyetri.hpp"
#include "test_util.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"

namespace ft = cv::fisheyetri;
using fisheyetri_test::expectThrowMentioningAll;

namespace {

std::string fixture(const std::string& name) { return std::string(FISHEYETRI_TEST_DATA_DIR) + "/" + name; }

std::string writeTemp(const std::string& ext, const std::string& text) {
    const std::string path = cv::tempfile(ext.c_str());
    std::ofstream(path) << text;
    return path;
}

// Camera-frame sample points: directions up to 85 degrees off the optical axis, several depths.
std::vector<cv::Vec3d> samplePoints() {
    std::vector<cv::Vec3d> pts;
    for (double theta : {0.0, 0.2, 0.6, 1.0, 1.3, 85.0 * CV_PI / 180.0})
        for (double phi : {0.0, 1.0, 2.5, 4.0, 5.5})
            for (double r : {0.3, 2.0, 15.0})
                pts.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta));
    return pts;
}

cv::Vec2d projectWith(const ft::Camera& c, const cv::Vec3d& Xc) {
    cv::Vec2d px(std::nan(""), std::nan(""));
    EXPECT_EQ(c.projectCam(Xc, px), ft::LIFT_OK) << Xc;
    return px;
}

// basalt's projection formulas (camera frame -> pixel), written from the models' definitions.
cv::Vec2d basaltEucm(double fx, double fy, double cx, double cy, double alpha, double beta, const cv::Vec3d& X) {
    const double d = std::sqrt(beta * (X[0] * X[0] + X[1] * X[1]) + X[2] * X[2]);
    const double den = alpha * d + (1.0 - alpha) * X[2];
    return cv::Vec2d(fx * X[0] / den + cx, fy * X[1] / den + cy);
}
cv::Vec2d basaltUcm(double fx, double fy, double cx, double cy, double alpha, const cv::Vec3d& X) {
    return basaltEucm(fx, fy, cx, cy, alpha, 1.0, X);
}
cv::Vec2d basaltDs(double fx, double fy, double cx, double cy, double xi, double alpha, const cv::Vec3d& X) {
    const double d1 = cv::norm(X);
    const double k = xi * d1 + X[2];
    const double d2 = std::sqrt(X[0] * X[0] + X[1] * X[1] + k * k);
    const double den = alpha * d2 + (1.0 - alpha) * k;
    return cv::Vec2d(fx * X[0] / den + cx, fy * X[1] / den + cy);
}

// Rotation of a unit quaternion via the axis-angle form (independent of the reader's formula).
cv::Matx33d quaternionRotation(double qx, double qy, double qz, double qw) {
    const double s = std::sqrt(qx * qx + qy * qy + qz * qz);
    const double angle = 2.0 * std::atan2(s, qw);
    cv::Vec3d r = s > 0 ? cv::Vec3d(qx, qy, qz) * (angle / s) : cv::Vec3d(0, 0, 0);
    cv::Matx33d R;
    cv::Rodrigues(r, R);
    return R;
}

void expectNear(const cv::Matx33d& a, const cv::Matx33d& b, double tol) {
    EXPECT_LE(cv::norm(a - b, cv::NORM_INF), tol) << a << " vs " << b;
}

}  // namespace

// ------------------------------------------------------------------ cv::omnidir FileStorage

TEST(CalibrationIO, OmnidirWriterReaderRoundTripInXmlYamlAndJson) {
    const cv::Matx33d K(408.9, -0.63, 630.3, 0, 410.5, 431.9, 0, 0, 1);
    const cv::Vec4d D(-0.0083, 0.0118, 0.0228, -0.0042);
    std::vector<ft::Camera> cams;
    for (int i = 0; i < 3; ++i)
        cams.emplace_back(K, D, 1.0534, cv::Vec3d(0.1 * i, -0.2, 0.3 + 0.05 * i), cv::Vec3d(0.5, -0.4 * i, 1.5 + i),
                          cv::Size(1280, 960));
    for (const char* ext : {".xml", ".yml", ".json"}) {
        const std::string path = cv::tempfile(ext);
        ft::writeOmnidirCalibration(path, cams);
        const std::vector<ft::Camera> back = ft::readOmnidirCalibration(path);
        std::remove(path.c_str());
        ASSERT_EQ(back.size(), cams.size()) << ext;
        for (size_t i = 0; i < cams.size(); ++i) {
            EXPECT_LE(cv::norm(back[i].K() - cams[i].K(), cv::NORM_INF), 1e-12) << ext;
            EXPECT_LE(cv::norm(back[i].D() - cams[i].D(), cv::NORM_INF), 1e-15) << ext;
            EXPECT_NEAR(back[i].xi(), cams[i].xi(), 1e-15) << ext;
            EXPECT_EQ(back[i].imageSize, cams[i].imageSize) << ext;
            expectNear(back[i].R_cam_from_world, cams[i].R_cam_from_world, 1e-14);
            EXPECT_LE(cv::norm(back[i].t_cam_from_world - cams[i].t_cam_from_world, cv::NORM_INF), 1e-14) << ext;
        }
    }
}

// The reader parses FileStorage's formats itself (yaml-cpp, nlohmann-json, tinyxml2). On files that
// cv::FileStorage writes (trusted bytes), its numbers are exactly those cv::FileStorage reads back:
// matrices of doubles, floats (rounded as stored), 3-channel rvecs, a 1x1 xi matrix, plain lists.
TEST(CalibrationIO, OmnidirReaderGivesWhatFileStorageReadsInEveryFormat) {
    const cv::Matx33d K(408.9, -0.63, 630.3, 0, 410.5, 431.9, 0, 0, 1);
    const cv::Mat Df = (cv::Mat_<float>(1, 4) << -0.0083f, 0.0118f, 0.0228f, -0.0042f);
    const cv::Mat xiM = (cv::Mat_<double>(1, 1) << 1.0534);
    const std::vector<cv::Vec3d> rvecs = {{0.1, -0.2, 0.3}, {0.0, 0.0, 0.0}, {-1.1, 0.4, 2.9}};
    const cv::Mat tvecs = (cv::Mat_<double>(3, 3) << 0.5, -0.4, 1.5, 0, 0, 2, 1e-17, 3.25e5, -7.0);
    for (const char* ext : {".xml", ".yml", ".json"}) {
        const std::string path = cv::tempfile(ext);
        {
            cv::FileStorage out(path, cv::FileStorage::WRITE);
            out << "image_width" << 1280 << "image_height" << 960 << "camera_matrix" << cv::Mat(K)
                << "distortion_coefficients" << Df << "xi" << xiM << "rvecs" << cv::Mat(rvecs) << "tvecs" << tvecs;
        }
        cv::Mat fsK, fsD, fsXi, fsR, fsT;
        {
            cv::FileStorage in(path, cv::FileStorage::READ);
            in["camera_matrix"] >> fsK;
            in["distortion_coefficients"] >> fsD;
            in["xi"] >> fsXi;
            in["rvecs"] >> fsR;
            in["tvecs"] >> fsT;
        }
        const std::vector<ft::Camera> ours = ft::readOmnidirCalibration(path);
        std::remove(path.c_str());
        ASSERT_EQ(ours.size(), rvecs.size()) << ext;
        fsD.convertTo(fsD, CV_64F);
        fsR = fsR.reshape(1, 3);
        for (int i = 0; i < 3; ++i) {
            const ft::Camera theirs(fsK, fsD, fsXi.at<double>(0), fsR.row(i).t(), fsT.row(i).t(), cv::Size(1280, 960));
            EXPECT_EQ(cv::norm(ours[i].K() - theirs.K(), cv::NORM_INF), 0.0) << ext;
            EXPECT_EQ(cv::norm(ours[i].D() - theirs.D(), cv::NORM_INF), 0.0) << ext;
            EXPECT_EQ(ours[i].xi(), theirs.xi()) << ext;
            EXPECT_EQ(ours[i].imageSize, theirs.imageSize) << ext;
            EXPECT_EQ(cv::norm(ours[i].R_cam_from_world - theirs.R_cam_from_world, cv::NORM_INF), 0.0) << ext;
            EXPECT_EQ(cv::norm(ours[i].t_cam_from_world - theirs.t_cam_from_world, cv::NORM_INF), 0.0) << ext;
        }
        EXPECT_NE(ours[0].D()[0], -0.0083) << ext << ": the float matrix is read as stored (rounded to float)";
    }
}

TEST(CalibrationIO, OmnidirReaderAcceptsRvecsTvecsAndXiAsMatrix) {
    const std::vector<ft::Camera> cams = ft::readOmnidirCalibration(fixture("omnidir_calib_rvecs_tvecs.yml"));
    ASSERT_EQ(cams.size(), 2u);
    EXPECT_DOUBLE_EQ(cams[0].xi(), 1.0534);
    EXPECT_DOUBLE_EQ(cams[0].K()(0, 1), -0.63);
    EXPECT_EQ(cams[0].imageSize, cv::Size(1280, 960));
    EXPECT_LE(cv::norm(cams[0].rvec() - cv::Vec3d(0.1, -0.2, 0.3)), 1e-14);
    EXPECT_LE(cv::norm(cams[1].t_cam_from_world - cv::Vec3d(0, 0, 2)), 0.0);
    expectNear(cams[1].R_cam_from_world, cv::Matx33d::eye(), 0.0);
}

TEST(CalibrationIO, OmnidirReaderWithoutExtrinsicsGivesOneIdentityPoseCamera) {
    const std::string path = writeTemp(".yml",
                                       "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                                       "   data: [ 400., 0., 320., 0., 400., 240., 0., 0., 1. ]\n"
                                       "distortion_coefficients: [ 0., 0., 0., 0. ]\nxi: 0.9\n");
    const std::vector<ft::Camera> cams = ft::readOmnidirCalibration(path);
    std::remove(path.c_str());
    ASSERT_EQ(cams.size(), 1u);
    EXPECT_DOUBLE_EQ(cams[0].xi(), 0.9);
    expectNear(cams[0].R_cam_from_world, cv::Matx33d::eye(), 0.0);
}

TEST(CalibrationIO, OmnidirWriterRefusesCamerasWithDifferentIntrinsics) {
    const ft::Camera a(cv::Matx33d(400, 0, 320, 0, 400, 240, 0, 0, 1), cv::noArray(), 0.9);
    const ft::Camera b(cv::Matx33d(401, 0, 320, 0, 400, 240, 0, 0, 1), cv::noArray(), 0.9);
    const std::string path = cv::tempfile(".yml");
    expectThrowMentioningAll([&] { ft::writeOmnidirCalibration(path, {a, b}); }, {"camera 1", "share"});
    expectThrowMentioningAll([&] { ft::writeOmnidirCalibration(path, {}); }, {"no cameras"});
    std::remove(path.c_str());
}

TEST(CalibrationIO, OmnidirWriterRefusesANonUnifiedCamera) {
    const ft::Camera ds(ft::MODEL_DOUBLE_SPHERE, std::vector<double>{158.3, 158.3, 255.0, 256.9, -0.17, 0.59});
    const std::string path = cv::tempfile(".yml");
    expectThrowMentioningAll([&] { ft::writeOmnidirCalibration(path, {ds}); },
                             {"writeOmnidirCalibration", "camera 0 is a DOUBLE_SPHERE camera", "unified model only"});
    EXPECT_FALSE(std::ifstream(path).good()) << "nothing is written";
    std::remove(path.c_str());
}

TEST(CalibrationIO, OmnidirMissingFileAndMissingKeyNameTheFileAndKey) {
    expectThrowMentioningAll([] { ft::readOmnidirCalibration("/nonexistent/dir/calib.yml"); },
                          {"readOmnidirCalibration", "/nonexistent/dir/calib.yml", "cannot open"});
    const std::string path = writeTemp(".yml",
                                       "%YAML:1.0\n---\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                                       "   data: [ 400., 0., 320., 0., 400., 240., 0., 0., 1. ]\n"
                                       "distortion_coefficients: [ 0., 0., 0., 0. ]\n");
    expectThrowMentioningAll([&] { ft::readOmnidirCalibration(path); }, {path, "missing key 'xi'"});
    std::remove(path.c_str());
}

// ------------------------------------------------------------------ Kalibr camchain

TEST(CalibrationIO, KalibrChainComposesTcnCnm1SoThatCamera0IsTheWorld) {
    const std::vector<ft::Camera> cams = ft::readKalibrCamchain(fixture("kalibr_chain3.yaml"));
    ASSERT_EQ(cams.size(), 3u);
    // Intrinsics: omni [xi, fu, fv, pu, pv], radtan [k1, k2, r1, r2]; pinhole = xi 0.
    EXPECT_DOUBLE_EQ(cams[0].xi(), 0.8);
    EXPECT_DOUBLE_EQ(cams[0].K()(0, 0), 820.5);
    EXPECT_DOUBLE_EQ(cams[0].K()(1, 1), 818.25);
    EXPECT_DOUBLE_EQ(cams[0].K()(0, 2), 376.0);
    EXPECT_DOUBLE_EQ(cams[0].K()(1, 2), 240.5);
    EXPECT_DOUBLE_EQ(cams[0].D()[3], -0.0004);
    EXPECT_EQ(cams[0].imageSize, cv::Size(752, 480));
    EXPECT_DOUBLE_EQ(cams[1].xi(), 1.1);
    EXPECT_DOUBLE_EQ(cams[2].xi(), 0.0);
    EXPECT_EQ(cams[2].D(), cv::Vec4d(0, 0, 0, 0));
    expectNear(cams[0].R_cam_from_world, cv::Matx33d::eye(), 0.0);
    // A known point of camera 0's frame, moved by hand through T_c1_c0 and then T_c2_c1 (test/data's
    // generator): the readers' world -> camera poses must give the same coordinates.
    const cv::Vec3d X(0.3, -0.2, 2.0);
    const cv::Vec3d X1(-0.232379101415377, -0.198, 2.0226687087129394);
    const cv::Vec3d X2(-0.2792534173554586, -0.44862842029959193, 2.019484490786346);
    EXPECT_LE(cv::norm(cams[0].R_cam_from_world * X + cams[0].t_cam_from_world - X), 1e-15);
    EXPECT_LE(cv::norm(cams[1].R_cam_from_world * X + cams[1].t_cam_from_world - X1), 1e-14);
    EXPECT_LE(cv::norm(cams[2].R_cam_from_world * X + cams[2].t_cam_from_world - X2), 1e-14);
    // And the pixels agree with projecting those camera-frame points.
    std::vector<cv::Point3d> world{cv::Point3d(X)};
    cv::Mat px;
    ft::projectPoints(world, px, cams[2]);
    const cv::Vec2d expected = projectWith(cams[2], X2);
    EXPECT_LE(cv::norm(px.at<cv::Vec2d>(0) - expected), 1e-9);
}

TEST(CalibrationIO, KalibrPinholeEquidistantReadsAsOpencvFisheyeAndUnknownModelsRaiseClearErrors) {
    const ft::Camera c = ft::readKalibrCamchain(fixture("kalibr_pinhole_equidistant.yaml")).at(0);
    EXPECT_EQ(c.model(), ft::MODEL_OPENCV_FISHEYE);
    EXPECT_EQ(c.params(), (std::vector<double>{461.487, 460.629, 356.557, 289.161, -0.0117, 0.0212, -0.0221, 0.0088}));
    const std::string path = writeTemp(".yaml",
                                       "cam0:\n  camera_model: scaramuzza\n  intrinsics: [0.6, 1.1, 460.0, 459.0, 365.0, 249.0]\n"
                                       "  distortion_model: none\n  resolution: [752, 480]\n");
    expectThrowMentioningAll([&] { ft::readKalibrCamchain(path); }, {path, "camera_model 'scaramuzza'", "'omni'"});
    std::remove(path.c_str());
}

TEST(CalibrationIO, KalibrMissingFileAndMissingKeysNameTheFileAndKey) {
    expectThrowMentioningAll([] { ft::readKalibrCamchain("/nonexistent/camchain.yaml"); },
                          {"readKalibrCamchain", "/nonexistent/camchain.yaml", "cannot open"});
    const std::string noIntr = writeTemp(".yaml", "cam0:\n  camera_model: omni\n  distortion_model: radtan\n");
    expectThrowMentioningAll([&] { ft::readKalibrCamchain(noIntr); }, {noIntr, "cam0", "missing key 'intrinsics'"});
    std::remove(noIntr.c_str());
    const std::string noT = writeTemp(".yaml",
                                      "cam0:\n  camera_model: omni\n  intrinsics: [0.8, 800, 800, 376, 240]\n"
                                      "  distortion_model: none\ncam1:\n  camera_model: omni\n"
                                      "  intrinsics: [0.8, 800, 800, 376, 240]\n  distortion_model: none\n");
    expectThrowMentioningAll([&] { ft::readKalibrCamchain(noT); }, {noT, "cam1", "missing key 'T_cn_cnm1'"});
    std::remove(noT.c_str());
}

TEST(CalibrationIO, KalibrShippedWikiExampleParsesItsCameraEntries) {
    // The wiki example has cam1 (with T_cn_cnm1) and a non-standard 'cam0_chain_example', no cam0:
    // not a chain, but each entry's intrinsics parse.
    const std::string path = fixture("kalibr_wiki_example_omni_radtan.yaml");
    expectThrowMentioningAll([&] { ft::readKalibrCamchain(path); }, {path, "missing key 'cam0'"});
    const ft::Camera c1 = ft::readKalibrCamera(path, "cam1");
    EXPECT_DOUBLE_EQ(c1.xi(), 0.80065662);
    EXPECT_DOUBLE_EQ(c1.K()(0, 0), 833.006);
    EXPECT_DOUBLE_EQ(c1.K()(1, 1), 830.345);
    EXPECT_DOUBLE_EQ(c1.K()(0, 2), 373.850);
    EXPECT_DOUBLE_EQ(c1.K()(1, 2), 253.749);
    EXPECT_DOUBLE_EQ(c1.D()[0], -0.33518750);
    EXPECT_DOUBLE_EQ(c1.D()[3], 0.00057686);
    EXPECT_EQ(c1.imageSize, cv::Size(752, 480));
    const ft::Camera c0 = ft::readKalibrCamera(path, "cam0_chain_example");
    EXPECT_DOUBLE_EQ(c0.xi(), 0.671111239995445);
    EXPECT_DOUBLE_EQ(c0.K()(0, 0), 770.7765589675081);
    expectThrowMentioningAll([&] { ft::readKalibrCamera(path, "cam7"); }, {path, "missing key 'cam7'"});
}

// ------------------------------------------------------------------ basalt

TEST(CalibrationIO, BasaltUcmReadsAsUcmAndProjectsLikeBasalt) {
    const std::vector<ft::Camera> cams = ft::readBasaltCalibration(fixture("basalt_ucm.json"));
    ASSERT_EQ(cams.size(), 2u);
    const double p[2][5] = {{190.978, 190.973, 254.932, 256.897, 0.629}, {300.0, 299.0, 376.0, 240.0, 0.4}};
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(cams[k].model(), ft::MODEL_UCM);
        EXPECT_EQ(cams[k].params(), std::vector<double>(p[k], p[k] + 5));
        for (const cv::Vec3d& X : samplePoints()) {
            const cv::Vec2d expected = basaltUcm(p[k][0], p[k][1], p[k][2], p[k][3], p[k][4], X);
            EXPECT_LE(cv::norm(projectWith(cams[k], X) - expected), 1e-9) << "camera " << k << " X " << X;
        }
    }
    EXPECT_EQ(cams[0].imageSize, cv::Size(512, 512));
    EXPECT_EQ(cams[1].imageSize, cv::Size(752, 480));
}

TEST(CalibrationIO, BasaltEucmReadsAsEucmForAnyBeta) {
    for (const char* file : {"basalt_eucm_beta1.json", "basalt_eucm_beta_not1.json"}) {
        const std::vector<ft::Camera> cams = ft::readBasaltCalibration(fixture(file));
        ASSERT_EQ(cams.size(), 1u);
        EXPECT_EQ(cams[0].model(), ft::MODEL_EUCM);
        const double beta = cams[0].params().at(5);
        EXPECT_EQ(beta, std::string(file) == "basalt_eucm_beta1.json" ? 1.0 : 1.127);
        for (const cv::Vec3d& X : samplePoints()) {
            const cv::Vec2d expected = basaltEucm(460.76, 459.40, 365.89, 249.33, 0.59, beta, X);
            EXPECT_LE(cv::norm(projectWith(cams[0], X) - expected), 1e-9) << file << " " << X;
        }
    }
}

TEST(CalibrationIO, BasaltDoubleSphereWithAlphaZeroReadsAsDoubleSphere) {
    const std::vector<ft::Camera> cams = ft::readBasaltCalibration(fixture("basalt_ds_alpha0.json"));
    ASSERT_EQ(cams.size(), 2u);
    const double p[2][5] = {{349.75, 348.72, 365.89, 249.33, 0.85}, {360.0, 361.0, 380.0, 256.0, 0.0}};
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(cams[k].model(), ft::MODEL_DOUBLE_SPHERE);
        EXPECT_EQ(cams[k].params().at(4), p[k][4]);
        for (const cv::Vec3d& X : samplePoints()) {
            if (k == 1 && X[2] <= 0.05 * cv::norm(X)) continue;  // xi = 0 is perspective: only the front
            const cv::Vec2d expected = basaltDs(p[k][0], p[k][1], p[k][2], p[k][3], p[k][4], 0.0, X);
            EXPECT_LE(cv::norm(projectWith(cams[k], X) - expected), 1e-9) << "camera " << k << " X " << X;
        }
    }
}

TEST(CalibrationIO, BasaltPosesAreTImuCamInvertedToWorldToCamera) {
    const std::vector<ft::Camera> cams = ft::readBasaltCalibration(fixture("basalt_ucm.json"));
    // Fixture pose 0: p = (-0.0168, -0.0689, 0.0051), q = 90 degrees about (0.1, -0.2, 1).
    const double h = std::sin(CV_PI / 4) / std::sqrt(0.01 + 0.04 + 1.0);
    const cv::Matx33d R_imu_cam = quaternionRotation(0.1 * h, -0.2 * h, 1.0 * h, std::cos(CV_PI / 4));
    expectNear(cams[0].R_world_from_cam(), R_imu_cam, 1e-12);
    EXPECT_LE(cv::norm(cams[0].center() - cv::Vec3d(-0.0168, -0.0689, 0.0051)), 1e-15);
    // A point in camera 0's frame maps to the IMU (world) frame as R_imu_cam X + p.
    const cv::Vec3d Xc(0.2, -0.1, 1.5), Xw = R_imu_cam * Xc + cv::Vec3d(-0.0168, -0.0689, 0.0051);
    EXPECT_LE(cv::norm(cams[0].R_cam_from_world * Xw + cams[0].t_cam_from_world - Xc), 1e-12);
}

TEST(CalibrationIO, BasaltShippedEurocDoubleSphereReadsAndProjectsLikeBasalt) {
    const std::vector<ft::Camera> cams = ft::readBasaltCalibration(fixture("euroc_ds_calib.json"));
    ASSERT_EQ(cams.size(), 2u);
    for (const ft::Camera& c : cams) {
        ASSERT_EQ(c.model(), ft::MODEL_DOUBLE_SPHERE);
        const std::vector<double> p = c.params();
        for (const cv::Vec3d& X : samplePoints()) {
            if (!c.inValidRegion(X)) continue;
            const cv::Vec2d expected = basaltDs(p[0], p[1], p[2], p[3], p[4], p[5], X);
            EXPECT_LE(cv::norm(projectWith(c, X) - expected), 1e-9) << X;
        }
    }
    EXPECT_NEAR(cams[0].params()[5], 0.566997, 1e-6);
}

TEST(CalibrationIO, BasaltKb4ReadsAsOpencvFisheye) {
    const std::vector<ft::Camera> cams = ft::readBasaltCalibration(fixture("basalt_kb4.json"));
    ASSERT_EQ(cams.size(), 1u);
    EXPECT_EQ(cams[0].model(), ft::MODEL_OPENCV_FISHEYE);
    EXPECT_EQ(cams[0].params(), (std::vector<double>{286.6, 286.46, 422.28, 395.22, -0.0068, 0.045, -0.0435, 0.0084}));
    EXPECT_EQ(cams[0].imageSize, cv::Size(848, 800));
}

TEST(CalibrationIO, BasaltMissingFileAndMissingKeyNameTheFileAndKey) {
    expectThrowMentioningAll([] { ft::readBasaltCalibration("/nonexistent/calib.json"); },
                          {"readBasaltCalibration", "/nonexistent/calib.json", "cannot open"});
    const std::string noPoses = writeTemp(
        ".json", R"({"value0": {"intrinsics": [{"camera_type": "ucm", "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0, "alpha": 0.5}}]}})");
    expectThrowMentioningAll([&] { ft::readBasaltCalibration(noPoses); }, {noPoses, "missing key 'value0.T_imu_cam'"});
    std::remove(noPoses.c_str());
    const std::string noAlpha = writeTemp(
        ".json",
        R"({"value0": {"T_imu_cam": [{"px": 0, "py": 0, "pz": 0, "qx": 0, "qy": 0, "qz": 0, "qw": 1}],)"
        R"( "intrinsics": [{"camera_type": "ucm", "intrinsics": {"fx": 1, "fy": 1, "cx": 0, "cy": 0}}]}})");
    expectThrowMentioningAll([&] { ft::readBasaltCalibration(noAlpha); },
                          {noAlpha, "value0.intrinsics[0].intrinsics: missing key 'alpha'"});
    std::remove(noAlpha.c_str());
    const std::string notJson = writeTemp(".json", "{ not json");
    expectThrowMentioningAll([&] { ft::readBasaltCalibration(notJson); }, {notJson, "JSON error"});
    std::remove(notJson.c_str());
}

TEST(CalibrationIO, KalibrMalformedValuesRaiseCvExceptionNamingTheFile) {
    const std::string path = writeTemp(".yaml", "cam0:\n  camera_model: [omni]\n  intrinsics: [0.8, 800, 800, 376, 240]\n");
    expectThrowMentioningAll([&] { ft::readKalibrCamchain(path); }, {"readKalibrCamchain", path, "YAML error"});
    expectThrowMentioningAll([&] { ft::readKalibrCamera(path, "cam0"); }, {"readKalibrCamera", path, "YAML error"});
    const std::string bad = writeTemp(".yaml", "cam0: [unclosed\n");
    expectThrowMentioningAll([&] { ft::readKalibrCamchain(bad); }, {bad, "YAML error"});
    std::remove(path.c_str());
    std::remove(bad.c_str());
}

TEST(CalibrationIO, OmnidirJsonWriterWritesStrictJsonWithoutComments) {
    const std::string path = ::testing::TempDir() + "fisheyetri_strict.json";
    std::vector<cv::fisheyetri::Camera> cams{
        cv::fisheyetri::Camera(cv::Matx33d(300, 0, 600, 0, 200, 400, 0, 0, 1), cv::noArray(), 0.5)};
    cv::fisheyetri::writeOmnidirCalibration(path, cams);
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(std::string::npos, text.find("//"));
    EXPECT_EQ(1u, cv::fisheyetri::readOmnidirCalibration(path).size());
}
