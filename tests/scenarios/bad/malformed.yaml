name: malformed
firmware: hello
cpu:
  clock: 100MHz
 quantum: [1us
