# The thesis experiment (digest section 6): the robot photographs a door from 256 cm down to 242 cm
# in 2 cm steps (8 stereo frames) with known motion u_r = 20 mm, u_beta = 0. `robot-vp replay` runs
# the reference pipeline on the rendered frames; the expectations compare with the thesis's table
# (section 3.5: 26 expected corners; 25/26 found left, 24 right, 22 matched) and with ground truth.
name: door_approach
description: door seen from 2560 mm down to 2420 mm, known motion, reference pipeline
seed: 1
world:
  background: [70, 70, 70]
  objects:
    - type: floor
      name: floor
      min: [-1000, -3000]
      max: [2560, 3000]
      texture: {type: paint, color: [150, 140, 125], noise: 8, texel_mm: 5}
    - type: wall
      name: wall
      from: [2560, 3000]
      to: [2560, -3000]
      height: 2700
      texture: {type: paint, color: [118, 150, 140], noise: 4, scale_mm: 60, texel_mm: 4, seed: 2}
    - type: door
      name: door
      center: [2560, 0]
      facing_deg: 180
      width: 910
      height: 2045
      frame_width: 70
      handle_side: right
      handle_height: 1050
    - type: panel
      name: light_switch
      from: [2560, 640]
      to: [2560, 560]
      bottom: 1050
      height: 120
      standoff: 8
      corners: true
      texture: {type: solid, color: [245, 243, 235]}

trajectory:
  frame_rate: 1Hz
  frames: 8
  start: {x: 0, y: 0, heading_deg: 0}
  segments:
    - {duration: 7s, speed: 20, turn_rate_deg: 0}

stereo:
  # Intrinsics, distortion, R and T default to the thesis calibration (Table 3.1).
  width: 640
  height: 480
  mount: {forward: 0, left: 60, height: 1630}
  noise_sigma: 1.5
  supersample: 2

expect:
  # The designed door has 26 strong corners in view; the detector finds them plus texture corners.
  - metric: replay.corners_left.min
    above: 20
  - metric: replay.corners_right.min
    above: 20
  - metric: replay.matched.min
    above: 21
  # Midpoint triangulation of integer-pixel corners: one pixel of disparity is about 64 mm of depth
  # at 2.4 m (digest 4.3), so a found designed corner must lie within 100 mm of its true position.
  - metric: replay.designed_corner_error_mm.max
    below: 100
  - metric: replay.final_pose_error_mm
    below: 50
