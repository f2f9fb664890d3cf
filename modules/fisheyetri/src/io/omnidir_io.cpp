// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// cv::omnidir calibration files: read from the FileStorage text formats through storage_tree
// (never through cv::FileStorage: its parsers crash on some untrusted bytes), written with
// cv::FileStorage (our own, trusted data).
#include "opencv2/fisheyetri/calibration_io.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "file_checks.hpp"
#include "storage_tree.hpp"

namespace cv {
namespace fisheyetri {

namespace {

using detail::StorageNode;

// A FileStorage `dt` of one element type: an optional channel count, then u c w s i f h d
// (OpenCV's depth letters). Returns the cv depth and the channel count, or false.
bool decodeDt(const std::string& dt, int* depth, int* channels) {
    size_t i = 0;
    int cn = 0;
    while (i < dt.size() && dt[i] >= '0' && dt[i] <= '9' && cn <= CV_CN_MAX) cn = cn * 10 + (dt[i++] - '0');
    if (i == 0) cn = 1;
    if (cn < 1 || cn > CV_CN_MAX || i + 1 != dt.size()) return false;
    static const std::string letters = "ucwsifhd";
    static const int depths[] = {CV_8U, CV_8S, CV_16U, CV_16S, CV_32S, CV_32F, CV_16F, CV_64F};
    const size_t k = letters.find(dt[i]);
    if (k == std::string::npos) return false;
    *depth = depths[k];
    *channels = cn;
    return true;
}

// The numbers of an `!!opencv-matrix` / type_id="opencv-matrix" map, as cv::read(FileNode, Mat)
// gives them: rows x cols x channels values stored in the `dt` type (so "u" saturates to 0..255
// and "f" rounds to float), then as doubles. The header must agree with the data before anything
// is allocated (a corrupted "rows" once asked for 103 GB; test/fuzz/corpus/omnidir_yaml).
std::vector<double> matrixValues(const char* where, const StorageNode& node, const char* key, const std::string& path) {
    const auto notAMatrix = [&] {
        io::fail(where, path, format("key '%s' is not a matrix (rows x cols does not match its data)", key));
    };
    const StorageNode *rows = node.find("rows"), *cols = node.find("cols"), *dt = node.find("dt"), *data = node.find("data");
    int depth = 0, channels = 0;
    if (!rows || !cols || !dt || !data || rows->kind != StorageNode::INT || cols->kind != StorageNode::INT ||
        rows->number < 0 || cols->number < 0 || dt->kind != StorageNode::STRING || !decodeDt(dt->text, &depth, &channels))
        notAMatrix();
    const double cells = rows->number * cols->number * channels;
    std::vector<double> v;
    if (data->isNumber() && cells == 1) {
        v.push_back(data->number);  // one value: XML's text of a single token is a scalar
    } else {
        if (data->kind != StorageNode::SEQ || cells != static_cast<double>(data->items.size())) notAMatrix();
        for (const auto& e : data->items) {
            if (!e.second.isNumber()) notAMatrix();
            v.push_back(e.second.number);
        }
    }
    if (v.empty()) io::fail(where, path, format("key '%s' is not a matrix", key));
    if (depth != CV_64F) {
        Mat stored, back;
        Mat(v, false).convertTo(stored, depth);
        stored.convertTo(back, CV_64F);
        v.assign(back.begin<double>(), back.end<double>());
    }
    return v;
}

// A key's numbers as one row: a number, a list of numbers or an opencv-matrix.
Mat readMatKey(const char* where, const StorageNode& top, const char* key, const std::string& path, bool required) {
    const StorageNode* node = top.find(key);
    if (!node || node->kind == StorageNode::NONE) {
        if (required) io::fail(where, path, format("missing key '%s'", key));
        return Mat();
    }
    std::vector<double> v;
    if (node->isNumber()) {
        v.push_back(node->number);
    } else if (node->kind == StorageNode::SEQ) {
        for (const auto& e : node->items) {
            if (!e.second.isNumber()) io::fail(where, path, format("key '%s' is not numeric", key));
            v.push_back(e.second.number);
        }
        if (v.empty()) io::fail(where, path, format("key '%s' is not a matrix", key));
    } else if (node->kind == StorageNode::MAP) {
        v = matrixValues(where, *node, key, path);
    } else {
        io::fail(where, path, format("key '%s' is not a matrix", key));
    }
    for (double x : v)
        if (!std::isfinite(x)) io::fail(where, path, format("key '%s' has non-finite entries", key));
    return Mat(v, true).reshape(1, 1);
}

// N x 3 (or N x 1 three-channel, or 3 x 1 for a single view) -> N rows of 3.
Mat asRows3(const char* where, Mat m, const char* key, const std::string& path) {
    if (m.total() % 3 != 0) io::fail(where, path, format("key '%s' must hold 3 values per view", key));
    return m.reshape(1, static_cast<int>(m.total() / 3));
}

// image_width / image_height: a number of pixels in [0, 1e6] (rounded as FileStorage rounds).
int imageSide(const char* where, const StorageNode& node, const char* key, const std::string& path) {
    if (!node.isNumber() || !(node.number >= 0 && node.number <= 1e6))
        io::fail(where, path, format("key '%s' must be a number of pixels in [0, 1e6]", key));
    return cvRound(node.number);
}

// What a FileStorage calibration holds, before a model is chosen.
struct StoredCalibration {
    Mat K, D;  // 1 x 9, 1 x N
    const char* kName = "camera_matrix";
    const char* dName = "distortion_coefficients";
    bool hasXi = false;
    double xi = 0.0;
    int fisheyeModel = -1;  // OpenCV's calibration sample writes fisheye_model: 0 or 1; -1 absent
    Size imageSize;
    Mat rvecs, tvecs;  // N x 3 each, or empty
};

StoredCalibration readStoredCalibration(const char* where, const std::string& path) {
    const std::string bytes = io::readSmallFile(where, path);
    if (path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0)
        io::fail(where, path, "compressed (.gz) calibrations are not read; decompress the file first", Error::StsNotImplemented);
    // A text calibration has no NUL bytes (OpenCV's own parser crashed on them: fuzz_omnidir_xml).
    if (bytes.find('\0') != std::string::npos) io::fail(where, path, "contains NUL bytes (not a text calibration file)");
    StorageNode top;
    try {
        top = detail::parseStorageText(bytes);
    } catch (const detail::StorageParseError& e) {
        // A file of another kind (e.g. an XML with two <camera> nodes) says so before the parser's reason.
        const std::string why = e.what();
        if (why.find("duplicate key") != std::string::npos)
            io::fail(where, path,
                     "not an OpenCV / cv::omnidir calibration (" + why +
                         "); such a file has one camera_matrix and one distortion_coefficients (and xi for cv::omnidir)");
        io::fail(where, path, why);
    }
    if (top.kind != StorageNode::MAP) io::fail(where, path, "not a calibration (the top level is not a map of keys)");

    StoredCalibration c;
    // OpenCV's calibration samples write camera_matrix / distortion_coefficients; cv::fisheye users
    // often save K and D.
    if (!top.find("camera_matrix") && top.find("K")) c.kName = "K";
    if (!top.find("distortion_coefficients") && top.find("D")) c.dName = "D";
    if (!top.find(c.kName) && !top.find(c.dName) && !top.find("xi"))
        io::fail(where, path,
                 "not an OpenCV / cv::omnidir calibration: it has none of the keys camera_matrix (or K), "
                 "distortion_coefficients (or D) and xi; if it is another tool's file, readCameras tells its format");
    c.K = readMatKey(where, top, c.kName, path, true);
    if (c.K.total() != 9) io::fail(where, path, format("key '%s' must be 3x3", c.kName));
    c.D = readMatKey(where, top, c.dName, path, true);
    const Mat xiM = readMatKey(where, top, "xi", path, false);
    c.hasXi = !xiM.empty();
    if (c.hasXi) {
        if (xiM.total() != 1) io::fail(where, path, "key 'xi' must be a single value");
        c.xi = xiM.at<double>(0);
    }
    if (const StorageNode* f = top.find("fisheye_model")) {
        if (!f->isNumber() || (f->number != 0 && f->number != 1)) io::fail(where, path, "key 'fisheye_model' must be 0 or 1");
        c.fisheyeModel = static_cast<int>(f->number);
    }
    const StorageNode *w = top.find("image_width"), *h = top.find("image_height");
    if (w && h && w->kind != StorageNode::NONE && h->kind != StorageNode::NONE)
        c.imageSize = Size(imageSide(where, *w, "image_width", path), imageSide(where, *h, "image_height", path));

    const Mat ext = readMatKey(where, top, "extrinsic_parameters", path, false);
    if (!ext.empty()) {
        if (ext.total() % 6 != 0) io::fail(where, path, "key 'extrinsic_parameters' must be N x 6 (rvec, tvec per view)");
        const Mat e = ext.reshape(1, static_cast<int>(ext.total() / 6));
        c.rvecs = e.colRange(0, 3).clone();
        c.tvecs = e.colRange(3, 6).clone();
    } else {
        const Mat r = readMatKey(where, top, "rvecs", path, false), t = readMatKey(where, top, "tvecs", path, false);
        if (r.empty() != t.empty())
            io::fail(where, path, format("key '%s' is missing (rvecs and tvecs go together)", r.empty() ? "rvecs" : "tvecs"));
        if (!r.empty()) {
            c.rvecs = asRows3(where, r, "rvecs", path);
            c.tvecs = asRows3(where, t, "tvecs", path);
            if (c.rvecs.rows != c.tvecs.rows) io::fail(where, path, "keys 'rvecs' and 'tvecs' have different view counts");
        }
    }
    return c;
}

// One camera per view (or one with the identity pose), built by make(R, t).
template <class Make>
std::vector<Camera> perView(const StoredCalibration& c, const char* where, const std::string& path, Make make) {
    std::vector<Camera> cams;
    try {
        if (c.rvecs.empty()) {
            cams.push_back(make(noArray(), noArray()));
        } else {
            for (int i = 0; i < c.rvecs.rows; ++i) cams.push_back(make(c.rvecs.row(i).t(), c.tvecs.row(i).t()));
        }
    } catch (const cv::Exception& e) {
        io::fail(where, path, std::string("invalid camera: ") + e.err, Error::StsBadArg);
    }
    return cams;
}

std::vector<Camera> unifiedCameras(const StoredCalibration& c, const char* where, const std::string& path) {
    if (c.D.total() != 4)
        io::fail(where, path,
                 format("key '%s' must hold 4 values (k1, k2, p1, p2) in a cv::omnidir calibration; it holds %d",
                        c.dName, static_cast<int>(c.D.total())));
    const Mat K = c.K.reshape(1, 3);
    return perView(c, where, path, [&](InputArray r, InputArray t) { return Camera(K, c.D, c.xi, r, t, c.imageSize); });
}

const char* const kExtraTerms[] = {"s1", "s2", "s3", "s4", "tauX", "tauY"};

// camera_matrix and distortion_coefficients of cv::calibrateCamera (4, 5, 8, 12 or 14 values) or
// cv::fisheye (4): MODEL_OPENCV, MODEL_FULL_OPENCV or MODEL_OPENCV_FISHEYE.
std::vector<Camera> opencvCameras(const StoredCalibration& c, const std::string& lens, const char* where,
                                  const std::string& path) {
    const int n = static_cast<int>(c.D.total());
    const double* d = c.D.ptr<double>();
    const double* k = c.K.ptr<double>();
    bool fisheye = lens == "fisheye";
    if (lens == "auto") {
        if (c.fisheyeModel >= 0) {
            fisheye = c.fisheyeModel == 1;
        } else if (n == 4) {
            io::fail(where, path,
                     format("key '%s' holds 4 values and the file does not say whose they are: cv::calibrateCamera's "
                            "(k1, k2, p1, p2) or cv::fisheye's (k1, k2, k3, k4); read it with lens 'perspective' or "
                            "'fisheye' (CLI: --camera-format opencv or opencv-fisheye)",
                            c.dName),
                     Error::StsBadArg);
        }
    } else if (c.fisheyeModel >= 0 && fisheye != (c.fisheyeModel == 1)) {
        io::fail(where, path,
                 format("lens '%s' was asked for, but the file says fisheye_model: %d; read it with lens 'auto'",
                        lens.c_str(), c.fisheyeModel),
                 Error::StsBadArg);
    }
    if (k[1] != 0.0)
        io::fail(where, path,
                 format("key '%s' has a skew K[0][1] = %g; the OPENCV and OPENCV_FISHEYE models have none", c.kName, k[1]),
                 Error::StsNotImplemented);
    if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0)
        io::fail(where, path, format("key '%s' must be [fx, 0, cx; 0, fy, cy; 0, 0, 1]", c.kName));
    std::vector<double> p = {k[0], k[4], k[2], k[5]};
    CameraModel model = MODEL_OPENCV;
    if (fisheye) {
        if (n != 4)
            io::fail(where, path,
                     format("key '%s' holds %d values; a cv::fisheye calibration has 4 (k1, k2, k3, k4)", c.dName, n));
        model = MODEL_OPENCV_FISHEYE;
        p.insert(p.end(), d, d + 4);
    } else {
        if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
            io::fail(where, path,
                     format("key '%s' holds %d values; cv::calibrateCamera writes 4, 5, 8, 12 or 14 (k1, k2, p1, p2[, "
                            "k3[, k4, k5, k6[, s1, s2, s3, s4[, tauX, tauY]]]]), cv::fisheye 4",
                            c.dName, n));
        for (int i = 8; i < n; ++i)
            if (d[i] != 0.0)
                io::fail(where, path,
                         format("key '%s' has the %s term %s = %g; fisheyetri's OpenCV models stop at k6 (FULL_OPENCV: "
                                "k1, k2, p1, p2, k3, k4, k5, k6); calibrate without CALIB_THIN_PRISM_MODEL and "
                                "CALIB_TILTED_MODEL, or fix those terms at zero (CALIB_FIX_S1_S2_S3_S4, "
                                "CALIB_FIX_TAUX_TAUY)",
                                c.dName, i < 12 ? "thin-prism" : "tilt", kExtraTerms[i - 8], d[i]),
                         Error::StsNotImplemented);
        p.insert(p.end(), d, d + std::min(n, 8));
        if (n > 4) {
            model = MODEL_FULL_OPENCV;
            p.resize(12, 0.0);
        }
    }
    return perView(c, where, path, [&](InputArray r, InputArray t) { return Camera(model, p, r, t, c.imageSize); });
}

std::vector<Camera> readOmnidirCalibrationImpl(const std::string& path) {
    const char* where = "readOmnidirCalibration";
    const StoredCalibration c = readStoredCalibration(where, path);
    if (!c.hasXi)
        io::fail(where, path,
                 format("missing key 'xi': not a cv::omnidir calibration; with %s and %d distortion coefficients it "
                        "reads as an OpenCV calibrateCamera / cv::fisheye file (readOpenCVCalibration or readCameras; "
                        "CLI: --camera-format opencv or opencv-fisheye)",
                        c.kName, static_cast<int>(c.D.total())));
    return unifiedCameras(c, where, path);
}

}  // namespace

std::vector<Camera> readOmnidirCalibration(const std::string& path) {
    try {
        return readOmnidirCalibrationImpl(path);
    } catch (const cv::Exception& e) {  // an OpenCV check (e.g. in a conversion)
        if (e.err.find(path) != std::string::npos) throw;
        io::fail("readOmnidirCalibration", path, "malformed file: " + e.err);
    }
}

std::vector<Camera> readOpenCVCalibration(const std::string& path, const String& lens) {
    const char* where = "readOpenCVCalibration";
    if (lens != "auto" && lens != "perspective" && lens != "fisheye")
        CV_Error(Error::StsBadArg, format("%s: lens '%s' is not 'auto', 'perspective' or 'fisheye'", where, lens.c_str()));
    try {
        const StoredCalibration c = readStoredCalibration(where, path);
        if (c.hasXi) {
            if (lens != "auto")
                io::fail(where, path,
                         format("has the key 'xi' (a cv::omnidir calibration, the unified model), but lens '%s' was "
                                "asked for; read it with lens 'auto' or readOmnidirCalibration",
                                lens.c_str()),
                         Error::StsBadArg);
            return unifiedCameras(c, where, path);
        }
        return opencvCameras(c, lens, where, path);
    } catch (const cv::Exception& e) {
        if (e.err.find(path) != std::string::npos) throw;
        io::fail(where, path, "malformed file: " + e.err);
    }
}

void writeOmnidirCalibration(const std::string& path, const std::vector<Camera>& cameras) {
    const char* where = "writeOmnidirCalibration";
    if (cameras.empty()) CV_Error(Error::StsBadArg, format("%s: %s: no cameras to write", where, path.c_str()));
    const Camera& c0 = cameras[0];
    for (size_t i = 0; i < cameras.size(); ++i) {
        const Camera& c = cameras[i];
        c.validate(where);
        if (c.model() != MODEL_UNIFIED)
            CV_Error(Error::StsBadArg, format("%s: %s: camera %d is a %s camera; an omnidir calibration holds the unified "
                                              "model only (K, D, xi)",
                                              where, path.c_str(), static_cast<int>(i), modelToString(c.model()).c_str()));
        if (norm(c.K() - c0.K(), NORM_INF) != 0.0 || norm(c.D() - c0.D(), NORM_INF) != 0.0 || c.xi() != c0.xi() ||
            c.imageSize != c0.imageSize)
            CV_Error(Error::StsBadArg, format("%s: %s: camera %d does not share camera 0's K, D, xi and image size "
                                              "(one omnidir calibration holds one set of intrinsics)",
                                              where, path.c_str(), static_cast<int>(i)));
    }
    FileStorage fs;
    try {
        fs.open(path, FileStorage::WRITE);
    } catch (const cv::Exception& e) {
        io::fail(where, path, std::string("cannot write: ") + e.err, Error::StsError);
    }
    if (!fs.isOpened()) io::fail(where, path, "cannot write the file", Error::StsError);
    fs << "nFrames" << static_cast<int>(cameras.size());
    if (c0.imageSize.area() > 0) fs << "image_width" << c0.imageSize.width << "image_height" << c0.imageSize.height;
    fs << "camera_matrix" << Mat(c0.K());
    fs << "distortion_coefficients" << Mat(c0.D()).reshape(1, 1);
    fs << "xi" << c0.xi();
    Mat ext(static_cast<int>(cameras.size()), 6, CV_64F);
    for (size_t i = 0; i < cameras.size(); ++i) {
        const Vec3d r = cameras[i].rvec(), t = cameras[i].t_cam_from_world;
        for (int k = 0; k < 3; ++k) {
            ext.at<double>(static_cast<int>(i), k) = r[k];
            ext.at<double>(static_cast<int>(i), 3 + k) = t[k];
        }
    }
    // JSON has no comments: write the explanation only in YAML / XML, so a .json stays strict JSON.
    if (!(fs.getFormat() == FileStorage::FORMAT_JSON))
        fs.writeComment("a set of 6-tuples (rotation vector + translation vector) for each view");
    fs << "extrinsic_parameters" << ext;
    fs.release();
}

}  // namespace fisheyetri
}  // namespace cv
