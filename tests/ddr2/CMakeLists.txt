# DDR2: timing table, controller (exact latencies, command legality), SystemC model, trace command.
rvp_add_gtest(test_ddr2_timing SOURCES test_ddr2_timing.cpp LIBS rvp_ddr2)
rvp_add_gtest(test_ddr2_controller SOURCES test_ddr2_controller.cpp LIBS rvp_ddr2)
rvp_add_gtest(test_mig_controller SOURCES test_mig_controller.cpp LIBS rvp_ddr2)
rvp_add_gtest(test_ddr2 SOURCES test_ddr2.cpp LIBS rvp_ddr2)
rvp_add_gtest(test_ddr2_initiators SOURCES test_ddr2_initiators.cpp LIBS rvp_ddr2)

# robot-vp ddr2 trace: exit codes and messages (the scenario tests' runner checks code and output).
set(DDR2_BAD ${CMAKE_CURRENT_SOURCE_DIR}/bad)
rvp_cli_test(ddr2_trace.example 0 "30 accesses.*p99.*bandwidth .* MB/s of 4266.7 MB/s peak" ddr2 trace
               ${CMAKE_SOURCE_DIR}/models/ddr2/examples/camera_and_cpu.trace
               --json ${CMAKE_CURRENT_BINARY_DIR}/camera_and_cpu.json)
rvp_cli_test(ddr2_trace.closed_page 0 "closed page.*row hits 0," ddr2 trace
               ${CMAKE_SOURCE_DIR}/models/ddr2/examples/camera_and_cpu.trace
               --set ddr2.page_policy=closed --set ddr2.address_mapping=row_column_bank)
rvp_cli_test(ddr2_trace.mig 0 "30 accesses.*FIFO full [0-9.]+  turnaround [0-9.]+  \\(MIG controller\\)" ddr2 trace
               ${CMAKE_SOURCE_DIR}/models/ddr2/examples/camera_and_cpu.trace --set ddr2.controller=mig)
rvp_cli_test(ddr2_trace.mig_closed_page 2 "ddr2.page_policy = closed does not apply to ddr2.controller = mig" ddr2 trace
               ${CMAKE_SOURCE_DIR}/models/ddr2/examples/camera_and_cpu.trace --set ddr2.controller=mig
               --set ddr2.page_policy=closed)
rvp_cli_test(ddr2_trace.bad_direction 2
               "bad_direction.trace:4: 'X' is not R or W, expected 'cycle address R\\|W size'" ddr2 trace
               ${DDR2_BAD}/bad_direction.trace)
rvp_cli_test(ddr2_trace.bad_fields 2 "bad_fields.trace:2: 3 fields, expected" ddr2 trace ${DDR2_BAD}/bad_fields.trace)
rvp_cli_test(ddr2_trace.bad_address 2 "bad_address.trace:1: bytes 0x10000000 .. 0x1000003f lie outside" ddr2 trace
               ${DDR2_BAD}/bad_address.trace)
rvp_cli_test(ddr2_trace.bad_cycle_order 2 "bad_cycle_order.trace:2: cycle 5 is before the previous" ddr2 trace
               ${DDR2_BAD}/bad_cycle_order.trace)
rvp_cli_test(ddr2_trace.bad_size 2 "bad_size.trace:1: size '0x40' is not a positive" ddr2 trace
               ${DDR2_BAD}/bad_size.trace)
rvp_cli_test(ddr2_trace.missing_file 2 "no_such.trace: cannot open" ddr2 trace ${DDR2_BAD}/no_such.trace)
rvp_cli_test(ddr2_trace.contradicting_keys 2 "ddr2.tRC = 50ns \\(from --set ddr2.tRC=50ns\\).*ddr2.tRAS = 45ns" ddr2 trace
               ${CMAKE_SOURCE_DIR}/models/ddr2/examples/camera_and_cpu.trace --set ddr2.tRC=50ns)
rvp_cli_test(ddr2_trace.bad_key 2 "unknown key 'tRCX' in 'ddr2'" ddr2 trace
               ${CMAKE_SOURCE_DIR}/models/ddr2/examples/camera_and_cpu.trace --set ddr2.tRCX=1ns)

# --commands and --accesses against hand-checked files (derivations in traces/README.md), and the
# controller's queue: with queue_depth 1 the bank-1 read enters only when the second read is taken.
function(ddr2_trace_files_test name)
  cmake_parse_arguments(T "" "" "FILES;ARGS" ${ARGN})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:robot-vp>;ddr2;trace;${T_ARGS}" "-DFILES=${T_FILES}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_files.cmake)
endfunction()
set(DDR2_TRACES ${CMAKE_CURRENT_SOURCE_DIR}/traces)
set(DDR2_OUT ${CMAKE_CURRENT_BINARY_DIR})
ddr2_trace_files_test(ddr2_trace.command_and_access_files
  ARGS ${DDR2_TRACES}/miss_then_conflict.trace --commands ${DDR2_OUT}/mtc.commands --accesses ${DDR2_OUT}/mtc.accesses
  FILES ${DDR2_OUT}/mtc.commands ${DDR2_TRACES}/miss_then_conflict.commands
        ${DDR2_OUT}/mtc.accesses ${DDR2_TRACES}/miss_then_conflict.accesses)
ddr2_trace_files_test(ddr2_trace.mig_command_and_access_files
  ARGS ${DDR2_TRACES}/miss_then_conflict.trace --set ddr2.controller=mig --commands ${DDR2_OUT}/mtc_mig.commands
       --accesses ${DDR2_OUT}/mtc_mig.accesses
  FILES ${DDR2_OUT}/mtc_mig.commands ${DDR2_TRACES}/miss_then_conflict_mig.commands
        ${DDR2_OUT}/mtc_mig.accesses ${DDR2_TRACES}/miss_then_conflict_mig.accesses)
foreach(depth 1 4)
  ddr2_trace_files_test(ddr2_trace.queue_depth_${depth}
    ARGS ${DDR2_TRACES}/queue_depth.trace --set ddr2.queue_depth=${depth} --accesses ${DDR2_OUT}/qd${depth}.accesses
    FILES ${DDR2_OUT}/qd${depth}.accesses ${DDR2_TRACES}/queue_depth_${depth}.accesses)
endforeach()
