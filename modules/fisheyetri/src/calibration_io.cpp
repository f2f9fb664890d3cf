// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// cv::omnidir FileStorage calibration: reader and writer (the other formats: src/io/).
#include "opencv2/fisheyetri/calibration_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "io/file_checks.hpp"

namespace cv {
namespace fisheyetri {

namespace {

using io::fail;
using io::requireReadable;
using io::requireUniqueKeys;

// ---------------------------------------------------------------- cv::omnidir FileStorage

Mat readMatKey(const FileStorage& fs, const char* key, const std::string& path, bool required) {
    const FileNode node = fs[key];
    if (node.empty() || node.isNone()) {
        if (required) fail("readOmnidirCalibration", path, format("missing key '%s'", key));
        return Mat();
    }
    Mat m;
    if (node.isReal() || node.isInt()) {
        m = (Mat_<double>(1, 1) << static_cast<double>(node));
    } else if (node.isSeq()) {  // a plain list of numbers
        std::vector<double> v;
        for (const FileNode& e : node) {
            if (!e.isReal() && !e.isInt()) fail("readOmnidirCalibration", path, format("key '%s' is not numeric", key));
            v.push_back(static_cast<double>(e));
        }
        m = Mat(v, true).reshape(1, 1);
    } else {
        // An opencv-matrix: its header must agree with its data before cv::Mat allocates rows x
        // cols (a corrupted "rows" would otherwise ask for gigabytes; found by fuzz_omnidir_yaml).
        if (node.isMap()) {
            const FileNode rows = node["rows"], cols = node["cols"], data = node["data"];
            const bool intHeader = rows.isInt() && cols.isInt() && static_cast<int>(rows) >= 0 &&
                                   static_cast<int>(cols) >= 0;
            const long long cells = intHeader ? static_cast<long long>(static_cast<int>(rows)) * static_cast<int>(cols) : -1;
            const std::string dt = node["dt"].isString() ? static_cast<std::string>(node["dt"]) : "";
            const long long channels = !dt.empty() && dt[0] >= '1' && dt[0] <= '4' ? dt[0] - '0' : 1;
            if (!intHeader || data.empty() || !data.isSeq() || cells * channels != static_cast<long long>(data.size()))
                fail("readOmnidirCalibration", path, format("key '%s' is not a matrix (rows x cols does not match its data)", key));
        }
        try {
            node >> m;
        } catch (const cv::Exception&) {
            fail("readOmnidirCalibration", path, format("key '%s' is not a matrix", key));
        }
        if (m.empty()) fail("readOmnidirCalibration", path, format("key '%s' is not a matrix", key));
    }
    Mat d;
    m.convertTo(d, CV_64F);
    d = d.reshape(1);
    for (auto it = d.begin<double>(); it != d.end<double>(); ++it)
        if (!std::isfinite(*it)) fail("readOmnidirCalibration", path, format("key '%s' has non-finite entries", key));
    return d;
}

// N x 3 (or N x 1 three-channel, or 3 x 1 for a single view) -> N rows of 3.
Mat asRows3(Mat m, const char* key, const std::string& path) {
    if (m.total() % 3 != 0) fail("readOmnidirCalibration", path, format("key '%s' must hold 3 values per view", key));
    return m.reshape(1, static_cast<int>(m.total() / 3));
}

}  // namespace

namespace {
std::vector<Camera> readOmnidirCalibrationImpl(const std::string& path);
}

std::vector<Camera> readOmnidirCalibration(const std::string& path) {
    try {
        return readOmnidirCalibrationImpl(path);
    } catch (const cv::Exception& e) {  // an OpenCV check inside FileStorage / FileNode
        if (e.err.find(path) != std::string::npos) throw;
        fail("readOmnidirCalibration", path, "malformed file: " + e.err);
    }
}

namespace {
std::vector<Camera> readOmnidirCalibrationImpl(const std::string& path) {
    const char* where = "readOmnidirCalibration";
    requireReadable(where, path);
    // OpenCV 4.6's parsers crash (a null read in FileStorage::open) on NUL bytes, found by
    // fuzz_omnidir_xml: a text calibration has none, so refuse them first (.gz is compressed).
    if (path.size() < 3 || path.compare(path.size() - 3, 3, ".gz") != 0) {
        std::ifstream in(path, std::ios::binary);
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (bytes.find('\0') != std::string::npos) fail(where, path, "contains NUL bytes (not a text calibration file)");
        // Its JSON and YAML parsers recurse per bracket: deep nesting overflows the stack.
        int depth = 0, deepest = 0;
        for (char c : bytes) {
            depth += (c == '[' || c == '{') - (c == ']' || c == '}');
            deepest = std::max(deepest, depth);
        }
        if (deepest > 256) fail(where, path, format("nests brackets %d deep (at most 256)", deepest));
    }
    FileStorage fs;
    try {
        fs.open(path, FileStorage::READ);
    } catch (const cv::Exception& e) {
        fail(where, path, std::string("not a FileStorage file: ") + e.err);
    }
    if (!fs.isOpened()) fail(where, path, "not a FileStorage file");
    // A file cut after its header has a root that is not a map: fs[key] would assert isMap().
    const FileNode top = fs.root();
    if (!top.isMap()) fail(where, path, "not a calibration (the top level is not a map of keys)");
    {
        std::vector<std::string> keys;
        for (const FileNode& e : top) keys.push_back(e.name());
        requireUniqueKeys(keys, where, path, "");
    }

    const Mat K = readMatKey(fs, "camera_matrix", path, true);
    if (K.total() != 9) fail(where, path, "key 'camera_matrix' must be 3x3");
    const Mat D = readMatKey(fs, "distortion_coefficients", path, true);
    if (D.total() != 4) fail(where, path, "key 'distortion_coefficients' must hold 4 values (k1, k2, p1, p2)");
    const Mat xiM = readMatKey(fs, "xi", path, true);
    if (xiM.total() != 1) fail(where, path, "key 'xi' must be a single value");
    Size imageSize;
    const FileNode w = fs["image_width"], h = fs["image_height"];
    if (!w.empty() && !h.empty()) imageSize = Size(static_cast<int>(w), static_cast<int>(h));

    Mat rvecs, tvecs;
    const Mat ext = readMatKey(fs, "extrinsic_parameters", path, false);
    if (!ext.empty()) {
        if (ext.total() % 6 != 0) fail(where, path, "key 'extrinsic_parameters' must be N x 6 (rvec, tvec per view)");
        const Mat e = ext.reshape(1, static_cast<int>(ext.total() / 6));
        rvecs = e.colRange(0, 3).clone();
        tvecs = e.colRange(3, 6).clone();
    } else {
        const Mat r = readMatKey(fs, "rvecs", path, false), t = readMatKey(fs, "tvecs", path, false);
        if (r.empty() != t.empty())
            fail(where, path, format("key '%s' is missing (rvecs and tvecs go together)", r.empty() ? "rvecs" : "tvecs"));
        if (!r.empty()) {
            rvecs = asRows3(r, "rvecs", path);
            tvecs = asRows3(t, "tvecs", path);
            if (rvecs.rows != tvecs.rows) fail(where, path, "keys 'rvecs' and 'tvecs' have different view counts");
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
        fail(where, path, std::string("invalid camera: ") + e.err, Error::StsBadArg);
    }
    return cams;
}
}  // namespace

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
        fail(where, path, std::string("cannot write: ") + e.err, Error::StsError);
    }
    if (!fs.isOpened()) fail(where, path, "cannot write the file", Error::StsError);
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
