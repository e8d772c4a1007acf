name: ddr2_trc
firmware: hello
ddr2:
  model: timed
  tRAS: 50ns
  tRC: 55ns
