# fisheyetri test fixture: a three-camera Kalibr camchain, 'omni' model with radtan distortion.
# T_cn_cnm1 maps points of camera n-1 to camera n (cam1: -12 deg about y; cam2: 7 deg about (1, 0.2, 0)).
cam0:
  camera_model: omni
  intrinsics: [0.8, 820.5, 818.25, 376.0, 240.5]
  distortion_model: radtan
  distortion_coeffs: [-0.3, 0.12, 0.0005, -0.0004]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
  - [0.9781476007338057, 0.0, -0.20791169081775934, -0.11]
  - [0.0, 1.0, 0.0, 0.002]
  - [0.20791169081775934, 0.0, 0.9781476007338057, 0.004]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: omni
  intrinsics: [1.1, 400.0, 401.5, 640.0, 480.0]
  distortion_model: radtan
  distortion_coeffs: [-0.01, 0.02, 0.001, 0.002]
  resolution: [1280, 960]
cam2:
  T_cn_cnm1:
  - [0.9997133135246662, 0.0014334323766688492, 0.023900544620445656, -0.095]
  - [0.0014334323766688492, 0.9928328381166558, -0.11950272310222829, -0.01]
  - [-0.023900544620445656, 0.11950272310222829, 0.992546151641322, 0.03]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  intrinsics: [458.654, 457.296, 367.215, 248.375]
  distortion_model: none
  resolution: [752, 480]
