// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// COLMAP's cameras.txt: one camera per line, "CAMERA_ID MODEL WIDTH HEIGHT PARAMS[]", '#' comments;
// and its binary cameras.bin, recognised by content (one set of model rules and checks for both).
// COLMAP puts pixel centres at half-integers (the upper-left pixel's centre is (0.5, 0.5)); ours
// sit at integers, so cx and cy move by -0.5 (EQUIRECTANGULAR's formula has the shift built in).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "colmap_binary.hpp"
#include "file_checks.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"

namespace cv {
namespace fisheyetri {

namespace {

using io::fail;
constexpr const char* kWhere = "readColmapCameras";

// COLMAP's camera models (src/colmap/sensor/models.h), by MODEL_ID: the parameter count, our model
// (-1: no exact counterpart, refused) and where its cx sits (cy follows). The fisheye models without
// four coefficients are OPENCV_FISHEYE with the missing ones zero (COLMAP's SIMPLE_RADIAL_FISHEYE:
// theta (1 + k theta^2); RADIAL_FISHEYE: + k2 theta^4; SIMPLE_FISHEYE / FISHEYE: theta), and
// single-focal ones repeat f. The one table of them: colmapCameraModels() hands it to Python.
struct ColmapModel {
    const char* name;
    int id;  // COLMAP's MODEL_ID (cameras.bin)
    int count;
    int model;  // a CameraModel, or -1
    int cx;  // index of cx in COLMAP's list; -1: no principal point (EQUIRECTANGULAR) or refused
};
const ColmapModel kModels[] = {
    {"SIMPLE_PINHOLE", 0, 3, MODEL_SIMPLE_PINHOLE, 1},
    {"PINHOLE", 1, 4, MODEL_PINHOLE, 2},
    {"SIMPLE_RADIAL", 2, 4, MODEL_SIMPLE_RADIAL, 1},
    {"RADIAL", 3, 5, MODEL_RADIAL, 1},
    {"OPENCV", 4, 8, MODEL_OPENCV, 2},
    {"OPENCV_FISHEYE", 5, 8, MODEL_OPENCV_FISHEYE, 2},
    {"FULL_OPENCV", 6, 12, MODEL_FULL_OPENCV, 2},
    {"FOV", 7, 5, MODEL_FOV, 2},
    {"SIMPLE_RADIAL_FISHEYE", 8, 4, MODEL_OPENCV_FISHEYE, 1},
    {"RADIAL_FISHEYE", 9, 5, MODEL_OPENCV_FISHEYE, 1},
    {"THIN_PRISM_FISHEYE", 10, 12, -1, -1},
    {"RAD_TAN_THIN_PRISM_FISHEYE", 11, 16, -1, -1},
    {"SIMPLE_DIVISION", 12, 4, -1, -1},
    {"DIVISION", 13, 5, -1, -1},
    {"SIMPLE_FISHEYE", 14, 3, MODEL_OPENCV_FISHEYE, 1},
    {"FISHEYE", 15, 4, MODEL_OPENCV_FISHEYE, 2},
    {"EUCM", 16, 6, MODEL_EUCM, 2},
    {"EQUIRECTANGULAR", 17, 2, MODEL_EQUIRECTANGULAR, -1},
};

const ColmapModel* modelById(int id) {
    for (const ColmapModel& c : kModels)
        if (c.id == id) return &c;
    return nullptr;
}

const ColmapModel* modelByName(const std::string& name) {
    for (const ColmapModel& c : kModels)
        if (name == c.name) return &c;
    return nullptr;
}

// Our parameters from COLMAP's (already shifted by -0.5 at cx, cy).
std::vector<double> ourParams(const ColmapModel& m, const std::vector<double>& c) {
    if (m.model != MODEL_OPENCV_FISHEYE || m.count == 8) return c;
    const bool oneFocal = m.cx == 1;
    std::vector<double> p = oneFocal ? std::vector<double>{c[0], c[0], c[1], c[2]}
                                     : std::vector<double>{c[0], c[1], c[2], c[3]};
    for (size_t i = static_cast<size_t>(m.cx) + 2; i < c.size(); ++i) p.push_back(c[i]);
    p.resize(8, 0.0);
    return p;
}

bool parseNumber(const std::string& s, double* v) {
    const char* b = s.data();
    const char* e = b + s.size();
    if (b != e && *b == '+') ++b;
    const std::from_chars_result r = std::from_chars(b, e, *v);
    return r.ec == std::errc() && r.ptr == e;
}

bool parseInteger(const std::string& s, long long* v) {
    const std::from_chars_result r = std::from_chars(s.data(), s.data() + s.size(), *v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::vector<std::string> tokens(const std::string& line) {
    std::vector<std::string> out;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

// One camera from COLMAP's parameters (in COLMAP's pixel convention); `cam` names it in messages.
void addCamera(std::map<int64, Camera>* cams, long long id, const ColmapModel& m, int width, int height,
               std::vector<double> c, const std::string& path, const std::string& cam) {
    if (m.cx >= 0) c[m.cx] -= 0.5, c[m.cx + 1] -= 0.5;
    CameraModel model = static_cast<CameraModel>(m.model);
    std::vector<double> p = ourParams(m, c);
    if (model == MODEL_FOV && p[4] == 0.0) {  // COLMAP's FOV at omega = 0 is its limit, the pinhole
        model = MODEL_PINHOLE;
        p.resize(4);
    }
    if (cams->count(id)) fail(kWhere, path, format("%s: CAMERA_ID %lld occurs twice", cam.c_str(), id));
    try {
        cams->emplace(id, Camera(model, p, noArray(), noArray(), Size(width, height)));
    } catch (const cv::Exception& e) {
        fail(kWhere, path, cam + ": invalid camera: " + e.err, Error::StsBadArg);
    }
}

// Little-endian reads within the bytes; an overrun says what needed the bytes.
struct BinaryReader {
    const std::string& bytes;
    const std::string& path;
    size_t pos = 0;
    template <class T>
    T get(const std::string& what) {
        if (bytes.size() - pos < sizeof(T))
            fail(kWhere, path,
                 format("cameras.bin truncated: %s needs %d bytes at byte %llu, the file has %llu; is it a complete "
                        "COLMAP cameras.bin (or a cameras.txt)?",
                        what.c_str(), static_cast<int>(sizeof(T)), static_cast<unsigned long long>(pos),
                        static_cast<unsigned long long>(bytes.size())));
        T v;
        std::memcpy(&v, bytes.data() + pos, sizeof(T));  // COLMAP writes little-endian, as every target here is
        pos += sizeof(T);
        return v;
    }
};

// COLMAP's cameras.bin: u64 count; per camera u32 CAMERA_ID, i32 MODEL_ID, u64 WIDTH, u64 HEIGHT,
// f64 PARAMS[] (src/colmap/scene/reconstruction_io_binary.cc); nothing after the last record.
std::map<int64, Camera> readColmapCamerasBin(const std::string& bytes, const std::string& path) {
    BinaryReader r{bytes, path};
    const uint64_t n = r.get<uint64_t>("the camera count");
    if (n == 0) fail(kWhere, path, "cameras.bin has no cameras (its count is 0)");
    if (n > (bytes.size() - 8) / 24)
        fail(kWhere, path,
             format("cameras.bin says %llu cameras, which need at least %llu bytes; the file has %llu: not a COLMAP "
                    "cameras.bin, or a truncated one",
                    static_cast<unsigned long long>(n), static_cast<unsigned long long>(8 + 24 * n),
                    static_cast<unsigned long long>(bytes.size())));
    std::map<int64, Camera> cams;
    for (uint64_t k = 0; k < n; ++k) {
        const std::string rec = format("camera record %llu", static_cast<unsigned long long>(k));
        const uint32_t id = r.get<uint32_t>(rec);
        const int32_t modelId = r.get<int32_t>(rec);
        const uint64_t width = r.get<uint64_t>(rec), height = r.get<uint64_t>(rec);
        const std::string cam = format("%s (camera %u)", rec.c_str(), id);
        const ColmapModel* m = modelById(modelId);
        if (!m)
            fail(kWhere, path, format("%s: MODEL_ID %d is not a COLMAP camera model", cam.c_str(), modelId),
                 Error::StsNotImplemented);
        if (m->model < 0)
            fail(kWhere, path,
                 format("%s: MODEL_ID %d (%s) has no exact counterpart among fisheyetri's models", cam.c_str(), modelId,
                        m->name),
                 Error::StsNotImplemented);
        if (width > 1000000 || height > 1000000)
            fail(kWhere, path, cam + ": WIDTH and HEIGHT must be integers in [0, 1e6]");
        std::vector<double> c(m->count);
        for (int i = 0; i < m->count; ++i) {
            c[i] = r.get<double>(format("%s (%s PARAMS)", rec.c_str(), m->name));
            if (!std::isfinite(c[i])) fail(kWhere, path, format("%s: PARAMS[%d] is not finite", cam.c_str(), i));
        }
        addCamera(&cams, id, *m, static_cast<int>(width), static_cast<int>(height), c, path, cam);
    }
    if (r.pos != bytes.size())
        fail(kWhere, path,
             format("cameras.bin has %llu bytes after its last camera record: not a COLMAP cameras.bin",
                    static_cast<unsigned long long>(bytes.size() - r.pos)));
    return cams;
}

}  // namespace

namespace io {

bool looksLikeColmapCamerasBin(const std::string& bytes) {
    // The count and the records add up to the file's size exactly, with known MODEL_IDs.
    if (bytes.size() < 8 + 24) return false;
    uint64_t n = 0;
    std::memcpy(&n, bytes.data(), 8);
    if (n == 0 || n > (bytes.size() - 8) / 24) return false;
    size_t pos = 8;
    for (uint64_t k = 0; k < n; ++k) {
        if (bytes.size() - pos < 24) return false;
        int32_t modelId = 0;
        std::memcpy(&modelId, bytes.data() + pos + 4, 4);
        const ColmapModel* m = modelById(modelId);
        if (!m) return false;
        const int count = m->count;
        pos += 24;
        if ((bytes.size() - pos) / 8 < static_cast<size_t>(count)) return false;
        pos += 8 * static_cast<size_t>(count);
    }
    return pos == bytes.size();
}

}  // namespace io

std::vector<ColmapCameraModel> colmapCameraModels() {
    std::vector<ColmapCameraModel> out;
    for (const ColmapModel& c : kModels) out.push_back({c.name, c.id, c.count, c.model});
    return out;
}

std::map<int64, Camera> readColmapCameras(const std::string& path) {
    return readColmapCamerasFromBuffer(io::readSmallFile(kWhere, path), path);
}

std::map<int64, Camera> readColmapCamerasFromBuffer(const std::string& text, const std::string& path) {
    if (text.size() > io::kMaxCalibrationFileBytes)
        fail(kWhere, path,
             format("is %llu bytes; calibration files are limited to %llu bytes (16 MiB)",
                    static_cast<unsigned long long>(text.size()),
                    static_cast<unsigned long long>(io::kMaxCalibrationFileBytes)),
             Error::StsOutOfRange);
    // cameras.txt is text; COLMAP's binary cameras.bin (NUL bytes in its counts) is read by its layout.
    if (text.find('\0') != std::string::npos) {
        if (io::looksLikeColmapCamerasBin(text) || (path.size() >= 4 && path.compare(path.size() - 4, 4, ".bin") == 0))
            return readColmapCamerasBin(text, path);
        fail(kWhere, path,
             "contains NUL bytes, and is neither a cameras.txt nor a COLMAP cameras.bin (its size does not fit the "
             "count and records of one)");
    }
    std::map<int64, Camera> cams;
    size_t start = 0;
    for (int lineNo = 1; start < text.size(); ++lineNo) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        const std::vector<std::string> tok = tokens(text.substr(start, end - start));
        start = end + 1;
        if (tok.empty() || tok[0][0] == '#') continue;
        const std::string at = format("line %d", lineNo);
        if (tok.size() < 4)
            fail(kWhere, path, at + ": expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS[], got " +
                                   std::to_string(tok.size()) + " fields");
        long long id = 0, width = 0, height = 0;
        if (!parseInteger(tok[0], &id) || id < 0 || id > 0xffffffffLL)
            fail(kWhere, path, at + ": CAMERA_ID '" + tok[0] + "' is not an integer in [0, 2^32)");
        const std::string cam = format("%s (camera %lld)", at.c_str(), id);
        const ColmapModel* m = modelByName(tok[1]);
        if (!m) fail(kWhere, path, cam + ": MODEL '" + tok[1] + "' is not a COLMAP camera model", Error::StsNotImplemented);
        if (m->model < 0)
            fail(kWhere, path, cam + ": MODEL '" + tok[1] + "' has no exact counterpart among fisheyetri's models",
                 Error::StsNotImplemented);
        if (!parseInteger(tok[2], &width) || !parseInteger(tok[3], &height) || width < 0 || height < 0 ||
            width > 1000000 || height > 1000000)
            fail(kWhere, path, cam + ": WIDTH and HEIGHT must be integers in [0, 1e6]");
        if (static_cast<int>(tok.size()) - 4 != m->count)
            fail(kWhere, path,
                 format("%s: PARAMS: a %s camera has %d parameters, got %d", cam.c_str(), m->name, m->count,
                        static_cast<int>(tok.size()) - 4));
        std::vector<double> c(m->count);
        for (int i = 0; i < m->count; ++i)
            if (!parseNumber(tok[4 + i], &c[i]) || !std::isfinite(c[i]))
                fail(kWhere, path, format("%s: PARAMS[%d] '%s' is not a finite number", cam.c_str(), i, tok[4 + i].c_str()));
        addCamera(&cams, id, *m, static_cast<int>(width), static_cast<int>(height), c, path, cam);
    }
    if (cams.empty()) fail(kWhere, path, "has no camera line (CAMERA_ID MODEL WIDTH HEIGHT PARAMS[])");
    return cams;
}

void colmapToOpenCVPixels(InputArray colmapPoints, OutputArray imagePoints) {
    Mat src = colmapPoints.getMat();
    if (src.empty()) {
        imagePoints.release();
        return;
    }
    if (src.depth() != CV_32F && src.depth() != CV_64F)
        CV_Error(Error::StsBadArg, "colmapToOpenCVPixels: colmapPoints must be CV_32F or CV_64F");
    const bool rows2 = src.channels() == 1 && src.dims == 2 && src.cols == 2;
    const bool chan2 = src.channels() == 2 && (src.rows == 1 || src.cols == 1);
    if (!rows2 && !chan2)
        CV_Error(Error::StsBadArg, "colmapToOpenCVPixels: colmapPoints must be (N, 2) or N two-channel points");
    Mat dst;
    src.convertTo(dst, src.depth(), 1.0, -0.5);
    dst.copyTo(imagePoints);
}

}  // namespace fisheyetri
}  // namespace cv
