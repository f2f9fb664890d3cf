// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Triangulation of a real chessboard seen by an omnidirectional (unified-model) camera, against the
// board's known geometry. Data: opencv_contrib's ccalib tutorial (omni_calib_data.xml, Apache-2.0):
// 15 views of a 9x6 board (pitch 0.2), 1280x960 images.
//
//  1. cv::omnidir::calibrate on all views (object and image points as CV_64F) gives K, D, xi and
//     per-view board -> camera poses (only the views it keeps, `idx`).
//  2. The views become calibrated cameras observing one static board (world = board frame).
//  3. Each of the 54 corners is triangulated from all kept views, and from --samples random pairs
//     and random triples of views (seeded), with every method; errors against the object points.
//
// The poses come from the same detections (an in-sample test): the errors measure how well the
// triangulation inverts the calibrated model, not an independent ground truth.
//
//   omnidir_chessboard [--data=FILE] [--methods=all] [--samples=200] [--seed=2015] [--flags=0]
//                      [--csv=out.csv] [--json=out.json] [--save-calibration=calib.yml]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "opencv2/fisheyetri.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"
#include "sample_util.hpp"

namespace ft = cv::fisheyetri;
namespace fs = fisheyetri_samples;

int main(int argc, char** argv) {
    const cv::String keys =
        std::string("{help h    |       | print this help}"
        "{data      | " FISHEYETRI_DATA_DIR "/omnidir-tutorial/omni_calib_data.xml | FileStorage with objectPoints, imagePoints, imageSize}")
        + fs::methodsKey() +
        "{samples   | 200   | random pairs and random triples of views per corner}"
        "{seed      | 2015  | seed of the random view subsets}"
        "{flags     | 0     | cv::omnidir::calibrate flags}"
        "{save-calibration |  | write the calibration (writeOmnidirCalibration) to this file}"
        + fs::outputKeys("the results");
    cv::CommandLineParser cli(argc, argv, keys);
    cli.about("Triangulates a real chessboard seen by an omnidirectional camera (opencv_contrib omnidir tutorial data).");
    if (fs::helpPrinted(cli)) return 0;
    const std::string path = cli.get<std::string>("data"), csvPath = cli.get<std::string>("csv"),
                      jsonPath = cli.get<std::string>("json"), savePath = cli.get<std::string>("save-calibration");
    const int samples = cli.get<int>("samples"), flags = cli.get<int>("flags");
    const uint64_t seed = static_cast<uint64_t>(cli.get<double>("seed"));
    const std::string methodsArg = cli.get<std::string>("methods");
    if (!cli.check() || samples < 0) {
        cli.printErrors();
        std::fprintf(stderr, "omnidir_chessboard: --samples must be >= 0\n");
        return 2;
    }
    std::vector<fs::NamedMethod> methods;
    if (!fs::parseMethodsArg("omnidir_chessboard", methodsArg, methods)) return 2;

    // ---- read the detections (object and image points to CV_64F, as calibrate needs one depth)
    std::vector<cv::Mat> objRaw, imgRaw;
    cv::Size imageSize;
    {
        cv::FileStorage fs(path, cv::FileStorage::READ);
        if (!fs.isOpened()) {
            std::fprintf(stderr, "omnidir_chessboard: cannot open %s (use --data=FILE)\n", path.c_str());
            return 1;
        }
        fs["objectPoints"] >> objRaw;
        fs["imagePoints"] >> imgRaw;
        fs["imageSize"] >> imageSize;
    }
    if (objRaw.empty() || objRaw.size() != imgRaw.size()) {
        std::fprintf(stderr, "omnidir_chessboard: %s needs objectPoints and imagePoints with one entry per view\n", path.c_str());
        return 1;
    }
    const int views = static_cast<int>(objRaw.size());
    std::vector<cv::Mat> obj(views), img(views);
    for (int k = 0; k < views; ++k) {
        objRaw[k].reshape(3, static_cast<int>(objRaw[k].total() * objRaw[k].channels() / 3)).convertTo(obj[k], CV_64FC3);
        imgRaw[k].reshape(2, static_cast<int>(imgRaw[k].total() * imgRaw[k].channels() / 2)).convertTo(img[k], CV_64FC2);
        if (obj[k].rows != obj[0].rows || img[k].rows != obj[k].rows || cv::norm(obj[k], obj[0], cv::NORM_INF) != 0.0) {
            std::fprintf(stderr, "omnidir_chessboard: every view must see the same board corners in the same order\n");
            return 1;
        }
    }
    const int corners = obj[0].rows;
    std::printf("fisheyetri: omnidir chessboard (opencv_contrib ccalib tutorial data, Apache-2.0)\n");
    std::printf("data %s: %d views x %d corners, image %dx%d\n", path.c_str(), views, corners, imageSize.width,
                imageSize.height);

    // ---- calibrate
    cv::Mat K, D, xiM, idx;
    std::vector<cv::Mat> rvecs, tvecs;
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 200, 1e-8);
    const double rms = cv::omnidir::calibrate(obj, img, imageSize, K, xiM, D, rvecs, tvecs, flags, criteria, idx);
    const double xi = xiM.at<double>(0);
    std::vector<int> used;
    for (int i = 0; i < static_cast<int>(idx.total()); ++i) used.push_back(idx.at<int>(i));
    std::printf("cv::omnidir::calibrate (flags %d, COUNT+EPS 200, 1e-8): rms %.4f px, xi %.4f, fx %.2f fy %.2f s %.4f cx %.2f "
                "cy %.2f, D (%.4f, %.4f, %.5f, %.5f); %d of %d views kept\n",
                flags, rms, xi, K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 1), K.at<double>(0, 2),
                K.at<double>(1, 2), D.at<double>(0), D.at<double>(1), D.at<double>(2), D.at<double>(3),
                static_cast<int>(used.size()), views);
    std::vector<ft::Camera> cams;
    for (size_t i = 0; i < used.size(); ++i) cams.emplace_back(K, D, xi, rvecs[i], tvecs[i], imageSize);
    if (cams.size() < 2) {
        std::fprintf(stderr, "omnidir_chessboard: calibrate kept fewer than two views\n");
        return 1;
    }
    if (!savePath.empty()) ft::writeOmnidirCalibration(savePath, cams);
    double maxAngle = 0.0, reproj = 0.0;
    for (size_t i = 0; i < used.size(); ++i) {
        const ft::Camera& c = cams[i];
        for (int j = 0; j < corners; ++j) {
            const cv::Vec3d X = obj[used[i]].at<cv::Vec3d>(j);
            const cv::Vec3d Xc = c.R_cam_from_world * X + c.t_cam_from_world;
            maxAngle = std::max(maxAngle, std::acos(Xc[2] / cv::norm(Xc)) * 180.0 / CV_PI);
            cv::Vec2d q;
            c.projectCam(Xc, q);
            reproj += cv::norm(q - img[used[i]].at<cv::Vec2d>(j));
        }
    }
    std::printf("field of view: the model images rays up to %.1f deg off axis; the corners are seen up to %.1f deg; mean "
                "reprojection of the board through the calibration %.4f px\n",
                cams[0].maxRayAngle() * 180.0 / CV_PI, maxAngle, reproj / (used.size() * corners));
    std::printf("world = board frame (pitch 0.2); errors in board units; %d random pairs and %d random triples per corner, "
                "seed %llu\n", samples, samples, static_cast<unsigned long long>(seed));

    // ---- triangulate: all views, random pairs, random triples
    const int V = static_cast<int>(cams.size());
    std::mt19937_64 gen(seed);
    std::vector<std::vector<std::vector<int>>> subsets(3);  // [all, pairs, triples][corner*samples + s] -> views
    for (int j = 0; j < corners; ++j) {
        std::vector<int> all(V);
        for (int v = 0; v < V; ++v) all[v] = v;
        subsets[0].push_back(all);
        for (int size = 2; size <= 3; ++size)
            for (int s = 0; s < samples; ++s) {
                std::vector<int> perm = all;
                for (int a = 0; a < size; ++a) {  // partial Fisher-Yates on raw generator bits
                    const int b = a + static_cast<int>(gen() % static_cast<uint64_t>(V - a));
                    std::swap(perm[a], perm[b]);
                }
                subsets[size - 1].emplace_back(perm.begin(), perm.begin() + size);
            }
    }
    const char* subsetNames[3] = {"all views", "random pairs", "random triples"};
    std::ostringstream csv;
    csv << "subset,method,triangulations,with_estimate,mean_3d_error,median_3d_error,p90_3d_error,max_3d_error,"
        << fs::statusCsvColumns() << '\n';
    cv::FileStorage json;
    fs::openJson(json, jsonPath);
    if (json.isOpened()) {
        json << "rms" << rms << "xi" << xi << "views_kept" << V << "samples" << samples << "seed" << static_cast<double>(seed)
             << "results" << "[";
    }
    std::printf("\n  %-15s %-10s %7s %11s %11s %11s %11s  %s\n", "subset", "method", "tried", "mean 3-D", "median 3-D",
                "p90 3-D", "max 3-D", "statuses");
    for (int si = 0; si < 3; ++si) {
        for (const auto& m : methods) {
            ft::TriangulationParams params;
            params.method = m.code;
            fs::ErrorSummary sum;
            for (size_t k = 0; k < subsets[si].size(); ++k) {
                const int j = si == 0 ? static_cast<int>(k) : static_cast<int>(k) / std::max(samples, 1);
                std::vector<ft::Camera> sc;
                std::vector<cv::Vec2d> px;
                for (int v : subsets[si][k]) sc.push_back(cams[v]), px.push_back(img[used[v]].at<cv::Vec2d>(j));
                const ft::TriangulationResult r = ft::triangulate(sc, px, params);
                ++sum.tried;
                ++sum.statuses[r.status];
                if (std::isfinite(r.point[0])) sum.errors.push_back(cv::norm(r.point - obj[0].at<cv::Vec3d>(j)));
            }
            std::printf("  %-15s %-10s %7d %11.6f %11.6f %11.6f %11.6f  %s\n", subsetNames[si], m.name.c_str(), sum.tried,
                        sum.mean(), sum.quantile(0.5), sum.quantile(0.9), sum.quantile(1.0),
                        fs::statusText(sum.statuses).c_str());
            csv << subsetNames[si] << ',' << m.name << ',' << sum.tried << ',' << sum.errors.size() << ',' << sum.mean() << ','
                << sum.quantile(0.5) << ',' << sum.quantile(0.9) << ',' << sum.quantile(1.0) << ',';
            fs::writeStatusColumns(csv, sum.statuses);
            csv << '\n';
            if (json.isOpened()) {
                json << "{" << "subset" << subsetNames[si] << "method" << m.name << "triangulations" << sum.tried
                     << "mean_3d_error" << sum.mean() << "median_3d_error" << sum.quantile(0.5) << "max_3d_error"
                     << sum.quantile(1.0);
                fs::writeStatusJson(json, sum.statuses);
                json << "}";
            }
        }
    }
    fs::closeJsonList(json);
    if (!fs::writeTextFile("omnidir_chessboard", csvPath, csv.str())) return 1;
    return 0;
}
