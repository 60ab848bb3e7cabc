%YAML:1.0
---
# Wide-angle board camera: 640 x 480, 105 deg horizontal, strong barrel distortion.
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 340.127255, 0., 326.500000, 0., 340.807509, 234.500000, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.3, 0.08, 0.0006, -0.0004, 0.0 ]
