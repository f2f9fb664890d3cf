// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Calibration files as other tools write them, beyond the formats' core layouts: OpenVINS camchains
// (T_imu_cam, flat 16-number transforms), OpenCV's calibrateCamera / cv::fisheye outputs, COLMAP's
// cameras.bin, VINS-Fusion top-level configs. Small files written here in each layout; reference
// values from the tools' own published numbers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "opencv2/fisheyetri.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"
#include "test_util.hpp"

namespace ft = cv::fisheyetri;
using fisheyetri_test::expectThrowMentioningAll;

namespace {

std::string fixture(const std::string& name) { return std::string(FISHEYETRI_TEST_DATA_DIR) + "/" + name; }

std::string writeTemp(const std::string& ext, const std::string& bytes) {
    const std::string path = cv::tempfile(ext.c_str());
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

struct TempFile {
    std::string path;
    TempFile(const std::string& ext, const std::string& bytes) : path(writeTemp(ext, bytes)) {}
    ~TempFile() { std::remove(path.c_str()); }
};

cv::Matx44d poseOf(const ft::Camera& c) {
    cv::Matx44d T = cv::Matx44d::eye();
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) T(i, j) = c.R_cam_from_world(i, j);
        T(i, 3) = c.t_cam_from_world[i];
    }
    return T;
}

// OpenVINS's config/euroc_mav/kalibr_imucam_chain.yaml layout (its numbers are EuRoC's T_BS of cam0
// and cam1): T_imu_cam only, a '%YAML:1.0' header, comments after keys.
const char* kEurocImuCam0 =
    "    - [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975]\n"
    "    - [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768]\n"
    "    - [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949]\n"
    "    - [0.0, 0.0, 0.0, 1.0]\n";
const char* kEurocImuCam1 =
    "    - [0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556]\n"
    "    - [0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024]\n"
    "    - [-0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038]\n"
    "    - [0.0, 0.0, 0.0, 1.0]\n";

std::string openvinsCam(int n, const std::string& transforms) {
    return cv::format("cam%d:\n", n) + transforms +
           "  camera_model: pinhole\n  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
           "  distortion_model: radtan\n  intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
           "  resolution: [752, 480]\n";
}

std::string eurocOpenvins() {
    return "%YAML:1.0\n\n" + openvinsCam(0, std::string("  T_imu_cam: #rotation from camera to IMU\n") + kEurocImuCam0) +
           openvinsCam(1, std::string("  T_imu_cam:\n") + kEurocImuCam1);
}

// ORB-SLAM3's Examples/Stereo/EuRoC.yaml, Stereo.T_c1_c2: the right camera's pose in the left
// camera's frame, published independently of OpenVINS.
const cv::Matx44d kOrbSlam3EurocTc1c2(0.999997256477797, -0.002317135723275, -0.000343393120620, 0.110074137800478,
                                      0.002312067192432, 0.999898048507103, -0.014090668452683, -0.000156612054392,
                                      0.000376008102320, 0.014089835846691, 0.999900662638081, 0.000889382785432, 0,
                                      0, 0, 1);

}  // namespace

// ------------------------------------------------------------------ OpenVINS camchains

TEST(RigFiles, OpenvinsTImuCamChainGivesEurocsPublishedStereoPose) {
    const TempFile f(".yaml", eurocOpenvins());
    const std::vector<ft::Camera> cams = ft::readKalibrCamchain(f.path);
    ASSERT_EQ(cams.size(), 2u);
    EXPECT_LE(cv::norm(poseOf(cams[0]) - cv::Matx44d::eye(), cv::NORM_INF), 1e-15);
    // cam1's pose in cam0's world is T_c1_c0 = (ORB-SLAM3's T_c1_c2)^-1.
    EXPECT_LE(cv::norm(poseOf(cams[1]).inv() - kOrbSlam3EurocTc1c2, cv::NORM_INF), 1e-6) << poseOf(cams[1]).inv();
    // The dispatcher reads it as Kalibr, the same rig.
    EXPECT_EQ(ft::detectCalibrationFormat(f.path), "kalibr");
    EXPECT_LE(cv::norm(poseOf(ft::readCameras(f.path)[1]) - poseOf(cams[1]), cv::NORM_INF), 0.0);
}

TEST(RigFiles, OpenvinsImuWorldFrameGivesEachCameraTCamImu) {
    const TempFile f(".yaml", eurocOpenvins());
    const std::vector<ft::Camera> cams = ft::readKalibrCamchainInFrame(f.path, "imu");
    ASSERT_EQ(cams.size(), 2u);
    // T_cam_imu is the inverse of the file's T_imu_cam: camera 0's centre is T_imu_cam's translation.
    const cv::Vec3d centre0 = -(cams[0].R_cam_from_world.t() * cams[0].t_cam_from_world);
    EXPECT_LE(cv::norm(centre0 - cv::Vec3d(-0.0216401454975, -0.064676986768, 0.00981073058949)), 1e-12);
    const cv::Vec3d centre1 = -(cams[1].R_cam_from_world.t() * cams[1].t_cam_from_world);
    EXPECT_LE(cv::norm(centre1 - cv::Vec3d(-0.0198435579556, 0.0453689425024, 0.00786212447038)), 1e-12);
    // The two frames differ by cam0's pose only.
    const std::vector<ft::Camera> c0 = ft::readKalibrCamchain(f.path);
    EXPECT_LE(cv::norm(poseOf(cams[1]) * poseOf(cams[0]).inv() - poseOf(c0[1]), cv::NORM_INF), 1e-12);
    expectThrowMentioningAll([&] { ft::readKalibrCamchainInFrame(f.path, "body"); }, {"worldFrame 'body'"});
}

TEST(RigFiles, KalibrImuWorldFrameWithoutAnImuTransformIsRefused) {
    const TempFile f(".yaml", openvinsCam(0, ""));
    EXPECT_EQ(ft::readKalibrCamchainInFrame(f.path, "cam0").size(), 1u);
    expectThrowMentioningAll([&] { ft::readKalibrCamchainInFrame(f.path, "imu"); },
                             {f.path, "worldFrame 'imu' needs cam0's T_cam_imu or T_imu_cam", "'cam0'"});
}

TEST(RigFiles, KalibrTCamImuAndTImuCamMustAgree) {
    // Kalibr's camchain-imucam gives T_cam_imu; a file with both must hold inverses.
    const cv::Matx44d Tic(0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008,
                          0.0149672133247, 0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797,
                          0.999660727178, 0.00981073058949, 0, 0, 0, 1);
    const cv::Matx44d Tci = Tic.inv();
    std::string ci = "  T_cam_imu:\n";
    for (int i = 0; i < 4; ++i)
        ci += cv::format("    - [%.17g, %.17g, %.17g, %.17g]\n", Tci(i, 0), Tci(i, 1), Tci(i, 2), Tci(i, 3));
    const std::string ic = std::string("  T_imu_cam:\n") + kEurocImuCam0;
    {
        const TempFile f(".yaml", openvinsCam(0, ci + ic));
        const ft::Camera c = ft::readKalibrCamchainInFrame(f.path, "imu").at(0);
        EXPECT_LE(cv::norm(poseOf(c) - Tci, cv::NORM_INF), 1e-12);
    }
    {
        // T_cam_imu given where T_imu_cam was meant (the same matrix under both keys): 13 cm apart.
        std::string wrong = "  T_cam_imu:\n";
        wrong += kEurocImuCam0;
        const TempFile f(".yaml", openvinsCam(0, wrong + ic));
        expectThrowMentioningAll([&] { ft::readKalibrCamchain(f.path); },
                                 {f.path, "cam0: T_cam_imu and the inverse of T_imu_cam disagree by", "fix or remove one"});
    }
}

TEST(RigFiles, KalibrTCnCnm1AndImuTransformsMustAgree) {
    const cv::Matx44d T10 = kOrbSlam3EurocTc1c2.inv();
    std::string chain = "  T_cn_cnm1:\n";
    for (int i = 0; i < 4; ++i)
        chain += cv::format("    - [%.17g, %.17g, %.17g, %.17g]\n", T10(i, 0), T10(i, 1), T10(i, 2), T10(i, 3));
    const std::string cam0 = openvinsCam(0, std::string("  T_imu_cam:\n") + kEurocImuCam0);
    {
        const TempFile f(".yaml", cam0 + openvinsCam(1, chain + "  T_imu_cam:\n" + kEurocImuCam1));
        EXPECT_LE(cv::norm(poseOf(ft::readKalibrCamchain(f.path).at(1)) - T10, cv::NORM_INF), 1e-12);
    }
    {
        // The chain transform inverted (a common slip): 22 cm off.
        std::string inverted = "  T_cn_cnm1:\n";
        for (int i = 0; i < 4; ++i)
            inverted += cv::format("    - [%.17g, %.17g, %.17g, %.17g]\n", kOrbSlam3EurocTc1c2(i, 0),
                                   kOrbSlam3EurocTc1c2(i, 1), kOrbSlam3EurocTc1c2(i, 2), kOrbSlam3EurocTc1c2(i, 3));
        const TempFile f(".yaml", cam0 + openvinsCam(1, inverted + "  T_imu_cam:\n" + kEurocImuCam1));
        expectThrowMentioningAll([&] { ft::readKalibrCamchain(f.path); },
                                 {f.path, "cam1: T_cn_cnm1 and the IMU transforms", "disagree by 0.2202 m and 1.637 deg"});
    }
}

TEST(RigFiles, KalibrWithoutAnyPoseOfCam1NamesTheKeysThatWouldDo) {
    const TempFile f(".yaml", openvinsCam(0, "") + openvinsCam(1, std::string("  T_imu_cam:\n") + kEurocImuCam1));
    expectThrowMentioningAll([&] { ft::readKalibrCamchain(f.path); },
                             {f.path, "cam1: missing key 'T_cn_cnm1'", "T_cam_imu or T_imu_cam on both cam1 and cam0"});
}

TEST(RigFiles, KalibrFlatSixteenNumberTransformIsRowMajor) {
    const cv::Matx44d T10 = kOrbSlam3EurocTc1c2.inv();
    std::string flat = "  T_cn_cnm1: [";
    for (int i = 0; i < 16; ++i) flat += cv::format("%s%.17g", i ? ", " : "", T10(i / 4, i % 4));
    flat += "]\n";
    const TempFile f(".yaml", openvinsCam(0, "") + openvinsCam(1, flat));
    EXPECT_LE(cv::norm(poseOf(ft::readKalibrCamchain(f.path).at(1)) - T10, cv::NORM_INF), 1e-12);
    // Other shapes stay refused, saying what the value looked like.
    for (const auto& bad : std::vector<std::pair<std::string, std::string>>{
             {"  T_cn_cnm1: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]\n", "a list of 12 items"},
             {"  T_cn_cnm1: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]\n", "a list of 3 items"},
             {"  T_cn_cnm1: 1.0\n", "a single value"},
             {"  T_cn_cnm1: [[1, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0]]\n", "a list of 4 items"}}) {
        const TempFile g(".yaml", openvinsCam(0, "") + openvinsCam(1, bad.first));
        expectThrowMentioningAll([&] { ft::readKalibrCamchain(g.path); },
                                 {g.path, "cam1.T_cn_cnm1 must be a 4x4 matrix (4 rows of 4 numbers, or 16 numbers row-major)",
                                  bad.second});
    }
}

// ------------------------------------------------------------------ OpenCV's calibration outputs

namespace {

// Camera-frame points up to maxDeg off the axis.
std::vector<cv::Point3d> pointsWithin(double maxDeg) {
    std::vector<cv::Point3d> pts;
    for (double deg = 0.0; deg <= maxDeg + 1e-9; deg += maxDeg / 6)
        for (double phi : {0.3, 1.9, 2.8, 4.4, 5.9}) {
            const double th = deg * CV_PI / 180.0;
            pts.emplace_back(1.7 * std::sin(th) * std::cos(phi), 1.7 * std::sin(th) * std::sin(phi), 1.7 * std::cos(th));
        }
    return pts;
}

// The camera projects camera-frame points as OpenCV's own function does (project(pts, px)).
template <class Project>
void expectProjectsLike(const ft::Camera& cam, double maxDeg, Project project) {
    const std::vector<cv::Point3d> pts = pointsWithin(maxDeg);
    std::vector<cv::Point2d> want;
    project(pts, want);
    ASSERT_EQ(want.size(), pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
        cv::Vec2d got;
        ASSERT_EQ(cam.projectCam(cv::Vec3d(pts[i]), got), ft::LIFT_OK) << pts[i];
        EXPECT_LE(cv::norm(got - cv::Vec2d(want[i])), 1e-9) << pts[i] << ": " << got << " vs " << want[i];
    }
}

cv::Matx33d kOf(const ft::Camera& c) {
    const std::vector<double> p = c.params();
    return cv::Matx33d(p[0], 0, p[2], 0, p[1], p[3], 0, 0, 1);
}

std::string yamlCalibration(const std::string& k, const std::string& dKey, const std::string& d, const std::string& extra = "") {
    return "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n" + extra +
           "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ " + k + " ]\n" + dKey +
           ": !!opencv-matrix\n   rows: 1\n   cols: " + std::to_string(std::count(d.begin(), d.end(), ',') + 1) +
           "\n   dt: d\n   data: [ " + d + " ]\n";
}

const char* kTutorialK = "6.5746697944293521e+002, 0., 3.1950000000000000e+002, 0., 6.5746697944293521e+002, "
                         "2.3950000000000000e+002, 0., 0., 1.";

}  // namespace

TEST(RigFiles, OpencvTutorialFiveCoefficientsReadAsFullOpencvProjectingLikeCvProjectPoints) {
    const std::string path = fixture("opencv_calibrate_camera.xml");
    EXPECT_EQ(ft::detectCalibrationFormat(path), "opencv");
    const std::vector<ft::Camera> cams = ft::readOpenCVCalibration(path);
    ASSERT_EQ(cams.size(), 2u);  // one per view of extrinsic_parameters
    const ft::Camera& c = cams[0];
    EXPECT_EQ(c.model(), ft::MODEL_FULL_OPENCV);
    EXPECT_EQ(c.imageSize, cv::Size(640, 480));
    const std::vector<double> want = {657.46697944293521, 657.46697944293521, 319.5, 239.5, -0.41802327176423804,
                                      0.50715244063187526, 0, 0, -0.57843597214487474, 0, 0, 0};
    EXPECT_EQ(c.params(), want);
    const cv::Mat D = (cv::Mat_<double>(1, 5) << -0.41802327176423804, 0.50715244063187526, 0, 0, -0.57843597214487474);
    expectProjectsLike(c, 25.0, [&](const std::vector<cv::Point3d>& p, std::vector<cv::Point2d>& px) {
        cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), kOf(c), D, px);
    });
    // The view poses are the file's rvec, tvec.
    cv::Matx33d R;
    cv::Rodrigues(cv::Vec3d(-0.3, 0.1, 0.2), R);
    EXPECT_LE(cv::norm(cams[1].R_cam_from_world - R, cv::NORM_INF), 1e-12);
    EXPECT_EQ(cams[1].t_cam_from_world, cv::Vec3d(0.1, -0.05, 2.0));
    // readCameras reads it the same way; readOmnidirCalibration says which reader fits.
    EXPECT_EQ(ft::readCameras(path).at(0).params(), want);
    expectThrowMentioningAll([&] { ft::readOmnidirCalibration(path); },
                             {path, "missing key 'xi': not a cv::omnidir calibration", "5 distortion coefficients",
                              "readOpenCVCalibration", "--camera-format opencv"});
}

TEST(RigFiles, OpencvRationalEightCoefficientsReadAsFullOpencvProjectingLikeCvProjectPoints) {
    const char* d = "0.12, -0.34, 0.0011, -0.0007, 0.09, 0.21, -0.15, 0.3";
    const TempFile f(".yml", yamlCalibration(kTutorialK, "distortion_coefficients", d));
    EXPECT_EQ(ft::detectCalibrationFormat(f.path), "opencv");
    const ft::Camera c = ft::readCameras(f.path).at(0);
    EXPECT_EQ(c.model(), ft::MODEL_FULL_OPENCV);
    const cv::Mat D = (cv::Mat_<double>(1, 8) << 0.12, -0.34, 0.0011, -0.0007, 0.09, 0.21, -0.15, 0.3);
    expectProjectsLike(c, 40.0, [&](const std::vector<cv::Point3d>& p, std::vector<cv::Point2d>& px) {
        cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), kOf(c), D, px);
    });
}

TEST(RigFiles, OpencvFourCoefficientsAreAmbiguousUntilTheLensIsNamed) {
    const std::string path = fixture("opencv_fisheye_kd.yml");
    EXPECT_EQ(ft::detectCalibrationFormat(path), "opencv");
    expectThrowMentioningAll([&] { ft::readCameras(path); },
                             {path, "key 'D' holds 4 values and the file does not say whose they are",
                              "cv::fisheye's (k1, k2, k3, k4)", "lens 'perspective' or 'fisheye'", "opencv-fisheye"});
    const ft::Camera fe = ft::readOpenCVCalibration(path, "fisheye").at(0);
    EXPECT_EQ(fe.model(), ft::MODEL_OPENCV_FISHEYE);
    EXPECT_EQ(fe.imageSize, cv::Size(1280, 800));
    const cv::Vec4d D(-0.0055, 0.0412, -0.0387, 0.0067);
    expectProjectsLike(fe, 80.0, [&](const std::vector<cv::Point3d>& p, std::vector<cv::Point2d>& px) {
        cv::fisheye::projectPoints(p, px, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), kOf(fe), D);
    });
    const ft::Camera pe = ft::readOpenCVCalibration(path, "perspective").at(0);
    EXPECT_EQ(pe.model(), ft::MODEL_OPENCV);
    expectProjectsLike(pe, 30.0, [&](const std::vector<cv::Point3d>& p, std::vector<cv::Point2d>& px) {
        cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), kOf(pe), D, px);
    });
    expectThrowMentioningAll([&] { ft::readOpenCVCalibration(path, "kb4"); }, {"lens 'kb4' is not"});
}

TEST(RigFiles, OpencvFisheyeModelKeyDecidesAndContradictingLensIsRefused) {
    const TempFile f(".yml", yamlCalibration(kTutorialK, "distortion_coefficients", "-0.0055, 0.0412, -0.0387, 0.0067",
                                             "fisheye_model: 1\n"));
    EXPECT_EQ(ft::readCameras(f.path).at(0).model(), ft::MODEL_OPENCV_FISHEYE);
    expectThrowMentioningAll([&] { ft::readOpenCVCalibration(f.path, "perspective"); },
                             {f.path, "lens 'perspective' was asked for, but the file says fisheye_model: 1"});
    const TempFile g(".yml", yamlCalibration(kTutorialK, "distortion_coefficients", "0.1, 0.01, 0, 0, 0.001",
                                             "fisheye_model: 1\n"));
    expectThrowMentioningAll([&] { ft::readCameras(g.path); },
                             {g.path, "holds 5 values; a cv::fisheye calibration has 4 (k1, k2, k3, k4)"});
}

TEST(RigFiles, OpencvThinPrismAndTiltTermsAreReadWhenZeroAndRefusedByNameOtherwise) {
    const std::string base = "0.12, -0.34, 0.0011, -0.0007, 0.09, 0.21, -0.15, 0.3";
    const TempFile zeros(".yml", yamlCalibration(kTutorialK, "distortion_coefficients", base + ", 0, 0, 0, 0, 0, 0"));
    const ft::Camera c = ft::readCameras(zeros.path).at(0);
    EXPECT_EQ(c.model(), ft::MODEL_FULL_OPENCV);
    EXPECT_EQ(c.params()[11], 0.3);
    const TempFile prism(".yml", yamlCalibration(kTutorialK, "distortion_coefficients", base + ", 0, 0.002, 0, 0"));
    expectThrowMentioningAll([&] { ft::readCameras(prism.path); },
                             {prism.path, "the thin-prism term s2 = 0.002", "stop at k6", "CALIB_FIX_S1_S2_S3_S4"});
    const TempFile tilt(".yml", yamlCalibration(kTutorialK, "distortion_coefficients", base + ", 0, 0, 0, 0, 0, -0.01"));
    expectThrowMentioningAll([&] { ft::readCameras(tilt.path); },
                             {tilt.path, "the tilt term tauY = -0.01", "CALIB_FIX_TAUX_TAUY"});
}

TEST(RigFiles, OpencvOtherCoefficientCountsAndSkewAreRefused) {
    const TempFile six(".yml", yamlCalibration(kTutorialK, "distortion_coefficients", "0.1, 0.01, 0, 0, 0.001, 0.2"));
    expectThrowMentioningAll([&] { ft::readCameras(six.path); },
                             {six.path, "holds 6 values; cv::calibrateCamera writes 4, 5, 8, 12 or 14"});
    const TempFile skew(".yml", yamlCalibration("600, 0.5, 320, 0, 600, 240, 0, 0, 1", "distortion_coefficients",
                                                "0.1, 0.01, 0, 0, 0.001"));
    expectThrowMentioningAll([&] { ft::readCameras(skew.path); }, {skew.path, "has a skew K[0][1] = 0.5"});
}

TEST(RigFiles, XmlThatIsNoCalibrationSaysSoBeforeWhy) {
    const TempFile f(".xml",
                     "<?xml version=\"1.0\"?>\n<opencv_storage>\n<camera><name>left</name></camera>\n"
                     "<camera><name>right</name></camera>\n</opencv_storage>\n");
    expectThrowMentioningAll([&] { ft::readCameras(f.path); },
                             {f.path, "not an OpenCV / cv::omnidir calibration (duplicate key 'camera')",
                              "one camera_matrix"});
    const TempFile g(".xml", "<?xml version=\"1.0\"?>\n<opencv_storage>\n<camera>left</camera>\n</opencv_storage>\n");
    expectThrowMentioningAll([&] { ft::readCameras(g.path); },
                             {g.path, "not an OpenCV / cv::omnidir calibration: it has none of the keys camera_matrix"});
}

// ------------------------------------------------------------------ COLMAP cameras.bin

namespace {

// COLMAP's cameras.bin layout: u64 count; per camera u32 id, i32 model id, u64 width, u64 height, f64 params.
struct BinCamera {
    uint32_t id;
    int32_t model;
    uint64_t width, height;
    std::vector<double> params;
};

std::string camerasBin(const std::vector<BinCamera>& cams, uint64_t count) {
    std::string b;
    const auto put = [&](const void* p, size_t n) { b.append(static_cast<const char*>(p), n); };
    put(&count, 8);
    for (const BinCamera& c : cams) {
        put(&c.id, 4), put(&c.model, 4), put(&c.width, 8), put(&c.height, 8);
        put(c.params.data(), 8 * c.params.size());
    }
    return b;
}

// COLMAP's documentation (doc/format.rst, cameras.txt) lists these two cameras; a fisheye one is added.
const std::vector<BinCamera> kDocCameras = {
    {1, 2, 3072, 2304, {2559.81, 1536, 1152, -0.0204997}},
    {2, 1, 3072, 2304, {2560.56, 2560.56, 1536, 1152}},
    {7, 5, 1280, 800, {285.72, 286.05, 642.81, 399.13, -0.0055, 0.0412, -0.0387, 0.0067}}};
const char* kDocCamerasTxt =
    "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
    "1 SIMPLE_RADIAL 3072 2304 2559.81 1536 1152 -0.0204997\n2 PINHOLE 3072 2304 2560.56 2560.56 1536 1152\n"
    "7 OPENCV_FISHEYE 1280 800 285.72 286.05 642.81 399.13 -0.0055 0.0412 -0.0387 0.0067\n";

}  // namespace

TEST(RigFiles, ColmapCamerasBinReadsAsTheSameCamerasAsItsText) {
    const TempFile bin(".bin", camerasBin(kDocCameras, 3)), txt(".txt", kDocCamerasTxt);
    EXPECT_EQ(ft::detectCalibrationFormat(bin.path), "colmap");
    const std::map<int64, ft::Camera> b = ft::readColmapCameras(bin.path), t = ft::readColmapCameras(txt.path);
    ASSERT_EQ(b.size(), 3u);
    for (const auto& kv : t) {
        ASSERT_EQ(b.count(kv.first), 1u) << kv.first;
        EXPECT_EQ(b.at(kv.first).model(), kv.second.model());
        EXPECT_EQ(b.at(kv.first).params(), kv.second.params());
        EXPECT_EQ(b.at(kv.first).imageSize, kv.second.imageSize);
    }
    // COLMAP's SIMPLE_RADIAL f, cx, cy, k with the half-pixel shift of the centre.
    EXPECT_EQ(b.at(1).model(), ft::MODEL_SIMPLE_RADIAL);
    EXPECT_EQ(b.at(1).params(), (std::vector<double>{2559.81, 1535.5, 1151.5, -0.0204997}));
    EXPECT_EQ(b.at(1).imageSize, cv::Size(3072, 2304));
    // The file's name plays no part: the same bytes named .txt read the same.
    const TempFile renamed(".txt", camerasBin(kDocCameras, 3));
    EXPECT_EQ(ft::readColmapCameras(renamed.path).at(7).params(), b.at(7).params());
    EXPECT_EQ(ft::readCameras(bin.path).size(), 3u);
}

TEST(RigFiles, ColmapCamerasBinTruncatedOversizedOrUnknownModelIsRefusedSayingWhere) {
    const std::string full = camerasBin(kDocCameras, 3);
    {
        const TempFile f(".bin", full.substr(0, full.size() - 5));
        expectThrowMentioningAll([&] { ft::readColmapCameras(f.path); },
                                 {f.path, "cameras.bin truncated: camera record 2 (OPENCV_FISHEYE PARAMS) needs 8 bytes"});
    }
    {
        const TempFile f(".bin", full + std::string(3, '\0'));
        expectThrowMentioningAll([&] { ft::readColmapCameras(f.path); }, {f.path, "3 bytes after its last camera record"});
    }
    {
        const TempFile f(".bin", camerasBin(kDocCameras, 1u << 30));
        expectThrowMentioningAll([&] { ft::readColmapCameras(f.path); },
                                 {f.path, "cameras.bin says 1073741824 cameras, which need at least"});
    }
    {
        std::vector<BinCamera> thin = {{3, 10, 640, 480, std::vector<double>(12, 0.0)}};
        const TempFile f(".bin", camerasBin(thin, 1));
        expectThrowMentioningAll([&] { ft::readColmapCameras(f.path); },
                                 {f.path, "camera record 0 (camera 3): MODEL_ID 10 (THIN_PRISM_FISHEYE) has no exact counterpart"});
        std::vector<BinCamera> unknown = {{3, 99, 640, 480, {}}};
        const TempFile g(".bin", camerasBin(unknown, 1));
        expectThrowMentioningAll([&] { ft::readColmapCameras(g.path); }, {g.path, "MODEL_ID 99 is not a COLMAP camera model"});
    }
    {
        std::vector<BinCamera> twice = {kDocCameras[1], kDocCameras[1]};
        const TempFile f(".bin", camerasBin(twice, 2));
        expectThrowMentioningAll([&] { ft::readColmapCameras(f.path); }, {f.path, "camera record 1 (camera 2): CAMERA_ID 2 occurs twice"});
    }
    {
        // NUL bytes that are no cameras.bin, in a file not named .bin.
        const TempFile f(".txt", std::string("1 PINHOLE\0 640", 14));
        expectThrowMentioningAll([&] { ft::readColmapCameras(f.path); },
                                 {f.path, "contains NUL bytes, and is neither a cameras.txt nor a COLMAP cameras.bin"});
    }
}

// ------------------------------------------------------------------ VINS-Fusion top-level config

namespace {

std::string bodyT(int k, const char* rows) {
    std::string d = rows;
    return cv::format("body_T_cam%d: !!opencv-matrix\n   rows: 4\n   cols: 4\n   dt: d\n   data: [", k) + d + "]\n";
}

// VINS-Fusion's config/euroc/euroc_stereo_imu_config.yaml layout; its body_T_cam0/1 are EuRoC's T_BS.
const char* kEurocBodyTCam0 =
    "0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247, "
    "0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0, 0, 0, 1";
const char* kEurocBodyTCam1 =
    "0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556, 0.999598781151, 0.0130119051815, "
    "0.0251588363115, 0.0453689425024, -0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038, 0, 0, 0, 1";
const char* kMei =
    "%YAML:1.0\n---\nmodel_type: MEI\ncamera_name: camera\nimage_width: 752\nimage_height: 480\n"
    "mirror_parameters:\n   xi: 1.9926618269451453\ndistortion_parameters:\n   k1: -0.0399258932468764\n"
    "   k2: 0.15160828121223818\n   p1: 0.00017756967825777937\n   p2: -4.0931856300095627e-04\n"
    "projection_parameters:\n   gamma1: 1.0146539021355498e+03\n   gamma2: 1.0146539021355498e+03\n"
    "   u0: 3.6704997233024072e+02\n   v0: 2.4906911467542183e+02\n";

struct VinsFolder {
    std::filesystem::path dir;
    explicit VinsFolder(const std::string& config) {
        dir = std::filesystem::path(cv::tempfile()) += "_vins";
        std::filesystem::create_directories(dir);
        std::ofstream(dir / "cam0_mei.yaml") << kMei;
        std::ofstream(dir / "cam1_mei.yaml") << kMei;
        std::ofstream(dir / "config.yaml") << config;
    }
    ~VinsFolder() { std::filesystem::remove_all(dir); }
    std::string config() const { return (dir / "config.yaml").string(); }
};

std::string vinsConfig(const std::string& cam1Name = "cam1_mei.yaml", bool withPose1 = true) {
    return std::string("%YAML:1.0\n\nimu: 1\nnum_of_cam: 2\nimu_topic: \"/imu0\"\nimage0_topic: \"/cam0/image_raw\"\n"
                       "cam0_calib: \"cam0_mei.yaml\"\ncam1_calib: \"") +
           cam1Name + "\"\nimage_width: 752\nimage_height: 480\nestimate_extrinsic: 0\n" + bodyT(0, kEurocBodyTCam0) +
           (withPose1 ? bodyT(1, kEurocBodyTCam1) : "");
}

}  // namespace

TEST(RigFiles, VinsFusionConfigFollowsItsCameraFilesAndBuildsTheStereoRig) {
    const VinsFolder v(vinsConfig());
    EXPECT_EQ(ft::detectCalibrationFormat(v.config()), "vins");
    const std::vector<ft::Camera> cams = ft::readCameras(v.config());
    ASSERT_EQ(cams.size(), 2u);
    EXPECT_EQ(cams[1].model(), ft::MODEL_UNIFIED);
    EXPECT_DOUBLE_EQ(cams[1].xi(), 1.9926618269451453);
    EXPECT_EQ(cams[0].imageSize, cv::Size(752, 480));
    EXPECT_LE(cv::norm(poseOf(cams[0]) - cv::Matx44d::eye(), cv::NORM_INF), 1e-12);
    EXPECT_LE(cv::norm(poseOf(cams[1]).inv() - kOrbSlam3EurocTc1c2, cv::NORM_INF), 1e-6) << poseOf(cams[1]).inv();
    // Passed where a camera file is expected, the config says what it is and which file to pass.
    expectThrowMentioningAll([&] { ft::readCamodocalCamera(v.config()); },
                             {v.config(), "is a VINS-Fusion config", "cam0_calib 'cam0_mei.yaml'", "readVinsFusionConfig"});
}

TEST(RigFiles, VinsFusionConfigRefusesFilesOutsideItsFolderAndMissingPoses) {
    {
        const VinsFolder v(vinsConfig("../cam1_mei.yaml"));
        expectThrowMentioningAll([&] { ft::readVinsFusionConfig(v.config()); },
                                 {v.config(), "cam1_calib '../cam1_mei.yaml' must name a camera file inside the config's folder"});
    }
    {
        const VinsFolder v(vinsConfig("cam7.yaml"));
        expectThrowMentioningAll([&] { ft::readVinsFusionConfig(v.config()); },
                                 {v.config(), "cam1_calib 'cam7.yaml': readCamodocalCamera:", "cam7.yaml: cannot open the file"});
    }
    {
        const VinsFolder v(vinsConfig("cam1_mei.yaml", false));
        expectThrowMentioningAll([&] { ft::readVinsFusionConfig(v.config()); },
                                 {v.config(), "missing key 'body_T_cam1'"});
    }
}
