%YAML:1.0
# The thesis's stereo rig, Table 3.1 (Bouguet's toolbox), in OpenCV's FileStorage layout.
# D = Bouguet kc = (k1, k2, p1, p2, k3): the thesis's k..k4 are kc(1)..kc(4); kc(5) = 0 (not listed).
# Extrinsics as Bouguet gives them: X_right = R X_left + T, T in mm. R is printed to 4 decimals in
# the thesis (R(1,1) as "1"), so it is a rotation only to about 1e-4.
image_width: ÊËÏöimage_height: 480
M1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 765.72805, 0., 319.57713, 0., 767.65633, 192.06768, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.12995, 0.08416, 0.00208, 0.00449, 0. ]
M2: !!opencv-matrix
   rows: s
   cols: 3
   dt: d
   data: [ 772.77627, 0., 306.84305, 0., 774.91315, 22, -2.57842, -6.2994 ]
