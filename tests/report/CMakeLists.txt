# report.html (vp/report): unit tests on made-up reports, then the pages of real runs checked in
# a headless Chromium.
rvp_add_gtest(test_html_report SOURCES test_html_report.cpp LIBS rvp_html_report rvp_report_test_support)
# report.json and the summary of `robot-vp run` (vp/report/run_report.h), the firmware-link registry (vp/run).
rvp_add_gtest(test_run_report SOURCES test_run_report.cpp LIBS rvp_session)

# Real runs to render: the corner budget (RTL Harris, ideal memory) and the closed loop with the TLM
# cores (timed DDR2, SLAM timeline, top view).
set(RVP_REPORT_RUNS ${CMAKE_CURRENT_BINARY_DIR}/runs)
add_test(NAME report.run_corner_budget_ideal
         COMMAND robot-vp run ${CMAKE_SOURCE_DIR}/scenarios/corner_budget_ideal.yaml
                 --out ${RVP_REPORT_RUNS}/corner_budget_ideal --quiet)
add_test(NAME report.run_door_approach_tlm
         COMMAND robot-vp run ${CMAKE_SOURCE_DIR}/scenarios/door_approach.yaml --set harris.model=tlm
                 --set ekf.model=tlm --out ${RVP_REPORT_RUNS}/door_approach_tlm --quiet)
add_test(NAME report.replay_door_replay
         COMMAND robot-vp replay ${CMAKE_SOURCE_DIR}/scenarios/door_replay.yaml --out ${RVP_REPORT_RUNS}/door_replay)
set_tests_properties(report.run_corner_budget_ideal report.run_door_approach_tlm report.replay_door_replay
                     PROPERTIES FIXTURES_SETUP report_runs TIMEOUT 600 LABELS report)

add_library(rvp_report_test_support INTERFACE)
target_include_directories(rvp_report_test_support INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_report_test_support INTERFACE GTest::gtest)

# Not rvp_add_gtest: these cases need the runs above (FIXTURES_REQUIRED on every discovered case) and
# write report.html into the same run folders, so they take turns (RESOURCE_LOCK).
add_executable(test_html_report_runs test_html_report_runs.cpp)
target_link_libraries(test_html_report_runs PRIVATE GTest::gtest_main rvp_html_report rvp_report_test_support fmt::fmt)
target_compile_definitions(test_html_report_runs PRIVATE RVP_REPORT_RUNS="${RVP_REPORT_RUNS}")
gtest_discover_tests(test_html_report_runs DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS report FIXTURES_REQUIRED report_runs RESOURCE_LOCK report_runs)
# The per-initiator DDR2 figures and core activity of the same runs (vp/report/memory_figures.h).
add_executable(test_html_report_memory test_html_report_memory.cpp)
target_link_libraries(test_html_report_memory PRIVATE GTest::gtest_main rvp_html_report rvp_report_test_support)
target_compile_definitions(test_html_report_memory PRIVATE RVP_REPORT_RUNS="${RVP_REPORT_RUNS}")
gtest_discover_tests(test_html_report_memory DISCOVERY_TIMEOUT 60
                     PROPERTIES TIMEOUT 300 LABELS report FIXTURES_REQUIRED report_runs)

# The waveform build of the Harris core: a window of clocks in an FST, read back (test_harris_wave.cpp).
# Verilator's FST tracing code loads and stores words at unaligned addresses by design, which the
# sanitizer build stops on; that build leaves the waveform test out.
if(NOT RVP_SANITIZE)
  rvp_add_gtest(test_harris_wave SOURCES test_harris_wave.cpp LIBS rvp_harris_rtl rvp_harris_verilated_fst)

  # robot-vp run --wave: a run window (a whole frame, about 120 MB of FST) and a time window.
  set(RVP_WAVE_RUNS ${CMAKE_CURRENT_BINARY_DIR}/wave_runs)
  add_test(NAME report.wave_run5
           COMMAND robot-vp run ${CMAKE_SOURCE_DIR}/scenarios/corner_budget_ideal.yaml --wave harris:5
                   --out ${RVP_WAVE_RUNS}/run5 --quiet)
  add_test(NAME report.wave_time
           COMMAND robot-vp run ${CMAKE_SOURCE_DIR}/scenarios/corner_budget_ideal.yaml --wave harris:79ms..79.2ms
                   --out ${RVP_WAVE_RUNS}/time --quiet)
  set_tests_properties(report.wave_run5 report.wave_time PROPERTIES FIXTURES_SETUP wave_runs TIMEOUT 600 LABELS report)
  add_executable(test_harris_wave_runs test_harris_wave_runs.cpp)
  target_link_libraries(test_harris_wave_runs PRIVATE GTest::gtest_main rvp_harris_verilated_fst rvp_report_test_support
                      nlohmann_json::nlohmann_json)
  target_compile_definitions(test_harris_wave_runs PRIVATE RVP_WAVE_RUNS="${RVP_WAVE_RUNS}")
  gtest_discover_tests(test_harris_wave_runs DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 LABELS report FIXTURES_REQUIRED wave_runs)
endif()

# Bad --wave values: exit 2 with the forms allowed, or the key that rules the waveform out.
set(RVP_WAVE_BAD ${CMAKE_CURRENT_BINARY_DIR}/wave_bad)
rvp_cli_test(report.wave_unknown_core 2 "--wave 'ekf': 'ekf' has no waveform build; the core with one is harris \\(allowed: harris, harris:N"
             run ${CMAKE_SOURCE_DIR}/scenarios/corner_budget.yaml --out ${RVP_WAVE_BAD} --wave ekf)
rvp_cli_test(report.wave_bad_range 2 "--wave 'harris:3..x': '3..x' is neither a run range nor a time range"
             run ${CMAKE_SOURCE_DIR}/scenarios/corner_budget.yaml --out ${RVP_WAVE_BAD} --wave harris:3..x)
rvp_cli_test(report.wave_run_too_large 2 "--wave 'harris:99999999999999999999': run number '99999999999999999999' is too large"
             run ${CMAKE_SOURCE_DIR}/scenarios/corner_budget.yaml --out ${RVP_WAVE_BAD} --wave harris:99999999999999999999)
rvp_cli_test(report.wave_reversed 2 "--wave 'harris:5..2': the window ends before it starts"
             run ${CMAKE_SOURCE_DIR}/scenarios/corner_budget.yaml --out ${RVP_WAVE_BAD} --wave harris:5..2)
rvp_cli_test(report.wave_needs_rtl 2 "--set harris.model=tlm: --wave harris records the Verilated core's signals, but harris.model is 'tlm'"
             run ${CMAKE_SOURCE_DIR}/scenarios/corner_budget.yaml --out ${RVP_WAVE_BAD} --wave harris --set harris.model=tlm)

# The SLAM top view: metre ticks and the enlarged box of a short path.
rvp_add_gtest(test_top_view SOURCES test_top_view.cpp LIBS rvp_slam_link opencv_imgcodecs)
