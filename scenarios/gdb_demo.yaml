# Firmware bring-up with a debugger: robot-vp run scenarios/gdb_demo.yaml --gdb 3333, then
# gdb-multiarch build/firmware/bin/gdb_demo.elf -ex 'target remote :3333'.
name: gdb_demo
description: a firmware to step through with gdb
seed: 1
firmware: gdb_demo
time_limit: 100ms
expect:
  - metric: run.exit_code
    equals: 0
