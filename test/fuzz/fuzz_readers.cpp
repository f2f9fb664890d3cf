// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Calibration readers on arbitrary bytes: a cv::Exception naming the file, or valid cameras.
#include <unistd.h>

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "harness.hpp"
#include "opencv2/fisheyetri.hpp"

namespace ft = cv::fisheyetri;

namespace fisheyetri_fuzz {

namespace {

using Reader = std::function<std::vector<ft::Camera>(const std::string& path)>;

// The bytes as a file with the given extension (the readers take paths; FileStorage picks the
// format by extension). One file per process, so parallel fuzzing jobs do not share it.
std::string writeInput(const uint8_t* data, size_t size, const char* extension) {
    const char* dir = std::getenv("TMPDIR");
    const std::string path = std::string(dir && *dir ? dir : "/tmp") + "/fisheyetri_fuzz_" +
                             std::to_string(static_cast<long>(getpid())) + extension;
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error("fuzz: cannot write " + path);
    if (size > 0 && std::fwrite(data, 1, size, f) != size) {
        std::fclose(f);
        throw std::runtime_error("fuzz: cannot write " + path);
    }
    std::fclose(f);
    return path;
}

// The contract of every reader: either cameras that pass Camera::validate, or a cv::Exception
// whose message names the file. Any other exception escapes (a finding).
void readerTarget(const Reader& read, const char* extension, const uint8_t* data, size_t size) {
    const std::string path = writeInput(data, size, extension);
    std::vector<ft::Camera> cams;
    try {
        cams = read(path);
    } catch (const cv::Exception& e) {
        std::remove(path.c_str());
        if (std::string(e.what()).find(path) == std::string::npos)
            throw Violation("reader error does not name the file: " + std::string(e.what()));
        return;
    }
    std::remove(path.c_str());
    for (size_t i = 0; i < cams.size(); ++i) {
        try {
            cams[i].validate("fuzz");
        } catch (const cv::Exception& e) {
            throw Violation("reader returned an invalid camera " + std::to_string(i) + ": " + e.what());
        }
    }
}

}  // namespace

void fuzzOmnidirYaml(const uint8_t* d, size_t n) { readerTarget(ft::readOmnidirCalibration, ".yml", d, n); }
void fuzzOmnidirXml(const uint8_t* d, size_t n) { readerTarget(ft::readOmnidirCalibration, ".xml", d, n); }
void fuzzOmnidirJson(const uint8_t* d, size_t n) { readerTarget(ft::readOmnidirCalibration, ".json", d, n); }
void fuzzKalibrCamchain(const uint8_t* d, size_t n) { readerTarget(ft::readKalibrCamchain, ".yaml", d, n); }
void fuzzKalibrCamera(const uint8_t* d, size_t n) {
    readerTarget([](const std::string& p) { return std::vector<ft::Camera>{ft::readKalibrCamera(p, "cam0")}; },
                 ".yaml", d, n);
}
// OpenVINS-style camchains (T_imu_cam, flat transforms) in the IMU's frame: every transform path.
void fuzzKalibrImuFrame(const uint8_t* d, size_t n) {
    readerTarget([](const std::string& p) { return ft::readKalibrCamchainInFrame(p, "imu"); }, ".yaml", d, n);
}
// cv::calibrateCamera / cv::fisheye FileStorage outputs; the first byte's parity picks the lens
// ("auto" or "fisheye") so that both model paths are fuzzed.
void fuzzOpenCVCalibration(const uint8_t* d, size_t n) {
    const char* lens = n > 0 && (d[0] & 1) ? "fisheye" : "auto";
    readerTarget([lens](const std::string& p) { return ft::readOpenCVCalibration(p, lens); }, ".yml", d, n);
}
void fuzzBasalt(const uint8_t* d, size_t n) { readerTarget(ft::readBasaltCalibration, ".json", d, n); }
void fuzzColmapCameras(const uint8_t* d, size_t n) {
    readerTarget(
        [](const std::string& p) {
            std::vector<ft::Camera> cams;
            for (const auto& kv : ft::readColmapCameras(p)) cams.push_back(kv.second);
            return cams;
        },
        ".txt", d, n);
}
// The same reader on bytes named .bin (cameras.bin's layout path; the seeds are binary models' cameras).
void fuzzColmapCamerasBin(const uint8_t* d, size_t n) {
    readerTarget(
        [](const std::string& p) {
            std::vector<ft::Camera> cams;
            for (const auto& kv : ft::readColmapCameras(p)) cams.push_back(kv.second);
            return cams;
        },
        ".bin", d, n);
}
// VINS-Fusion configs: the config alone (its camera files do not exist beside the fuzz input, so the
// parse, the name checks and the pose matrices are what is fuzzed).
void fuzzVinsFusion(const uint8_t* d, size_t n) { readerTarget(ft::readVinsFusionConfig, ".yaml", d, n); }
void fuzzCamodocal(const uint8_t* d, size_t n) {
    readerTarget([](const std::string& p) { return std::vector<ft::Camera>{ft::readCamodocalCamera(p)}; }, ".yaml", d, n);
}
// The dispatcher picks a reader from the content (the seeds are one file of each format). Inputs it
// routes to readOmnidirCalibration are left to the omnidir_* targets, whose cv::FileStorage
// findings are pending (test/fuzz/pending): here they would only find those again.
void fuzzReadCameras(const uint8_t* d, size_t n) {
    readerTarget(
        [](const std::string& p) {
            if (ft::detectCalibrationFormat(p) == "omnidir") return std::vector<ft::Camera>{};
            return ft::readCameras(p);
        },
        ".cal", d, n);
}

}  // namespace fisheyetri_fuzz
