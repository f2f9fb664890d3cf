// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Calibration readers, one case per format and model: a file written in the tool's own layout
// gives a camera of the expected model that projects like the tool's formula (written here from
// each tool's definition, independently of src/models), plus cv::omnidir / cv::projectPoints as
// outside anchors. COLMAP cases compare with COLMAP's convention shifted by -0.5.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>

#include "opencv2/fisheyetri.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"
#include "test_util.hpp"

namespace ft = cv::fisheyetri;

namespace {

using Projector = std::function<cv::Vec2d(const cv::Vec3d&)>;

struct F {
    double fx, fy, cx, cy;
    cv::Vec2d px(double mx, double my) const { return cv::Vec2d(fx * mx + cx, fy * my + cy); }
};

// OpenCV's radial-tangential (rational) distortion on the z = 1 plane.
cv::Vec2d radtan(const F& f, const std::vector<double>& k, const cv::Vec3d& X) {
    std::vector<double> c(k);
    c.resize(8, 0.0);  // k1 k2 p1 p2 k3 k4 k5 k6
    const double x = X[0] / X[2], y = X[1] / X[2], r2 = x * x + y * y;
    const double radial = (1 + r2 * (c[0] + r2 * (c[1] + r2 * c[4]))) / (1 + r2 * (c[5] + r2 * (c[6] + r2 * c[7])));
    return f.px(x * radial + 2 * c[2] * x * y + c[3] * (r2 + 2 * x * x),
                y * radial + c[2] * (r2 + 2 * y * y) + 2 * c[3] * x * y);
}

// Kannala-Brandt with theta = atan2(r, z).
cv::Vec2d kb4(const F& f, const std::vector<double>& k, const cv::Vec3d& X) {
    const double r = std::hypot(X[0], X[1]);
    if (r == 0.0) return f.px(0, 0);
    const double t = std::atan2(r, X[2]), t2 = t * t;
    const double d = t * (1 + k[0] * t2 + k[1] * t2 * t2 + k[2] * t2 * t2 * t2 + k[3] * t2 * t2 * t2 * t2);
    return f.px(d * X[0] / r, d * X[1] / r);
}

// FOV (Devernay-Faugeras), atan2 form.
cv::Vec2d fov(const F& f, double w, const cv::Vec3d& X) {
    const double ru = std::hypot(X[0], X[1]);
    if (ru == 0.0) return f.px(0, 0);
    const double rd = std::atan2(2 * ru * std::tan(w / 2), X[2]) / w;
    return f.px(rd * X[0] / ru, rd * X[1] / ru);
}

cv::Vec2d eucm(const F& f, double alpha, double beta, const cv::Vec3d& X) {
    const double d = std::sqrt(beta * (X[0] * X[0] + X[1] * X[1]) + X[2] * X[2]);
    const double den = alpha * d + (1 - alpha) * X[2];
    return f.px(X[0] / den, X[1] / den);
}

cv::Vec2d ds(const F& f, double xi, double alpha, const cv::Vec3d& X) {
    const double d1 = cv::norm(X), k = xi * d1 + X[2];
    const double d2 = std::sqrt(X[0] * X[0] + X[1] * X[1] + k * k);
    const double den = alpha * d2 + (1 - alpha) * k;
    return f.px(X[0] / den, X[1] / den);
}

// cv::omnidir::projectPoints (identity pose).
cv::Vec2d omnidir(const F& f, double xi, const std::vector<double>& d, const cv::Vec3d& X) {
    std::vector<cv::Vec3d> in{X};
    std::vector<cv::Vec2d> out;
    const cv::Matx33d K(f.fx, 0, f.cx, 0, f.fy, f.cy, 0, 0, 1);
    cv::omnidir::projectPoints(in, out, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, xi, cv::Vec4d(d[0], d[1], d[2], d[3]));
    return out[0];
}

// COLMAP's EQUIRECTANGULAR in COLMAP's convention (pixel centres at half-integers).
cv::Vec2d colmapEquirect(double w, double h, const cv::Vec3d& X) {
    const double lon = std::atan2(X[0], X[2]), lat = std::atan2(-X[1], std::hypot(X[0], X[2]));
    return cv::Vec2d((lon + CV_PI) * w / (2 * CV_PI), (CV_PI / 2 - lat) * h / CV_PI);
}

// COLMAP's convention -> ours.
Projector shifted(Projector colmap) {
    return [colmap](const cv::Vec3d& X) { return colmap(X) - cv::Vec2d(0.5, 0.5); };
}

enum class Reader { Kalibr, Basalt, Colmap, Camodocal };

struct Case {
    const char* name;
    Reader reader;
    std::string text;
    ft::CameraModel model;
    cv::Size size;
    double maxAngleDeg;  // sample rays up to this angle off the axis (within each model's range)
    Projector expected;
};

std::string kalibr(const std::string& model, const std::string& intr, const std::string& dist, const std::string& coeffs) {
    return "cam0:\n  camera_model: " + model + "\n  intrinsics: " + intr + "\n  distortion_model: " + dist +
           (coeffs.empty() ? "" : "\n  distortion_coeffs: " + coeffs) + "\n  resolution: [752, 480]\n  rostopic: /cam0/image_raw\n";
}

std::string basalt(const std::string& type, const std::string& intr) {
    return R"({"value0": {"T_imu_cam": [{"px": 0.0, "py": 0.0, "pz": 0.0, "qx": 0.0, "qy": 0.0, "qz": 0.0, "qw": 1.0}],)"
           R"( "intrinsics": [{"camera_type": ")" + type + R"(", "intrinsics": {)" + intr + R"(}}], "resolution": [[752, 480]],)"
           R"( "vignette": [], "calib_accel_bias": [0, 0, 0, 0, 0, 0, 0, 0, 0], "calib_gyro_bias": [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}})";
}

std::string colmap(const std::string& line) {
    return "# Camera list with one line of data per camera:\n#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
           "# Number of cameras: 1\n" + line + "\n";
}

std::string camodocal(const std::string& body) {
    return "%YAML:1.0\n---\n" + body;
}

const F kF{460.5, 459.25, 370.75, 250.25};
const F kColmapF{460.5, 459.25, 371.25, 250.75};  // kF in COLMAP's convention (+0.5)

std::vector<Case> cases() {
    const std::vector<double> rt{-0.28, 0.07, 0.0002, -0.0003}, kb{-0.0117, 0.0212, -0.0221, 0.0088};
    const std::string mei =
        "model_type: MEI\ncamera_name: camera\nimage_width: 752\nimage_height: 480\nmirror_parameters:\n   xi: 0.81\n"
        "distortion_parameters:\n   k1: -0.34\n   k2: 0.17\n   p1: -0.00067\n   p2: 0.00072\n"
        "projection_parameters:\n   gamma1: 834.06\n   gamma2: 831.41\n   u0: 374.32\n   v0: 254.22\n";
    const std::string kbCamodocal =
        "model_type: KANNALA_BRANDT\ncamera_name: camera\nimage_width: 752\nimage_height: 480\n"
        "projection_parameters:\n   k2: -0.0117\n   k3: 0.0212\n   k4: -0.0221\n   k5: 0.0088\n   mu: 460.5\n"
        "   mv: 459.25\n   u0: 370.75\n   v0: 250.25\n";
    const std::string pinholeCamodocal =
        "model_type: PINHOLE\ncamera_name: camera\nimage_width: 752\nimage_height: 480\n"
        "distortion_parameters:\n   k1: -0.28\n   k2: 0.07\n   p1: 0.0002\n   p2: -0.0003\n"
        "projection_parameters:\n   fx: 460.5\n   fy: 459.25\n   cx: 370.75\n   cy: 250.25\n";
    const cv::Size S(752, 480);
    return {
        {"kalibr_pinhole_radtan", Reader::Kalibr, kalibr("pinhole", "[460.5, 459.25, 370.75, 250.25]", "radtan", "[-0.28, 0.07, 0.0002, -0.0003]"),
         ft::MODEL_OPENCV, S, 40, [=](const cv::Vec3d& X) { return radtan(kF, rt, X); }},
        {"kalibr_pinhole_equidistant", Reader::Kalibr, kalibr("pinhole", "[460.5, 459.25, 370.75, 250.25]", "equidistant", "[-0.0117, 0.0212, -0.0221, 0.0088]"),
         ft::MODEL_OPENCV_FISHEYE, S, 110, [=](const cv::Vec3d& X) { return kb4(kF, kb, X); }},
        {"kalibr_pinhole_fov", Reader::Kalibr, kalibr("pinhole", "[460.5, 459.25, 370.75, 250.25]", "fov", "[0.925]"),
         ft::MODEL_FOV, S, 120, [=](const cv::Vec3d& X) { return fov(kF, 0.925, X); }},
        {"kalibr_pinhole_none", Reader::Kalibr, kalibr("pinhole", "[460.5, 459.25, 370.75, 250.25]", "none", ""),
         ft::MODEL_PINHOLE, S, 60, [=](const cv::Vec3d& X) { return kF.px(X[0] / X[2], X[1] / X[2]); }},
        {"kalibr_omni_radtan", Reader::Kalibr, kalibr("omni", "[0.81, 834.06, 831.41, 374.32, 254.22]", "radtan", "[-0.34, 0.17, -0.00067, 0.00072]"),
         ft::MODEL_UNIFIED, S, 60, [=](const cv::Vec3d& X) { return omnidir({834.06, 831.41, 374.32, 254.22}, 0.81, {-0.34, 0.17, -0.00067, 0.00072}, X); }},
        {"kalibr_omni_none", Reader::Kalibr, kalibr("omni", "[1.2, 300.0, 301.0, 374.32, 254.22]", "none", ""),
         ft::MODEL_UNIFIED, S, 120, [=](const cv::Vec3d& X) { return omnidir({300.0, 301.0, 374.32, 254.22}, 1.2, {0, 0, 0, 0}, X); }},
        {"kalibr_ds_none", Reader::Kalibr, kalibr("ds", "[-0.172, 0.593, 158.29, 158.27, 254.96, 256.89]", "none", ""),
         ft::MODEL_DOUBLE_SPHERE, S, 118, [=](const cv::Vec3d& X) { return ds({158.29, 158.27, 254.96, 256.89}, -0.172, 0.593, X); }},
        {"kalibr_eucm_none", Reader::Kalibr, kalibr("eucm", "[0.59, 1.127, 460.76, 459.41, 365.89, 249.33]", "none", ""),
         ft::MODEL_EUCM, S, 125, [=](const cv::Vec3d& X) { return eucm({460.76, 459.41, 365.89, 249.33}, 0.59, 1.127, X); }},

        {"basalt_pinhole", Reader::Basalt, basalt("pinhole", R"("fx": 460.5, "fy": 459.25, "cx": 370.75, "cy": 250.25)"),
         ft::MODEL_PINHOLE, S, 60, [=](const cv::Vec3d& X) { return kF.px(X[0] / X[2], X[1] / X[2]); }},
        {"basalt_ucm", Reader::Basalt, basalt("ucm", R"("fx": 460.5, "fy": 459.25, "cx": 370.75, "cy": 250.25, "alpha": 0.629)"),
         ft::MODEL_UCM, S, 125, [=](const cv::Vec3d& X) { return eucm(kF, 0.629, 1.0, X); }},
        {"basalt_eucm", Reader::Basalt, basalt("eucm", R"("fx": 460.5, "fy": 459.25, "cx": 370.75, "cy": 250.25, "alpha": 0.59, "beta": 1.127)"),
         ft::MODEL_EUCM, S, 125, [=](const cv::Vec3d& X) { return eucm(kF, 0.59, 1.127, X); }},
        {"basalt_ds", Reader::Basalt, basalt("ds", R"("fx": 158.29, "fy": 158.27, "cx": 254.96, "cy": 256.89, "xi": -0.172, "alpha": 0.593)"),
         ft::MODEL_DOUBLE_SPHERE, S, 118, [=](const cv::Vec3d& X) { return ds({158.29, 158.27, 254.96, 256.89}, -0.172, 0.593, X); }},
        {"basalt_kb4", Reader::Basalt, basalt("kb4", R"("fx": 460.5, "fy": 459.25, "cx": 370.75, "cy": 250.25, "k1": -0.0117, "k2": 0.0212, "k3": -0.0221, "k4": 0.0088)"),
         ft::MODEL_OPENCV_FISHEYE, S, 110, [=](const cv::Vec3d& X) { return kb4(kF, kb, X); }},
        {"basalt_fov", Reader::Basalt, basalt("fov", R"("fx": 460.5, "fy": 459.25, "cx": 370.75, "cy": 250.25, "w": 0.925)"),
         ft::MODEL_FOV, S, 120, [=](const cv::Vec3d& X) { return fov(kF, 0.925, X); }},

        {"colmap_simple_pinhole", Reader::Colmap, colmap("1 SIMPLE_PINHOLE 752 480 460.5 371.25 250.75"),
         ft::MODEL_SIMPLE_PINHOLE, S, 60, shifted([=](const cv::Vec3d& X) { return cv::Vec2d(460.5 * X[0] / X[2] + 371.25, 460.5 * X[1] / X[2] + 250.75); })},
        {"colmap_pinhole", Reader::Colmap, colmap("1 PINHOLE 752 480 460.5 459.25 371.25 250.75"),
         ft::MODEL_PINHOLE, S, 60, shifted([=](const cv::Vec3d& X) { return kColmapF.px(X[0] / X[2], X[1] / X[2]); })},
        {"colmap_simple_radial", Reader::Colmap, colmap("1 SIMPLE_RADIAL 752 480 460.5 371.25 250.75 -0.12"),
         ft::MODEL_SIMPLE_RADIAL, S, 40, shifted([=](const cv::Vec3d& X) { return radtan({460.5, 460.5, 371.25, 250.75}, {-0.12, 0, 0, 0}, X); })},
        {"colmap_radial", Reader::Colmap, colmap("1 RADIAL 752 480 460.5 371.25 250.75 -0.12 0.02"),
         ft::MODEL_RADIAL, S, 40, shifted([=](const cv::Vec3d& X) { return radtan({460.5, 460.5, 371.25, 250.75}, {-0.12, 0.02, 0, 0}, X); })},
        {"colmap_opencv", Reader::Colmap, colmap("1 OPENCV 752 480 460.5 459.25 371.25 250.75 -0.28 0.07 0.0002 -0.0003"),
         ft::MODEL_OPENCV, S, 40, shifted([=](const cv::Vec3d& X) { return radtan(kColmapF, rt, X); })},
        {"colmap_opencv_fisheye", Reader::Colmap, colmap("1 OPENCV_FISHEYE 752 480 460.5 459.25 371.25 250.75 -0.0117 0.0212 -0.0221 0.0088"),
         ft::MODEL_OPENCV_FISHEYE, S, 85, shifted([=](const cv::Vec3d& X) { return kb4(kColmapF, kb, X); })},
        {"colmap_full_opencv", Reader::Colmap, colmap("1 FULL_OPENCV 752 480 460.5 459.25 371.25 250.75 -0.28 0.07 0.0002 -0.0003 0.01 0.05 0.002 0.001"),
         ft::MODEL_FULL_OPENCV, S, 40, shifted([=](const cv::Vec3d& X) { return radtan(kColmapF, {-0.28, 0.07, 0.0002, -0.0003, 0.01, 0.05, 0.002, 0.001}, X); })},
        {"colmap_fov", Reader::Colmap, colmap("1 FOV 752 480 460.5 459.25 371.25 250.75 0.925"),
         ft::MODEL_FOV, S, 85, shifted([=](const cv::Vec3d& X) {
             const double r = std::hypot(X[0] / X[2], X[1] / X[2]);  // COLMAP: on the z = 1 plane, atan
             const double s = r > 0 ? std::atan(2 * r * std::tan(0.925 / 2)) / (r * 0.925) : 2 * std::tan(0.925 / 2) / 0.925;
             return kColmapF.px(s * X[0] / X[2], s * X[1] / X[2]);
         })},
        {"colmap_simple_radial_fisheye", Reader::Colmap, colmap("1 SIMPLE_RADIAL_FISHEYE 752 480 460.5 371.25 250.75 -0.02"),
         ft::MODEL_OPENCV_FISHEYE, S, 85, shifted([=](const cv::Vec3d& X) { return kb4({460.5, 460.5, 371.25, 250.75}, {-0.02, 0, 0, 0}, X); })},
        {"colmap_radial_fisheye", Reader::Colmap, colmap("1 RADIAL_FISHEYE 752 480 460.5 371.25 250.75 -0.02 0.003"),
         ft::MODEL_OPENCV_FISHEYE, S, 85, shifted([=](const cv::Vec3d& X) { return kb4({460.5, 460.5, 371.25, 250.75}, {-0.02, 0.003, 0, 0}, X); })},
        {"colmap_simple_fisheye", Reader::Colmap, colmap("1 SIMPLE_FISHEYE 752 480 460.5 371.25 250.75"),
         ft::MODEL_OPENCV_FISHEYE, S, 85, shifted([=](const cv::Vec3d& X) { return kb4({460.5, 460.5, 371.25, 250.75}, {0, 0, 0, 0}, X); })},
        {"colmap_fisheye", Reader::Colmap, colmap("1 FISHEYE 752 480 460.5 459.25 371.25 250.75"),
         ft::MODEL_OPENCV_FISHEYE, S, 85, shifted([=](const cv::Vec3d& X) { return kb4(kColmapF, {0, 0, 0, 0}, X); })},
        {"colmap_eucm", Reader::Colmap, colmap("16 EUCM 752 480 460.5 459.25 371.25 250.75 0.59 1.127"),
         ft::MODEL_EUCM, S, 85, shifted([=](const cv::Vec3d& X) { return eucm(kColmapF, 0.59, 1.127, X); })},
        {"colmap_equirectangular", Reader::Colmap, colmap("3 EQUIRECTANGULAR 2048 1024 2048 1024"),
         ft::MODEL_EQUIRECTANGULAR, cv::Size(2048, 1024), 175, shifted([=](const cv::Vec3d& X) { return colmapEquirect(2048, 1024, X); })},

        {"camodocal_mei", Reader::Camodocal, camodocal(mei), ft::MODEL_UNIFIED, S, 60,
         [=](const cv::Vec3d& X) { return omnidir({834.06, 831.41, 374.32, 254.22}, 0.81, {-0.34, 0.17, -0.00067, 0.00072}, X); }},
        {"camodocal_kannala_brandt", Reader::Camodocal, camodocal(kbCamodocal), ft::MODEL_OPENCV_FISHEYE, S, 110,
         [=](const cv::Vec3d& X) { return kb4(kF, kb, X); }},
        {"camodocal_pinhole", Reader::Camodocal, camodocal(pinholeCamodocal), ft::MODEL_OPENCV, S, 40,
         [=](const cv::Vec3d& X) { return radtan(kF, rt, X); }},
    };
}

const std::vector<Case>& allCases() {
    static const std::vector<Case> c = cases();
    return c;
}

std::string writeTemp(const char* ext, const std::string& text) {
    const std::string path = cv::tempfile(ext);
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

ft::Camera readCase(const Case& c) {
    const char* ext = c.reader == Reader::Basalt ? ".json" : c.reader == Reader::Colmap ? ".txt" : ".yaml";
    const std::string path = writeTemp(ext, c.text);
    std::vector<ft::Camera> cams;
    switch (c.reader) {
        case Reader::Kalibr: cams = ft::readKalibrCamchain(path); break;
        case Reader::Basalt: cams = ft::readBasaltCalibration(path); break;
        case Reader::Colmap:
            for (const auto& kv : ft::readColmapCameras(path)) cams.push_back(kv.second);
            break;
        case Reader::Camodocal: cams.push_back(ft::readCamodocalCamera(path)); break;
    }
    // The dispatcher recognizes the format and gives the same camera.
    const std::vector<ft::Camera> viaDispatcher = ft::readCameras(path);
    std::remove(path.c_str());
    EXPECT_EQ(cams.size(), 1u);
    EXPECT_EQ(viaDispatcher.size(), 1u);
    if (!viaDispatcher.empty()) EXPECT_EQ(viaDispatcher[0].params(), cams.at(0).params());
    return cams.at(0);
}

class ReaderCase : public ::testing::TestWithParam<size_t> {};

}  // namespace

TEST_P(ReaderCase, FileInTheToolsLayoutProjectsLikeTheToolsFormula) {
    const Case& c = allCases()[GetParam()];
    const ft::Camera cam = readCase(c);
    EXPECT_EQ(cam.model(), c.model) << ft::modelToString(cam.model());
    EXPECT_EQ(cam.imageSize, c.size);
    ASSERT_LT(c.maxAngleDeg * CV_PI / 180.0, cam.maxRayAngle()) << "the case samples beyond the model's range";
    int checked = 0;
    for (double deg = 0.0; deg <= c.maxAngleDeg + 1e-9; deg += c.maxAngleDeg / 8)
        for (double phi : {0.3, 1.9, 2.8, 4.4, 5.9}) {
            const double th = deg * CV_PI / 180.0;
            const cv::Vec3d X = 2.5 * cv::Vec3d(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi), std::cos(th));
            cv::Vec2d got;
            ASSERT_EQ(cam.projectCam(X, got), ft::LIFT_OK) << c.name << " at " << deg << " deg";
            const cv::Vec2d want = c.expected(X);
            EXPECT_LE(cv::norm(got - want), 1e-9 * (1.0 + cv::norm(want))) << c.name << " at " << deg << " deg: " << got << " vs " << want;
            ++checked;
        }
    EXPECT_EQ(checked, 45);
}

INSTANTIATE_TEST_SUITE_P(Readers, ReaderCase, ::testing::Range<size_t>(0, allCases().size()),
                         [](const ::testing::TestParamInfo<size_t>& info) { return std::string(allCases()[info.param].name); });

// ------------------------------------------------------------------ errors name the file and the key

namespace {
using fisheyetri_test::expectThrowMentioningAll;

template <class Read>
void expectFileError(const char* ext, const std::string& text, Read read, std::vector<std::string> needles) {
    const std::string path = writeTemp(ext, text);
    needles.push_back(path);
    expectThrowMentioningAll([&] { read(path); }, needles);
    std::remove(path.c_str());
}
}  // namespace

TEST(Readers, KalibrUnknownModelOrPairNamesTheFileAndKey) {
    const auto read = [](const std::string& p) { return ft::readKalibrCamchain(p); };
    expectFileError(".yaml", kalibr("scaramuzza", "[1, 2, 3, 4]", "none", ""), read, {"cam0", "camera_model 'scaramuzza'"});
    expectFileError(".yaml", kalibr("ds", "[-0.1, 0.6, 300, 300, 376, 240]", "radtan", "[0, 0, 0, 0]"), read,
                    {"cam0", "camera_model 'ds' with distortion_model 'radtan'", "not a Kalibr model"});
    expectFileError(".yaml", kalibr("omni", "[0.8, 300, 300, 376, 240]", "equidistant", "[0, 0, 0, 0]"), read,
                    {"cam0", "'omni' with distortion_model 'equidistant'"});
    expectFileError(".yaml", kalibr("pinhole", "[300, 300, 376, 240]", "division", "[0.1]"), read,
                    {"cam0", "distortion_model 'division'"});
    expectFileError(".yaml", kalibr("ds", "[0.6, 300, 300, 376, 240]", "none", ""), read,
                    {"cam0.intrinsics", "[xi, alpha, fu, fv, pu, pv]"});
    expectFileError(".yaml", kalibr("pinhole", "[300, 300, 376, 240]", "equidistant", "[0.1, 0.2]"), read,
                    {"cam0.distortion_coeffs", "[k1, k2, k3, k4]"});
    expectFileError(".yaml", kalibr("eucm", "[0.6, -1.0, 300, 300, 376, 240]", "none", ""), read,
                    {"cam0: invalid camera", "EUCM parameter beta"});
}

TEST(Readers, BasaltUnknownTypeOrMissingParameterNamesTheFileAndKey) {
    const auto read = [](const std::string& p) { return ft::readBasaltCalibration(p); };
    expectFileError(".json", basalt("bal", R"("fx": 1, "fy": 1, "cx": 0, "cy": 0)"), read,
                    {"value0.intrinsics[0].camera_type", "'bal'"});
    expectFileError(".json", basalt("kb4", R"("fx": 300, "fy": 300, "cx": 376, "cy": 240, "k1": 0, "k2": 0, "k3": 0)"), read,
                    {"value0.intrinsics[0].intrinsics: missing key 'k4'"});
    expectFileError(".json", basalt("ds", R"("fx": 300, "fy": 300, "cx": 376, "cy": 240, "xi": 1.5, "alpha": 0.5)"), read,
                    {"camera 0 ('ds'): invalid camera", "DOUBLE_SPHERE parameter xi = 1.5"});
    expectFileError(".json", basalt("fov", R"("fx": 300, "fy": 300, "cx": 376, "cy": 240, "w": "wide")"), read,
                    {"value0.intrinsics[0].intrinsics.w is not a number"});
}

TEST(Readers, ColmapMalformedLineNamesTheFileLineAndField) {
    const auto read = [](const std::string& p) { return ft::readColmapCameras(p); };
    expectFileError(".txt", colmap("1 FOO 752 480 1 2 3"), read, {"line 4 (camera 1)", "MODEL 'FOO'", "not a COLMAP camera model"});
    expectFileError(".txt", colmap("1 THIN_PRISM_FISHEYE 752 480 1 1 1 1 0 0 0 0 0 0 0 0"), read,
                    {"MODEL 'THIN_PRISM_FISHEYE'", "no exact counterpart"});
    expectFileError(".txt", colmap("1 PINHOLE 752 480 460 460 376"), read, {"PARAMS: a PINHOLE camera has 4 parameters, got 3"});
    expectFileError(".txt", colmap("1 PINHOLE 752 480 460 460 abc 240"), read, {"PARAMS[2] 'abc' is not a finite number"});
    expectFileError(".txt", colmap("1 PINHOLE 752 480 460 460 376 nan"), read, {"PARAMS[3] 'nan' is not a finite number"});
    expectFileError(".txt", colmap("1 PINHOLE -752 480 460 460 376 240"), read, {"WIDTH and HEIGHT"});
    expectFileError(".txt", colmap("x PINHOLE 752 480 460 460 376 240"), read, {"line 4", "CAMERA_ID 'x'"});
    expectFileError(".txt", colmap("1 PINHOLE 752 480 460 460 376 240\n1 PINHOLE 752 480 460 460 376 240"), read,
                    {"line 5 (camera 1)", "CAMERA_ID 1 occurs twice"});
    expectFileError(".txt", colmap("1 PINHOLE 752 480 0 460 376 240"), read, {"line 4 (camera 1): invalid camera", "fx = 0"});
    expectFileError(".txt", colmap("1 PINHOLE"), read, {"line 4", "expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]"});
    expectFileError(".txt", colmap("# no camera"), read, {"has no camera line"});
}

TEST(Readers, CamodocalUnknownModelOrMissingKeyNamesTheFileAndKey) {
    const auto read = [](const std::string& p) { return ft::readCamodocalCamera(p); };
    expectFileError(".yaml", camodocal("model_type: SCARAMUZZA\ncamera_name: c\n"), read, {"model_type 'SCARAMUZZA'"});
    expectFileError(".yaml", camodocal("camera_name: c\nimage_width: 752\n"), read, {"missing key 'model_type'"});
    expectFileError(".yaml",
                    camodocal("model_type: MEI\ndistortion_parameters:\n   k1: 0\n   k2: 0\n   p1: 0\n   p2: 0\n"
                              "projection_parameters:\n   gamma1: 1\n   gamma2: 1\n   u0: 1\n   v0: 1\n"),
                    read, {"missing key 'mirror_parameters'"});
    expectFileError(".yaml",
                    camodocal("model_type: KANNALA_BRANDT\nprojection_parameters:\n   k2: 0\n   k3: 0\n   k4: 0\n   k5: 0\n"
                              "   mu: 300\n   mv: 300\n   v0: 240\n"),
                    read, {"projection_parameters: missing key 'u0'"});
    expectFileError(".yaml",
                    camodocal("model_type: MEI\nmirror_parameters:\n   xi: -0.5\ndistortion_parameters:\n   k1: 0\n   k2: 0\n"
                              "   p1: 0\n   p2: 0\nprojection_parameters:\n   gamma1: 1\n   gamma2: 1\n   u0: 1\n   v0: 1\n"),
                    read, {"invalid camera", "xi"});
}

TEST(Readers, DispatcherRefusesAFileOfNoKnownFormat) {
    expectFileError(".txt", "hello: world\n", [](const std::string& p) { return ft::readCameras(p); },
                    {"readCameras", "cannot tell the calibration format"});
    expectFileError(".txt", "  \n\n", [](const std::string& p) { return ft::readCameras(p); }, {"readCameras", "is empty"});
}

// ------------------------------------------------------------------ COLMAP pixel convention

TEST(Readers, ColmapCamerasAreKeyedByCameraIdInAscendingOrder) {
    const std::string path = writeTemp(".txt", colmap("7 PINHOLE 752 480 460 461 376 240\n2 SIMPLE_PINHOLE 640 480 500 320 240"));
    const std::map<int64, ft::Camera> cams = ft::readColmapCameras(path);
    const std::vector<ft::Camera> viaDispatcher = ft::readCameras(path);
    std::remove(path.c_str());
    ASSERT_EQ(cams.size(), 2u);
    EXPECT_EQ(cams.begin()->first, 2);
    EXPECT_EQ(cams.rbegin()->first, 7);
    EXPECT_EQ(cams.at(2).params(), (std::vector<double>{500, 319.5, 239.5}));
    EXPECT_EQ(cams.at(7).params(), (std::vector<double>{460, 461, 375.5, 239.5}));
    EXPECT_EQ(cams.at(7).imageSize, cv::Size(752, 480));
    ASSERT_EQ(viaDispatcher.size(), 2u);
    EXPECT_EQ(viaDispatcher[0].model(), ft::MODEL_SIMPLE_PINHOLE);
    EXPECT_EQ(viaDispatcher[1].model(), ft::MODEL_PINHOLE);
}

TEST(Readers, ColmapObservationsShiftedByHalfAPixelLiftToTheRaysColmapProjected) {
    // COLMAP projects X to (x, y) in its convention; colmapToOpenCVPixels moves the observation to
    // ours, and our camera read from the same cameras.txt lifts it back to X's direction.
    // A 1600 x 1600 image, so that rays up to 85 degrees fall inside it.
    const std::string path =
        writeTemp(".txt", colmap("1 OPENCV_FISHEYE 1600 1600 460.5 459.25 800.5 800.5 -0.0117 0.0212 -0.0221 0.0088"));
    const F colmapF{460.5, 459.25, 800.5, 800.5};
    const ft::Camera cam = ft::readColmapCameras(path).at(1);
    std::remove(path.c_str());
    std::vector<cv::Point2d> colmapPixels;
    std::vector<cv::Vec3d> rays;
    for (double deg : {0.0, 20.0, 45.0, 70.0, 85.0})
        for (double phi : {0.5, 2.0, 4.0}) {
            const double th = deg * CV_PI / 180;
            rays.emplace_back(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi), std::cos(th));
            colmapPixels.emplace_back(kb4(colmapF, {-0.0117, 0.0212, -0.0221, 0.0088}, rays.back()));
        }
    std::vector<cv::Point2d> ours;
    ft::colmapToOpenCVPixels(colmapPixels, ours);
    ASSERT_EQ(ours.size(), colmapPixels.size());
    EXPECT_EQ(ours[1], colmapPixels[1] - cv::Point2d(0.5, 0.5));
    cv::Mat bearings, status;
    ft::liftPoints(ours, cam, bearings, status);
    for (size_t i = 0; i < rays.size(); ++i) {
        EXPECT_EQ(status.at<int>(static_cast<int>(i)), ft::LIFT_OK);
        EXPECT_LE(cv::norm(bearings.at<cv::Vec3d>(static_cast<int>(i)) - rays[i]), 1e-12) << i;
    }
    // Without the shift the rays are off by half a pixel's angle, far above the round-off.
    ft::liftPoints(colmapPixels, cam, bearings);
    EXPECT_GT(cv::norm(bearings.at<cv::Vec3d>(3) - rays[3]), 1e-4);
}

TEST(Readers, ColmapToOpenCVPixelsKeepsShapeAndTypeAndRefusesOthers) {
    cv::Mat a = (cv::Mat_<float>(2, 2) << 1.5f, 2.5f, 10.f, 0.5f), b;
    ft::colmapToOpenCVPixels(a, b);
    EXPECT_EQ(b.type(), CV_32F);
    EXPECT_EQ(b.size(), a.size());
    EXPECT_EQ(b.at<float>(0, 0), 1.0f);
    EXPECT_EQ(b.at<float>(1, 1), 0.0f);
    expectThrowMentioningAll([] { cv::Mat o; ft::colmapToOpenCVPixels(cv::Mat::zeros(3, 3, CV_64F), o); },
                             {"colmapToOpenCVPixels", "(N, 2)"});
    expectThrowMentioningAll([] { cv::Mat o; ft::colmapToOpenCVPixels(cv::Mat::zeros(3, 2, CV_32S), o); },
                             {"colmapToOpenCVPixels", "CV_32F or CV_64F"});
}

// ------------------------------------------------------------------ the calibration presets

namespace {
// basalt's real calibrations are shipped under test/data (BSD-3-Clause, NOTICE.md); the VINS-Fusion
// MEI files (GPL-3.0) are not, and are read from ../shared/data beside the repository when present.
std::string shipped(const std::string& name) { return std::string(FISHEYETRI_TEST_DATA_DIR) + "/" + name; }
std::string preset(const std::string& name) { return std::string(FISHEYETRI_SHARED_PRESETS_DIR) + "/" + name; }
bool presetsPresent() { return std::ifstream(preset("PROVENANCE.txt")).good(); }

void expectTheImageCentreRoundTrips(const ft::Camera& c, const std::string& file) {
    const cv::Vec2d centre(0.5 * c.imageSize.width, 0.5 * c.imageSize.height);
    cv::Vec3d b;
    ASSERT_EQ(c.liftPixel(centre, b), ft::LIFT_OK) << file;
    cv::Vec2d back;
    ASSERT_EQ(c.projectCam(b, back), ft::LIFT_OK) << file;
    EXPECT_LE(cv::norm(back - centre), 1e-9) << file;
}
}  // namespace

// (Their projections and lifts over the whole image against basalt's formulas:
// test/python/test_calibration_py.py test_every_real_basalt_preset_projects_and_lifts_by_basalts_formula_over_the_image.)
TEST(Readers, EveryShippedBasaltPresetReadsAsItsModel) {
    const struct {
        const char* file;
        ft::CameraModel model;
    } presets[] = {
        {"euroc_ds_calib.json", ft::MODEL_DOUBLE_SPHERE}, {"tumvi_512_ds_calib.json", ft::MODEL_DOUBLE_SPHERE},
        {"euroc_eucm_calib.json", ft::MODEL_EUCM},        {"tumvi_512_eucm_calib.json", ft::MODEL_EUCM},
        {"t265_kb4_calib.json", ft::MODEL_OPENCV_FISHEYE},
    };
    for (const auto& p : presets) {
        const std::vector<ft::Camera> cams = ft::readCameras(shipped(p.file));
        ASSERT_EQ(cams.size(), 2u) << p.file;
        for (const ft::Camera& c : cams) {
            EXPECT_EQ(c.model(), p.model) << p.file;
            EXPECT_GT(c.imageSize.area(), 0) << p.file;
            expectTheImageCentreRoundTrips(c, p.file);
        }
    }
}

TEST(Readers, EveryVinsFusionPresetReadsAsItsModel) {
    if (!presetsPresent()) GTEST_SKIP() << "no ../shared/data/calibration-presets beside the repository (GPL-3.0 files, not shipped)";
    for (const char* file : {"vins_fusion_euroc_cam0_mei.yaml", "vins_fusion_euroc_cam1_mei.yaml"}) {
        const std::vector<ft::Camera> cams = ft::readCameras(preset(file));
        ASSERT_EQ(cams.size(), 1u) << file;
        EXPECT_EQ(cams[0].model(), ft::MODEL_UNIFIED) << file;
        EXPECT_GT(cams[0].imageSize.area(), 0) << file;
        expectTheImageCentreRoundTrips(cams[0], file);
    }
    // The VINS-Fusion MEI file: gamma1 = fx, ..., as camodocal writes them.
    const ft::Camera mei = ft::readCamodocalCamera(preset("vins_fusion_euroc_cam1_mei.yaml"));
    EXPECT_DOUBLE_EQ(mei.xi(), 8.1261505894146113e-01);
    EXPECT_DOUBLE_EQ(mei.K()(0, 0), 8.3406249735437791e+02);
    EXPECT_DOUBLE_EQ(mei.D()[3], 7.2311255846767091e-04);
    EXPECT_EQ(mei.imageSize, cv::Size(752, 480));
}
