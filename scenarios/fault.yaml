# A firmware bug: a load from an unmapped address with no trap handler installed. The VP reports the
# trap (PC, instruction, mcause, mtval, registers) and ends with exit code 3.
name: fault
description: unhandled load access fault gives a trap report
seed: 1
firmware: fault
time_limit: 10ms
expect:
  - metric: run.stop
    equals: trap
