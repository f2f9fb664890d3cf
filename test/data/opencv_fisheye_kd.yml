%YAML:1.0
---
# fisheyetri test fixture: a cv::fisheye::calibrate result saved as K and D (as users of cv::fisheye
# save it), with the image size. The file does not say it is a fisheye calibration.
image_width: 1280
image_height: 800
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 285.72, 0., 642.31, 0., 286.05, 398.63, 0., 0., 1. ]
D: !!opencv-matrix
   rows: 4
   cols: 1
   dt: d
   data: [ -0.0055, 0.0412, -0.0387, 0.0067 ]
