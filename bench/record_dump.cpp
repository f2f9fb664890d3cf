// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Every field of every result (the record's lists, the solver's report but its time), as bytes in
// hex, of triangulate, triangulatePoints (CV_64F and CV_32F), triangulateObservations and
// triangulateRays over 36 settings (3 methods x 6 uncertainty flags x outlier handling off / on) at
// 2, 4 and 7 views with an outlier camera and pixels that do not lift: two builds are bit for bit
// equal when their dumps are (cmp). Public API only: builds against an older library too.
//
//   bench/record_dump OUT.txt
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>
#include "opencv2/fisheyetri.hpp"
namespace ft = cv::fisheyetri;
static FILE* out;
template <class T> void put(const T& v) { const unsigned char* p = reinterpret_cast<const unsigned char*>(&v); for (size_t i = 0; i < sizeof(T); ++i) std::fprintf(out, "%02x", p[i]); std::fputc(' ', out); }
static void dumpResult(const ft::TriangulationResult& r) {
    put(r.method);
#define FT_PUT(Type, name, batchName, BatchType, init, doc) put(r.name);
    CV_FISHEYETRI_POINT_FIELDS(FT_PUT)
#undef FT_PUT
#define FT_PUTV(Type, name, BatchType, missing, doc) for (size_t i = 0; i < r.name.size(); ++i) put(static_cast<Type>(r.name[i])); std::fputc('|', out);
    CV_FISHEYETRI_VIEW_FIELDS(FT_PUTV)
#undef FT_PUTV
    std::fprintf(out, "%s ", r.solver.statusName.c_str());
#define FT_PUTS(Type, name, batchName, BatchType, init, doc) if (std::string(#name) != "solveTime") put(r.solver.name);
    CV_FISHEYETRI_SOLVER_FIELDS(FT_PUTS)
#undef FT_PUTS
    std::fputc('\n', out);
}
int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: record_dump OUT.txt\n");
        return 2;
    }
    out = std::fopen(argv[1], "w");
    if (!out) return 1;
    const int P = 150;
    std::vector<ft::TriangulationParams> settings;
    for (int m : {ft::METHOD_ALGEBRAIC, ft::METHOD_AUTO, ft::METHOD_LOCAL})
        for (int u : {0, 1, 2, 4, 5, 7})
            for (double tau : {0.0, 0.02}) {
                ft::TriangulationParams p; p.method = m; p.uncertainty = u; p.maxAngularError = tau;
                settings.push_back(p);
            }
    for (int n : {2, 4, 7}) {
        ft::SyntheticSettings s; s.numCameras = n; s.imageNoise = 1.0; s.calibrationError = 0.5; s.seed = 99;
        s.outlier = n > 2;
        std::vector<ft::SyntheticInstance> inst;
        for (int k = 0; k < P; ++k) inst.push_back(ft::makeSyntheticInstance(s, k));
        // some far points / degenerate ones
        for (const ft::TriangulationParams& p : settings) {
            std::fprintf(out, "# n %d method %d unc %d tau %g\n", n, p.method, p.uncertainty, p.maxAngularError);
            for (int k = 0; k < P; ++k) {
                std::vector<cv::Vec2d> px = inst[k].imagePoints;
                if (k % 17 == 3) px[0] = cv::Vec2d(1e7, 1e7);  // a pixel that does not lift
                dumpResult(ft::triangulate(inst[k].cameras, px, p));
            }
            cv::Mat tracks(P, 2 * n, CV_64F, cv::Scalar(std::nan("")));
            for (int k = 0; k < P; ++k)
                for (int v = 0; v < n; ++v) {
                    if ((k + v) % 5 == 0) continue;
                    const ft::Camera& c = inst[0].cameras[v]; cv::Vec2d q;
                    if (c.projectCam(c.R_cam_from_world * inst[k].point + c.t_cam_from_world, q) != ft::LIFT_OK) continue;
                    tracks.at<double>(k, 2 * v) = q[0] + std::sin(k + v); tracks.at<double>(k, 2 * v + 1) = q[1] + std::cos(k * v);
                }
            for (const auto& r : ft::triangulatePoints(inst[0].cameras, tracks, p)) dumpResult(r);
            cv::Mat t32; tracks.convertTo(t32, CV_32F);
            for (const auto& r : ft::triangulatePoints(inst[0].cameras, t32, p)) dumpResult(r);
            std::vector<ft::Camera> cams; std::vector<int64_t> pid; std::vector<int32_t> cid; std::vector<double> uv;
            for (int k = 0; k < P; ++k) for (int v = 0; v < n; ++v) {
                pid.push_back((k * 7) % P); cid.push_back((int32_t)cams.size()); cams.push_back(inst[k].cameras[v]);
                uv.push_back(inst[k].imagePoints[v][0]); uv.push_back(inst[k].imagePoints[v][1]);
            }
            ft::ObservationBatch b;
            ft::triangulateObservations(cams, pid.size(), pid.data(), cid.data(), uv.data(), p, &b);
            for (size_t i = 0; i < b.points.size(); ++i) { put(b.points[i]); put(b.status[i]); put(b.residual[i]); put(b.covariances[i]); put(b.distanceIntervals[i]); put(b.directions[i]); }
            std::fputc('\n', out);
            for (size_t i = 0; i < b.angularErrors.size(); ++i) { put(b.angularErrors[i]); put(b.reprojectionErrors[i]); put(b.inliers[i]); put(b.viewStatus[i]); }
            std::fputc('\n', out);
            // rays
            for (int k = 0; k < 20; ++k) {
                std::vector<cv::Vec3d> c, w;
                for (int v = 0; v < n; ++v) { c.push_back(inst[k].cameras[v].center()); cv::Vec3d b3; if (inst[k].cameras[v].liftPixel(inst[k].imagePoints[v], b3) != ft::LIFT_OK) b3 = cv::Vec3d(0, 0, 1); w.push_back(inst[k].cameras[v].R_world_from_cam() * b3); }
                dumpResult(ft::triangulateRays(c, w, p));
            }
        }
    }
    std::fclose(out);
}
