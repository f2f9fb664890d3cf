// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Reproduces the synthetic tables of Chesi (IEEE TAC 2014, Tables I-VI; MVA 2013, Table 1):
// for each cell, our mean 3-D and reprojection errors beside the papers' numbers.
//
//   paper_tables [--systems=500] [--seed=2014] [--tables=I,III,V,MVA] [--table1-ce=1.0]
//                [--sdp=true] [--max-angular-error=2] [--min-triangulation-angle=1.5]
//                [--csv=out.csv] [--json=out.json]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "opencv2/fisheyetri.hpp"
#include "sample_util.hpp"

namespace ft = cv::fisheyetri;
namespace fs = fisheyetri_samples;

namespace {

const double kLevels[4] = {0.5, 1.0, 1.5, 2.0};

// One protocol: a table pair of the papers (3-D error, reprojection error) and its generator.
struct Protocol {
    std::string name;       // "I" (with II), "III" (with IV), "V" (with VI), "MVA"
    std::string title;
    std::vector<int> views;
    // Paper values [view index][level]; this method then algebraic. Empty when the paper has none.
    std::vector<std::vector<double>> paper3dThis, paper3dAlg, paperReprojThis, paperReprojAlg;
};

struct Cell {
    double err3d = 0, reproj = 0, reprojTrue = 0, medianUs = 0;
    int count = 0, failures = 0, exact = 0;
    int lowParallax = 0;     // STATUS_LOW_PARALLAX (not counted in failures: the point is kept)
    int outlierDropped = 0;  // outlier handling on: camera 0 (the protocol's outlier) left out, every other view kept
};

std::vector<Protocol> paperProtocols() {
    std::vector<Protocol> p(4);
    p[0] = {"I", "TAC Tables I-II: image noise eta_IN", {2, 3, 4},
            {{4.015, 3.643, 3.835, 4.349}, {1.932, 1.656, 1.746, 1.802}, {1.431, 1.260, 1.357, 1.528}},
            {{4.164, 3.712, 4.075, 4.306}, {2.282, 1.844, 2.108, 2.304}, {1.675, 1.577, 1.549, 1.736}},
            {{3.291, 3.286, 3.266, 3.255}, {2.861, 2.905, 2.993, 2.778}, {2.784, 2.842, 2.823, 2.733}},
            {{3.802, 3.616, 3.610, 3.693}, {3.450, 3.417, 3.568, 3.488}, {3.014, 3.027, 3.083, 3.190}}};
    p[1] = {"III", "TAC Tables III-IV: calibration error eta_CE", {2, 3, 4},
            {{1.660, 6.448, 4.787, 6.457}, {0.975, 1.690, 2.509, 3.814}, {0.627, 1.286, 1.867, 2.540}},
            {{1.771, 6.508, 5.352, 6.900}, {1.135, 2.013, 2.713, 4.362}, {0.752, 1.684, 2.255, 3.181}},
            {{1.652, 3.198, 5.046, 6.090}, {1.567, 3.104, 4.565, 5.680}, {1.380, 2.614, 4.266, 5.288}},
            {{1.928, 3.674, 5.696, 18.738}, {1.900, 3.703, 4.815, 6.859}, {1.576, 3.022, 4.459, 6.138}}};
    p[2] = {"V", "TAC Tables V-VI: image noise eta_IN with an outlier (one camera at 100 px)", {4},
            {{2.738, 4.773, 6.864, 9.838}}, {{3.284, 5.574, 8.870, 11.338}},
            {{5.044, 9.340, 14.018, 16.471}}, {{5.914, 10.697, 16.832, 20.165}}};
    p[3] = {"MVA", "MVA 2013 Table 1: noise and calibration error of the same eta", {2, 3, 4},
            {{1.9145, 3.592, 5.8116, 7.8517}, {0.96464, 1.9393, 2.7042, 3.6104}, {0.80961, 1.5383, 2.1309, 2.9188}},
            {{2.021, 3.6212, 6.1174, 8.1519}, {1.0846, 2.1688, 3.0144, 4.1615}, {0.9066, 1.7793, 2.4941, 3.4809}},
            {}, {}};
    return p;
}

struct Options {
    double table1Ce = 1.0, outlierPx = 100.0;
    bool outlierPerEta = false;
    double maxAngularError = 0.0;        // radians; Tables V-VI are also run with it when > 0
    double minTriangulationAngle = 0.0;  // radians; LOW_PARALLAX counts per cell
    uint64_t seed = 2014;
};

// Tables I-II and V-VI add the calibration error --table1-ce to every cell: a value we fitted (with
// eta_CE = 0 the errors are ten times below the papers' rows), not one the papers give.
bool usesTable1Ce(const Protocol& p) { return p.name == "I" || p.name == "V"; }

ft::SyntheticSettings settingsFor(const Protocol& p, int n, double level, const Options& o) {
    const double table1Ce = o.table1Ce;
    ft::SyntheticSettings s;
    s.numCameras = n;
    s.seed = o.seed;
    if (p.name == "I") {
        s.imageNoise = level;
        s.calibrationError = table1Ce;
    } else if (p.name == "III") {
        s.calibrationError = level;
    } else if (p.name == "V") {
        s.imageNoise = level;
        s.calibrationError = table1Ce;
        s.outlier = true;
        s.outlierNoise = o.outlierPerEta ? o.outlierPx * level : o.outlierPx;
    } else {
        s.imageNoise = level;
        s.calibrationError = level;
        s.rotationPerturbation = ft::ROTATION_ANGLES;
    }
    return s;
}

Cell evaluate(const ft::SyntheticSettings& s, int systems, int method, const Options& o, bool outliers = false) {
    Cell cell;
    std::vector<double> times;
    ft::TriangulationParams params;
    params.method = method;
    params.minTriangulationAngle = o.minTriangulationAngle;
    if (outliers) params.maxAngularError = o.maxAngularError;
    for (int k = 0; k < systems; ++k) {
        const ft::SyntheticInstance inst = ft::makeSyntheticInstance(s, static_cast<uint64_t>(k));
        const auto t0 = std::chrono::steady_clock::now();
        const ft::TriangulationResult r = ft::triangulate(inst.cameras, inst.imagePoints, params);
        times.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
        if (r.status == ft::STATUS_LOW_PARALLAX) ++cell.lowParallax;
        else if (r.status != ft::STATUS_OK) ++cell.failures;
        if (outliers && !r.inliers.empty() && !r.inliers[0] &&
            std::count(r.inliers.begin(), r.inliers.end(), true) + 1 == static_cast<long>(r.inliers.size()))
            ++cell.outlierDropped;
        if (r.exact) ++cell.exact;
        if (!std::isfinite(r.point[0])) continue;
        cell.err3d += cv::norm(r.point - inst.point);
        double reproj = 0.0;
        int seen = 0;
        for (double e : r.reprojectionErrors)
            if (std::isfinite(e)) reproj += e, ++seen;
        cell.reproj += seen ? reproj / seen : 0.0;
        // The same against the truth: true cameras, noise-free pixels.
        double reprojTrue = 0.0;
        int seenTrue = 0;
        for (size_t i = 0; i < inst.trueCameras.size(); ++i) {
            const ft::Camera& cam = inst.trueCameras[i];
            cv::Vec2d px;
            if (cam.projectCam(cam.R_cam_from_world * r.point + cam.t_cam_from_world, px) != ft::LIFT_OK) continue;
            reprojTrue += cv::norm(px - inst.trueImagePoints[i]);
            ++seenTrue;
        }
        cell.reprojTrue += seenTrue ? reprojTrue / seenTrue : 0.0;
        ++cell.count;
    }
    if (cell.count) cell.err3d /= cell.count, cell.reproj /= cell.count, cell.reprojTrue /= cell.count;
    std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
    cell.medianUs = times.empty() ? 0.0 : times[times.size() / 2];
    return cell;
}

std::string fmtRow(const char* label, const std::vector<double>& v) {
    std::ostringstream os;
    char buf[32];
    std::snprintf(buf, sizeof buf, "  %-18s", label);
    os << buf;
    for (double x : v) {
        std::snprintf(buf, sizeof buf, "%9.3f", x);
        os << buf;
    }
    return os.str();
}

}  // namespace

int main(int argc, char** argv) {
    const cv::String keys =
        std::string("{help h    |         | print this help}"
        "{systems   | 500     | vision systems per cell (the papers: 500)}"
        "{seed      | 2014    | base seed of the generator}"
        "{tables    | I,III,V,MVA | which protocols to run (comma-separated: I, III, V, MVA)}"
        "{table1-ce | 1.0     | calibration error eta_CE (percent) present in Tables I, II, V, VI}"
        "{outlier-px | 100    | image noise (px) of the outlier camera in Tables V-VI}"
        "{outlier-per-eta | false | outlier noise = outlier-px * eta_IN instead of outlier-px}"
        "{sdp       | true    | run METHOD_SDP as 'this' (false: METHOD_LOCAL, much faster)}"
        "{max-angular-error | 2 | degrees: Tables V-VI also with outlier handling (maxAngularError); 0 = not}"
        "{min-triangulation-angle | 1.5 | degrees: points below it are counted as LOW_PARALLAX per cell}") +
        fs::outputKeys("every cell");
    cv::CommandLineParser cli(argc, argv, keys);
    cli.about("Reproduces the synthetic tables of Chesi 2013/2014 with fisheyetri.");
    if (fs::helpPrinted(cli)) return 0;
    const int systems = cli.get<int>("systems");
    const uint64_t seed = static_cast<uint64_t>(cli.get<double>("seed"));
    const std::string tables = "," + cli.get<std::string>("tables") + ",";
    const double table1Ce = cli.get<double>("table1-ce");
    Options opts;
    opts.table1Ce = table1Ce;
    opts.seed = seed;
    opts.outlierPx = cli.get<double>("outlier-px");
    opts.outlierPerEta = cli.get<bool>("outlier-per-eta");
    opts.maxAngularError = cli.get<double>("max-angular-error") * CV_PI / 180.0;
    opts.minTriangulationAngle = cli.get<double>("min-triangulation-angle") * CV_PI / 180.0;
    const bool useSdp = cli.get<bool>("sdp");
    const std::string csvPath = cli.get<std::string>("csv"), jsonPath = cli.get<std::string>("json");
    if (!cli.check() || systems < 1) {
        cli.printErrors();
        std::fprintf(stderr, "paper_tables: --systems must be >= 1\n");
        return 2;
    }

    std::vector<std::pair<int, const char*>> methods{{ft::METHOD_LOCAL, "LOCAL"}, {ft::METHOD_ALGEBRAIC, "ALGEBRAIC"}};
    if (useSdp) methods.insert(methods.begin(), {ft::METHOD_SDP, "SDP"});
    const int thisMethod = useSdp ? ft::METHOD_SDP : ft::METHOD_LOCAL;
    std::ostringstream csv;
    csv << "table,n,level,method,mean_3d_error,mean_reprojection_error_px,mean_reprojection_vs_truth_px,paper_3d,"
           "paper_reprojection,exact_rate,median_time_us,not_ok,systems,calibration_error,low_parallax,"
           "max_angular_error_deg,outlier_dropped\n";
    cv::FileStorage json;
    fs::openJson(json, jsonPath);
    if (json.isOpened()) json << "cells" << "[";

    std::printf("fisheyetri paper tables: %d systems per cell, seed %llu, eta_CE in Tables I/II/V/VI = %g%% (fitted)\n",
                systems, static_cast<unsigned long long>(seed), table1Ce);
    std::printf("'this' is %s; 'paper' rows are Chesi's numbers. Reprojection errors: against the given cameras and\n"
                "pixels, and 'vs truth' against the true cameras and noise-free pixels.\n", useSdp ? "METHOD_SDP" : "METHOD_LOCAL");
    for (const Protocol& p : paperProtocols()) {
        if (tables.find("," + p.name + ",") == std::string::npos) continue;
        std::printf("\n%s\n", p.title.c_str());
        if (usesTable1Ce(p))
            std::printf("  with calibration error eta_CE = %g%% in every cell (--table1-ce: a fitted parameter, not "
                        "given by the paper)\n", table1Ce);
        for (size_t vi = 0; vi < p.views.size(); ++vi) {
            const int n = p.views[vi];
            std::map<int, std::vector<Cell>> cells;
            for (const auto& m : methods)
                for (double level : kLevels)
                    cells[m.first].push_back(evaluate(settingsFor(p, n, level, opts), systems, m.first, opts));
            // Tables V-VI with outlier handling on: 'this' and algebraic (keyed by -1 - method).
            const bool robustToo = p.name == "V" && opts.maxAngularError > 0.0;
            if (robustToo)
                for (int method : {thisMethod, static_cast<int>(ft::METHOD_ALGEBRAIC)})
                    for (double level : kLevels)
                        cells[-1 - method].push_back(evaluate(settingsFor(p, n, level, opts), systems, method, opts, true));
            auto column = [&](int method, int what) {  // 0: 3-D, 1: reprojection, 2: vs truth, 3: exact %, 4: median ms
                std::vector<double> v;
                for (const Cell& c : cells[method])
                    v.push_back(what == 0 ? c.err3d : what == 1 ? c.reproj : what == 2 ? c.reprojTrue
                                : what == 3 ? 100.0 * c.exact / systems : what == 4 ? c.medianUs / 1000.0
                                : what == 5 ? c.lowParallax : 100.0 * c.outlierDropped / systems);
                return v;
            };
            auto print = [&](const char* label, const std::vector<double>& v) { std::printf("%s\n", fmtRow(label, v).c_str()); };
            std::printf(" n = %d            eta =     0.5      1.0      1.5      2.0\n", n);
            std::printf(" 3-D error\n");
            print("this (ours)", column(thisMethod, 0));
            print("this (paper)", p.paper3dThis[vi]);
            if (useSdp) print("LOCAL (ours)", column(ft::METHOD_LOCAL, 0));
            print("algebraic (ours)", column(ft::METHOD_ALGEBRAIC, 0));
            print("algebraic (paper)", p.paper3dAlg[vi]);
            std::printf(" reprojection error (px)\n");
            print("this (ours)", column(thisMethod, 1));
            print("this vs truth", column(thisMethod, 2));
            if (!p.paperReprojThis.empty()) print("this (paper)", p.paperReprojThis[vi]);
            print("algebraic (ours)", column(ft::METHOD_ALGEBRAIC, 1));
            print("algebraic vs truth", column(ft::METHOD_ALGEBRAIC, 2));
            if (!p.paperReprojAlg.empty()) print("algebraic (paper)", p.paperReprojAlg[vi]);
            if (useSdp) {
                print("SDP exact (%)", column(ft::METHOD_SDP, 3));
                print("SDP median ms", column(ft::METHOD_SDP, 4));
            }
            print("LOCAL median ms", column(ft::METHOD_LOCAL, 4));
            if (robustToo) {
                std::printf(" with outlier handling (maxAngularError = %g deg)\n", opts.maxAngularError * 180.0 / CV_PI);
                print("this, 3-D error", column(-1 - thisMethod, 0));
                print("algebraic, 3-D", column(-1 - ft::METHOD_ALGEBRAIC, 0));
                print("this, reproj px", column(-1 - thisMethod, 1));
                print("this exact (%)", column(-1 - thisMethod, 3));
                print("outlier out (%)", column(-1 - thisMethod, 6));
                print("this median ms", column(-1 - thisMethod, 4));
            }
            if (opts.minTriangulationAngle > 0.0) print("LOW_PARALLAX (pts)", column(thisMethod, 5));
            std::vector<std::pair<int, std::string>> rows;
            for (const auto& m : methods) rows.emplace_back(m.first, m.second);
            if (robustToo)
                for (const auto& m : methods)
                    if (m.first == thisMethod || m.first == ft::METHOD_ALGEBRAIC) rows.emplace_back(-1 - m.first, std::string(m.second) + "+CONSENSUS");
            for (const auto& m : rows) {
                for (int l = 0; l < 4; ++l) {
                    const Cell& c = cells[m.first][l];
                    const bool robust = m.first < 0;
                    const bool isThis = m.first == thisMethod || m.first == -1 - thisMethod;
                    const bool isAlg = m.first == ft::METHOD_ALGEBRAIC || m.first == -1 - ft::METHOD_ALGEBRAIC;
                    const double nan = std::nan("");
                    const double paper3d = isThis ? p.paper3dThis[vi][l] : isAlg ? p.paper3dAlg[vi][l] : nan;
                    const auto& reprojTable = isThis ? p.paperReprojThis : p.paperReprojAlg;
                    const double paperReproj = (reprojTable.empty() || !(isThis || isAlg)) ? nan : reprojTable[vi][l];
                    const double exactRate = static_cast<double>(c.exact) / systems;
                    const double etaCe = settingsFor(p, n, kLevels[l], opts).calibrationError;
                    csv << p.name << ',' << n << ',' << kLevels[l] << ',' << m.second << ',' << c.err3d << ','
                        << c.reproj << ',' << c.reprojTrue << ',' << paper3d << ',' << paperReproj << ',' << exactRate << ','
                        << c.medianUs << ',' << c.failures << ',' << systems << ',' << etaCe << ',' << c.lowParallax << ','
                        << (robust ? opts.maxAngularError * 180.0 / CV_PI : 0.0) << ',' << c.outlierDropped << '\n';
                    if (json.isOpened()) {
                        json << "{" << "table" << p.name << "n" << n << "level" << kLevels[l] << "method" << m.second
                             << "mean_3d_error" << c.err3d << "mean_reprojection_error_px" << c.reproj
                             << "mean_reprojection_vs_truth_px" << c.reprojTrue << "paper_3d" << paper3d
                             << "paper_reprojection" << paperReproj << "exact_rate" << exactRate
                             << "median_time_us" << c.medianUs << "not_ok" << c.failures << "calibration_error"
                             << etaCe << "low_parallax" << c.lowParallax << "max_angular_error_deg"
                             << (robust ? opts.maxAngularError * 180.0 / CV_PI : 0.0) << "outlier_dropped"
                             << c.outlierDropped << "}";
                    }
                }
            }
        }
    }
    fs::closeJsonList(json);
    if (!fs::writeTextFile("paper_tables", csvPath, csv.str())) return 1;
    return 0;
}
