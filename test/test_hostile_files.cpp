// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Hostile calibration files: each is a cv::Exception naming the file, never a crash, a hang or
// a memory blow-up. Generic cases run through every reader of kReaders (one line per reader).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;
namespace fs = std::filesystem;

namespace {

struct Reader {
    const char* name;
    const char* extension;
    std::function<std::vector<ft::Camera>(const std::string&)> read;
    const char* validFixture;  // in test/data
};

const std::vector<Reader> kReaders = {
    {"omnidir_yaml", ".yml", ft::readOmnidirCalibration, "omnidir_calib_rvecs_tvecs.yml"},
    {"omnidir_json", ".json", ft::readOmnidirCalibration, "omnidir_calib_rvecs_tvecs.yml"},
    {"omnidir_xml", ".xml", ft::readOmnidirCalibration, "omnidir_rig.xml"},
    {"kalibr", ".yaml", ft::readKalibrCamchain, "kalibr_chain3.yaml"},
    {"kalibr_imu_frame", ".yaml", [](const std::string& p) { return ft::readKalibrCamchainInFrame(p, "imu"); },
     "kalibr_chain3.yaml"},
    {"opencv_xml", ".xml", [](const std::string& p) { return ft::readOpenCVCalibration(p); }, "opencv_calibrate_camera.xml"},
    {"opencv_fisheye_yaml", ".yml", [](const std::string& p) { return ft::readOpenCVCalibration(p, "fisheye"); },
     "opencv_fisheye_kd.yml"},
    {"kalibr_camera", ".yaml",
     [](const std::string& p) { return std::vector<ft::Camera>{ft::readKalibrCamera(p, "cam0")}; },
     "kalibr_wiki_example_omni_radtan.yaml"},
    {"basalt", ".json", ft::readBasaltCalibration, "euroc_ds_calib.json"},
    {"colmap_cameras", ".txt",
     [](const std::string& p) {
         std::vector<ft::Camera> cams;
         for (const auto& kv : ft::readColmapCameras(p)) cams.push_back(kv.second);
         return cams;
     },
     "colmap_cameras.txt"},
    {"colmap_cameras_bin", ".bin",
     [](const std::string& p) {
         std::vector<ft::Camera> cams;
         for (const auto& kv : ft::readColmapCameras(p)) cams.push_back(kv.second);
         return cams;
     },
     "colmap_cameras.bin"},
    {"camodocal", ".yaml", [](const std::string& p) { return std::vector<ft::Camera>{ft::readCamodocalCamera(p)}; },
     "camodocal_mei.yaml"},
    {"vins_fusion", ".yaml", ft::readVinsFusionConfig, "vins_fusion_config.yaml"},
    {"read_cameras", ".yaml", ft::readCameras, "kalibr_chain3.yaml"},
};

std::string fixture(const std::string& name) { return std::string(FISHEYETRI_TEST_DATA_DIR) + "/" + name; }

std::string readAll(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::string writeTemp(const std::string& ext, const std::string& bytes) {
    const std::string path = cv::tempfile(ext.c_str());
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

// The reader throws a cv::Exception that names the path and contains `needle` (if given).
void expectFileError(const Reader& r, const std::string& path, const std::string& needle = "") {
    try {
        r.read(path);
        ADD_FAILURE() << r.name << ": no exception for " << path;
    } catch (const cv::Exception& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << r.name << ": " << msg;
        if (!needle.empty()) EXPECT_NE(msg.find(needle), std::string::npos) << r.name << ": " << msg;
    }
}

void expectBytesError(const Reader& r, const std::string& bytes, const std::string& needle = "") {
    const std::string path = writeTemp(r.extension, bytes);
    expectFileError(r, path, needle);
    std::remove(path.c_str());
}

class HostileFile : public ::testing::TestWithParam<size_t> {
protected:
    const Reader& reader() const { return kReaders[GetParam()]; }
};

}  // namespace

TEST_P(HostileFile, DirectoryIsRefusedNamingThePath) {
    const fs::path dir = fs::path(cv::tempfile()) += "_dir";
    fs::create_directory(dir);
    expectFileError(reader(), dir.string(), "is a directory");
    fs::remove(dir);
}

TEST_P(HostileFile, FileAboveTheSizeLimitIsRefusedBeforeParsing) {
    const std::string path = writeTemp(reader().extension, "");
    fs::resize_file(path, (16u << 20) + 1);  // sparse: no disk used
    expectFileError(reader(), path, "limited to");
    std::remove(path.c_str());
}

TEST_P(HostileFile, EmptyFileIsAnError) { expectBytesError(reader(), ""); }

TEST_P(HostileFile, BinaryGarbageIsAnError) {
    std::string bytes;
    uint32_t x = 2463534242u;
    for (int i = 0; i < 4096; ++i) {  // xorshift32: reproducible noise, NULs and invalid UTF-8 included
        x ^= x << 13, x ^= x >> 17, x ^= x << 5;
        bytes.push_back(static_cast<char>(x & 0xff));
    }
    expectBytesError(reader(), bytes);
}

TEST_P(HostileFile, EveryTruncationOfAValidFileIsAnErrorOrValidCameras) {
    const std::string full = readAll(fixture(reader().validFixture));
    ASSERT_FALSE(full.empty());
    for (size_t cut = 0; cut < full.size(); cut += std::max<size_t>(1, full.size() / 97)) {
        const std::string path = writeTemp(reader().extension, full.substr(0, cut));
        try {
            for (const ft::Camera& c : reader().read(path)) c.validate("truncated");
        } catch (const cv::Exception& e) {
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "cut " << cut << ": " << e.what();
        }
        std::remove(path.c_str());
    }
}

TEST_P(HostileFile, DeeplyNestedInputIsAnErrorNotAStackOverflow) {
    const bool json = std::string(reader().extension) == ".json";
    const int depth = 200000;
    const std::string bytes = json ? "{\"value0\": " + std::string(depth, '[') + std::string(depth, ']') + "}"
                                   : "cam0: " + std::string(depth, '[') + std::string(depth, ']') + "\n";
    expectBytesError(reader(), bytes);
}

INSTANTIATE_TEST_SUITE_P(Readers, HostileFile, ::testing::Range<size_t>(0, kReaders.size()),
                         [](const ::testing::TestParamInfo<size_t>& info) {
                             return std::string(kReaders[info.param].name);
                         });

namespace {
const Reader& readerNamed(const std::string& name) {
    for (const Reader& r : kReaders)
        if (name == r.name) return r;
    throw std::out_of_range(name);
}

const char* kKalibrCam0 =
    "cam0:\n  camera_model: omni\n  intrinsics: [0.8, 460.0, 460.0, 370.0, 250.0]\n"
    "  distortion_model: radtan\n  distortion_coeffs: [0.0, 0.0, 0.0, 0.0]\n  resolution: [752, 480]\n";
}  // namespace

TEST(HostileYaml, AliasBombEndsQuicklyWithAnError) {
    // "Billion laughs": 9 levels of 9 aliases, 9^9 leaves if expanded.
    std::string y = "a0: &a0 [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n";
    for (int i = 1; i <= 9; ++i) {
        y += cv::format("a%d: &a%d [", i, i);
        for (int k = 0; k < 9; ++k) y += cv::format("*a%d%s", i - 1, k < 8 ? ", " : "]\n");
    }
    y += "cam0:\n  camera_model: omni\n  intrinsics: *a9\n  distortion_model: none\n";
    expectBytesError(readerNamed("kalibr"), y, "intrinsics");
    expectBytesError(readerNamed("omnidir_yaml"), "%YAML:1.0\n---\n" + y);
}

TEST(HostileYaml, OverflowingNumberIsAnError) {
    std::string y = kKalibrCam0;
    y.replace(y.find("460.0"), 5, "1e999");
    expectBytesError(readerNamed("kalibr"), y, "intrinsics");
    expectBytesError(readerNamed("omnidir_yaml"),
                     "%YAML:1.0\n---\ncamera_matrix: [1e999, 0, 1, 0, 1, 1, 0, 0, 1]\n"
                     "distortion_coefficients: [0, 0, 0, 0]\nxi: 0.5\n", "camera_matrix");
}

// Found by fuzzing (UBSan): a resolution of 9.7e105 was cast to int.
TEST(HostileYaml, ResolutionBeyondAnIntIsAnError) {
    std::string y = kKalibrCam0;
    y.replace(y.find("752"), 3, "9.7e105");
    expectBytesError(readerNamed("kalibr"), y, "resolution");
}

TEST(HostileYaml, NanWrittenAsTextIsAnError) {
    std::string y = kKalibrCam0;
    y.replace(y.find("0.8"), 3, ".nan");
    expectBytesError(readerNamed("kalibr"), y, "non-finite");
    expectBytesError(readerNamed("omnidir_yaml"),
                     "%YAML:1.0\n---\ncamera_matrix: [1, 0, 1, 0, 1, 1, 0, 0, 1]\n"
                     "distortion_coefficients: [0, 0, 0, 0]\nxi: .nan\n", "xi");
}

TEST(HostileYaml, DuplicateKeysAreAnError) {
    expectBytesError(readerNamed("kalibr"), std::string(kKalibrCam0) + kKalibrCam0, "duplicate key 'cam0'");
    std::string y = kKalibrCam0;
    y += "  camera_model: pinhole\n";
    expectBytesError(readerNamed("kalibr"), y, "duplicate key 'camera_model'");
    expectBytesError(readerNamed("kalibr_camera"), y, "duplicate key 'camera_model'");
    expectBytesError(readerNamed("omnidir_yaml"),
                     "%YAML:1.0\n---\ncamera_matrix: [1, 0, 1, 0, 1, 1, 0, 0, 1]\nxi: 0.5\n"
                     "distortion_coefficients: [0, 0, 0, 0]\nxi: 2.0\n", "duplicate key 'xi'");
}

TEST(HostileYaml, CamodocalDuplicateKeysAreAnError) {
    std::string y = readAll(fixture("camodocal_mei.yaml"));
    expectBytesError(readerNamed("camodocal"), y + "model_type: PINHOLE\n", "duplicate key 'model_type'");
    y.insert(y.find("   k2:"), "   k1: 0.5\n");
    expectBytesError(readerNamed("camodocal"), y, "duplicate key 'k1' in distortion_parameters");
}

TEST(HostileText, ColmapHugeNumbersAndNulBytesAreErrors) {
    const std::string line = "1 PINHOLE 752 480 460 460 376 240\n";
    expectBytesError(readerNamed("colmap_cameras"), "1 PINHOLE 752 480 1e999 460 376 240\n", "PARAMS[0] '1e999'");
    expectBytesError(readerNamed("colmap_cameras"), "99999999999999999999 PINHOLE 752 480 460 460 376 240\n", "CAMERA_ID");
    expectBytesError(readerNamed("colmap_cameras"), "1 PINHOLE 752 9999999999 460 460 376 240\n", "WIDTH and HEIGHT");
    expectBytesError(readerNamed("colmap_cameras"), line + std::string("2 PINHOLE\0 752", 14), "NUL bytes");
    // The dispatcher on a COLMAP file with a hostile line reports the COLMAP reader's error.
    expectBytesError(readerNamed("read_cameras"), line + "2 PINHOLE 752 480 460 460 376 .nan\n", "PARAMS[3]");
}

TEST(HostileJson, DuplicateKeysAreAnError) {
    std::string j = readAll(fixture("basalt_ucm.json"));
    const size_t at = j.find("\"value0\"");
    ASSERT_NE(at, std::string::npos);
    j.insert(j.find('{', at) + 1, "\"T_imu_cam\": [],");
    expectBytesError(readerNamed("basalt"), j, "duplicate key 'T_imu_cam'");
}

TEST(HostileJson, NanAndOverflowingNumbersAreErrors) {
    std::string j = readAll(fixture("basalt_ucm.json"));
    const size_t at = j.find("\"fx\":");
    ASSERT_NE(at, std::string::npos);
    const size_t end = j.find(',', at);
    std::string nanText = j, huge = j;
    nanText.replace(at, end - at, "\"fx\": NaN");
    huge.replace(at, end - at, "\"fx\": 1e999");
    expectBytesError(readerNamed("basalt"), nanText, "JSON error");
    expectBytesError(readerNamed("basalt"), huge);
}

// Found by fuzzing: OpenCV 4.6's FileStorage parsers crash on these bytes (a SEGV on a mangled XML
// declaration; a deadly signal on a YAML matrix header with an empty key). The omnidir reader no
// longer hands untrusted bytes to FileStorage: each is a clear error naming the file.
TEST(HostileOmnidir, BytesThatCrashedOpenCvsParsersAreErrors) {
    expectBytesError(readerNamed("omnidir_xml"), "<?xml vesrirxope=", "XML error");
    std::string y = readAll(fixture("omnidir_calib_rvecs_tvecs.yml"));
    y.replace(y.find("   dt: d"), 8, "   : ddt  ");
    expectBytesError(readerNamed("omnidir_yaml"), y);
}

TEST(HostileOmnidir, MatrixHeaderThatDisagreesWithItsDataIsAnError) {
    std::string y = readAll(fixture("omnidir_calib_rvecs_tvecs.yml"));
    y.replace(y.find("rows: 2"), 7, "rows: 2000000000");
    expectBytesError(readerNamed("omnidir_yaml"), y, "key 'rvecs' is not a matrix");
    std::string x = readAll(fixture("omnidir_rig.xml"));
    x.replace(x.find("<dt>d</dt>"), 10, "<dt>q</dt>");
    expectBytesError(readerNamed("omnidir_xml"), x, "key 'camera_matrix' is not a matrix");
}

TEST(HostileOmnidir, XmlWithAnotherRootOrMixedContentIsAnError) {
    expectBytesError(readerNamed("omnidir_xml"), "<?xml version=\"1.0\"?>\n<calibration><xi>0.5</xi></calibration>\n",
                     "<opencv_storage>");
    expectBytesError(readerNamed("omnidir_xml"),
                     "<?xml version=\"1.0\"?>\n<opencv_storage><xi>0.5<_>1</_></xi></opencv_storage>\n", "mixes");
}

TEST(HostileOmnidir, CompressedFileIsRefusedWithAClearError) {
    const std::string path = writeTemp(".yml.gz", "\x1f\x8b\x08\x00");
    expectFileError(readerNamed("omnidir_yaml"), path, "compressed (.gz)");
    std::remove(path.c_str());
}
