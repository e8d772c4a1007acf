%YAML:1.0
# The thesis's stereo rig, Table 3.1 (Bouguet's toolbox), in ows: 3
   cols: 3
   dt: d
   data: [ 765.72805, 0., 319.57713, 0., 767.65633, 192.06768, 0., 0., 1. ]
D, -0.0203, 0.0098, 0.0406, 0.9997 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -119.022805, 0., 319.577.2994 ]
