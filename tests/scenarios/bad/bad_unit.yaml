name: bad_unit
firmware: hello
cpu:
  quantum: 10 parsecs
