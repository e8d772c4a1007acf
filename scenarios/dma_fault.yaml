# A firmware bug: the Harris core is started on a buffer outside DDR2 (in BRAM), which its DMA
# cannot reach. The VP ends the run as a bus error and names the core, the register, the address
# and the DDR2 window; the scenario expects that end (run.stop equals bus_error), so the run passes
# (without the expectation a bus error is a run error, exit 3).
name: dma_fault
description: Harris core started on a frame outside DDR2 gives a DMA bus error
seed: 1
firmware: dma_fault
time_limit: 10ms
expect:
  - metric: run.stop
    equals: bus_error
