name: bad_choice
firmware: hello
ddr2:
  model: fast
