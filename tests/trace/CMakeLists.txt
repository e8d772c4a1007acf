# Timeline traces (issue 7): the writer and simctl's phases as unit tests; whole runs of robot-vp
# with --trace, whose traces a second test program checks against the same runs' reports.
rvp_add_gtest(test_tracer SOURCES test_tracer.cpp LIBS rvp_core rvp_simctl)

set(RVP_SCENARIOS ${CMAKE_SOURCE_DIR}/scenarios)
set(TRACE_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)

# The runs (CTest fixture trace_runs): the first stereo frame of corner_budget at transaction level
# (DDR2 timed, every stage and wait present; 105 ms, half the run, keeps the trace at 25 MB),
# corner_budget_ideal at frame level, and 80 ms of corner_budget at command level (the first
# frame's capture and the start of its Harris run). The short runs end
# at their time limit (exit 3): their traces must still be complete.
rvp_cli_test(trace.run.corner_budget_transaction 3 "time limit of 105ms reached"
             run ${RVP_SCENARIOS}/corner_budget.yaml --quiet --out ${TRACE_OUT}/transaction --set time_limit=105ms
             --trace ${TRACE_OUT}/transaction/trace.json --trace-level transaction)
rvp_cli_test(trace.run.corner_budget_ideal_frame 0 "corner_budget_ideal: firmware exit 0.*7/7 expectations hold"
             run ${RVP_SCENARIOS}/corner_budget_ideal.yaml --quiet --out ${TRACE_OUT}/frame
             --trace ${TRACE_OUT}/frame/trace.json)
rvp_cli_test(trace.run.corner_budget_command_80ms 3 "time limit of 80ms reached"
             run ${RVP_SCENARIOS}/corner_budget.yaml --quiet --out ${TRACE_OUT}/command --set time_limit=80ms
             --trace ${TRACE_OUT}/command/trace.json --trace-level command)
# The SLAM firmware's first 3 s of door_approach (TLM cores, 3 s wall): the EKF engine's operations.
rvp_cli_test(trace.run.door_approach_3s 3 "time limit of 3s reached"
             run ${RVP_SCENARIOS}/door_approach.yaml --quiet --out ${TRACE_OUT}/slam --set time_limit=3s
             --set harris.model=tlm --set ekf.model=tlm --trace ${TRACE_OUT}/slam/trace.json)
set_tests_properties(trace.run.corner_budget_transaction trace.run.corner_budget_ideal_frame
                     trace.run.corner_budget_command_80ms trace.run.door_approach_3s
                     PROPERTIES FIXTURES_SETUP trace_runs)

# Reads the runs' traces and reports; no SystemC in it, so a plain GoogleTest program. Labelled
# integration, not unit: it needs whole runs with firmware (the sanitizer build has none).
add_executable(test_trace_run test_trace_run.cpp)
target_link_libraries(test_trace_run PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_trace_run PRIVATE TRACE_OUT="${TRACE_OUT}")
gtest_discover_tests(test_trace_run DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS integration FIXTURES_REQUIRED trace_runs)
# The DDR2 bandwidth counters of the same runs against their reports.
add_executable(test_trace_bandwidth test_trace_bandwidth.cpp)
target_link_libraries(test_trace_bandwidth PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_trace_bandwidth PRIVATE TRACE_OUT="${TRACE_OUT}")
gtest_discover_tests(test_trace_bandwidth DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS integration FIXTURES_REQUIRED trace_runs)

# Bad options: exit 2 with what is allowed.
rvp_cli_test(trace.bad_level 2 "--trace-level 'frames' is not a trace level; allowed: frame, transaction, command"
             run ${RVP_SCENARIOS}/hello.yaml --out ${TRACE_OUT}/bad --trace ${TRACE_OUT}/bad/t.json --trace-level frames)
rvp_cli_test(trace.level_needs_trace 2 "--trace-level requires --trace"
             run ${RVP_SCENARIOS}/hello.yaml --out ${TRACE_OUT}/bad --trace-level frame)
rvp_cli_test(trace.unwritable_file 2 "/dev/null/t.json: cannot create the trace file \\(--trace\\)"
             run ${RVP_SCENARIOS}/hello.yaml --out ${TRACE_OUT}/bad --trace /dev/null/t.json)

# The same run twice gives the same trace, byte for byte.
add_test(NAME trace.deterministic
         COMMAND ${CMAKE_COMMAND}
                 "-DCMD=$<TARGET_FILE:robot-vp>;run;${RVP_SCENARIOS}/corner_budget_ideal.yaml;--quiet;--out;${TRACE_OUT}/frame_again;--trace;${TRACE_OUT}/frame_again/trace.json"
                 -DFIRST=${TRACE_OUT}/frame/trace.json -DSECOND=${TRACE_OUT}/frame_again/trace.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/same_trace.cmake)
set_tests_properties(trace.deterministic PROPERTIES FIXTURES_REQUIRED trace_runs TIMEOUT 600)
