# fisheyetri test fixture: a Kalibr pinhole camera with equidistant distortion (MODEL_OPENCV_FISHEYE).
cam0:
  camera_model: pinhole
  intrinsics: [461.487, 460.629, 356.557, 289.161]
  distortion_model: equidistant
  distortion_coeffs: [-0.0117, 0.0212, -0.0221, 0.0088]
  resolution: [752, 480]
