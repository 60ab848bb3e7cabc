%YAML:1.0
---
# HD camera: 1280 x 720, 60 deg horizontal, principal point off centre, small distortion.
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1108.512517, 0., 643.800000, 0., 1108.512517, 356.400000, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.05, 0.012, 0.0003, -0.0002, 0.0 ]
