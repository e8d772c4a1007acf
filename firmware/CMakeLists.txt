# Firmware for the soft RISC-V core, cross-compiled as an ExternalProject (firmware/cross) so the
# host toolchain and the RISC-V toolchain never mix in one CMake project.
#   target `firmware`: every program, ELFs in ${RVP_FIRMWARE_DIR}/<program>.elf
#   tests  firmware_layout_<program>: the ELF's sections fit the address map
include(ExternalProject)
get_filename_component(repo_root ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

set(RVP_CLINT_HZ 10000000 CACHE STRING "mtime frequency the firmware assumes (the CLINT model's default)")
if(NOT RVP_CLINT_HZ MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "RVP_CLINT_HZ must be a positive integer number of Hz, got '${RVP_CLINT_HZ}'")
endif()

set(RVP_BENCH_SCALE 1 CACHE STRING "Work multiplier of the bench firmware (1 = about 300 M instructions)")
if(NOT RVP_BENCH_SCALE MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "RVP_BENCH_SCALE must be a positive integer, got '${RVP_BENCH_SCALE}'")
endif()

find_program(RVP_RISCV_GCC riscv64-unknown-elf-gcc)
if(NOT RVP_RISCV_GCC)
  message(FATAL_ERROR "riscv64-unknown-elf-gcc not found: install gcc-riscv64-unknown-elf and "
                      "picolibc-riscv64-unknown-elf (scripts/setup), or configure with -DRVP_FIRMWARE=OFF")
endif()

# The programs: every firmware/<name>/main.c (sorted), the one list; the cross project builds each
# and checks that it built exactly these. CONFIGURE_DEPENDS: a new program folder reconfigures.
file(GLOB program_mains CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/main.c)
set(RVP_FIRMWARE_PROGRAMS "")
foreach(main IN LISTS program_mains)
  get_filename_component(program_dir ${main} DIRECTORY)
  get_filename_component(program ${program_dir} NAME)
  list(APPEND RVP_FIRMWARE_PROGRAMS ${program})
endforeach()
list(SORT RVP_FIRMWARE_PROGRAMS)

# Headers and linker memory regions generated from the platform's own tables (one source of truth).
set(generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(GLOB register_tables CONFIGURE_DEPENDS ${repo_root}/models/*/*_regs.def)
set(generated_files ${generated_dir}/rvp_address_map.h ${generated_dir}/rvp_memory.ld)
foreach(table IN LISTS register_tables)
  get_filename_component(stem ${table} NAME_WE)
  list(APPEND generated_files ${generated_dir}/rvp_${stem}.h)
endforeach()
set(generator ${repo_root}/cmake/gen_firmware_headers.cmake)
add_custom_command(
  OUTPUT ${generated_files}
  COMMAND ${CMAKE_COMMAND} -DOUT=${generated_dir} -DMAP=${repo_root}/vp/address_map.def
          "-DREGS=${register_tables}" -P ${generator}
  DEPENDS ${generator} ${repo_root}/vp/address_map.def ${register_tables}
  COMMENT "Generating firmware headers from the address map and register tables"
  VERBATIM)
add_custom_target(firmware_headers DEPENDS ${generated_files})

set(elf_files ${RVP_FIRMWARE_DIR}/bench_qemu_virt.elf)  # bench for QEMU's virt machine (scripts/bench iss)
foreach(program IN LISTS RVP_FIRMWARE_PROGRAMS)
  list(APPEND elf_files ${RVP_FIRMWARE_DIR}/${program}.elf)
endforeach()

# A list inside one -D argument needs ExternalProject's LIST_SEPARATOR.
string(REPLACE ";" "|" programs_escaped "${RVP_FIRMWARE_PROGRAMS}")
set(cross_args
  -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/toolchain-rv32.cmake
  -DRVP_GENERATED_DIR=${generated_dir}
  -DRVP_FIRMWARE_DIR=${RVP_FIRMWARE_DIR}
  -DRVP_CLINT_HZ=${RVP_CLINT_HZ}
  -DRVP_BENCH_SCALE=${RVP_BENCH_SCALE}
  -DRVP_WERROR=${RVP_WERROR}
  "-DRVP_EXPECTED_PROGRAMS=${programs_escaped}")
if(CCACHE)
  list(APPEND cross_args -DCMAKE_C_COMPILER_LAUNCHER=${CCACHE})
endif()

# BUILD_ALWAYS: the inner Ninja build tracks each source and header itself, so running it every
# time is cheap and a change to any firmware file rebuilds exactly what it affects.
ExternalProject_Add(firmware
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/cross
  BINARY_DIR ${CMAKE_CURRENT_BINARY_DIR}/cross
  PREFIX ${CMAKE_CURRENT_BINARY_DIR}/cross-prefix
  LIST_SEPARATOR |
  CMAKE_GENERATOR ${CMAKE_GENERATOR}
  CMAKE_ARGS ${cross_args}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${elf_files}
  DEPENDS firmware_headers
  USES_TERMINAL_BUILD ON)

# Layout check of every ELF: entry at _start, allocated sections inside bram or ddr2, stack at the
# top of bram. It reads the ELF with the cross binutils, so it runs only where they exist.
find_program(RVP_RISCV_READELF riscv64-unknown-elf-readelf)
if(RVP_RISCV_READELF)
  foreach(program IN LISTS RVP_FIRMWARE_PROGRAMS)
    add_test(NAME firmware_layout_${program}
      COMMAND ${CMAKE_COMMAND} -DELF=${RVP_FIRMWARE_DIR}/${program}.elf -DREADELF=${RVP_RISCV_READELF}
              -DMAP=${repo_root}/vp/address_map.def -P ${CMAKE_CURRENT_SOURCE_DIR}/check_elf_layout.cmake)
  endforeach()
endif()

# The firmware SDK (firmware/sdk, firmware/README.md): headers, runtime and driver sources, linker
# scripts, toolchain file, the CMake package and firmware.mk, staged in the build folder as they are
# installed, so an out-of-tree program builds against either:
#   <prefix>/share/robot-vp/firmware/        include/ src/ ld/ toolchain-rv32.cmake firmware.mk
#   <prefix>/lib/cmake/RobotVpFirmware/      RobotVpFirmwareConfig.cmake
include(${CMAKE_CURRENT_SOURCE_DIR}/firmware_flags.cmake)
set(sdk_dir ${CMAKE_BINARY_DIR}/share/robot-vp/firmware)
set(sdk_package_dir ${CMAKE_BINARY_DIR}/lib/cmake/RobotVpFirmware)
set(sdk_sources ${RVP_FIRMWARE_RUNTIME_SOURCES} ${RVP_FIRMWARE_DRIVER_SOURCES})
set(RVP_SDK_SOURCE_FILES "")
foreach(source IN LISTS sdk_sources)
  get_filename_component(file ${source} NAME)
  string(APPEND RVP_SDK_SOURCE_FILES " ${file}")
endforeach()
string(STRIP "${RVP_SDK_SOURCE_FILES}" RVP_SDK_SOURCE_FILES)
list(JOIN RVP_FIRMWARE_C_OPTIONS " " c_options_text)
set(RVP_FIRMWARE_C_OPTIONS_LIST ${RVP_FIRMWARE_C_OPTIONS})
set(RVP_FIRMWARE_C_OPTIONS "${c_options_text}")  # firmware.mk wants them space-separated
configure_file(sdk/firmware.mk.in ${sdk_dir}/firmware.mk @ONLY)
set(RVP_FIRMWARE_C_OPTIONS ${RVP_FIRMWARE_C_OPTIONS_LIST})
configure_file(sdk/RobotVpFirmwareConfig.cmake.in ${sdk_package_dir}/RobotVpFirmwareConfig.cmake @ONLY)
file(GLOB sdk_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.h ${CMAKE_CURRENT_SOURCE_DIR}/drivers/*.h)
list(TRANSFORM sdk_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(generated_headers ${generated_files})
list(FILTER generated_headers INCLUDE REGEX "\\.h$")
set(sdk_stamp ${CMAKE_CURRENT_BINARY_DIR}/sdk.stamp)
add_custom_command(
  OUTPUT ${sdk_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${sdk_dir}/include ${sdk_dir}/src ${sdk_dir}/ld
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${sdk_headers} ${generated_headers} ${sdk_dir}/include
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${sdk_sources} ${sdk_dir}/src
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/common/rvp_firmware.ld
          ${generated_dir}/rvp_memory.ld ${sdk_dir}/ld
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/toolchain-rv32.cmake
          ${CMAKE_CURRENT_SOURCE_DIR}/firmware_flags.cmake ${sdk_dir}
  COMMAND ${CMAKE_COMMAND} -E touch ${sdk_stamp}
  DEPENDS ${sdk_headers} ${generated_files} ${sdk_sources} ${CMAKE_CURRENT_SOURCE_DIR}/common/rvp_firmware.ld
          ${CMAKE_CURRENT_SOURCE_DIR}/toolchain-rv32.cmake ${CMAKE_CURRENT_SOURCE_DIR}/firmware_flags.cmake
  COMMENT "Staging the firmware SDK in ${sdk_dir}"
  VERBATIM)
add_custom_target(firmware_sdk ALL DEPENDS ${sdk_stamp})
install(DIRECTORY ${sdk_dir} DESTINATION share/robot-vp)
install(DIRECTORY ${sdk_package_dir} DESTINATION lib/cmake)

# The SDK end to end: skeletons out of the tree built with the package and with firmware.mk and run,
# one in a copy of the tree configured and built (tests/firmware_sdk/sdk_test.py).
find_program(RVP_MAKE make)
find_program(RVP_RISCV_OBJCOPY riscv64-unknown-elf-objcopy)
find_program(RVP_SDK_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RVP_MAKE AND RVP_RISCV_OBJCOPY AND RVP_SDK_PYTHON AND TARGET robot-vp)
  add_test(NAME firmware_sdk
    COMMAND ${RVP_SDK_PYTHON} ${repo_root}/tests/firmware_sdk/sdk_test.py --robot-vp $<TARGET_FILE:robot-vp>
            --cmake ${CMAKE_COMMAND} --make ${RVP_MAKE} --objcopy ${RVP_RISCV_OBJCOPY} --source ${repo_root})
  set_tests_properties(firmware_sdk PROPERTIES TIMEOUT 600 LABELS integration)
endif()
