%YAML:1.0
---
# Tele camera: 640 x 480, 22 deg horizontal, slight pincushion distortion.
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1646.257285, 0., 317.000000, 0., 1646.257285, 243.000000, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0.04, 0.0, -0.0002, 0.0003, 0.0 ]
