%YAML:1.0
---
# The default simulated camera: 384 x 288 pixels, 45 degrees horizontal field of
# view (fx = 192 / tan(22.5 deg)), mild barrel distortion (k1, k2, p1, p2, k3), as
# OpenCV's calibration tool writes such files.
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
   data: [ -0.08, 0.015, 0.0005, -0.0003, 0. ]
