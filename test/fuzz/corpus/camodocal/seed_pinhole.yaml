%YAML:1.0
---
model_type: PINHOLE
camera_name: c
image_width: 752
image_height: 480
distortion_parameters:
   k1: -0.28
   k2: 0.07
   p1: 0.0002
   p2: -0.0003
projection_parameters:
   fx: 460.5
   fy: 459.25
   cx: 370.75
   cy: 250.25
