# corner_budget (../corner_budget.yaml) for sweeps: the same cameras, DDR2-533 on one shared port and
# Harris cores at 100 MHz, three stereo frames of the door. Its expectations hold at every setting
# the studies try (no clock floor on the core time), so a point fails only when something breaks.
name: corner_study
description: corner_budget for parameter sweeps, expectations that hold at any clock or DDR2 grade
seed: 1
firmware: corner_budget
time_limit: 400ms

world: ../worlds/door.yaml
trajectory:
  frame_rate: 1Hz
  frames: 1
  start: {x: 0, y: 0, heading_deg: 0}
  segments:
    - {duration: 1s, speed: 0, turn_rate_deg: 0}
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
  ports: 1
harris:
  model: rtl
  store: ddr2
  stage1_clock: 100MHz
  stage2_clock: 100MHz
  threshold: 5000

expect:
  - metric: corner_latency.frames_reported
    equals: 6
  - metric: corner_latency.breakdown_error_s
    below: 1ns
  - metric: cam_rx_left.frames_dropped
    equals: 0
  - metric: cam_rx_right.frames_dropped
    equals: 0
  - metric: run.exit_code
    equals: 0
