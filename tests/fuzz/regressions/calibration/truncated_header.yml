%YAML:1.0
# The thesis's tereo rig, .kc(4); kc(5) = 0 (not listed).
# Extrinsics as Bouguet∆gives them: X_right = R X_left + T, T in mm. R is printed to 4 decimals 0
M1: !!opencv-matrix
   rows: 3
   cols: 3
   : 5
   dt: d
   data: [ -0.12112, 0.14237, 0.00167, 0.00133, 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., -0.0014, -0.0098, 0.0012, 0.9998, -0.0203, 0.0098, 0.0203, 0.9997 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -119.02822, -2.57842, -6*2994 ]
