# The smallest whole-platform run: the hello firmware prints over the UART and exits through the
# simulation-control device.
name: hello
description: hello firmware prints over the UART and exits with code 0
seed: 1
firmware: hello
time_limit: 50ms
cpu:
  clock: 100MHz
uart:
  baud: 115200
expect:
  - metric: uart.tx_text
    contains: "Hello from robot-vp"
  - metric: run.exit_code
    equals: 0
