%YAML:1.0
---
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.3702376395345914e+02, 0., 6.3950000000000000e+02, 0.,
       5.3702376395345914e+02, 3.5950000000000000e+02, 0., 0., 1. ]
# plumb_bob: k1 k2 p1 p2 k3
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -8.0000000000000002e-02, 1.0000000000000000e-02, 0., 0., 0. ]
# floor pose: X_camera = R X_floor + t (floor: REP-103, z up; camera: OpenCV, z forward), m
camera_from_world_rotation: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., -1., 0., 0., 0., -1. ]
camera_from_world_translation: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -3., 2., 3. ]
