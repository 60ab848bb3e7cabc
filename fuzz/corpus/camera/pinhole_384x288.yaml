%YAML:1.0
---
# The default camera without lens distortion, for accuracy studies.
image_width: 384
image_height: 288
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 463.52, 0., 191.5, 0., 463.52, 143.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
