# The XBee link end to end: the xbee_demo firmware brings the robot's module up in API mode (AP=2),
# sends HELLO and a telemetry update every 100 ms (pose on a scripted track, new landmarks, timing)
# and answers image requests from the cameras' latest frames. The PC module's serial port appears
# on the host as a pseudo-terminal (path on stderr, symlink out/xbee_demo/xbee-pty): a PC program
# such as scripts/telemetry-viewer or digi-xbee opens it like a USB XBee adapter while the run goes
# on in wall-clock time. With no client the run still ends after demo_run_time.
name: xbee_demo
description: XBee API-mode link, telemetry protocol v1 and image requests over a host pty
seed: 1
firmware: xbee_demo
time_limit: 60s
xbee:
  series: 2
  api_mode: 2
  baud: 9600
xbee_uart:
  baud: 9600
xbee_host:
  enable: true
  mode: pty
  pty_link: out/xbee_demo/xbee-pty
  demo_run_time: 20s
cam_left:
  source: colour_bars
cam_right:
  source: colour_bars
expect:
  - metric: uart.tx_text
    contains: "xbee_demo: link up, series 2, AP=2, NP 84"
  - metric: uart.tx_text
    contains: "xbee_demo done"
  - metric: run.exit_code
    equals: 0
  - metric: xbee.telemetry.robot.tx_status_failed
    equals: 0
  - metric: xbee.telemetry.robot.messages_sent
    above: 100
