# GDB stub tests: the codec against hand-worked bytes, the server over a loopback socket, and a
# real gdb-multiarch session against robot-vp running the gdb_demo firmware.
rvp_add_gtest(rvp_gdb_tests SOURCES rsp_codec_test.cpp gdb_server_test.cpp LIBS rvp_gdb Threads::Threads)

find_program(RVP_GDB_MULTIARCH gdb-multiarch)
find_program(RVP_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT RVP_SYSTEM_PYTHON)
  find_program(RVP_SYSTEM_PYTHON python3)
endif()
# The session needs the cross-compiled demo, gdb-multiarch and a python3; without them it is
# shown as skipped rather than dropped.
if(RVP_FIRMWARE AND RVP_GDB_MULTIARCH AND RVP_SYSTEM_PYTHON)
  foreach(mode session disconnect devices)
    add_test(NAME gdb_${mode}_gdb_demo
      COMMAND ${RVP_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/gdb_session_test.py
        --mode ${mode}
        --robot-vp $<TARGET_FILE:robot-vp>
        --gdb ${RVP_GDB_MULTIARCH}
        --scenario ${CMAKE_SOURCE_DIR}/scenarios/gdb_demo.yaml
        --elf ${RVP_FIRMWARE_DIR}/gdb_demo.elf
        --source ${CMAKE_SOURCE_DIR}/firmware/gdb_demo/main.c
        --workdir ${CMAKE_CURRENT_BINARY_DIR}/${mode})
    set_tests_properties(gdb_${mode}_gdb_demo PROPERTIES TIMEOUT 240 LABELS integration)
  endforeach()
else()
  add_test(NAME gdb_session_gdb_demo
           COMMAND ${CMAKE_COMMAND} -E echo "skipped: needs the firmware, gdb-multiarch and python3")
  set_tests_properties(gdb_session_gdb_demo PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
endif()
