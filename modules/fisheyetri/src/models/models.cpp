// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Lens-model registry and dispatch: see models.hpp.
#include "models.hpp"

#include <cctype>
#include <cmath>
#include <limits>
#include <string>

#include "double_sphere.hpp"
#include "equirectangular.hpp"
#include "eucm.hpp"
#include "fov.hpp"
#include "kannala_brandt.hpp"
#include "perspective.hpp"
#include "ucm.hpp"
#include "unified.hpp"

namespace cv {
namespace fisheyetri {
namespace detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr ParamRange kFocal(const char* name) { return {name, 0.0, kInf, true, true}; }
constexpr ParamRange kAny(const char* name) { return {name, -kInf, kInf, true, true}; }
constexpr ParamRange kUnit(const char* name) { return {name, 0.0, 1.0, false, false}; }

// In CameraModel order.
const ModelSpec kSpecs[] = {
    {MODEL_UNIFIED, "UNIFIED", 9,
     {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy"), {"xi", 0.0, kInf, false, true}, kAny("k1"), kAny("k2"), kAny("p1"),
      kAny("p2"), kAny("s")},
     1},
    {MODEL_UCM, "UCM", 5, {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy"), kUnit("alpha")}, 0},
    {MODEL_EUCM, "EUCM", 6,
     {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy"), kUnit("alpha"), {"beta", 0.0, kInf, true, true}}, 0},
    {MODEL_DOUBLE_SPHERE, "DOUBLE_SPHERE", 6,
     {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy"), {"xi", -1.0, 1.0, false, false}, kUnit("alpha")}, 0},
    {MODEL_OPENCV_FISHEYE, "OPENCV_FISHEYE", 8,
     {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy"), kAny("k1"), kAny("k2"), kAny("k3"), kAny("k4")}, 0},
    {MODEL_FOV, "FOV", 5, {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy"), {"omega", 0.0, CV_PI, true, true}}, 0},
    {MODEL_PINHOLE, "PINHOLE", 4, {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy")}, 0},
    {MODEL_SIMPLE_PINHOLE, "SIMPLE_PINHOLE", 3, {kFocal("f"), kAny("cx"), kAny("cy")}, 0},
    {MODEL_SIMPLE_RADIAL, "SIMPLE_RADIAL", 4, {kFocal("f"), kAny("cx"), kAny("cy"), kAny("k")}, 0},
    {MODEL_RADIAL, "RADIAL", 5, {kFocal("f"), kAny("cx"), kAny("cy"), kAny("k1"), kAny("k2")}, 0},
    {MODEL_OPENCV, "OPENCV", 8,
     {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy"), kAny("k1"), kAny("k2"), kAny("p1"), kAny("p2")}, 0},
    {MODEL_FULL_OPENCV, "FULL_OPENCV", 12,
     {kFocal("fx"), kFocal("fy"), kAny("cx"), kAny("cy"), kAny("k1"), kAny("k2"), kAny("p1"), kAny("p2"), kAny("k3"),
      kAny("k4"), kAny("k5"), kAny("k6")}, 0},
    {MODEL_EQUIRECTANGULAR, "EQUIRECTANGULAR", 2, {{"w", 0.0, kInf, true, true}, {"h", 0.0, kInf, true, true}}, 0},
};
constexpr int kNumModels = static_cast<int>(sizeof(kSpecs) / sizeof(kSpecs[0]));

std::string rangeText(const ParamRange& r) {
    if (r.lo == -kInf && r.hi == kInf) return "finite";
    if (r.hi == kInf) return format(r.loOpen ? "> %g" : ">= %g", r.lo);
    return format("in %c%g, %g%c", r.loOpen ? '(' : '[', r.lo, r.hi, r.hiOpen ? ')' : ']');
}

bool inRange(const ParamRange& r, double v) {
    if (!std::isfinite(v)) return false;
    const bool aboveLo = r.loOpen ? v > r.lo : v >= r.lo;
    const bool belowHi = r.hiOpen ? v < r.hi : v <= r.hi;
    return aboveLo && belowHi;
}

}  // namespace

const ModelSpec& modelSpec(CameraModel model, const char* where) {
    const int i = static_cast<int>(model);
    if (i < 0 || i >= kNumModels) CV_Error(Error::StsBadArg, format("%s: unknown camera model %d", where, i));
    return kSpecs[i];
}

void checkModelParams(CameraModel model, const double* p, const char* where, int n) {
    const ModelSpec& spec = modelSpec(model, where);
    for (int i = 0; i < (n < 0 ? spec.count : n); ++i)
        if (!inRange(spec.params[i], p[i]))
            CV_Error(Error::StsBadArg, format("%s: %s parameter %s = %g; it must be %s", where, spec.name, spec.params[i].name,
                                              p[i], rangeText(spec.params[i]).c_str()));
}

void summaryOf(CameraModel model, const double* p, Matx33d* K, Vec4d* D, double* xi) {
    double fx = p[0], fy = p[1], cx = p[2], cy = p[3], s = 0.0;
    *D = Vec4d(0, 0, 0, 0);
    *xi = 0.0;
    switch (model) {
        case MODEL_UNIFIED:
            s = p[unified::kSkewSlot], *xi = p[4], *D = Vec4d(p[5], p[6], p[7], p[8]);
            break;
        case MODEL_SIMPLE_PINHOLE:
        case MODEL_SIMPLE_RADIAL:
        case MODEL_RADIAL: fx = p[0], fy = p[0], cx = p[1], cy = p[2]; break;
        case MODEL_EQUIRECTANGULAR:
            fx = p[0] / (2.0 * CV_PI), fy = p[1] / CV_PI, cx = 0.5 * p[0] - 0.5, cy = 0.5 * p[1] - 0.5;
            break;
        default: break;
    }
    *K = Matx33d(fx, s, cx, 0.0, fy, cy, 0.0, 0.0, 1.0);
}

double modelLimitOf(CameraModel model, const double* p) {
    switch (model) {
        case MODEL_OPENCV_FISHEYE: return kannala_brandt::thetaMaxOf(p + 4);
        case MODEL_PINHOLE:
        case MODEL_SIMPLE_PINHOLE:
        case MODEL_SIMPLE_RADIAL:
        case MODEL_RADIAL:
        case MODEL_OPENCV:
        case MODEL_FULL_OPENCV: return perspective::rMaxOf(perspective::Params::from(model, p, 0.0));
        case MODEL_UNIFIED: return unified::rFoldOf(p[5], p[6]);
        default: return 0.0;
    }
}

bool inValidRegionOfModel(CameraModel model, const double* p, double limit, const Eigen::Vector3d& X_cam) {
    return withModel(model, p, limit, [&](const auto& q) { return inValidRegion(q, X_cam); });
}

double maxRayAngleOfModel(CameraModel model, const double* p, double limit) {
    return withModel(model, p, limit, [&](const auto& q) { return maxRayAngle(q); });
}

}  // namespace detail
}  // namespace fisheyetri
}  // namespace cv
