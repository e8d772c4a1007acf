# CMake toolchain file for the robot-vp soft core: RV32IMFC, machine mode, bare metal, picolibc.
# Debian's riscv64-unknown-elf-gcc holds the rv32imf/ilp32f multilib; do not add _zicsr/_zifencei
# to -march (multilib selection then falls back to rv64 and the link fails).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR riscv32)

set(CMAKE_C_COMPILER riscv64-unknown-elf-gcc)
set(CMAKE_ASM_COMPILER riscv64-unknown-elf-gcc)
set(CMAKE_OBJDUMP riscv64-unknown-elf-objdump CACHE FILEPATH "")
set(CMAKE_SIZE riscv64-unknown-elf-size CACHE FILEPATH "")

include(${CMAKE_CURRENT_LIST_DIR}/firmware_flags.cmake)  # RVP_RV32_ARCH_FLAGS, RVP_RV32_LINK_FLAGS
# picolibc.specs exactly once, in the C flags (the link line reuses them).
set(CMAKE_C_FLAGS_INIT "${RVP_RV32_ARCH_FLAGS} --specs=picolibc.specs")
set(CMAKE_ASM_FLAGS_INIT "${RVP_RV32_ARCH_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${RVP_RV32_LINK_FLAGS}")

# No crt0 or linker script of ours exists at try-compile time: test the compiler with a library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
