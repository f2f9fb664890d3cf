// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// readCameras: the calibration format of a file from its content (the rule is documented in
// calibration_io.hpp), then that format's reader. Plain scans, no regular expressions (libstdc++'s
// recurse per character and overflow the stack on long hostile lines).
#include <cctype>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "colmap_binary.hpp"
#include "file_checks.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"

namespace cv {
namespace fisheyetri {

namespace {

std::vector<std::string> linesOf(const std::string& text) {
    std::vector<std::string> lines;
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return lines;
}

// The line is "<key>" + optional blanks + ':' (at column 0, a top-level YAML key). With
// digits = true, key is a prefix followed by one or more digits (cam0, cam12).
bool isTopLevelKey(const std::string& line, const std::string& key, bool digits = false) {
    if (line.compare(0, key.size(), key) != 0) return false;
    size_t i = key.size();
    if (digits) {
        const size_t d = i;
        while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
        if (i == d) return false;
    }
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    return i < line.size() && line[i] == ':';
}

// "<integer> <UPPER_CASE_WORD> ..." (a COLMAP cameras.txt line).
bool isColmapLine(const std::string& line) {
    size_t i = line.find_first_not_of(" \t");
    const size_t d = i;
    while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
    if (i == d || i >= line.size() || (line[i] != ' ' && line[i] != '\t')) return false;
    i = line.find_first_not_of(" \t", i);
    const size_t w = i;
    while (i < line.size() && (std::isupper(static_cast<unsigned char>(line[i])) || line[i] == '_')) ++i;
    return i > w && w != std::string::npos && (i == line.size() || line[i] == ' ' || line[i] == '\t' || line[i] == '\r');
}

// The text has the key in JSON ("key") or XML (<key> or <key attributes>).
bool hasKey(const std::string& text, bool xml, const char* key) {
    if (!xml) return text.find(std::string("\"") + key + "\"") != std::string::npos;
    const std::string open = std::string("<") + key;
    for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
        const size_t next = at + open.size();
        if (next < text.size() && (text[next] == '>' || text[next] == ' ' || text[next] == '\t')) return true;
    }
    return false;
}

// An OpenCV calibration's keys: camera_matrix (or K) and distortion_coefficients (or D).
bool hasOpenCVKeys(const std::string& text, bool xml) {
    return (hasKey(text, xml, "camera_matrix") || hasKey(text, xml, "K")) &&
           (hasKey(text, xml, "distortion_coefficients") || hasKey(text, xml, "D"));
}

// Why the bytes are not JSON: nlohmann's reason, or "" when they parse. SAX, so that nothing is built
// (and deep nesting costs no recursion); comments are allowed, as cv::FileStorage writes them.
std::string jsonError(const std::string& text) {
    struct Checker : nlohmann::json_sax<nlohmann::json> {
        std::string error;
        bool null() override { return true; }
        bool boolean(bool) override { return true; }
        bool number_integer(number_integer_t) override { return true; }
        bool number_unsigned(number_unsigned_t) override { return true; }
        bool number_float(number_float_t, const string_t&) override { return true; }
        bool string(string_t&) override { return true; }
        bool binary(binary_t&) override { return true; }
        bool start_object(std::size_t) override { return true; }
        bool key(string_t&) override { return true; }
        bool end_object() override { return true; }
        bool start_array(std::size_t) override { return true; }
        bool end_array() override { return true; }
        bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
            error = e.what();
            return false;
        }
    } checker;
    nlohmann::json::sax_parse(text, &checker, nlohmann::json::input_format_t::json, true, true);
    return checker.error;
}

// The reader of each format name readCameras takes (named; "auto" detects one of them first).
const char* const kFormats[] = {"omnidir", "opencv", "opencv-fisheye", "kalibr", "basalt", "colmap", "camodocal", "vins"};

}  // namespace

String detectCalibrationFormat(const std::string& path) {
    const char* where = "readCameras";
    const std::string text = io::readSmallFile(where, path);
    if (path.size() >= 3 && path.compare(path.size() - 3, 3, ".gz") == 0) return "omnidir";
    if (io::looksLikeColmapCamerasBin(text)) return "colmap";  // binary: its count and records fill the file
    // Only the head decides: a calibration states its kind in its first keys.
    const std::string head = text.substr(0, 65536);
    const size_t first = head.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) io::fail(where, path, "is empty");
    // cv::omnidir files have xi; cv::calibrateCamera / cv::fisheye files ("opencv") do not.
    if (head[first] == '{') {
        if (head.find("\"value0\"") != std::string::npos) return "basalt";
        if (hasKey(head, false, "camera_matrix") || hasKey(head, false, "K"))
            return !hasKey(head, false, "xi") && hasOpenCVKeys(head, false) ? "opencv" : "omnidir";
        const std::string why = jsonError(text);
        if (!why.empty()) io::fail(where, path, "not valid JSON (" + why + ")");
        io::fail(where, path, "JSON without 'value0' (basalt) or 'camera_matrix' (cv::omnidir)");
    }
    if (head.compare(first, 5, "<?xml") == 0 || head.find("<opencv_storage>") != std::string::npos)
        return !hasKey(head, true, "xi") && hasOpenCVKeys(head, true) ? "opencv" : "omnidir";
    const std::vector<std::string> lines = linesOf(head);
    const auto topLevel = [&](const char* key) {
        for (const std::string& line : lines)
            if (isTopLevelKey(line, key)) return true;
        return false;
    };
    if (topLevel("model_type")) return "camodocal";
    if (topLevel("cam0_calib")) return "vins";
    if (topLevel("camera_matrix") || (topLevel("K") && topLevel("D"))) return topLevel("xi") ? "omnidir" : "opencv";
    for (const std::string& line : lines)
        if (isTopLevelKey(line, "cam", true)) return "kalibr";
    for (const std::string& line : lines) {
        const size_t c = line.find_first_not_of(" \t\r");
        if (c == std::string::npos || line[c] == '#') continue;
        if (isColmapLine(line)) return "colmap";
        break;
    }
    io::fail(where, path,
             "cannot tell the calibration format (no 'value0' for basalt, 'camera_matrix' for cv::omnidir, 'cam0' "
             "for Kalibr, 'model_type' for camodocal, nor a COLMAP cameras.txt line 'CAMERA_ID MODEL WIDTH HEIGHT "
             "PARAMS[]')");
}

std::vector<Camera> readCamerasWithFormat(const std::string& path, const String& format, String& formatRead) {
    formatRead.clear();
    bool known = format == "auto";
    for (const char* f : kFormats) known = known || format == f;
    if (!known) {
        std::string names = "auto";
        for (const char* f : kFormats) names += std::string(", ") + f;
        CV_Error(Error::StsBadArg, "readCameras: format '" + format + "' is not one of " + names);
    }
    const bool detected = format == "auto";
    const String fmt = detected ? detectCalibrationFormat(path) : format;
    formatRead = fmt;  // before the reader: its error is that format's
    if (fmt == "basalt") return readBasaltCalibration(path);
    if (fmt == "kalibr") return readKalibrCamchain(path);
    if (fmt == "camodocal") return {readCamodocalCamera(path)};
    // Detected: the file's fisheye_model (or its coefficient count) decides; named: the caller's lens.
    if (fmt == "opencv") return readOpenCVCalibration(path, detected ? "auto" : "perspective");
    if (fmt == "opencv-fisheye") return readOpenCVCalibration(path, "fisheye");
    if (fmt == "vins") return readVinsFusionConfig(path);
    if (fmt == "colmap") {
        std::vector<Camera> cams;
        for (const auto& kv : readColmapCameras(path)) cams.push_back(kv.second);
        return cams;
    }
    return readOmnidirCalibration(path);
}

std::vector<Camera> readCameras(const std::string& path) {
    String formatRead;
    return readCamerasWithFormat(path, "auto", formatRead);
}

}  // namespace fisheyetri
}  // namespace cv
