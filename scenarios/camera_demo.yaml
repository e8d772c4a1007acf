# Both OV7720 cameras through SCCB and the capture DMAs: the firmware probes and configures the
# cameras (RGB555 VGA, 30 fps), captures two frames of the colour-bar pattern from each into DDR2
# by frame-done interrupts and checks the bars.
name: camera_demo
description: OV7720 probe and setup over SCCB, two frames captured from both cameras into DDR2
seed: 1
firmware: camera_demo
time_limit: 400ms
cam_left:
  source: colour_bars
cam_right:
  source: colour_bars
expect:
  - metric: uart.tx_text
    contains: "cam_left: OV7720 PID 0x77 VER 0x20"
  - metric: uart.tx_text
    contains: "cam_right: pixel checksum"
  - metric: uart.tx_text
    contains: "colour bars ok"
  - metric: uart.tx_text
    contains: "camera_demo done"
  - metric: cam_rx_left.frames_done
    equals: 2
  - metric: cam_rx_right.frames_done
    equals: 2
  - metric: cam_rx_left.frames_dropped
    equals: 0
  - metric: cam_rx_right.frames_dropped
    equals: 0
  - metric: cam_left.frame_rate_hz
    within: [30.0, 30.1]
  - metric: sccb.nacks
    equals: 0
  - metric: run.exit_code
    equals: 0
