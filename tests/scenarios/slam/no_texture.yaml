# A world with no texture in view: one plain wall, evenly lit. The Harris cores find nothing, the
# EKF only predicts; the run goes on and the report warns at every keyframe.
name: slam_no_texture
seed: 1
firmware: slam
time_limit: 1.5s
world:
  background: [90, 90, 90]
  objects:
    - {type: wall, name: plain_wall, from: [2000, 3000], to: [2000, -3000], height: 3000,
       texture: {type: solid, color: [128, 128, 128]}}
trajectory:
  frame_rate: 1Hz
  frames: 2
  start: {x: 0, y: 0, heading_deg: 0}
  segments:
    - {duration: 1.2s, speed: 100, turn_rate_deg: 0}
stereo: {width: 640, height: 480, mount: {forward: 0, left: 60, height: 1000}, noise_sigma: 1.5}
cam_left: {source: world}
cam_right: {source: world}
harris: {model: tlm, store: onchip, stage1_clock: 100MHz, stage2_clock: 100MHz, threshold: 5000}
ekf: {model: tlm}
slam: {keyframes: 3, keyframe_distance: 40}
expect:
  - metric: run.exit_code
    equals: 0
  - metric: slam.keyframes
    equals: 3
  - metric: slam.landmarks
    equals: 0
  - metric: slam.warnings
    contains: "no corners in view"
