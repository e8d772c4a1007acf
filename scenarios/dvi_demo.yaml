# The DVI output end to end: the firmware draws a known test picture (colour bars, grey ramp, lines,
# circles, crosses, a scaled camera-format image) into DDR2, brings the CH7301C up over I2C and
# scans three frames out at 640x480@60; each frame is written as out/dvi_demo/dvi_<frame>.png.
# DDR2 is timed, so the scan-out competes in the arbiter with the CPU's accesses.
name: dvi_demo
description: CH7301C bring-up over I2C and three 640x480@60 frames of a test picture to PNG
seed: 1
firmware: dvi_demo
time_limit: 300ms
ddr2:
  model: timed
ch7301c:
  every: 1
expect:
  - metric: uart.tx_text
    contains: "ch7301c: DID 0x17 PM 0xc0"
  - metric: uart.tx_text
    contains: "dvi_demo done"
  - metric: dvi_out.frames
    above: 2
  - metric: dvi_out.underflow_pixels
    equals: 0
  - metric: ch7301c.frames_shown
    above: 2
  - metric: ch7301c.frames_written
    above: 2
  - metric: dvi_i2c.address_nacks
    equals: 0
  - metric: run.exit_code
    equals: 0
