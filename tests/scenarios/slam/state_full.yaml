# The EKF state full: with room for 5 landmarks the door's ~25 corners overflow it at the first
# keyframe; the firmware counts and drops the new ones, goes on, and the report warns.
name: slam_state_full
seed: 1
firmware: slam
time_limit: 3s
world: ../../../scenarios/worlds/door.yaml
trajectory:
  frame_rate: 1Hz
  frames: 2
  start: {x: 0, y: 0, heading_deg: 0}
  segments:
    - {duration: 2s, speed: 20, turn_rate_deg: 0}
stereo: {width: 640, height: 480, mount: {forward: 0, left: 60, height: 1630}, noise_sigma: 1.5}
cam_left: {source: world}
cam_right: {source: world}
harris: {model: tlm, store: onchip, stage1_clock: 100MHz, stage2_clock: 100MHz, threshold: 5000}
matcher: {neighbour_radius: 80}
ekf: {model: tlm, max_landmarks: 5}
slam: {keyframes: 2, keyframe_distance: 19.5}
expect:
  - metric: run.exit_code
    equals: 0
  - metric: slam.landmarks
    equals: 5
  - metric: slam.state_full_drops
    above: 10
  - metric: slam.warnings
    contains: "EKF state full"
