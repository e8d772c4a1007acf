# corner_budget under memory pressure, for the arbitration study: the slowest DDR2 clock the model
# accepts (8 ns) with a closed page policy (every burst pays ACT + PRE), the Harris cores at 400 MHz
# (about their thesis f_max) so their DMA asks for the most bandwidth, and capture FIFOs of two
# bursts (128 B), so a camera whose writes wait too long on a shared port loses its frame.
name: corner_stress
description: corner_budget with slow DDR2, fast Harris cores and 128-byte capture FIFOs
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
cam_rx_left: {fifo_depth: 128B}
cam_rx_right: {fifo_depth: 128B}
ddr2:
  model: timed
  ports: 1
  tCK: 8ns
  page_policy: closed
harris:
  model: rtl
  store: ddr2
  stage1_clock: 400MHz
  stage2_clock: 400MHz
  threshold: 5000

expect:
  # A dropped frame is what the study counts; these fail on the settings that lose one.
  - metric: cam_rx_left.frames_dropped
    equals: 0
  - metric: cam_rx_right.frames_dropped
    equals: 0
  - metric: run.exit_code
    equals: 0
