// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Camera: construction, validation, and the batch project / lift functions.
#include "opencv2/fisheyetri/camera.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "input.hpp"
#include "models/models.hpp"
#include "models/unified.hpp"
#include "rotation.hpp"

namespace cv {
namespace fisheyetri {

namespace {

Mat asDoubleMat(InputArray a, const char* name) {
    Mat m = a.getMat(), d;
    if (m.depth() != CV_32F && m.depth() != CV_64F)
        CV_Error(Error::StsBadArg, format("Camera: %s must be CV_32F or CV_64F", name));
    m.convertTo(d, CV_64F);
    return d.reshape(1, static_cast<int>(d.total()));  // a column of all entries, row-major
}

bool allFinite(const double* p, int n) {
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(p[i])) return false;
    return true;
}

// R (3x3 or Rodrigues) and t, each optional, into the pose.
void readPose(InputArray R_, InputArray t_, Matx33d* R_cam_from_world, Vec3d* t_cam_from_world) {
    if (!R_.empty()) {
        const size_t count = R_.total() * R_.channels();
        Mat r = asDoubleMat(R_, "R");
        if (count == 9) {
            for (int i = 0; i < 9; ++i) R_cam_from_world->val[i] = r.at<double>(i);
        } else if (count == 3) {
            if (!allFinite(r.ptr<double>(), 3)) CV_Error(Error::StsBadArg, "Camera: R has non-finite entries");
            *R_cam_from_world = detail::rotationFromVector(Vec3d(r.ptr<double>()));
        } else {
            CV_Error(Error::StsBadArg, "Camera: R must be a 3x3 rotation matrix or a 3-element Rodrigues vector");
        }
    }
    if (!t_.empty()) {
        if (t_.total() * t_.channels() != 3) CV_Error(Error::StsBadArg, "Camera: t must hold 3 elements");
        Mat t = asDoubleMat(t_, "t");
        for (int i = 0; i < 3; ++i) (*t_cam_from_world)[i] = t.at<double>(i);
    }
}

// The read-only K, D, xi of a non-UNIFIED camera: fx, fy, cx, cy in K (EQUIRECTANGULAR: pixels per
// radian at the image centre, and the centre), D = 0, xi = 0.
void summaryOf(CameraModel model, const double* p, Matx33d* K, Vec4d* D, double* xi) {
    double fx = p[0], fy = p[1], cx = p[2], cy = p[3];
    if (model == MODEL_SIMPLE_PINHOLE || model == MODEL_SIMPLE_RADIAL || model == MODEL_RADIAL)
        fx = p[0], fy = p[0], cx = p[1], cy = p[2];
    if (model == MODEL_EQUIRECTANGULAR)
        fx = p[0] / (2.0 * CV_PI), fy = p[1] / CV_PI, cx = 0.5 * p[0] - 0.5, cy = 0.5 * p[1] - 0.5;
    *K = Matx33d(fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0);
    *D = Vec4d(0, 0, 0, 0);
    *xi = 0.0;
}

// R^T R = I to 1e-6 (max |(R^T R - I)_jk|, by hand: cv::norm's generic path costs more than the
// rest of the checks) and det R >= 0. R finite.
bool isRotation(const Matx33d& R) {
    double orthoError = 0.0;
    for (int j = 0; j < 3; ++j)
        for (int k = j; k < 3; ++k) {
            const double dot = R(0, j) * R(0, k) + R(1, j) * R(1, k) + R(2, j) * R(2, k);
            orthoError = std::max(orthoError, std::abs(dot - (j == k ? 1.0 : 0.0)));
        }
    const double det = R(0, 0) * (R(1, 1) * R(2, 2) - R(1, 2) * R(2, 1)) -
                       R(0, 1) * (R(1, 0) * R(2, 2) - R(1, 2) * R(2, 0)) +
                       R(0, 2) * (R(1, 0) * R(2, 1) - R(1, 1) * R(2, 0));
    return orthoError <= 1e-6 && !(det < 0.0);
}

void checkPose(const Matx33d& R, const Vec3d& t, const char* where) {
    if (!allFinite(R.val, 9) || !allFinite(t.val, 3))
        CV_Error(Error::StsBadArg, format("%s: the pose has non-finite entries", where));
    if (!isRotation(R)) CV_Error(Error::StsBadArg, format("%s: R is not a rotation (R^T R != I or det R < 0)", where));
}

// Every check of Camera::validate() on a MODEL_UNIFIED camera in one pass, with one test for the
// finiteness of all 26 numbers: true exactly when validate() passes (when false, validate() runs
// its checks one by one and throws the first failure's message). Batches validate every camera
// per call, so this is on their path.
bool unifiedCameraValid(const Camera& c) {
    bool finite = std::isfinite(c.xi);  // & without a branch or a chain of dependent additions
    for (double v : c.K.val) finite &= std::isfinite(v);
    for (double v : c.D.val) finite &= std::isfinite(v);
    for (double v : c.R_cam_from_world.val) finite &= std::isfinite(v);
    for (double v : c.t_cam_from_world.val) finite &= std::isfinite(v);
    if (!finite) return false;
    const Matx33d& K = c.K;
    if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0) || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0)
        return false;
    if (c.xi < 0.0 || c.imageSize.width < 0 || c.imageSize.height < 0) return false;
    return isRotation(c.R_cam_from_world);
}

}  // namespace

String modelToString(CameraModel model) { return detail::modelSpec(model, "modelToString").name; }

CameraModel modelFromString(const String& name) {
    std::string upper(name);
    for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    std::string known;
    for (int i = 0; i <= MODEL_EQUIRECTANGULAR; ++i) {
        const detail::ModelSpec& spec = detail::modelSpec(static_cast<CameraModel>(i), "modelFromString");
        if (upper == spec.name) return spec.model;
        known += (i ? ", " : "") + std::string(spec.name);
    }
    CV_Error(Error::StsBadArg, format("modelFromString: unknown camera model '%s'; known models: %s", name.c_str(), known.c_str()));
}

std::vector<String> modelParamNames(CameraModel model) {
    const detail::ModelSpec& spec = detail::modelSpec(model, "modelParamNames");
    std::vector<String> names;
    for (int i = 0; i < spec.count; ++i) names.emplace_back(spec.params[i].name);
    return names;
}

Camera::Camera()
    : K(Matx33d::eye()), D(0, 0, 0, 0), xi(0.0), R_cam_from_world(Matx33d::eye()),
      t_cam_from_world(0, 0, 0), imageSize(), model_(MODEL_UNIFIED), modelParams_(), modelLimit_(0.0) {}

Camera::Camera(InputArray K_, InputArray D_, double xi_, InputArray R_, InputArray t_, Size imageSize_)
    : Camera() {
    if (K_.empty() || K_.total() != 9) CV_Error(Error::StsBadArg, "Camera: K must be a 3x3 matrix");
    Mat k = asDoubleMat(K_, "K");
    for (int i = 0; i < 9; ++i) K.val[i] = k.at<double>(i);
    if (!D_.empty()) {
        if (D_.total() * D_.channels() != 4)
            CV_Error(Error::StsBadArg, "Camera: D must hold 4 coefficients (k1, k2, p1, p2) or be empty");
        Mat d = asDoubleMat(D_, "D");
        for (int i = 0; i < 4; ++i) D[i] = d.at<double>(i);
    }
    xi = xi_;
    readPose(R_, t_, &R_cam_from_world, &t_cam_from_world);
    imageSize = imageSize_;
    // Clean the round-off a decomposition leaves below the diagonal (validate() still rejects
    // anything larger than 1e-9 relative).
    const double scale = std::max(std::abs(K(0, 0)), std::abs(K(1, 1)));
    for (int idx : {3, 6, 7})
        if (std::abs(K.val[idx]) <= 1e-9 * scale) K.val[idx] = 0.0;
    if (std::abs(K(2, 2) - 1.0) <= 1e-9) K(2, 2) = 1.0;
    validate("Camera");
}

Camera::Camera(CameraModel model, InputArray params_, InputArray R_, InputArray t_, Size imageSize_) : Camera() {
    const detail::ModelSpec& spec = detail::modelSpec(model, "Camera");
    const int count = params_.empty() ? 0 : static_cast<int>(params_.total() * params_.channels());
    if (count != spec.count) {
        std::string names;
        for (int i = 0; i < spec.count; ++i) names += (i ? " " : "") + std::string(spec.params[i].name);
        CV_Error(Error::StsBadArg,
                 format("Camera: a %s camera takes %d parameters (%s); got %d", spec.name, spec.count, names.c_str(), count));
    }
    Mat p = asDoubleMat(params_, "params");
    double v[kMaxModelParams] = {};
    for (int i = 0; i < count; ++i) v[i] = p.at<double>(i);
    detail::checkModelParams(model, v, "Camera");
    readPose(R_, t_, &R_cam_from_world, &t_cam_from_world);
    imageSize = imageSize_;
    if (model == MODEL_UNIFIED) {
        K = Matx33d(v[0], 0.0, v[2], 0.0, v[1], v[3], 0.0, 0.0, 1.0);
        xi = v[4];
        D = Vec4d(v[5], v[6], v[7], v[8]);
    } else {
        model_ = model;
        for (int i = 0; i < count; ++i) modelParams_[i] = v[i];
        modelLimit_ = detail::modelLimitOf(model, v);
        summaryOf(model, v, &K, &D, &xi);
    }
    validate("Camera");
}

std::vector<double> Camera::params() const {
    if (model_ == MODEL_UNIFIED) return {K(0, 0), K(1, 1), K(0, 2), K(1, 2), xi, D[0], D[1], D[2], D[3]};
    const int count = detail::modelSpec(model_, "Camera::params").count;
    return std::vector<double>(modelParams_.val, modelParams_.val + count);
}

void Camera::validate(const char* where) const {
    if (model_ != MODEL_UNIFIED) {
        detail::checkModelParams(model_, modelParams_.val, where);
        Matx33d K0;
        Vec4d D0;
        double xi0;
        summaryOf(model_, modelParams_.val, &K0, &D0, &xi0);
        if (K != K0 || D != D0 || xi != xi0)
            CV_Error(Error::StsBadArg, format("%s: K, D and xi of a %s camera are a read-only summary of its params; build a new "
                                              "Camera to change them", where, modelToString(model_).c_str()));
        checkPose(R_cam_from_world, t_cam_from_world, where);
        if (imageSize.width < 0 || imageSize.height < 0)
            CV_Error(Error::StsBadArg, format("%s: imageSize must be non-negative", where));
        return;
    }
    if (unifiedCameraValid(*this)) return;
    if (!allFinite(K.val, 9)) CV_Error(Error::StsBadArg, format("%s: K has non-finite entries", where));
    if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0))
        CV_Error(Error::StsBadArg, format("%s: K has fx = %g, fy = %g; both must be > 0", where, K(0, 0), K(1, 1)));
    if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0)
        CV_Error(Error::StsBadArg, format("%s: K must be upper triangular with K(2,2) = 1", where));
    if (!allFinite(D.val, 4)) CV_Error(Error::StsBadArg, format("%s: D has non-finite entries", where));
    if (!std::isfinite(xi) || xi < 0.0)
        CV_Error(Error::StsBadArg, format("%s: xi = %g; xi must be finite and >= 0", where, xi));
    checkPose(R_cam_from_world, t_cam_from_world, where);
    if (imageSize.width < 0 || imageSize.height < 0)
        CV_Error(Error::StsBadArg, format("%s: imageSize must be non-negative", where));
}

Vec3d Camera::center() const { return -(R_cam_from_world.t() * t_cam_from_world); }

Matx33d Camera::R_world_from_cam() const { return R_cam_from_world.t(); }

Vec3d Camera::rvec() const { return detail::vectorFromRotation(R_cam_from_world); }

double Camera::maxRayAngle() const {
    if (model_ != MODEL_UNIFIED) return detail::maxRayAngleOfModel(model_, modelParams_.val, modelLimit_);
    return xi <= 1.0 ? std::acos(-xi) : std::acos(-1.0 / xi);
}

bool Camera::inValidRegion(const Vec3d& X_cam) const {
    const Eigen::Vector3d X(X_cam[0], X_cam[1], X_cam[2]);
    if (model_ != MODEL_UNIFIED) return detail::inValidRegionOfModel(model_, modelParams_.val, modelLimit_, X);
    const double n = X.norm();
    return n > 0.0 && std::isfinite(n) && detail::rayImageable(xi, X / n);
}

namespace {

// The checks of Camera::liftPixel before the model: LIFT_OK when the pixel is finite and, for a
// camera with an image size, inside the image.
int pixelStatus(const Size& imageSize, const Vec2d& pixel) {
    if (!std::isfinite(pixel[0]) || !std::isfinite(pixel[1])) return LIFT_NOT_FINITE;
    if (imageSize.area() > 0 &&
        (pixel[0] < -0.5 || pixel[1] < -0.5 || pixel[0] > imageSize.width - 0.5 || pixel[1] > imageSize.height - 0.5))
        return LIFT_OUTSIDE_IMAGE;
    return LIFT_OK;
}

int setPixel(int status, const Eigen::Vector2d& p, Vec2d* pixel) {
    if (status == LIFT_OK) *pixel = Vec2d(p.x(), p.y());
    return status;
}

int setBearing(int status, const Eigen::Vector3d& b, Vec3d* bearing) {
    if (status == LIFT_OK) *bearing = Vec3d(b.x(), b.y(), b.z());
    return status;
}

}  // namespace

int Camera::projectCam(const Vec3d& X_cam, Vec2d& pixel) const {
    if (model_ == MODEL_UNIFIED) return detail::projectCameraPoint(*this, detail::intrinsicsOf(*this), X_cam, &pixel);
    Eigen::Vector2d p;
    const Eigen::Vector3d X(X_cam[0], X_cam[1], X_cam[2]);
    return setPixel(detail::projectWithModel(model_, modelParams_.val, modelLimit_, X, &p), p, &pixel);
}

int Camera::liftPixel(const Vec2d& pixel, Vec3d& bearing_cam) const {
    if (model_ == MODEL_UNIFIED) return detail::liftCameraPixel(*this, detail::intrinsicsOf(*this), pixel, &bearing_cam);
    const int pre = pixelStatus(imageSize, pixel);
    if (pre != LIFT_OK) return pre;
    Eigen::Vector3d b;
    const Eigen::Vector2d uv(pixel[0], pixel[1]);
    return setBearing(detail::liftWithModel(model_, modelParams_.val, modelLimit_, uv, &b), b, &bearing_cam);
}

namespace detail {

int projectCameraPoint(const Camera& camera, const Intrinsics& intrinsics, const Vec3d& X_cam, Vec2d* pixel) {
    if (camera.model() != MODEL_UNIFIED) return camera.projectCam(X_cam, *pixel);
    Eigen::Vector2d p;
    return setPixel(projectCamPoint(intrinsics, Eigen::Vector3d(X_cam[0], X_cam[1], X_cam[2]), &p), p, pixel);
}

int liftCameraPixel(const Camera& camera, const Intrinsics& intrinsics, const Vec2d& pixel, Vec3d* bearing) {
    if (camera.model() != MODEL_UNIFIED) return camera.liftPixel(pixel, *bearing);
    const int pre = pixelStatus(camera.imageSize, pixel);
    if (pre != LIFT_OK) return pre;
    Eigen::Vector3d b;
    return setBearing(liftPixel(intrinsics, Eigen::Vector2d(pixel[0], pixel[1]), &b), b, bearing);
}

}  // namespace detail

void projectPoints(InputArray objectPoints, OutputArray imagePoints, const Camera& camera, OutputArray status) {
    camera.validate("projectPoints");
    const std::vector<double> X = detail::readPoints(objectPoints, 3, "projectPoints", "objectPoints");
    const int n = static_cast<int>(X.size() / 3);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Mat out(n, 1, CV_64FC2), st(n, 1, CV_32S);
    for (int i = 0; i < n; ++i) {
        const Vec3d Xw(X[3 * i], X[3 * i + 1], X[3 * i + 2]);
        Vec2d p(nan, nan);
        int s = LIFT_NOT_FINITE;
        if (std::isfinite(Xw[0]) && std::isfinite(Xw[1]) && std::isfinite(Xw[2]))
            s = camera.projectCam(camera.R_cam_from_world * Xw + camera.t_cam_from_world, p);
        if (s != LIFT_OK) p = Vec2d(nan, nan);
        out.at<Vec2d>(i) = p;
        st.at<int>(i) = s;
    }
    out.copyTo(imagePoints);
    if (status.needed()) st.copyTo(status);
}

void liftPoints(InputArray imagePoints, const Camera& camera, OutputArray bearings, OutputArray status) {
    camera.validate("liftPoints");
    const std::vector<double> uv = detail::readPoints(imagePoints, 2, "liftPoints", "imagePoints");
    const int n = static_cast<int>(uv.size() / 2);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Mat out(n, 1, CV_64FC3), st(n, 1, CV_32S);
    for (int i = 0; i < n; ++i) {
        Vec3d b(nan, nan, nan);
        const int s = camera.liftPixel(Vec2d(uv[2 * i], uv[2 * i + 1]), b);
        if (s != LIFT_OK) b = Vec3d(nan, nan, nan);
        out.at<Vec3d>(i) = b;
        st.at<int>(i) = s;
    }
    out.copyTo(bearings);
    if (status.needed()) st.copyTo(status);
}

}  // namespace fisheyetri
}  // namespace cv
