name: unknown_key
firmware: hello
cpu:
  clock: 100MHz
  quantom: 1us
