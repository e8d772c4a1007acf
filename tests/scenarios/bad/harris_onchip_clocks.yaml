name: harris_onchip_clocks
firmware: hello
harris:
  store: onchip
  stage1_clock: 429MHz
  stage2_clock: 365MHz
