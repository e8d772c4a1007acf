# How every robot-vp firmware is compiled and linked: one definition for the in-tree cross project
# (firmware/cross), the toolchain file and the exported SDK (firmware/sdk: the CMake package and
# firmware.mk get these values substituted). Paths are relative to the firmware folder.
set(RVP_RV32_ARCH_FLAGS "-march=rv32imfc -mabi=ilp32f")
set(RVP_RV32_LINK_FLAGS "-nostartfiles -Wl,--no-warn-rwx-segments -Wl,--gc-sections")
# -ffp-contract=off: GCC fuses multiply-adds by default on RV32F; the float code (odometry, matcher,
# triangulation, EKF front-end) is tested against host builds that round every product and sum.
set(RVP_FIRMWARE_C_OPTIONS -O2 -g -Wall -Wextra -ffunction-sections -fdata-sections -ffp-contract=off)
# The runtime (reset entry, trap entry and report, stdio over the UART) and the device drivers
# every program links.
set(RVP_FIRMWARE_RUNTIME_SOURCES common/crt0.S common/trap_entry.S common/trap.c common/console.c)
set(RVP_FIRMWARE_DRIVER_SOURCES
  drivers/uart.c drivers/timer.c drivers/plic.c drivers/simctl.c drivers/sccb.c drivers/ov7720.c drivers/cam_rx.c
  drivers/harris.c drivers/encoders.c drivers/odometry.c drivers/i2c.c drivers/ch7301c.c drivers/dvi_out.c
  drivers/framebuffer.c)
