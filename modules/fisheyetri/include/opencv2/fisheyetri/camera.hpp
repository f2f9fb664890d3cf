// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_CAMERA_HPP
#define OPENCV_FISHEYETRI_CAMERA_HPP

#include <vector>

#include <opencv2/core.hpp>

#include "opencv2/fisheyetri/types.hpp"

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief The model's name, as in the table of CameraModel without "MODEL_" ("DOUBLE_SPHERE"). */
CV_EXPORTS String modelToString(CameraModel model);
/** @brief The model of a name, case-insensitive ("double_sphere"); throws cv::Exception listing
 * the known names otherwise. */
CV_EXPORTS CameraModel modelFromString(const String& name);
/** @brief The names of the model's parameters, in order (fx, fy, cx, cy, xi, alpha for DOUBLE_SPHERE). */
CV_EXPORTS std::vector<String> modelParamNames(CameraModel model);

namespace detail {
struct CameraAccess;  // the library's internal read access to a Camera's prepared model (src/)
}  // namespace detail

/** @brief A calibrated central camera: a lens model (CameraModel), its parameter vector, its pose
 * and optionally its image size. The classic constructor makes the unified (Mei) model of cv::omnidir.
 *
 * Intrinsics follow cv::omnidir exactly @cite Mei2007 @cite Chesi2014 : a world point X is moved to
 * the camera frame, \f$X_c = R X + t\f$, projected to the unit sphere \f$X_s = X_c/\|X_c\|\f$,
 * then to the normalized plane from a centre shifted by xi along the axis,
 * \f$m = (X_{s,1}, X_{s,2}) / (X_{s,3} + \xi)\f$, distorted by radial (k1, k2) and tangential
 * (p1, p2) terms, and mapped to pixels by
 * \f$K = \begin{pmatrix} f_x & s & c_x \\ 0 & f_y & c_y \\ 0 & 0 & 1\end{pmatrix}\f$.
 *
 * xi = 0 is a perspective camera, xi = 1 a parabolic mirror; xi > 1 sees rays up to
 * arccos(-1/xi) off the optical axis (a field of view beyond 180 degrees).
 *
 * The argument order everywhere is (K, D, xi). The pose is world -> camera (OpenCV's rvec/tvec
 * convention).
 *
 * Other models are built from their parameters, Camera(MODEL_DOUBLE_SPHERE, params, R, t). The
 * intrinsics are immutable: K(), D() and xi() read them (for the other models a summary: K holds
 * fx, fy, cx, cy, for EQUIRECTANGULAR the pixels per radian and the centre; D = 0, xi = 0); to
 * change them, build a new Camera. The pose and the image size are public fields.
 *
 * Every model's valid region (inValidRegion, projectCam) is the lift's domain: a ray it projects
 * lifts back to itself; rays beyond the distortion's fold, where a pixel has two rays, are outside.
 */
class CV_EXPORTS Camera {
public:
    /** @brief Identity camera: K = I, D = 0, xi = 0, identity pose. */
    Camera();

    /** @brief Builds and validates a camera.
     * @param K 3x3 camera matrix (CV_64F or CV_32F): fx, skew, cx / 0, fy, cy / 0, 0, 1.
     * @param D distortion (k1, k2, p1, p2): 4 elements, or empty for none.
     * @param xi mirror parameter, finite and >= 0.
     * @param R rotation world -> camera: 3x3 matrix or 3x1 Rodrigues vector; empty for identity.
     * @param t translation world -> camera, 3 elements; empty for zero.
     * @param imageSize optional image size; pixels outside it are reported as LIFT_OUTSIDE_IMAGE.
     * Throws cv::Exception (StsBadArg) on wrong shapes, non-finite values, xi < 0, fx or fy <= 0,
     * K(2,:) != (0, 0, 1) or K(1,0) != 0 (beyond 1e-9 relative; smaller round-off, as left by
     * cv::decomposeProjectionMatrix, is cleaned to exact zeros), or a non-orthonormal R.
     */
    Camera(InputArray K, InputArray D, double xi, InputArray R = noArray(), InputArray t = noArray(),
           Size imageSize = Size());

    /** @brief Builds and validates a camera of any model.
     * @param model the lens model.
     * @param params its parameters in the order of the CameraModel table (CV_64F or CV_32F, any shape
     * holding exactly that many values). UNIFIED also takes a tenth value, the skew s of K
     * (0 when absent).
     * @param R, t, imageSize as in the constructor above.
     * Throws cv::Exception (StsBadArg) naming the model and the parameter when a count or value is
     * invalid (focal lengths > 0; UCM/EUCM alpha in [0, 1]; EUCM beta > 0; DOUBLE_SPHERE xi in
     * [-1, 1], alpha in [0, 1]; FOV omega in (0, pi); UNIFIED xi >= 0; EQUIRECTANGULAR w, h > 0;
     * every value finite).
     */
    Camera(CameraModel model, InputArray params, InputArray R = noArray(), InputArray t = noArray(),
           Size imageSize = Size());

    /** @brief The lens model. */
    CameraModel model() const { return model_; }
    /** @brief The model's parameters in its order (UNIFIED: fx fy cx cy xi k1 k2 p1 p2; a skew in K
     * is not among them). */
    std::vector<double> params() const;

    /** @brief Camera matrix (fx, s, cx; 0, fy, cy; 0, 0, 1); for models other than UNIFIED a summary
     * (fx, fy, cx, cy; EQUIRECTANGULAR: pixels per radian and the centre), without skew. */
    Matx33d K() const;
    /** @brief Distortion (k1, k2, p1, p2) of a UNIFIED camera; 0 for other models. */
    Vec4d D() const;
    /** @brief Mirror parameter xi (>= 0) of a UNIFIED camera; 0 for other models. */
    double xi() const;

    /** @brief Checks the fields a caller can change (the pose and the image size; the intrinsics
     * were checked when the camera was built); throws cv::Exception naming `where`. */
    void validate(const char* where = "Camera") const;

    Matx33d R_cam_from_world;   //!< rotation world -> camera
    Vec3d t_cam_from_world;     //!< translation world -> camera: X_cam = R X_world + t
    Size imageSize;             //!< (0, 0) when unknown

/** @brief Optical centre (centre of the unit sphere) in world coordinates: -R^T t. */
    Vec3d center() const;
    /** @brief Rotation camera -> world, R^T. */
    Matx33d R_world_from_cam() const;
    /** @brief The pose as a Rodrigues vector (world -> camera). */
    Vec3d rvec() const;

    /** @brief Largest angle (radians) between the optical axis and a ray the model can image.
     * UNIFIED: arccos(-xi) for xi <= 1 (the ray must satisfy cos(angle) + xi > 0), arccos(-1/xi)
     * for xi > 1 (beyond it the projection folds back onto rays already imaged), or the ray angle
     * of the radial distortion's fold (the first stationary point of r (1 + k1 r^2 + k2 r^4)) when
     * that comes first. Other models:
     * the CameraModel table (the perspective family: atan(r_max) of the monotone range of the
     * radial distortion, pi/2 when it is monotone everywhere). */
    double maxRayAngle() const;

    /** @brief True when the model can image the camera-frame point (its valid region). */
    bool inValidRegion(const Vec3d& X_cam) const;

    /** @brief Projects one camera-frame point; returns LIFT_OK or LIFT_OUTSIDE_MODEL.
     * @param X_cam point in the camera frame. @param pixel output pixel (unchanged on failure). */
    int projectCam(const Vec3d& X_cam, Vec2d& pixel) const;

    /** @brief projectCam() with the projection's Jacobian d pixel / d X_cam (2 x 3, pixels per unit
     * of X_cam), in closed form from the lens model; returns projectCam()'s status and pixel.
     * @param X_cam point in the camera frame. @param pixel output pixel, @param jacobian output
     * 2x3 Jacobian (both unchanged on failure). */
    int projectCamJacobian(const Vec3d& X_cam, Vec2d& pixel, Matx23d& jacobian) const;

    /** @brief Lifts one pixel to a unit bearing in the camera frame; returns a LiftStatus.
     * @param pixel image point (u, v). @param bearing_cam output unit vector (unchanged on failure). */
    int liftPixel(const Vec2d& pixel, Vec3d& bearing_cam) const;

private:
    friend struct detail::CameraAccess;         //!< the library's read access to the prepared model
    CameraModel model_;                         //!< the lens model
    Vec<double, kMaxModelParams> modelParams_;  //!< its parameters, in order (UNIFIED: then the skew)
    double modelLimit_;                         //!< derived once: KB theta_max, perspective r_max, UNIFIED r_fold
};

/** @brief Projects world points to pixels through a generalized camera.
 *
 * UNIFIED agrees with cv::omnidir::projectPoints, OPENCV_FISHEYE with cv::fisheye::projectPoints
 * (front hemisphere) and OPENCV / FULL_OPENCV with cv::projectPoints, for every point the model
 * can image (Camera::inValidRegion).
 * @param objectPoints N world points: (N, 3) or (N, 1, 3) CV_64F/CV_32F, or std::vector<Point3d>.
 * @param imagePoints output (N, 1) CV_64FC2 pixels; NaN where the point cannot be imaged.
 * @param camera the camera.
 * @param status optional output (N, 1) CV_32S LiftStatus per point (LIFT_OK or LIFT_OUTSIDE_MODEL).
 */
CV_EXPORTS void projectPoints(InputArray objectPoints, OutputArray imagePoints, const Camera& camera,
                              OutputArray status = noArray());

/** @brief Lifts pixels to unit bearings on the camera's sphere (camera frame).
 *
 * The exact inverse of projectPoints. UNIFIED: iterative (Newton) undistortion with a convergence
 * check, then the unified-model inverse @cite Chesi2014 (eqs. 12-15), including the back
 * hemisphere for xi > 1. UCM, EUCM, DOUBLE_SPHERE, FOV, EQUIRECTANGULAR: closed form.
 * OPENCV_FISHEYE: Newton on theta, bracketed on the monotone range; the perspective family:
 * Newton on the distortion. Pixels outside the model's image or valid region get a status and a
 * NaN bearing, never a wrong ray.
 * @param imagePoints N pixels: (N, 2) or (N, 1, 2) CV_64F/CV_32F, or std::vector<Point2d>.
 * @param camera the camera.
 * @param bearings output (N, 1) CV_64FC3 unit vectors in the camera frame (NaN where not lifted).
 * @param status optional output (N, 1) CV_32S LiftStatus per pixel.
 */
CV_EXPORTS void liftPoints(InputArray imagePoints, const Camera& camera, OutputArray bearings,
                           OutputArray status = noArray());

//! @}

}  // namespace fisheyetri
}  // namespace cv

#endif
