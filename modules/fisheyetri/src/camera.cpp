// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
// Camera: construction, validation, and the batch project / lift functions.
#include "opencv2/fisheyetri/camera.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "camera_access.hpp"
#include "input.hpp"
#include "models/models.hpp"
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

// The checks of the classic constructor on K, D and xi, with their messages.
void checkClassicIntrinsics(const Matx33d& K, const Vec4d& D, double xi, const char* where) {
    if (!allFinite(K.val, 9)) CV_Error(Error::StsBadArg, format("%s: K has non-finite entries", where));
    if (!(K(0, 0) > 0.0) || !(K(1, 1) > 0.0))
        CV_Error(Error::StsBadArg, format("%s: K has fx = %g, fy = %g; both must be > 0", where, K(0, 0), K(1, 1)));
    if (K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0)
        CV_Error(Error::StsBadArg, format("%s: K must be upper triangular with K(2,2) = 1", where));
    if (!allFinite(D.val, 4)) CV_Error(Error::StsBadArg, format("%s: D has non-finite entries", where));
    if (!std::isfinite(xi) || xi < 0.0)
        CV_Error(Error::StsBadArg, format("%s: xi = %g; xi must be finite and >= 0", where, xi));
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
    : R_cam_from_world(Matx33d::eye()), t_cam_from_world(0, 0, 0), imageSize(), model_(MODEL_UNIFIED), modelParams_(),
      modelLimit_(0.0) {
    modelParams_[0] = modelParams_[1] = 1.0;  // K = I, D = 0, xi = 0
    modelLimit_ = detail::modelLimitOf(model_, modelParams_.val);
}

Camera::Camera(InputArray K_, InputArray D_, double xi_, InputArray R_, InputArray t_, Size imageSize_)
    : Camera() {
    if (K_.empty() || K_.total() != 9) CV_Error(Error::StsBadArg, "Camera: K must be a 3x3 matrix");
    Mat k = asDoubleMat(K_, "K");
    Matx33d K;
    for (int i = 0; i < 9; ++i) K.val[i] = k.at<double>(i);
    Vec4d D(0, 0, 0, 0);
    if (!D_.empty()) {
        if (D_.total() * D_.channels() != 4)
            CV_Error(Error::StsBadArg, "Camera: D must hold 4 coefficients (k1, k2, p1, p2) or be empty");
        Mat d = asDoubleMat(D_, "D");
        for (int i = 0; i < 4; ++i) D[i] = d.at<double>(i);
    }
    readPose(R_, t_, &R_cam_from_world, &t_cam_from_world);
    imageSize = imageSize_;
    // Clean the round-off a decomposition leaves below the diagonal (the check still rejects
    // anything larger than 1e-9 relative).
    const double scale = std::max(std::abs(K(0, 0)), std::abs(K(1, 1)));
    for (int idx : {3, 6, 7})
        if (std::abs(K.val[idx]) <= 1e-9 * scale) K.val[idx] = 0.0;
    if (std::abs(K(2, 2) - 1.0) <= 1e-9) K(2, 2) = 1.0;
    checkClassicIntrinsics(K, D, xi_, "Camera");
    const double v[] = {K(0, 0), K(1, 1), K(0, 2), K(1, 2), xi_, D[0], D[1], D[2], D[3], K(0, 1)};
    for (int i = 0; i < 10; ++i) modelParams_[i] = v[i];
    modelLimit_ = detail::modelLimitOf(model_, modelParams_.val);
    validate("Camera");
}

Camera::Camera(CameraModel model, InputArray params_, InputArray R_, InputArray t_, Size imageSize_) : Camera() {
    const detail::ModelSpec& spec = detail::modelSpec(model, "Camera");
    const int count = params_.empty() ? 0 : static_cast<int>(params_.total() * params_.channels());
    if (count < spec.count || count > spec.count + spec.optional) {
        std::string names, optional;
        for (int i = 0; i < spec.count; ++i) names += (i ? " " : "") + std::string(spec.params[i].name);
        for (int i = spec.count; i < spec.count + spec.optional; ++i) optional += std::string(" ") + spec.params[i].name;
        CV_Error(Error::StsBadArg, format("Camera: a %s camera takes %d parameters (%s)%s; got %d", spec.name, spec.count,
                                          names.c_str(), optional.empty() ? "" : format(", then optionally%s", optional.c_str()).c_str(),
                                          count));
    }
    Mat p = asDoubleMat(params_, "params");
    double v[kMaxModelParams] = {};
    for (int i = 0; i < count; ++i) v[i] = p.at<double>(i);
    detail::checkModelParams(model, v, "Camera", count);
    readPose(R_, t_, &R_cam_from_world, &t_cam_from_world);
    imageSize = imageSize_;
    model_ = model;
    for (int i = 0; i < kMaxModelParams; ++i) modelParams_[i] = v[i];
    modelLimit_ = detail::modelLimitOf(model, v);
    validate("Camera");
}

std::vector<double> Camera::params() const {
    const int count = detail::modelSpec(model_, "Camera::params").count;
    return std::vector<double>(modelParams_.val, modelParams_.val + count);
}

Matx33d Camera::K() const {
    Matx33d K;
    Vec4d D;
    double xi;
    detail::summaryOf(model_, modelParams_.val, &K, &D, &xi);
    return K;
}

Vec4d Camera::D() const {
    Matx33d K;
    Vec4d D;
    double xi;
    detail::summaryOf(model_, modelParams_.val, &K, &D, &xi);
    return D;
}

double Camera::xi() const {
    Matx33d K;
    Vec4d D;
    double xi;
    detail::summaryOf(model_, modelParams_.val, &K, &D, &xi);
    return xi;
}

void Camera::validate(const char* where) const {
    checkPose(R_cam_from_world, t_cam_from_world, where);
    if (imageSize.width < 0 || imageSize.height < 0)
        CV_Error(Error::StsBadArg, format("%s: imageSize must be non-negative", where));
}

Vec3d Camera::center() const { return -(R_cam_from_world.t() * t_cam_from_world); }

Matx33d Camera::R_world_from_cam() const { return R_cam_from_world.t(); }

Vec3d Camera::rvec() const { return detail::vectorFromRotation(R_cam_from_world); }

double Camera::maxRayAngle() const { return detail::maxRayAngleOfModel(model_, modelParams_.val, modelLimit_); }

bool Camera::inValidRegion(const Vec3d& X_cam) const {
    return detail::inValidRegionOfModel(model_, modelParams_.val, modelLimit_, Eigen::Vector3d(X_cam[0], X_cam[1], X_cam[2]));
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
    Eigen::Vector2d p;
    const Eigen::Vector3d X(X_cam[0], X_cam[1], X_cam[2]);
    return setPixel(detail::projectWithModel(model_, modelParams_.val, modelLimit_, X, &p), p, &pixel);
}

int Camera::projectCamJacobian(const Vec3d& X_cam, Vec2d& pixel, Matx23d& jacobian) const {
    Eigen::Vector2d p;
    detail::ProjectionJacobian J;
    const Eigen::Vector3d X(X_cam[0], X_cam[1], X_cam[2]);
    const int status = detail::projectJacobianWithModel(model_, modelParams_.val, modelLimit_, X, &p, &J);
    if (status == LIFT_OK)
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 3; ++c) jacobian(r, c) = J(r, c);
    return setPixel(status, p, &pixel);
}

int Camera::liftPixel(const Vec2d& pixel, Vec3d& bearing_cam) const {
    const int pre = pixelStatus(imageSize, pixel);
    if (pre != LIFT_OK) return pre;
    Eigen::Vector3d b;
    const Eigen::Vector2d uv(pixel[0], pixel[1]);
    return setBearing(detail::liftWithModel(model_, modelParams_.val, modelLimit_, uv, &b), b, &bearing_cam);
}

void projectPoints(InputArray objectPoints, OutputArray imagePoints, const Camera& camera, OutputArray status) {
    camera.validate("projectPoints");
    const std::vector<double> X = detail::readPoints(objectPoints, 3, "projectPoints", "objectPoints");
    const int n = static_cast<int>(X.size() / 3);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Mat out(n, 1, CV_64FC2), st(n, 1, CV_32S);
    // The model resolved once for the batch (Camera::projectCam's calls, without its switch per point).
    using A = detail::CameraAccess;
    detail::withModel(A::model(camera), A::params(camera), A::limit(camera), [&](const auto& q) {
        for (int i = 0; i < n; ++i) {
            const Vec3d Xw(X[3 * i], X[3 * i + 1], X[3 * i + 2]);
            Eigen::Vector2d p(nan, nan);
            int s = LIFT_NOT_FINITE;
            if (std::isfinite(Xw[0]) && std::isfinite(Xw[1]) && std::isfinite(Xw[2])) {
                const Vec3d Xc = camera.R_cam_from_world * Xw + camera.t_cam_from_world;
                s = project(q, Eigen::Vector3d(Xc[0], Xc[1], Xc[2]), &p);
            }
            out.at<Vec2d>(i) = s == LIFT_OK ? Vec2d(p.x(), p.y()) : Vec2d(nan, nan);
            st.at<int>(i) = s;
        }
        return 0;
    });
    out.copyTo(imagePoints);
    if (status.needed()) st.copyTo(status);
}

void liftPoints(InputArray imagePoints, const Camera& camera, OutputArray bearings, OutputArray status) {
    camera.validate("liftPoints");
    const std::vector<double> uv = detail::readPoints(imagePoints, 2, "liftPoints", "imagePoints");
    const int n = static_cast<int>(uv.size() / 2);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Mat out(n, 1, CV_64FC3), st(n, 1, CV_32S);
    // The model resolved once for the batch (Camera::liftPixel's checks and calls, without its
    // switch per pixel).
    using A = detail::CameraAccess;
    detail::withModel(A::model(camera), A::params(camera), A::limit(camera), [&](const auto& q) {
        for (int i = 0; i < n; ++i) {
            const Vec2d pixel(uv[2 * i], uv[2 * i + 1]);
            Eigen::Vector3d b(nan, nan, nan);
            int s = pixelStatus(camera.imageSize, pixel);
            if (s == LIFT_OK) s = lift(q, Eigen::Vector2d(pixel[0], pixel[1]), &b);
            out.at<Vec3d>(i) = s == LIFT_OK ? Vec3d(b.x(), b.y(), b.z()) : Vec3d(nan, nan, nan);
            st.at<int>(i) = s;
        }
        return 0;
    });
    out.copyTo(bearings);
    if (status.needed()) st.copyTo(status);
}

}  // namespace fisheyetri
}  // namespace cv
