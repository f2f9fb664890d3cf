%YAML:1.0
---
image_width: 640
image_height: 480
fisheye_model: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 657.5, 0., 319.5, 0., 657.5, 239.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 14
   dt: d
   data: [ 0.12, -0.34, 0.0011, -0.0007, 0.09, 0.21, -0.15, 0.3, 0, 0, 0, 0, 0, 0 ]
rvecs: [ 0.1, 0.2, 0.3 ]
tvecs: [ 0.0, 0.1, 2.0 ]
