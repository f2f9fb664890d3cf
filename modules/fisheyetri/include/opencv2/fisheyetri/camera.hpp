// This file is part of fisheyetri, an OpenCV-contrib-style module.
#ifndef OPENCV_FISHEYETRI_CAMERA_HPP
#define OPENCV_FISHEYETRI_CAMERA_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace fisheyetri {

//! @addtogroup fisheyetri
//! @{

/** @brief Per-point outcome of lifting a pixel to a bearing (or of projecting a point).
 *
 * Numerical outcomes, never exceptions: a batch keeps one entry per input point.
 */
enum LiftStatus {
    LIFT_OK = 0,               //!< lifted (or projected) exactly
    LIFT_OUTSIDE_MODEL = 1,    //!< beyond the unified model's image: for xi > 1 a normalized radius > 1/sqrt(xi^2-1)
    LIFT_NOT_CONVERGED = 2,    //!< iterative undistortion did not converge, or the distortion folds there
    LIFT_OUTSIDE_IMAGE = 3,    //!< outside [-0.5, width - 0.5] x [-0.5, height - 0.5] (pixel centres at integers) when the camera carries an image size
    LIFT_NOT_FINITE = 4,       //!< a non-finite coordinate (NaN or Inf)
    LIFT_NOT_OBSERVED = 5      //!< triangulatePoints: the view does not see the point (NaN pixel)
};

/** @brief A calibrated generalized camera: the unified (Mei) model of cv::omnidir plus its pose.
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

    /** @brief The same checks as the constructor, on this object's fields; throws cv::Exception. */
    void validate(const char* where = "Camera") const;

    Matx33d K;                  //!< camera matrix (fx, s, cx; 0, fy, cy; 0, 0, 1)
    Vec4d D;                    //!< distortion (k1, k2, p1, p2)
    double xi;                  //!< unified-model mirror parameter (>= 0)
    Matx33d R_cam_from_world;   //!< rotation world -> camera
    Vec3d t_cam_from_world;     //!< translation world -> camera: X_cam = R X_world + t
    Size imageSize;             //!< (0, 0) when unknown

    /** @brief Optical centre (centre of the unit sphere) in world coordinates: -R^T t. */
    Vec3d center() const;
    /** @brief Rotation camera -> world, R^T. */
    Matx33d R_world_from_cam() const;
    /** @brief The pose as a Rodrigues vector (world -> camera). */
    Vec3d rvec() const;

    /** @brief Largest angle (radians) between the optical axis and a ray the model can image:
     * arccos(-xi) for xi <= 1 (the ray must satisfy cos(angle) + xi > 0), arccos(-1/xi) for
     * xi > 1 (beyond it the projection folds back onto rays already imaged). */
    double maxRayAngle() const;

    /** @brief Projects one camera-frame point; returns LIFT_OK or LIFT_OUTSIDE_MODEL.
     * @param X_cam point in the camera frame. @param pixel output pixel (unchanged on failure). */
    int projectCam(const Vec3d& X_cam, Vec2d& pixel) const;

    /** @brief Lifts one pixel to a unit bearing in the camera frame; returns a LiftStatus.
     * @param pixel image point (u, v). @param bearing_cam output unit vector (unchanged on failure). */
    int liftPixel(const Vec2d& pixel, Vec3d& bearing_cam) const;
};

/** @brief Projects world points to pixels through a generalized camera.
 *
 * Agrees with cv::omnidir::projectPoints for every point the model can image.
 * @param objectPoints N world points: (N, 3) or (N, 1, 3) CV_64F/CV_32F, or std::vector<Point3d>.
 * @param imagePoints output (N, 1) CV_64FC2 pixels; NaN where the point cannot be imaged.
 * @param camera the camera.
 * @param status optional output (N, 1) CV_32S LiftStatus per point (LIFT_OK or LIFT_OUTSIDE_MODEL).
 */
CV_EXPORTS void projectPoints(InputArray objectPoints, OutputArray imagePoints, const Camera& camera,
                              OutputArray status = noArray());

/** @brief Lifts pixels to unit bearings on the camera's sphere (camera frame).
 *
 * The exact inverse of projectPoints: iterative (Newton) undistortion with a convergence check,
 * then the unified-model inverse @cite Chesi2014 (eqs. 12-15), including the back hemisphere
 * for xi > 1. Pixels outside the valid region get a status and a NaN bearing, never a wrong ray.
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
