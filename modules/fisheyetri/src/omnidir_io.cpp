// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// cv::omnidir calibration files: read from the FileStorage text formats through storage_tree
// (never through cv::FileStorage: its parsers crash on some untrusted bytes), written with
// cv::FileStorage (our own, trusted data).
#include "opencv2/fisheyetri/calibration_io.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "io/file_checks.hpp"
#include "storage_tree.hpp"

namespace cv {
namespace fisheyetri {

namespace {

using detail::StorageNode;

const char* const kRead = "readOmnidirCalibration";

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
std::vector<double> matrixValues(const StorageNode& node, const char* key, const std::string& path) {
    const auto notAMatrix = [&] {
        io::fail(kRead, path, format("key '%s' is not a matrix (rows x cols does not match its data)", key));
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
    if (v.empty()) io::fail(kRead, path, format("key '%s' is not a matrix", key));
    if (depth != CV_64F) {
        Mat stored, back;
        Mat(v, false).convertTo(stored, depth);
        stored.convertTo(back, CV_64F);
        v.assign(back.begin<double>(), back.end<double>());
    }
    return v;
}

// A key's numbers as one row: a number, a list of numbers or an opencv-matrix.
Mat readMatKey(const StorageNode& top, const char* key, const std::string& path, bool required) {
    const StorageNode* node = top.find(key);
    if (!node || node->kind == StorageNode::NONE) {
        if (required) io::fail(kRead, path, format("missing key '%s'", key));
        return Mat();
    }
    std::vector<double> v;
    if (node->isNumber()) {
        v.push_back(node->number);
    } else if (node->kind == StorageNode::SEQ) {
        for (const auto& e : node->items) {
            if (!e.second.isNumber()) io::fail(kRead, path, format("key '%s' is not numeric", key));
            v.push_back(e.second.number);
        }
        if (v.empty()) io::fail(kRead, path, format("key '%s' is not a matrix", key));
    } else if (node->kind == StorageNode::MAP) {
        v = matrixValues(*node, key, path);
    } else {
        io::fail(kRead, path, format("key '%s' is not a matrix", key));
    }
    for (double x : v)
        if (!std::isfinite(x)) io::fail(kRead, path, format("key '%s' has non-finite entries", key));
    return Mat(v, true).reshape(1, 1);
}

// N x 3 (or N x 1 three-channel, or 3 x 1 for a single view) -> N rows of 3.
Mat asRows3(Mat m, const char* key, const std::string& path) {
    if (m.total() % 3 != 0) io::fail(kRead, path, format("key '%s' must hold 3 values per view", key));
    return m.reshape(1, static_cast<int>(m.total() / 3));
}

// image_width / image_height: a number of pixels in [0, 1e6] (rounded as FileStorage rounds).
int imageSide(const StorageNode& node, const char* key, const std::string& path) {
    if (!node.isNumber() || !(node.number >= 0 && node.number <= 1e6))
        io::fail(kRead, path, format("key '%s' must be a number of pixels in [0, 1e6]", key));
    return cvRound(node.number);
}

std::vector<Camera> readOmnidirCalibrationImpl(const std::string& path) {
    const std::string bytes = io::readSmallFile(kRead, path);
    if (path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0)
        io::fail(kRead, path, "compressed (.gz) calibrations are not read; decompress the file first", Error::StsNotImplemented);
    // A text calibration has no NUL bytes (OpenCV's own parser crashed on them: fuzz_omnidir_xml).
    if (bytes.find('\0') != std::string::npos) io::fail(kRead, path, "contains NUL bytes (not a text calibration file)");
    StorageNode top;
    try {
        top = detail::parseStorageText(bytes);
    } catch (const detail::StorageParseError& e) {
        io::fail(kRead, path, e.what());
    }
    if (top.kind != StorageNode::MAP) io::fail(kRead, path, "not a calibration (the top level is not a map of keys)");

    const Mat K = readMatKey(top, "camera_matrix", path, true);
    if (K.total() != 9) io::fail(kRead, path, "key 'camera_matrix' must be 3x3");
    const Mat D = readMatKey(top, "distortion_coefficients", path, true);
    if (D.total() != 4) io::fail(kRead, path, "key 'distortion_coefficients' must hold 4 values (k1, k2, p1, p2)");
    const Mat xiM = readMatKey(top, "xi", path, true);
    if (xiM.total() != 1) io::fail(kRead, path, "key 'xi' must be a single value");
    Size imageSize;
    const StorageNode *w = top.find("image_width"), *h = top.find("image_height");
    if (w && h && w->kind != StorageNode::NONE && h->kind != StorageNode::NONE)
        imageSize = Size(imageSide(*w, "image_width", path), imageSide(*h, "image_height", path));

    Mat rvecs, tvecs;
    const Mat ext = readMatKey(top, "extrinsic_parameters", path, false);
    if (!ext.empty()) {
        if (ext.total() % 6 != 0) io::fail(kRead, path, "key 'extrinsic_parameters' must be N x 6 (rvec, tvec per view)");
        const Mat e = ext.reshape(1, static_cast<int>(ext.total() / 6));
        rvecs = e.colRange(0, 3).clone();
        tvecs = e.colRange(3, 6).clone();
    } else {
        const Mat r = readMatKey(top, "rvecs", path, false), t = readMatKey(top, "tvecs", path, false);
        if (r.empty() != t.empty())
            io::fail(kRead, path, format("key '%s' is missing (rvecs and tvecs go together)", r.empty() ? "rvecs" : "tvecs"));
        if (!r.empty()) {
            rvecs = asRows3(r, "rvecs", path);
            tvecs = asRows3(t, "tvecs", path);
            if (rvecs.rows != tvecs.rows) io::fail(kRead, path, "keys 'rvecs' and 'tvecs' have different view counts");
        }
    }

    const double xi = xiM.at<double>(0);
    std::vector<Camera> cams;
    try {
        if (rvecs.empty()) {
            cams.emplace_back(K.reshape(1, 3), D, xi, noArray(), noArray(), imageSize);
        } else {
            for (int i = 0; i < rvecs.rows; ++i)
                cams.emplace_back(K.reshape(1, 3), D, xi, rvecs.row(i).t(), tvecs.row(i).t(), imageSize);
        }
    } catch (const cv::Exception& e) {
        io::fail(kRead, path, std::string("invalid camera: ") + e.err, Error::StsBadArg);
    }
    return cams;
}

}  // namespace

std::vector<Camera> readOmnidirCalibration(const std::string& path) {
    try {
        return readOmnidirCalibrationImpl(path);
    } catch (const cv::Exception& e) {  // an OpenCV check (e.g. in a conversion)
        if (e.err.find(path) != std::string::npos) throw;
        io::fail(kRead, path, "malformed file: " + e.err);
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
        if (norm(c.K - c0.K, NORM_INF) != 0.0 || norm(c.D - c0.D, NORM_INF) != 0.0 || c.xi != c0.xi ||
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
    fs << "camera_matrix" << Mat(c0.K);
    fs << "distortion_coefficients" << Mat(c0.D).reshape(1, 1);
    fs << "xi" << c0.xi;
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
