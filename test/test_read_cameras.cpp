// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// readCameras as the one dispatcher: the format it reports for every calibration file under
// test/data, named formats, and COLMAP's cameras from bytes (readColmapCamerasFromBuffer) and its
// model table (colmapCameraModels).
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace {

std::string data(const std::string& name) { return std::string(FISHEYETRI_TEST_DATA_DIR) + "/" + name; }

std::string bytesOf(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct TempFile {
    std::string path;
    TempFile(const char* ext, const std::string& bytes) : path(cv::tempfile(ext)) {
        std::ofstream(path, std::ios::binary) << bytes;
    }
    ~TempFile() { std::remove(path.c_str()); }
};

void expectSameCameras(const std::vector<ft::Camera>& a, const std::vector<ft::Camera>& b, const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].model(), b[i].model()) << what << " camera " << i;
        EXPECT_EQ(a[i].params(), b[i].params()) << what << " camera " << i;
        EXPECT_EQ(a[i].imageSize, b[i].imageSize) << what << " camera " << i;
        EXPECT_EQ(cv::norm(a[i].R_cam_from_world - b[i].R_cam_from_world, cv::NORM_INF), 0.0) << what;
        EXPECT_EQ(cv::norm(a[i].t_cam_from_world - b[i].t_cam_from_world, cv::NORM_INF), 0.0) << what;
    }
}

std::vector<ft::Camera> colmapList(const std::map<int64, ft::Camera>& cams) {
    std::vector<ft::Camera> out;
    for (const auto& kv : cams) out.push_back(kv.second);
    return out;
}

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const cv::Exception& e) {
        return e.err;
    }
    return "";
}

}  // namespace

TEST(ReadCameras, ReportsTheFormatItDetectedForEverySampleFileAndReadsWithThatFormatsReader) {
    using Reader = std::function<std::vector<ft::Camera>(const std::string&)>;
    const Reader basalt = ft::readBasaltCalibration, kalibr = ft::readKalibrCamchain;
    const Reader omnidir = ft::readOmnidirCalibration, vins = ft::readVinsFusionConfig;
    const Reader opencv = [](const std::string& p) { return ft::readOpenCVCalibration(p, "auto"); };
    const Reader camodocal = [](const std::string& p) { return std::vector<ft::Camera>{ft::readCamodocalCamera(p)}; };
    const Reader colmap = [](const std::string& p) { return colmapList(ft::readColmapCameras(p)); };
    const struct {
        const char* file;
        const char* format;
        Reader reader;
    } files[] = {
        {"basalt_ds_alpha0.json", "basalt", basalt},     {"basalt_eucm_beta1.json", "basalt", basalt},
        {"basalt_eucm_beta_not1.json", "basalt", basalt}, {"basalt_kb4.json", "basalt", basalt},
        {"basalt_ucm.json", "basalt", basalt},           {"euroc_ds_calib.json", "basalt", basalt},
        {"euroc_eucm_calib.json", "basalt", basalt},     {"t265_kb4_calib.json", "basalt", basalt},
        {"tumvi_512_ds_calib.json", "basalt", basalt},   {"tumvi_512_eucm_calib.json", "basalt", basalt},
        {"camodocal_mei.yaml", "camodocal", camodocal},  {"colmap_cameras.bin", "colmap", colmap},
        {"colmap_cameras.txt", "colmap", colmap},        {"kalibr_chain3.yaml", "kalibr", kalibr},
        {"kalibr_ds_rig.yaml", "kalibr", kalibr},        {"kalibr_pinhole_equidistant.yaml", "kalibr", kalibr},
        {"omnidir_calib_rvecs_tvecs.yml", "omnidir", omnidir}, {"omnidir_rig.xml", "omnidir", omnidir},
        {"opencv_calibrate_camera.xml", "opencv", opencv}, {"vins_fusion_config.yaml", "vins", vins},
    };
    for (const auto& f : files) {
        const std::string path = data(f.file);
        EXPECT_EQ(ft::detectCalibrationFormat(path), f.format) << f.file;
        cv::String read = "unset";
        const std::vector<ft::Camera> cams = ft::readCamerasWithFormat(path, "auto", read);
        EXPECT_EQ(read, f.format) << f.file;
        expectSameCameras(cams, f.reader(path), f.file);
        expectSameCameras(cams, ft::readCameras(path), f.file);  // the one-argument form is the same reading
        // Named, the format reads the same cameras and is reported as named.
        cv::String named;
        expectSameCameras(ft::readCamerasWithFormat(path, f.format, named), cams, std::string(f.file) + " named");
        EXPECT_EQ(named, f.format) << f.file;
    }
}

TEST(ReadCameras, ReaderErrorLeavesTheFormatWhoseReaderFailedAndDetectionErrorLeavesItEmpty) {
    // cv::fisheye's 4 coefficients without fisheye_model: detected "opencv", whose reader refuses them.
    cv::String read = "unset";
    const std::string ambiguous = data("opencv_fisheye_kd.yml");
    EXPECT_NE(messageOf([&] { ft::readCamerasWithFormat(ambiguous, "auto", read); }).find("does not say whose they are"),
              std::string::npos);
    EXPECT_EQ(read, "opencv");
    // Kalibr's wiki example holds single camera entries without cam0: detected "kalibr", no chain.
    read = "unset";
    const std::string wiki = data("kalibr_wiki_example_omni_radtan.yaml");
    EXPECT_NE(messageOf([&] { ft::readCamerasWithFormat(wiki, "auto", read); }).find("missing key 'cam0'"),
              std::string::npos);
    EXPECT_EQ(read, "kalibr");
    const TempFile garbage(".yaml", "this is not a calibration\n");
    read = "unset";
    EXPECT_NE(messageOf([&] { ft::readCamerasWithFormat(garbage.path, "auto", read); }).find("cannot tell the calibration format"),
              std::string::npos);
    EXPECT_EQ(read, "");
    // A named format's reader runs without detection (omnidir on a Kalibr chain: its missing key).
    read = "unset";
    const std::string msg = messageOf([&] { ft::readCamerasWithFormat(data("kalibr_chain3.yaml"), "omnidir", read); });
    EXPECT_NE(msg.find("readOmnidirCalibration"), std::string::npos) << msg;
    EXPECT_EQ(read, "omnidir");
}

TEST(ReadCameras, NamedOpenCVFormatsChooseTheLens) {
    cv::String read;
    const std::string path = data("opencv_fisheye_kd.yml");
    EXPECT_EQ(ft::readCamerasWithFormat(path, "opencv-fisheye", read).at(0).model(), ft::MODEL_OPENCV_FISHEYE);
    EXPECT_EQ(read, "opencv-fisheye");
    EXPECT_EQ(ft::readCamerasWithFormat(path, "opencv", read).at(0).model(), ft::MODEL_OPENCV);
    EXPECT_EQ(read, "opencv");
}

TEST(ReadCameras, UnknownFormatNameIsRefusedNamingTheFormats) {
    cv::String read = "unset";
    const std::string msg = messageOf([&] { ft::readCamerasWithFormat(data("kalibr_chain3.yaml"), "yaml", read); });
    EXPECT_NE(msg.find("format 'yaml' is not one of auto, omnidir, opencv, opencv-fisheye, kalibr, basalt, colmap, "
                       "camodocal, vins"),
              std::string::npos)
        << msg;
    EXPECT_EQ(read, "");
}

TEST(ReadCameras, JsonWithoutCalibrationKeysSaysWhetherItParses) {
    const TempFile broken(".json", "{ not json"), other(".json", "{\"foo\": 1} // a comment\n");
    const std::string b = messageOf([&] { ft::detectCalibrationFormat(broken.path); });
    EXPECT_NE(b.find(broken.path + ": not valid JSON ("), std::string::npos) << b;
    const std::string o = messageOf([&] { ft::readCameras(other.path); });
    EXPECT_NE(o.find(other.path + ": JSON without 'value0' (basalt) or 'camera_matrix' (cv::omnidir)"), std::string::npos)
        << o;
}

TEST(ColmapCameras, FromBufferReadsTheCamerasAndMessagesOfThePath) {
    for (const char* name : {"colmap_cameras.bin", "colmap_cameras.txt"}) {
        const std::string path = data(name);
        expectSameCameras(colmapList(ft::readColmapCamerasFromBuffer(bytesOf(path), path)),
                          colmapList(ft::readColmapCameras(path)), name);
        EXPECT_EQ(ft::readColmapCamerasFromBuffer(bytesOf(path), path).begin()->first,
                  ft::readColmapCameras(path).begin()->first);
        // A file with a stray line: the same message, with the name where the path is.
        const std::string cut = bytesOf(path) + "\nx";
        const TempFile f(std::string(name).substr(std::string(name).rfind('.')).c_str(), cut);
        const std::string fromFile = messageOf([&] { ft::readColmapCameras(f.path); });
        ASSERT_FALSE(fromFile.empty()) << name;
        EXPECT_EQ(messageOf([&] { ft::readColmapCamerasFromBuffer(cut, f.path); }), fromFile) << name;
    }
    const std::string big((16u << 20) + 1, ' ');
    EXPECT_NE(messageOf([&] { ft::readColmapCamerasFromBuffer(big, "big.txt"); }).find("limited to"), std::string::npos);
}

TEST(ColmapCameras, ModelTableListsEveryColmapModelAndDrivesTheReader) {
    const std::vector<ft::ColmapCameraModel> table = ft::colmapCameraModels();
    ASSERT_EQ(table.size(), 18u);
    // COLMAP's ids and parameter counts (src/colmap/sensor/models.h).
    const int counts[] = {3, 4, 4, 5, 8, 8, 12, 5, 4, 5, 12, 16, 4, 5, 3, 4, 6, 2};
    // A valid PARAMS[] of each supported model (its length is the table's count, or the reader refuses it).
    const std::map<std::string, std::string> params = {
        {"SIMPLE_PINHOLE", "300 320 240"}, {"PINHOLE", "300 300 320 240"}, {"SIMPLE_RADIAL", "300 320 240 0"},
        {"RADIAL", "300 320 240 0 0"}, {"OPENCV", "300 300 320 240 0 0 0 0"},
        {"OPENCV_FISHEYE", "300 300 320 240 0 0 0 0"}, {"FULL_OPENCV", "300 300 320 240 0 0 0 0 0 0 0 0"},
        {"FOV", "300 300 320 240 0.5"}, {"SIMPLE_RADIAL_FISHEYE", "300 320 240 0"},
        {"RADIAL_FISHEYE", "300 320 240 0 0"}, {"SIMPLE_FISHEYE", "300 320 240"}, {"FISHEYE", "300 300 320 240"},
        {"EUCM", "300 300 320 240 0.5 1"}, {"EQUIRECTANGULAR", "640 480"}};
    for (int i = 0; i < 18; ++i) {
        EXPECT_EQ(table[i].id, i);
        EXPECT_EQ(table[i].numParams, counts[i]) << table[i].name;
        // Each supported model reads as the table says; each refused one is refused by name.
        const std::string head = "1 " + table[i].name + " 640 480 ";
        if (table[i].model >= 0) {
            ASSERT_EQ(params.count(table[i].name), 1u) << table[i].name;
            const std::string line = head + params.at(table[i].name) + "\n";
            EXPECT_EQ(ft::readColmapCamerasFromBuffer(line, "cameras.txt").at(1).model(), table[i].model) << line;
        } else {
            std::string line = head;
            for (int k = 0; k < table[i].numParams; ++k) line += " 0";
            EXPECT_NE(messageOf([&] { ft::readColmapCamerasFromBuffer(line + "\n", "cameras.txt"); })
                          .find("has no exact counterpart"),
                      std::string::npos)
                << line;
        }
    }
    EXPECT_EQ(table[5].name, "OPENCV_FISHEYE");
    EXPECT_EQ(table[5].model, ft::MODEL_OPENCV_FISHEYE);
    EXPECT_EQ(table[10].model, -1);
    EXPECT_EQ(table[17].name, "EQUIRECTANGULAR");
}
