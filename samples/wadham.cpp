// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// The papers' real-data experiment (Chesi, IEEE TAC 2014 Sec. IV-B; MVA 2013 Sec. 3.2) on the
// Oxford VGG "Wadham College" sequence: 5 perspective views, 1331 tracks, 3019 image points.
//
//  1. Read the 5 projection matrices, decompose them (cv::decomposeProjectionMatrix) into K, R, centre.
//  2. True points: the 1331 tracks triangulated in the perspective cameras with the standard
//     (Hartley-normalized, homogeneous) n-view DLT on the given corners (--truth=dlt; or
//     --truth=local for our METHOD_LOCAL with xi = 0, or --truth=p3d for VGG's reconstruction).
//  3. Generalized cameras: the same orientation, xi = 0.5, the same K (scaled by --k-scale),
//     centres moved along the optical axis by --shift times the view's median depth (positive =
//     toward the scene, which enlarges the spanned image area); the true points projected on them
//     are the true pixels.
//  4. Corruption as in the papers' synthetic protocol: TAC: eta_IN = eta_CE = 0.2 (uniform pixel
//     noise in [-0.2, 0.2]; xi, fx, fy, cx, cy, skew, every centre entry and every rotation entry
//     multiplied by factors in [1 - 0.002, 1 + 0.002], the rotation re-orthonormalized); MVA:
//     eta = 1 for both, the rotation perturbed through its rotation vector.
//  5. Each point triangulated from every view that sees it (triangulatePoints, NaN where unseen).
//
//   wadham [--data=DIR] [--protocols=TAC,MVA] [--methods=all] [--seed=2014] [--trials=1]
//          [--shift=0.25] [--xi=0.5] [--k-scale=1] [--truth=dlt] [--csv=out.csv] [--json=out.json]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "opencv2/fisheyetri.hpp"
#include "sample_util.hpp"

namespace ft = cv::fisheyetri;
namespace fs = fisheyetri_samples;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The rotation nearest to M in the Frobenius norm: the SVD polar factor, with det +1.
cv::Matx33d nearestRotation(const cv::Matx33d& M) {
    cv::Matx33d U, Vt;
    cv::Matx31d w;
    cv::SVD::compute(M, w, U, Vt);
    const double s = cv::determinant(U * Vt) < 0 ? -1.0 : 1.0;
    return U * cv::Matx33d(1, 0, 0, 0, 1, 0, 0, 0, s) * Vt;
}

struct View {
    cv::Matx34d P;
    ft::Camera cam;  // perspective camera equal to P
    std::vector<cv::Vec2d> corners;
};

std::vector<double> readNumbers(const std::string& path) {
    std::ifstream f(path);
    if (!f) CV_Error(cv::Error::StsObjectNotFound, "wadham: cannot open " + path);
    std::vector<double> v;
    double x;
    while (f >> x) v.push_back(x);
    return v;
}

View readView(const std::string& dir, int k) {
    View v;
    const std::string base = cv::format("%s/%03d", dir.c_str(), k);
    const std::vector<double> p = readNumbers(base + ".P");
    if (p.size() != 12) CV_Error(cv::Error::StsParseError, "wadham: " + base + ".P must hold 12 numbers");
    for (int i = 0; i < 12; ++i) v.P.val[i] = p[i];
    // Sign: points in front must have a positive third coordinate, i.e. det(M) > 0 for P = [M | p4].
    if (cv::determinant(v.P.get_minor<3, 3>(0, 0)) < 0) v.P *= -1.0;
    cv::Mat K, R, C4;
    cv::decomposeProjectionMatrix(cv::Mat(v.P), K, R, C4);
    cv::Matx33d Km(K), Rm(R);
    // RQ may return negative diagonal entries of K: K R = (K S)(S R) with S = diag(+-1).
    for (int i = 0; i < 3; ++i) {
        if (Km(i, i) < 0) {
            for (int r = 0; r < 3; ++r) Km(r, i) = -Km(r, i);
            for (int c = 0; c < 3; ++c) Rm(i, c) = -Rm(i, c);
        }
    }
    Km *= 1.0 / Km(2, 2);
    Km(1, 0) = Km(2, 0) = Km(2, 1) = 0.0;
    Km(2, 2) = 1.0;
    const double w = C4.at<double>(3);
    const cv::Vec3d C(C4.at<double>(0) / w, C4.at<double>(1) / w, C4.at<double>(2) / w);
    v.cam = ft::Camera(Km, cv::noArray(), 0.0, nearestRotation(Rm), -(nearestRotation(Rm) * C), cv::Size(1024, 768));
    const std::vector<double> c = readNumbers(base + ".corners");
    for (size_t i = 0; i + 1 < c.size(); i += 2) v.corners.emplace_back(c[i], c[i + 1]);
    return v;
}

// Tracks: one row per scene point, one corner index per view or -1.
std::vector<std::vector<int>> readTracks(const std::string& path, int V) {
    std::ifstream f(path);
    if (!f) CV_Error(cv::Error::StsObjectNotFound, "wadham: cannot open " + path);
    std::vector<std::vector<int>> tracks;
    std::string line;
    while (std::getline(f, line)) {
        std::stringstream ss(line);
        std::vector<int> row;
        std::string tok;
        while (ss >> tok) row.push_back(tok == "*" ? -1 : std::stoi(tok));
        if (row.empty()) continue;
        if (static_cast<int>(row.size()) != V) CV_Error(cv::Error::StsParseError, "wadham: bad row in " + path);
        tracks.push_back(row);
    }
    return tracks;
}

// Standard n-view linear triangulation (homogeneous DLT, Hartley & Zisserman 12.2) with Hartley
// normalization of the pixels (centre of the 1024x768 image, scale 1/512) and of each P.
cv::Vec3d dlt(const std::vector<cv::Matx34d>& Ps, const std::vector<cv::Vec2d>& px) {
    const cv::Matx33d T(1.0 / 512, 0, -1.0, 0, 1.0 / 512, -384.0 / 512, 0, 0, 1);
    cv::Mat A(2 * static_cast<int>(Ps.size()), 4, CV_64F);
    for (size_t i = 0; i < Ps.size(); ++i) {
        cv::Matx34d P = T * Ps[i];
        P *= 1.0 / cv::norm(P);
        const cv::Vec3d x = T * cv::Vec3d(px[i][0], px[i][1], 1.0);
        for (int c = 0; c < 4; ++c) {
            A.at<double>(2 * static_cast<int>(i), c) = x[0] * P(2, c) - P(0, c);
            A.at<double>(2 * static_cast<int>(i) + 1, c) = x[1] * P(2, c) - P(1, c);
        }
    }
    cv::Mat w, u, vt;
    cv::SVD::compute(A, w, u, vt, cv::SVD::FULL_UV);
    const double h = vt.at<double>(3, 3);
    return cv::Vec3d(vt.at<double>(3, 0) / h, vt.at<double>(3, 1) / h, vt.at<double>(3, 2) / h);
}

struct Stats {
    double err3d = 0, reproj = 0, reprojTrue = 0;
    int count = 0;
    fs::StatusCounts<int> statuses;
    std::map<int, std::pair<double, int>> err3dByViews;  // views -> (sum, count)
};

struct Protocol {
    std::string name, title;
    double etaIn, etaCe;
    bool rotationAngles;
    double paperThis3d, paperAlg3d, paperThisReproj, paperAlgReproj;
};

}  // namespace

int main(int argc, char** argv) {
    const cv::String keys =
        std::string("{help h    |        | print this help}"
        "{data      | " FISHEYETRI_DATA_DIR "/vgg-wadham-college | folder with 00N.P, 00N.corners, nview-corners, p3d}"
        "{protocols | TAC,MVA | TAC (eta_IN = eta_CE = 0.2, rotation entries), MVA (eta = 1, rotation vector), CUSTOM (--eta-in, --eta-ce)}"
        "{eta-in    | 0.2    | CUSTOM protocol: image noise eta_IN (px)}"
        "{eta-ce    | 0.0    | CUSTOM protocol: calibration error eta_CE (percent)}"
        "{rotation  | entries | CUSTOM protocol: rotation perturbation, entries (TAC) or angles (MVA)}") +
        fs::methodsKey() +
        "{seed      | 2014   | seed of the corruption (trial t uses stream (seed, t))}"
        "{trials    | 1      | corruption draws; > 1 prints the mean and spread over draws}"
        "{shift     | 0.25   | centre moved along the optical axis by shift * median depth of the view (> 0: toward the scene)}"
        "{xi        | 0.5    | xi of the generalized cameras}"
        "{k-scale   | 1.0    | generalized cameras' fx, fy = k-scale * the perspective ones (cx, cy kept)}"
        "{truth     | dlt    | true points: dlt (standard perspective DLT), local (METHOD_LOCAL, xi = 0) or p3d (VGG's)}"
        + fs::outputKeys("the results");
    cv::CommandLineParser cli(argc, argv, keys);
    cli.about("The Wadham College real-data experiment of Chesi (TAC 2014 Sec. IV-B, MVA 2013 Sec. 3.2).");
    if (fs::helpPrinted(cli)) return 0;
    const std::string dir = cli.get<std::string>("data"), protocolsArg = "," + cli.get<std::string>("protocols") + ",";
    const uint64_t seed = static_cast<uint64_t>(cli.get<double>("seed"));
    const int trials = cli.get<int>("trials");
    const double shift = cli.get<double>("shift"), xi = cli.get<double>("xi"), kScale = cli.get<double>("k-scale");
    const std::string truthMode = cli.get<std::string>("truth"), csvPath = cli.get<std::string>("csv"),
                      jsonPath = cli.get<std::string>("json");
    const std::string methodsArg = cli.get<std::string>("methods");
    const double etaIn = cli.get<double>("eta-in"), etaCe = cli.get<double>("eta-ce");
    const std::string rotationArg = cli.get<std::string>("rotation");
    if (!cli.check() || trials < 1 || !(etaIn >= 0) || !(etaCe >= 0 && etaCe < 100) ||
        (rotationArg != "entries" && rotationArg != "angles") || !(xi >= 0) || !(kScale > 0) ||
        (truthMode != "dlt" && truthMode != "local" && truthMode != "p3d")) {
        cli.printErrors();
        std::fprintf(stderr, "wadham: need --trials >= 1, --xi >= 0, --k-scale > 0, --truth=dlt|local|p3d, --eta-in >= 0, "
                             "0 <= --eta-ce < 100, --rotation=entries|angles\n");
        return 2;
    }
    std::vector<fs::NamedMethod> methods;
    if (!fs::parseMethodsArg("wadham", methodsArg, methods)) return 2;

    // ---- 1. the perspective views and the tracks
    const int V = 5;
    std::vector<View> views;
    std::vector<std::vector<int>> tracks;
    std::vector<double> p3dRaw;
    try {
        for (int k = 1; k <= V; ++k) views.push_back(readView(dir, k));
        tracks = readTracks(dir + "/nview-corners", V);
        p3dRaw = readNumbers(dir + "/p3d");
    } catch (const cv::Exception& e) {
        std::fprintf(stderr, "%s\n(use --data=DIR)\n", e.err.c_str());
        return 1;
    }
    const int P = static_cast<int>(tracks.size());
    if (static_cast<int>(p3dRaw.size()) != 3 * P) {
        std::fprintf(stderr, "wadham: p3d has %d values for %d tracks\n", static_cast<int>(p3dRaw.size()), P);
        return 1;
    }
    std::map<int, int> seenCount;
    int imagePoints = 0;
    for (const auto& t : tracks) {
        int n = 0;
        for (int v = 0; v < V; ++v)
            if (t[v] >= 0) {
                ++n;
                if (t[v] >= static_cast<int>(views[v].corners.size())) {
                    std::fprintf(stderr, "wadham: corner index %d out of range in view %d\n", t[v], v + 1);
                    return 1;
                }
            }
        ++seenCount[n];
        imagePoints += n;
    }
    std::printf("fisheyetri: Wadham College (Oxford VGG, http://www.robots.ox.ac.uk/~vgg/data/data-mview.html)\n");
    std::printf("data %s: %d views, %d scene points, %d image points; seen in 2/3/4/5 views: %d/%d/%d/%d\n", dir.c_str(), V,
                P, imagePoints, seenCount[2], seenCount[3], seenCount[4], seenCount[5]);

    // Perspective pixels (P x 2V, NaN where unseen) and a check of the decomposition against P.
    cv::Mat persp(P, 2 * V, CV_64F, cv::Scalar(kNaN));
    for (int p = 0; p < P; ++p)
        for (int v = 0; v < V; ++v)
            if (tracks[p][v] >= 0) {
                persp.at<double>(p, 2 * v) = views[v].corners[tracks[p][v]][0];
                persp.at<double>(p, 2 * v + 1) = views[v].corners[tracks[p][v]][1];
            }
    double decompErr = 0.0;
    for (int p = 0; p < P; ++p) {
        const cv::Vec3d X(p3dRaw[3 * p], p3dRaw[3 * p + 1], p3dRaw[3 * p + 2]);
        for (int v = 0; v < V; ++v) {
            const cv::Vec3d h = views[v].P * cv::Vec4d(X[0], X[1], X[2], 1.0);
            cv::Vec2d px;
            views[v].cam.projectCam(views[v].cam.R_cam_from_world * X + views[v].cam.t_cam_from_world, px);
            decompErr = std::max(decompErr, cv::norm(px - cv::Vec2d(h[0] / h[2], h[1] / h[2])));
        }
    }
    std::printf("K, R, centre from cv::decomposeProjectionMatrix; max |camera(X) - P X| over p3d = %.2e px\n", decompErr);
    for (int v = 0; v < V; ++v) {
        const ft::Camera& c = views[v].cam;
        const cv::Vec3d C = c.center();
        std::printf("  view %d: fx %.2f fy %.2f skew %.3f cx %.2f cy %.2f  centre (%.3f, %.3f, %.3f)\n", v + 1, c.K()(0, 0),
                    c.K()(1, 1), c.K()(0, 1), c.K()(0, 2), c.K()(1, 2), C[0], C[1], C[2]);
    }

    // ---- 2. the true points
    std::vector<cv::Vec3d> truth(static_cast<size_t>(P));
    std::vector<cv::Matx34d> Ps;
    for (const View& v : views) Ps.push_back(v.P);
    std::vector<ft::Camera> perspCams;
    for (const View& v : views) perspCams.push_back(v.cam);
    std::vector<ft::TriangulationResult> localTruth;
    if (truthMode == "local") localTruth = ft::triangulatePoints(perspCams, persp);
    double dP3d = 0.0, reprojPersp = 0.0;
    int reprojN = 0, truthBad = 0;
    for (int p = 0; p < P; ++p) {
        std::vector<cv::Matx34d> sp;
        std::vector<cv::Vec2d> px;
        for (int v = 0; v < V; ++v)
            if (tracks[p][v] >= 0) sp.push_back(Ps[v]), px.push_back(views[v].corners[tracks[p][v]]);
        const cv::Vec3d X3(p3dRaw[3 * p], p3dRaw[3 * p + 1], p3dRaw[3 * p + 2]);
        if (truthMode == "dlt") truth[p] = dlt(sp, px);
        else if (truthMode == "p3d") truth[p] = X3;
        else {
            truth[p] = localTruth[p].point;
            if (localTruth[p].status != ft::STATUS_OK) ++truthBad;
        }
        dP3d += cv::norm(truth[p] - X3);
        for (int v = 0; v < V; ++v)
            if (tracks[p][v] >= 0) {
                const ft::Camera& c = views[v].cam;
                cv::Vec2d q;
                c.projectCam(c.R_cam_from_world * truth[p] + c.t_cam_from_world, q);
                reprojPersp += cv::norm(q - views[v].corners[tracks[p][v]]);
                ++reprojN;
            }
    }
    std::printf("true points: %s; mean distance to VGG's p3d %.4f, mean reprojection in the perspective views %.3f px%s\n",
                truthMode == "dlt" ? "standard perspective n-view DLT (Hartley-normalized)"
                : truthMode == "local" ? "METHOD_LOCAL in the perspective cameras (xi = 0)"
                                       : "VGG's p3d",
                dP3d / P, reprojPersp / reprojN, truthBad ? cv::format(" (%d not OK)", truthBad).c_str() : "");

    // ---- 3. the generalized cameras and the true pixels
    std::vector<ft::Camera> trueCams;
    cv::Mat truePx(P, 2 * V, CV_64F, cv::Scalar(kNaN));
    std::printf("generalized cameras: xi = %g, K = perspective K with fx, fy x %g; centre moved by %g x the view's median "
                "depth along the optical axis (%s)\n",
                xi, kScale, shift, shift >= 0 ? "toward the scene" : "away from the scene");
    int outsideImage = 0, notImaged = 0;
    for (int v = 0; v < V; ++v) {
        const ft::Camera& c = views[v].cam;
        std::vector<double> depths;
        for (int p = 0; p < P; ++p)
            if (tracks[p][v] >= 0) depths.push_back((c.R_cam_from_world * truth[p] + c.t_cam_from_world)[2]);
        std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
        const double med = depths[depths.size() / 2];
        const double s = shift * med;
        const cv::Vec3d axis(c.R_cam_from_world(2, 0), c.R_cam_from_world(2, 1), c.R_cam_from_world(2, 2));  // world
        const cv::Vec3d C = c.center() + s * axis;
        cv::Matx33d K = c.K();
        K(0, 0) *= kScale;
        K(1, 1) *= kScale;
        K(0, 1) *= kScale;
        const ft::Camera g(K, cv::noArray(), xi, c.R_cam_from_world, -(c.R_cam_from_world * C));
        trueCams.push_back(g);
        double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300, amax = 0;
        double pumin = 1e300, pumax = -1e300, pvmin = 1e300, pvmax = -1e300;
        for (int p = 0; p < P; ++p) {
            if (tracks[p][v] < 0) continue;
            const cv::Vec3d Xc = g.R_cam_from_world * truth[p] + g.t_cam_from_world;
            cv::Vec2d q;
            if (g.projectCam(Xc, q) != ft::LIFT_OK) {
                ++notImaged;
                continue;
            }
            truePx.at<double>(p, 2 * v) = q[0];
            truePx.at<double>(p, 2 * v + 1) = q[1];
            umin = std::min(umin, q[0]), umax = std::max(umax, q[0]), vmin = std::min(vmin, q[1]), vmax = std::max(vmax, q[1]);
            amax = std::max(amax, std::acos(Xc[2] / cv::norm(Xc)) * 180.0 / CV_PI);
            if (q[0] < 0 || q[1] < 0 || q[0] >= 1024 || q[1] >= 768) ++outsideImage;
            const cv::Vec2d o = views[v].corners[tracks[p][v]];
            pumin = std::min(pumin, o[0]), pumax = std::max(pumax, o[0]), pvmin = std::min(pvmin, o[1]), pvmax = std::max(pvmax, o[1]);
        }
        std::printf("  view %d: median depth %.3f, shift %.3f; true pixels span [%.0f, %.0f] x [%.0f, %.0f] "
                    "(area %.2f of the perspective corners' [%.0f, %.0f] x [%.0f, %.0f]); max ray angle %.1f deg\n",
                    v + 1, med, s, umin, umax, vmin, vmax, (umax - umin) * (vmax - vmin) / ((pumax - pumin) * (pvmax - pvmin)),
                    pumin, pumax, pvmin, pvmax, amax);
    }
    std::printf("  %d true pixels outside 1024x768, %d observations not imageable\n", outsideImage, notImaged);
    if (notImaged) {
        std::fprintf(stderr, "wadham: some true points cannot be imaged; use a smaller --shift\n");
        return 1;
    }

    // ---- 4-5. corruption and triangulation
    std::vector<Protocol> protocols{
        {"TAC", "TAC 2014 Sec. IV-B: eta_IN = eta_CE = 0.2 (rotation entries, re-orthonormalized)", 0.2, 0.2, false, 0.396,
         0.446, 0.476, 0.480},
        {"MVA", "MVA 2013 Sec. 3.2: eta = 1 (noise and calibration error; rotation vector)", 1.0, 1.0, true, 3.3579, 5.1525,
         kNaN, kNaN},
        {"CUSTOM", cv::format("Custom: eta_IN = %g px, eta_CE = %g%% (rotation %s)", etaIn, etaCe, rotationArg.c_str()), etaIn,
         etaCe, rotationArg == "angles", kNaN, kNaN, kNaN, kNaN},
    };
    std::printf("methods:");
    for (const auto& m : methods) std::printf(" %s", m.name.c_str());
    std::printf("; 'paper this' is Chesi's certified optimum of the same criterion as LOCAL and SDP\n");
    std::printf("seed %llu, %d trial(s); 3-D error in p3d units; reprojection: given (corrupted) cameras vs given (noisy) "
                "pixels, and 'vs truth': true cameras vs noise-free pixels\n",
                static_cast<unsigned long long>(seed), trials);

    std::ostringstream csv;
    csv << "protocol,method,trials,seed,shift,xi,k_scale,mean_3d_error,std_3d_over_trials,mean_reprojection_px,"
           "mean_reprojection_vs_truth_px,paper_3d,paper_reprojection,points_with_estimate,"
        << fs::statusCsvColumns() << ",err3d_2views,err3d_3views,err3d_4views,err3d_5views\n";
    cv::FileStorage json;
    fs::openJson(json, jsonPath);
    if (json.isOpened()) {
        json << "seed" << static_cast<double>(seed) << "trials" << trials << "shift" << shift << "xi" << xi << "k_scale"
             << kScale << "truth" << truthMode << "results" << "[";
    }
    for (const Protocol& pr : protocols) {
        if (protocolsArg.find("," + pr.name + ",") == std::string::npos) continue;
        std::map<std::string, std::vector<Stats>> perTrial;
        for (int t = 0; t < trials; ++t) {
            ft::SyntheticRandom u(seed, static_cast<uint64_t>(t));
            const int rotation = pr.rotationAngles ? ft::ROTATION_ANGLES : ft::ROTATION_ENTRIES_REORTHONORMALIZED;
            std::vector<ft::Camera> cams;
            // "All the entries of K": the skew too (it is ~0 here).
            for (const ft::Camera& c : trueCams) cams.push_back(ft::perturbCalibration(c, pr.etaCe, rotation, u, true));
            cv::Mat px = truePx.clone();
            for (int p = 0; p < P; ++p)
                for (int k = 0; k < 2 * V; ++k)
                    if (!std::isnan(px.at<double>(p, k))) px.at<double>(p, k) += u.uniform(-pr.etaIn, pr.etaIn);
            for (const auto& m : methods) {
                ft::TriangulationParams params;
                params.method = m.code;
                const std::vector<ft::TriangulationResult> res = ft::triangulatePoints(cams, px, params);
                Stats s;
                for (int p = 0; p < P; ++p) {
                    const ft::TriangulationResult& r = res[p];
                    ++s.statuses[r.status];
                    if (!std::isfinite(r.point[0])) continue;
                    const double e = cv::norm(r.point - truth[p]);
                    s.err3d += e;
                    int nv = 0;
                    double rg = 0, rt = 0;
                    int ng = 0, nt = 0;
                    for (int v = 0; v < V; ++v) {
                        if (tracks[p][v] < 0) continue;
                        ++nv;
                        if (std::isfinite(r.reprojectionErrors[v])) rg += r.reprojectionErrors[v], ++ng;
                        const ft::Camera& c = trueCams[v];
                        cv::Vec2d q;
                        if (c.projectCam(c.R_cam_from_world * r.point + c.t_cam_from_world, q) == ft::LIFT_OK) {
                            rt += cv::norm(q - cv::Vec2d(truePx.at<double>(p, 2 * v), truePx.at<double>(p, 2 * v + 1)));
                            ++nt;
                        }
                    }
                    s.reproj += ng ? rg / ng : 0.0;
                    s.reprojTrue += nt ? rt / nt : 0.0;
                    s.err3dByViews[nv].first += e;
                    ++s.err3dByViews[nv].second;
                    ++s.count;
                }
                if (s.count) s.err3d /= s.count, s.reproj /= s.count, s.reprojTrue /= s.count;
                perTrial[m.name].push_back(s);
            }
        }
        std::printf("\n%s\n", pr.title.c_str());
        std::printf("  %-10s %10s %10s %8s %10s %10s %10s %8s  %s\n", "method", "3-D err", "paper 3-D", "+-trials", "reproj px",
                    "vs truth", "paper rep", "points", "statuses");
        for (const auto& m : methods) {
            const std::vector<Stats>& st = perTrial[m.name];
            double e = 0, e2 = 0, rp = 0, rt = 0;
            fs::StatusCounts<double> statusMean;
            std::map<int, std::pair<double, int>> byViews;
            for (const Stats& s : st) {
                e += s.err3d, e2 += s.err3d * s.err3d, rp += s.reproj, rt += s.reprojTrue;
                for (const auto& kv : s.statuses) statusMean[kv.first] += kv.second;
                for (const auto& kv : s.err3dByViews)
                    byViews[kv.first].first += kv.second.first, byViews[kv.first].second += kv.second.second;
            }
            const double n = static_cast<double>(st.size());
            e /= n, rp /= n, rt /= n;
            const double sd = st.size() > 1 ? std::sqrt(std::max(0.0, (e2 / n - e * e) * n / (n - 1))) : kNaN;
            for (auto& kv : statusMean) kv.second /= n;
            const bool isAlg = m.code == ft::METHOD_ALGEBRAIC;
            const double paper3d = isAlg ? pr.paperAlg3d : pr.paperThis3d;
            const double paperRep = isAlg ? pr.paperAlgReproj : pr.paperThisReproj;
            const std::string statuses = fs::statusText(statusMean);
            std::printf("  %-10s %10.4f %10.4f %8s %10.4f %10.4f %10s %8d  %s\n", m.name.c_str(), e, paper3d,
                        std::isnan(sd) ? "-" : cv::format("%.4f", sd).c_str(), rp, rt,
                        std::isnan(paperRep) ? "-" : cv::format("%.3f", paperRep).c_str(), st.back().count, statuses.c_str());
            std::string bv;
            double bvv[6] = {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
            for (const auto& kv : byViews) {
                if (kv.first < 6) bvv[kv.first] = kv.second.first / kv.second.second;
                bv += cv::format("  %d views %.4f", kv.first, kv.second.first / kv.second.second);
            }
            std::printf("  %-10s 3-D error by views seen:%s\n", "", bv.c_str());
            csv << pr.name << ',' << m.name << ',' << trials << ',' << seed << ',' << shift << ',' << xi << ',' << kScale << ','
                << e << ',' << sd << ',' << rp << ',' << rt << ',' << paper3d << ',' << paperRep << ',' << st.back().count << ',';
            fs::writeStatusColumns(csv, statusMean);
            csv << ',' << bvv[2] << ',' << bvv[3] << ',' << bvv[4] << ',' << bvv[5] << '\n';
            if (json.isOpened()) {
                json << "{" << "protocol" << pr.name << "method" << m.name << "mean_3d_error" << e << "mean_reprojection_px"
                     << rp << "mean_reprojection_vs_truth_px" << rt << "paper_3d" << paper3d << "points_with_estimate"
                     << st.back().count;
                fs::writeStatusJson(json, statusMean);
                json << "}";
            }
        }
    }
    fs::closeJsonList(json);
    if (!fs::writeTextFile("wadham", csvPath, csv.str())) return 1;
    return 0;
}
