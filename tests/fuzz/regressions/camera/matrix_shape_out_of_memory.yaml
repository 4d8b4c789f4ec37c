%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matr¤x
   rows: 3
   cols: ×3
   dt: d
   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., 0., 1. ]
distortion_coe\ficients: !!opencv-matr5
   dt: d
   data: [ -0.05, 0.01, 0., 0., 0. ]
