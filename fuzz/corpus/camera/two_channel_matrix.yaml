%YAML:1.0
---
image_width: 96
image_height: 72
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: "2d"
   data: [ 90., 0., 47.5, .NaN, .NaN, .NaN, 0., 90., 35.5, .NaN, .NaN, .NaN, 0., 0., 1., .NaN, .NaN, .NaN ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0., 0., 0., 0. ]
