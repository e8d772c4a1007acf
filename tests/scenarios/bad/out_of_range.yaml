name: out_of_range
firmware: hello
bram:
  size: 8MiB
