# door_approach (the thesis experiment, see door_approach.yaml) on the accelerated SoC of issue 16:
# slam.accelerate = association hands the data association (Psi from Sigma's blocks, its inverse and
# the Mahalanobis distance of every landmark, for every observation) to the association unit beside
# the EKF engine (rtl/ekf/README.md "Association unit"). RTL cores as in door_approach; the estimates
# must be door_approach's bit for bit (tests/scenarios), only the update stage gets shorter.
name: door_approach_rt
description: the door experiment with the association unit (slam.accelerate = association), RTL cores
seed: 1
firmware: slam
time_limit: 9s

world: worlds/door.yaml
trajectory:
  # 1 Hz frames are the replay's photographs (pose_at_frame); the SoC's cameras run at 30 fps.
  frame_rate: 1Hz
  frames: 8
  start: {x: 0, y: 0, heading_deg: 0}
  segments:
    - {duration: 7.5s, speed: 20, turn_rate_deg: 0}
stereo:
  width: 640
  height: 480
  mount: {forward: 0, left: 60, height: 1630}
  noise_sigma: 1.5
  supersample: 2

cam_left: {source: world}
cam_right: {source: world}
ddr2:
  model: timed
harris:
  model: rtl
  store: ddr2
  stage1_clock: 100MHz
  stage2_clock: 100MHz
  threshold: 5000          # door_replay.yaml says why
matcher:
  neighbour_radius: 80     # door_replay.yaml says why
ekf:
  model: rtl
  sigma: bram
slam:
  keyframes: 8
  # 30 fps at 20 mm/s is 0.67 mm per frame: a keyframe comes 30 frames (20.0 mm) after the last.
  keyframe_distance: 19.5
  accelerate: association

expect:
  - metric: run.exit_code
    equals: 0
  - metric: slam.keyframes
    equals: 8
  # The thesis matched 22 of 26 designed corners (section 3.5).
  - metric: slam.matches.min
    above: 21
  # Straight motion measured by slip-free encoders, corrected by ~25 landmarks each keyframe: the
  # error stays inside 4 sigma of the odometry noise model over the 140 mm (k1 = 3e-4: 2.4 mm).
  - metric: slam.final_pose_error_mm
    below: 10
  # A landmark from one integer-pixel corner pair is within two pixels' worth of depth (150 mm at
  # 2.56 m, door_replay.yaml); repeated observations average that down.
  - metric: slam.landmark_error_mm.mean
    below: 60
