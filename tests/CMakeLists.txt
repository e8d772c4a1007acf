# rvp_cli_test(name exit_code match ARGS...): runs `robot-vp ARGS...` and checks its exit code and
# that its output matches the regular expression `match` (tests/scenarios/expect_run.cmake). Every
# such run goes through the TLM-2.0 protocol checkers (RVP_TLM_CHECK=1): a violation fails it.
function(rvp_cli_test name exit_code match)
  string(REPLACE ";" "\\;" match_escaped "${match}")
  set(cmd $<TARGET_FILE:robot-vp> ${ARGN})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" -DEXIT=${exit_code} "-DMATCH=${match_escaped}"
                   -P ${CMAKE_SOURCE_DIR}/tests/scenarios/expect_run.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600 ENVIRONMENT "RVP_TLM_CHECK=1")
endfunction()

# One folder per area; each test file tests one model. No existence check: a renamed or missing
# area is a configure error, not a set of tests that silently stop running.
foreach(area config models cpu fpu gdb harris stereo calibrate stereo_fw slam_fw ekf ekf_engine world platform scenarios replay ddr2 camera encoders report trace sweep xbee_client xbee dvi contract fuzz)
  add_subdirectory(${area})
endforeach()
