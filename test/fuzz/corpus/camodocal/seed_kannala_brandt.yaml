%YAML:1.0
---
model_type: KANNALA_BRANDT
camera_name: c
image_width: 752
image_height: 480
projection_parameters:
   k2: -0.0117
   k3: 0.0212
   k4: -0.0221
   k5: 0.0088
   mu: 460.5
   mv: 459.25
   u0: 370.75
   v0: 250.25
