# The cross-compiled firmware project (RV32IMFC, picolibc). Built from firmware/CMakeLists.txt as an
# ExternalProject with firmware/toolchain-rv32.cmake; not meant to be configured by hand, but it can
# be (pass the same -D variables as firmware/CMakeLists.txt does).
cmake_minimum_required(VERSION 3.25)
project(rvp_firmware LANGUAGES C ASM)

foreach(required RVP_GENERATED_DIR RVP_FIRMWARE_DIR RVP_CLINT_HZ)
  if(NOT DEFINED ${required})
    message(FATAL_ERROR "firmware/cross needs -D${required}=... (set by firmware/CMakeLists.txt)")
  endif()
endforeach()
option(RVP_WERROR "Treat compiler warnings as errors" OFF)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS ON)   # gnu11: inline asm and attributes
set(CMAKE_BUILD_TYPE "" CACHE STRING "" FORCE)  # optimisation is chosen below, per program
set(firmware_root ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(linker_script ${firmware_root}/common/rvp_firmware.ld)

include(${firmware_root}/firmware_flags.cmake)
add_compile_options(${RVP_FIRMWARE_C_OPTIONS})
if(RVP_WERROR)
  add_compile_options(-Werror)
endif()
add_compile_definitions(RVP_CLINT_HZ=${RVP_CLINT_HZ}u)
include_directories(${RVP_GENERATED_DIR} ${firmware_root}/common ${firmware_root}/drivers)

# Runtime and drivers as object libraries: their objects always reach the link, so symbols that
# only picolibc references (stdout, _exit) resolve whatever the archive order; --gc-sections drops
# what a program does not use.
list(TRANSFORM RVP_FIRMWARE_RUNTIME_SOURCES PREPEND ${firmware_root}/ OUTPUT_VARIABLE runtime_sources)
list(TRANSFORM RVP_FIRMWARE_DRIVER_SOURCES PREPEND ${firmware_root}/ OUTPUT_VARIABLE driver_sources)
add_library(rvp_runtime OBJECT ${runtime_sources})
add_library(rvp_drivers OBJECT ${driver_sources})

# rvp_add_program(name [OPT flag] [SOURCES ...]): firmware/<name>/main.c (+ SOURCES) -> <name>.elf
function(rvp_add_program name)
  cmake_parse_arguments(ARG "" "OPT" "SOURCES" ${ARGN})
  add_executable(${name} ${firmware_root}/${name}/main.c ${ARG_SOURCES})
  if(ARG_OPT)
    target_compile_options(${name} PRIVATE ${ARG_OPT})  # later -O wins over the default -O2
  endif()
  target_link_libraries(${name} PRIVATE rvp_runtime rvp_drivers)
  # -T (not -Wl,-T) so picolibc.specs drops its own picolibc.ld; -L finds the generated rvp_memory.ld.
  target_link_options(${name} PRIVATE -T ${linker_script} -L${RVP_GENERATED_DIR}
    -Wl,-Map=${RVP_FIRMWARE_DIR}/${name}.map)
  set_target_properties(${name} PROPERTIES
    SUFFIX .elf
    RUNTIME_OUTPUT_DIRECTORY ${RVP_FIRMWARE_DIR}
    LINK_DEPENDS "${linker_script};${RVP_GENERATED_DIR}/rvp_memory.ld")
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}> VERBATIM)
  set_property(GLOBAL APPEND PROPERTY RVP_PROGRAMS ${name})
endfunction()

rvp_add_program(hello)
rvp_add_program(irq_demo)
rvp_add_program(fault)
rvp_add_program(gdb_demo OPT -Og)   # gdb steps lines and prints locals
rvp_add_program(bench SOURCES ${firmware_root}/bench/kernels.c ${firmware_root}/bench/platform_vp.c)
set(RVP_BENCH_SCALE 1 CACHE STRING "Work multiplier of the bench firmware")
target_compile_definitions(bench PRIVATE BENCH_SCALE=${RVP_BENCH_SCALE}u)

# bench for QEMU's virt machine (scripts/bench iss compares the ISS with qemu-system-riscv32): the
# same main.c and kernels.c with the same flags and the same linker script, laid out in virt's RAM
# by its own rvp_memory.ld (found first on -L); crt0 is the VP's, the rest is qemu_virt/. Not a
# VP program, so not in RVP_PROGRAMS (no VP layout check).
set(virt_dir ${firmware_root}/bench/qemu_virt)
add_executable(bench_qemu_virt ${firmware_root}/bench/main.c ${firmware_root}/bench/kernels.c
               ${virt_dir}/platform_virt.c ${firmware_root}/common/crt0.S)
target_link_options(bench_qemu_virt PRIVATE -T ${linker_script} -L${virt_dir}
  -Wl,-Map=${RVP_FIRMWARE_DIR}/bench_qemu_virt.map)
set_target_properties(bench_qemu_virt PROPERTIES
  SUFFIX .elf
  RUNTIME_OUTPUT_DIRECTORY ${RVP_FIRMWARE_DIR}
  LINK_DEPENDS "${linker_script};${virt_dir}/rvp_memory.ld")
rvp_add_program(camera_demo)
rvp_add_program(corner_budget)
rvp_add_program(dma_fault)

# slam: the robot's main loop with the stereo firmware and the EKF front-end.
add_library(rvp_stereo OBJECT ${firmware_root}/stereo/stereo_match.c ${firmware_root}/stereo/triangulate.c)
target_include_directories(rvp_stereo PUBLIC ${firmware_root}/stereo)
rvp_add_program(slam SOURCES ${firmware_root}/slam/ekf_slam.c ${firmware_root}/drivers/ekf_engine.c
                ${firmware_root}/slam/overlay.c)
target_link_libraries(slam PRIVATE rvp_stereo)
# harris.subpixel on the CPU. -Os for it and the main loop: with it the SLAM firmware's code no
# longer fits the 64 KiB block RAM at -O2 (both run once per corner or keyframe, nothing hot).
target_sources(slam PRIVATE ${firmware_root}/drivers/harris_subpixel.c)
set_source_files_properties(${firmware_root}/drivers/harris_subpixel.c ${firmware_root}/slam/main.c
                            PROPERTIES COMPILE_OPTIONS -Os)

# The XBee link: API-mode driver, telemetry protocol and its robot end (only programs that use it).
add_library(rvp_telemetry OBJECT ${firmware_root}/drivers/xbee.c ${firmware_root}/common/telemetry.c
            ${firmware_root}/common/telemetry_link.c)
# -Os: the SLAM firmware's code already nearly fills the 64 KiB block RAM; nothing here is hot.
target_compile_options(rvp_telemetry PRIVATE -Os)
set_source_files_properties(${firmware_root}/slam/telemetry.c PROPERTIES COMPILE_OPTIONS -Os)
rvp_add_program(xbee_demo)
target_link_libraries(xbee_demo PRIVATE rvp_telemetry)
target_sources(slam PRIVATE ${firmware_root}/slam/telemetry.c)
target_link_libraries(slam PRIVATE rvp_telemetry)
target_include_directories(slam PRIVATE ${firmware_root}/slam)
# 3 KiB of stack (the deepest path, main -> stereo_match_corners, takes about 1.2 KiB plus an
# interrupt frame: firmware/slam/README.md) leave bram room for the association unit's path.
target_link_options(slam PRIVATE -Wl,--defsym=__stack_size=0xC00)

# dvi_demo: the DVI path end to end; its test picture is also drawn by the host test (tests/dvi).
rvp_add_program(dvi_demo SOURCES ${firmware_root}/dvi_demo/test_picture.c)
target_include_directories(dvi_demo PRIVATE ${firmware_root}/dvi_demo)

# Every other firmware/<name>/main.c is a program too (robot-vp new-firmware makes them): built by its
# own firmware/<name>/CMakeLists.txt when it has one (it calls rvp_add_program), else from main.c.
file(GLOB program_mains CONFIGURE_DEPENDS ${firmware_root}/*/main.c)
foreach(main IN LISTS program_mains)
  get_filename_component(program_dir ${main} DIRECTORY)
  get_filename_component(program ${program_dir} NAME)
  if(TARGET ${program})
    continue()
  elseif(EXISTS ${program_dir}/CMakeLists.txt)
    add_subdirectory(${program_dir} ${CMAKE_CURRENT_BINARY_DIR}/programs/${program})
  else()
    rvp_add_program(${program})
  endif()
endforeach()

# The host side finds the programs by the same glob (byproducts, layout tests); both must agree.
get_property(programs GLOBAL PROPERTY RVP_PROGRAMS)
list(SORT programs)
if(DEFINED RVP_EXPECTED_PROGRAMS AND NOT programs STREQUAL RVP_EXPECTED_PROGRAMS)
  message(FATAL_ERROR "firmware/CMakeLists.txt expects programs '${RVP_EXPECTED_PROGRAMS}' but "
                      "firmware/cross/CMakeLists.txt builds '${programs}': every firmware/<name>/main.c must "
                      "give one rvp_add_program(<name>)")
endif()
