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
//   omnidir_chessboard [--data=FILE] [--methods=auto] [--samples=200] [--seed=2015] [--flags=0]
//                      [--csv=out.csv] [--json=out.json] [--save-calibration=calib.yml]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/ccalib/omnidir.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "opencv2/fisheyetri.hpp"
#include "opencv2/fisheyetri/calibration_io.hpp"

namespace ft = cv::fisheyetri;

#ifndef FISHEYETRI_DATA_DIR
#define FISHEYETRI_DATA_DIR "data"
#endif

namespace {

// Every method the library may offer; --methods=auto runs those available in this build.
const std::vector<std::pair<std::string, int>> kMethods{
    {"LOCAL", ft::METHOD_LOCAL},
    {"ALGEBRAIC", ft::METHOD_ALGEBRAIC},
    {"SDP", ft::METHOD_SDP},
};

bool methodAvailable(int method) {
    ft::TriangulationParams p;
    p.method = method;
    try {
        const ft::Camera a(cv::Matx33d::eye(), cv::noArray(), 0.5), b(cv::Matx33d::eye(), cv::noArray(), 0.5,
                                                                      cv::Vec3d(0, 0, 0), cv::Vec3d(-1, 0, 0));
        ft::triangulate({a, b}, std::vector<cv::Point2d>{{0.1, 0.0}, {-0.1, 0.0}}, p);
        return true;
    } catch (const cv::Exception&) {
        return false;
    }
}

std::vector<std::pair<std::string, int>> parseMethods(const std::string& arg) {
    std::vector<std::pair<std::string, int>> out;
    if (arg == "auto" || arg.empty()) {
        for (const auto& m : kMethods)
            if (methodAvailable(m.second)) out.push_back(m);
        return out;
    }
    std::stringstream ss(arg);
    std::string name;
    while (std::getline(ss, name, ',')) {
        std::transform(name.begin(), name.end(), name.begin(), ::toupper);
        bool found = false;
        for (const auto& m : kMethods)
            if (m.first == name) {
                if (!methodAvailable(m.second))
                    CV_Error(cv::Error::StsBadArg, "method '" + name + "' is not available in this build");
                out.push_back(m), found = true;
            }
        if (!found) CV_Error(cv::Error::StsBadArg, "unknown method '" + name + "'");
    }
    return out;
}

struct Summary {
    std::vector<double> errors;
    std::map<int, int> statuses;
    int tried = 0;
    double mean() const {
        double s = 0;
        for (double e : errors) s += e;
        return errors.empty() ? std::nan("") : s / errors.size();
    }
    double quantile(double q) const {
        if (errors.empty()) return std::nan("");
        std::vector<double> e = errors;
        const size_t k = std::min(e.size() - 1, static_cast<size_t>(q * (e.size() - 1) + 0.5));
        std::nth_element(e.begin(), e.begin() + k, e.end());
        return e[k];
    }
    std::string statusText() const {
        std::string s;
        for (const auto& kv : statuses) s += cv::format("%s%s %d", s.empty() ? "" : ", ", ft::statusToString(kv.first), kv.second);
        return s;
    }
};

}  // namespace

int main(int argc, char** argv) {
    const cv::String keys =
        "{help h    |       | print this help}"
        "{data      | " FISHEYETRI_DATA_DIR "/omnidir-tutorial/omni_calib_data.xml | FileStorage with objectPoints, imagePoints, imageSize}"
        "{methods   | auto  | comma-separated methods (LOCAL, ALGEBRAIC, SDP); auto = those available}"
        "{samples   | 200   | random pairs and random triples of views per corner}"
        "{seed      | 2015  | seed of the random view subsets}"
        "{flags     | 0     | cv::omnidir::calibrate flags}"
        "{save-calibration |  | write the calibration (writeOmnidirCalibration) to this file}"
        "{csv       |       | write the results as CSV}"
        "{json      |       | write the results as JSON}";
    cv::CommandLineParser cli(argc, argv, keys);
    cli.about("Triangulates a real chessboard seen by an omnidirectional camera (opencv_contrib omnidir tutorial data).");
    if (cli.has("help")) {
        cli.printMessage();
        return 0;
    }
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
    std::vector<std::pair<std::string, int>> methods;
    try {
        methods = parseMethods(methodsArg);
    } catch (const cv::Exception& e) {
        std::fprintf(stderr, "omnidir_chessboard: %s (known: LOCAL, ALGEBRAIC, SDP)\n", e.err.c_str());
        return 2;
    }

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
    csv << "subset,method,triangulations,with_estimate,mean_3d_error,median_3d_error,p90_3d_error,max_3d_error,ok,degenerate,"
           "behind_camera,outside_valid_region,not_certified,not_converged\n";
    cv::FileStorage json;
    if (!jsonPath.empty()) {
        json.open(jsonPath, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_JSON);
        json << "rms" << rms << "xi" << xi << "views_kept" << V << "samples" << samples << "seed" << static_cast<double>(seed)
             << "results" << "[";
    }
    std::printf("\n  %-15s %-10s %7s %11s %11s %11s %11s  %s\n", "subset", "method", "tried", "mean 3-D", "median 3-D",
                "p90 3-D", "max 3-D", "statuses");
    for (int si = 0; si < 3; ++si) {
        for (const auto& m : methods) {
            ft::TriangulationParams params;
            params.method = m.second;
            Summary sum;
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
            std::printf("  %-15s %-10s %7d %11.6f %11.6f %11.6f %11.6f  %s\n", subsetNames[si], m.first.c_str(), sum.tried,
                        sum.mean(), sum.quantile(0.5), sum.quantile(0.9), sum.quantile(1.0), sum.statusText().c_str());
            auto sc = [&](int code) { return sum.statuses.count(code) ? sum.statuses.at(code) : 0; };
            csv << subsetNames[si] << ',' << m.first << ',' << sum.tried << ',' << sum.errors.size() << ',' << sum.mean() << ','
                << sum.quantile(0.5) << ',' << sum.quantile(0.9) << ',' << sum.quantile(1.0) << ',' << sc(ft::STATUS_OK) << ','
                << sc(ft::STATUS_DEGENERATE) << ',' << sc(ft::STATUS_BEHIND_CAMERA) << ','
                << sc(ft::STATUS_OUTSIDE_VALID_REGION) << ',' << sc(ft::STATUS_NOT_CERTIFIED) << ','
                << sc(ft::STATUS_NOT_CONVERGED) << '\n';
            if (json.isOpened()) {
                json << "{" << "subset" << subsetNames[si] << "method" << m.first << "triangulations" << sum.tried
                     << "mean_3d_error" << sum.mean() << "median_3d_error" << sum.quantile(0.5) << "max_3d_error"
                     << sum.quantile(1.0) << "status_counts" << "{";
                for (const auto& kv : sum.statuses) json << ft::statusToString(kv.first) << kv.second;
                json << "}" << "}";
            }
        }
    }
    if (json.isOpened()) {
        json << "]";
        json.release();
    }
    if (!csvPath.empty()) {
        std::ofstream f(csvPath);
        if (!f) {
            std::fprintf(stderr, "omnidir_chessboard: cannot write %s\n", csvPath.c_str());
            return 1;
        }
        f << csv.str();
    }
    return 0;
}
