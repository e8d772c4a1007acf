# xbee_demo without a live client: the PC module's serial input is replayed from a file
# (xbee_image_request.replay: a ping, then a 160x120 grey image request) and everything the PC
# module puts out is recorded. No wall-clock pacing: the run is a function of the scenario and seed
# alone. The report's xbee.telemetry gives the telemetry rate and the image transfer time at the
# configured baud (xbee.baud and xbee_uart.baud; try --set for 115200).
name: xbee_replay
description: XBee telemetry and an image request replayed from a file; telemetry rate and image transfer time
seed: 1
firmware: xbee_demo
time_limit: 120s
xbee:
  series: 2
  api_mode: 2
  baud: 9600
xbee_uart:
  baud: 9600
xbee_host:
  enable: true
  mode: file
  replay: xbee_image_request.replay
  record: out/xbee_replay/xbee-record.txt
  demo_run_time: 10s
cam_left:
  source: colour_bars
cam_right:
  source: colour_bars
expect:
  - metric: run.exit_code
    equals: 0
  - metric: xbee.telemetry.robot.images_sent
    equals: 1
  - metric: xbee.telemetry.robot.last_image.bytes
    equals: 19200
  - metric: xbee.telemetry.robot.tx_status_failed
    equals: 0
  - metric: xbee.telemetry.pc.by_type.pong
    equals: 1
  - metric: xbee.telemetry.pc.by_type.image_end
    equals: 1
