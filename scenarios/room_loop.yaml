# The robot drives a 1.6 m square loop (6.4 m, turning on the spot at the corners, as a
# differential-drive robot does) in a closed, textured room, then 0.4 m further along its first leg
# so it sees its first view again: loop closure. The encoders slip and count with noise; the SLAM
# firmware takes a keyframe every 40 mm or 5 degrees of odometry. The report compares the pose and
# the map with the ground truth (landmark truth: the world point behind the corner that created it),
# counts landmarks mapped twice, and draws top_view.png. RTL cores here; the scenario tests also run
# it with `--set harris.model=tlm --set ekf.model=tlm`.
name: room_loop
description: a 6.4 m square loop with loop closure, encoder slip and noise, whole SoC
seed: 1
firmware: slam
time_limit: 56s

world: worlds/loop_room.yaml
trajectory:
  # The frames are for `robot-vp replay` (4 per second); the SoC's cameras run at 30 fps.
  frame_rate: 4Hz
  start: {x: -800, y: 0, heading_deg: 0}
  segments:
    - {duration: 10.6667s, speed: 150, turn_rate_deg: 0}
    - {duration: 2s, speed: 0, turn_rate_deg: 45}
    - {duration: 10.6667s, speed: 150, turn_rate_deg: 0}
    - {duration: 2s, speed: 0, turn_rate_deg: 45}
    - {duration: 10.6667s, speed: 150, turn_rate_deg: 0}
    - {duration: 2s, speed: 0, turn_rate_deg: 45}
    - {duration: 10.6667s, speed: 150, turn_rate_deg: 0}
    - {duration: 2s, speed: 0, turn_rate_deg: 45}
    - {duration: 2.6667s, speed: 150, turn_rate_deg: 0}
stereo:
  width: 640
  height: 480
  mount: {forward: 0, left: 60, height: 400}
  noise_sigma: 1.5
  supersample: 2

cam_left: {source: world}
cam_right: {source: world}
ddr2:
  model: timed
harris:
  model: rtl
  store: onchip            # one fused pass per image: stage 2 fed straight from stage 1
  stage1_clock: 100MHz
  stage2_clock: 100MHz
  threshold: 5000
matcher:
  neighbour_radius: 80
encoders:
  # Mean 1 % of the travel unseen (uniform 0..2 % per wheel and 10 ms): inside the thesis's
  # odometry noise (k1 = 3e-4 is a 1.7 % sigma of u_r).
  slip: 0.01
  count_noise: 0.5
ekf:
  model: rtl
  sigma: bram
  # The thesis's k3 (5e-7 rad^2/mm^2) predicts a heading sigma of 1.6 degrees per 40 mm keyframe,
  # more than half the checker posters' pitch seen from 2.5 m (150 mm = 3.4 degrees): association
  # then locks onto the neighbouring cell and the heading jumps by one cell (measured: 3.2 degrees
  # at the third keyframe). These encoders' slip (mean 1 %, uniform per wheel and 10 ms) turns the
  # heading by ~0.02 degrees per 40 mm; k3 = 2e-8 (0.32 degrees) keeps a tenfold margin.
  k3: 2e-8
slam:
  run_time: 53.5s          # the trajectory's end
  keyframe_distance: 40
  keyframe_angle_deg: 5

expect:
  - metric: run.exit_code
    equals: 0
  - metric: slam.keyframes
    above: 150
  # The path returns to its start (the last 0.4 m): loop closure keyframes exist...
  - metric: slam.loop_closure_keyframes
    above: 5
  # ...and there the first landmarks are matched again, not mapped a second time.
  - metric: slam.loop_closure_duplicates
    equals: 0
  # Elsewhere a corner can be mapped twice when the matcher pairs a checker corner with its
  # neighbour cell (a wrong disparity, so a wrong depth the EKF cannot associate): a few, not many.
  - metric: slam.duplicate_landmarks
    below: 5
  # 6.4 m of driving with 1 % slip would be 64 mm of odometry error alone; the map holds it below.
  - metric: slam.pose_error_mm.max
    below: 80
  - metric: slam.final_pose_error_mm
    below: 40
  # One pixel of disparity is 86 mm of depth at 2.8 m (Z^2 / (f B)); the landmarks seen most are nearer.
  - metric: slam.landmark_error_mm.median
    below: 40
  - metric: slam.landmark_error_mm.mean
    below: 80
