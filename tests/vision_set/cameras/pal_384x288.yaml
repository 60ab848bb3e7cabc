%YAML:1.0
---
# Flight camera: the values of cameras/default_384x288.yaml (384 x 288, 45 deg, mild distortion).
image_width: 384
image_height: 288
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 463.520000, 0., 191.500000, 0., 463.520000, 143.500000, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.08, 0.015, 0.0005, -0.0003, 0.0 ]
