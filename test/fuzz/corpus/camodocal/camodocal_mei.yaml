%YAML:1.0
---
model_type: MEI
camera_name: fisheyetri_fixture
image_width: 752
image_height: 480
mirror_parameters:
   xi: 0.75
distortion_parameters:
   k1: -0.3
   k2: 0.15
   p1: -0.0005
   p2: 0.0007
projection_parameters:
   gamma1: 820.5
   gamma2: 818.25
   u0: 376.0
   v0: 240.5
