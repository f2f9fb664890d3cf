// This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
#ifndef OPENCV_FISHEYETRI_HPP
#define OPENCV_FISHEYETRI_HPP

/** @defgroup fisheyetri Certified triangulation in calibrated cameras of 13 central lens models

Recovers scene points from their images in calibrated generalized cameras: perspective,
fisheye, catadioptric and 360-degree cameras in 13 central lens models (CameraModel: the unified
model of cv::omnidir, UCM, EUCM, double sphere, Kannala-Brandt / cv::fisheye, FOV, COLMAP's
perspective family and equirectangular), with fields of view beyond 180 degrees, read from
cv::omnidir, Kalibr, basalt, COLMAP and camodocal calibration files. The criterion is the mean cosine between measured and
predicted bearings @cite Chesi2013; the SOS/LMI relaxation of @cite Chesi2014 bounds it and
certifies global optimality per point.

Entry points: triangulate() (cameras and pixels), triangulateRays() (world-frame rays, for a
camera model of the caller's own), triangulatePoints() (many tracks, threaded), triangulateObservations() (observation lists:
point, camera, pixel rows, the long format of SfM tracks). Methods
(TriangulationMethod): METHOD_ALGEBRAIC (the papers' linear baseline), METHOD_LOCAL (NLopt on
the criterion with its constraints), METHOD_SDP (the relaxation and its Theorem 2 certificate)
and METHOD_AUTO, the default (a local solve, then the cheapest step that proves it optimal:
a Lagrangian-dual certificate, a convexity region, or METHOD_SDP). With
TriangulationParams::maxAngularError > 0, outlier views are left out: the inlier set is a maximum
consensus, proven so where the cone-feasibility proof decides (TriangulationResult::consensusProven).
*/

#include "opencv2/fisheyetri/calibration_io.hpp"
#include "opencv2/fisheyetri/camera.hpp"
#include "opencv2/fisheyetri/observations_batch.hpp"
#include "opencv2/fisheyetri/tracks_batch.hpp"
#include "opencv2/fisheyetri/params_table.hpp"
#include "opencv2/fisheyetri/synthetic.hpp"
#include "opencv2/fisheyetri/types.hpp"
#include "opencv2/fisheyetri/triangulation.hpp"

#endif
