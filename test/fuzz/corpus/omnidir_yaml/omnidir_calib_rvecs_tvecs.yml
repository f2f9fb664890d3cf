%YAML:1.0
---
# fisheyetri test fixture: a cv::omnidir calibration with per-view rvecs / tvecs (N x 3) instead of
# extrinsic_parameters.
image_width: 1280
image_height: 960
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 408.9, -0.63, 630.3, 0., 410.5, 431.9, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -0.0083, 0.0118, 0.0228, -0.0042 ]
xi: !!opencv-matrix
   rows: 1
   cols: 1
   dt: d
   data: [ 1.0534 ]
rvecs: !!opencv-matrix
   rows: 2
   cols: 3
   dt: d
   data: [ 0.1, -0.2, 0.3, 0., 0., 0. ]
tvecs: !!opencv-matrix
   rows: 2
   cols: 3
   dt: d
   data: [ 0.5, -0.4, 1.5, 0., 0., 2. ]
