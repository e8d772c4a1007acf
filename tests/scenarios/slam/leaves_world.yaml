# A trajectory that leaves the world: the robot drives through the door's wall at x = 2560 mm and
# on into the void behind it. Nothing is in view after that; the run goes on and the report warns.
name: slam_leaves_world
seed: 1
firmware: slam
time_limit: 2.5s
world: ../../../scenarios/worlds/door.yaml
trajectory:
  frame_rate: 1Hz
  frames: 2
  start: {x: 2300, y: 0, heading_deg: 0}
  segments:
    - {duration: 2s, speed: 400, turn_rate_deg: 0}
stereo: {width: 640, height: 480, mount: {forward: 0, left: 60, height: 1630}, noise_sigma: 1.5}
cam_left: {source: world}
cam_right: {source: world}
harris: {model: tlm, store: onchip, stage1_clock: 100MHz, stage2_clock: 100MHz, threshold: 5000}
ekf: {model: tlm}
slam: {run_time: 2s, keyframe_distance: 200}
expect:
  - metric: run.exit_code
    equals: 0
  - metric: slam.warnings
    contains: "leaves the world"
  - metric: slam.warnings
    contains: "no corners in view"
