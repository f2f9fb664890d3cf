# fisheyetri test fixture: a two-camera Kalibr camchain with the double-sphere model (ds-none),
# intrinsics [xi, alpha, fu, fv, pu, pv] near TUM-VI's 512 x 512 fisheyes; cam1 is 10 cm to the
# right of cam0 and turned 5 degrees about y (T_cn_cnm1 maps points of cam0 to cam1).
cam0:
  camera_model: ds
  intrinsics: [-0.172, 0.593, 158.29, 158.27, 254.96, 256.89]
  distortion_model: none
  distortion_coeffs: []
  resolution: [512, 512]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
  - [0.9961946980917455, 0.0, -0.08715574274765817, -0.1]
  - [0.0, 1.0, 0.0, 0.0]
  - [0.08715574274765817, 0.0, 0.9961946980917455, 0.0]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: ds
  intrinsics: [-0.171, 0.5926, 157.92, 157.89, 252.57, 255.02]
  distortion_model: none
  distortion_coeffs: []
  resolution: [512, 512]
  rostopic: /cam1/image_raw
