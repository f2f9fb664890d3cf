%YAML:1.0

# fisheyetri test fixture in the layout of VINS-Fusion's top-level configs (e.g. its
# config/euroc/euroc_stereo_imu_config.yaml): both cameras are camodocal_mei.yaml beside this file,
# body_T_cam0 / body_T_cam1 are EuRoC's published cam0 / cam1 T_BS.
imu: 1
num_of_cam: 2
cam0_calib: "camodocal_mei.yaml"
cam1_calib: "camodocal_mei.yaml"
image_width: 752
image_height: 480
estimate_extrinsic: 0
body_T_cam0: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,
          0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,
          -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,
          0, 0, 0, 1]
body_T_cam1: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556,
          0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024,
          -0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038,
          0, 0, 0, 1]
