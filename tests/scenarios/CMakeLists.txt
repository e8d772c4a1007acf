# Scenario regressions: robot-vp runs shipped scenario files and bad input, checked by exit code
# and output.
set(RVP_SCENARIOS ${CMAKE_SOURCE_DIR}/scenarios)
set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/bad)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/out)

function(rvp_scenario_test name exit_code match)
  string(REPLACE ";" "\\;" match_escaped "${match}")
  set(cmd $<TARGET_FILE:robot-vp> ${ARGN})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" -DEXIT=${exit_code} "-DMATCH=${match_escaped}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_run.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endfunction()

rvp_scenario_test(scenario.hello 0 "Hello from robot-vp.*2/2 expectations hold"
                  run ${RVP_SCENARIOS}/hello.yaml --out ${OUT}/hello)
rvp_scenario_test(scenario.irq_demo 0 "irq_demo done.*5/5 expectations hold"
                  run ${RVP_SCENARIOS}/irq_demo.yaml --out ${OUT}/irq_demo)
rvp_scenario_test(scenario.fault_trap_report 3
                  "unhandled trap: load access fault \\(mcause 5.*pc 0x[0-9a-f]+  instruction 0x[0-9a-f]+.*mtval 0x30000000.*x2  sp   0x0000fff0"
                  run ${RVP_SCENARIOS}/fault.yaml --out ${OUT}/fault)
rvp_scenario_test(scenario.expectation_fails 1 "FAIL  uart.tx_text contains"
                  run ${RVP_SCENARIOS}/hello.yaml --out ${OUT}/hello_fail --set firmware=gdb_demo)
rvp_scenario_test(scenario.time_limit 3 "time_limit: time limit of 10us reached"
                  run ${RVP_SCENARIOS}/hello.yaml --out ${OUT}/hello_short --set time_limit=10us)
rvp_scenario_test(scenario.check_all 0 "hello.yaml: ok"
                  check ${RVP_SCENARIOS}/hello.yaml ${RVP_SCENARIOS}/irq_demo.yaml ${RVP_SCENARIOS}/fault.yaml
                        ${RVP_SCENARIOS}/gdb_demo.yaml)
rvp_scenario_test(scenario.list_cpu 0 "cpu.quantum  time .*default '10us'" list cpu)
rvp_scenario_test(scenario.show_config 0 "quantum: 2us  # --set cpu.quantum=2us"
                  run ${RVP_SCENARIOS}/hello.yaml --show-config --set cpu.quantum=2us)

# Bad input: exit 2 with FILE:LINE:COL and what is allowed.
rvp_scenario_test(bad.unknown_key 2 "unknown_key.yaml:5:3: unknown key 'quantom' in 'cpu'; allowed: quantum"
                  check ${BAD}/unknown_key.yaml)
rvp_scenario_test(bad.unit 2 "bad_unit.yaml:4:12: bad value for 'quantum' \\(time\\): unknown time unit 'parsecs'"
                  check ${BAD}/bad_unit.yaml)
rvp_scenario_test(bad.range 2 "out_of_range.yaml:4:9: value '8MiB' for 'size' is out of range \\(allowed: 4KiB .. 1MiB\\)"
                  check ${BAD}/out_of_range.yaml)
rvp_scenario_test(bad.malformed_yaml 2 "malformed.yaml:[0-9]+:[0-9]+: malformed YAML"
                  check ${BAD}/malformed.yaml)
rvp_scenario_test(bad.missing_firmware 2 "missing_firmware.yaml:1:1: missing required key 'firmware'"
                  run ${BAD}/missing_firmware.yaml)
rvp_scenario_test(bad.unknown_section 2 "unknown_section.yaml:3:1: unknown key 'expekt'; allowed: expect"
                  check ${BAD}/unknown_section.yaml)
rvp_scenario_test(bad.expectation 2 "bad_expectation.yaml:5:5: unknown key 'approx' in expectation"
                  check ${BAD}/bad_expectation.yaml)
rvp_scenario_test(bad.choice 2 "bad_choice.yaml:4:10: bad value for 'model' \\(choice\\): 'fast' is not one of: functional"
                  check ${BAD}/bad_choice.yaml)
rvp_scenario_test(bad.elf 2 "not_an_elf.elf: " run ${BAD}/not_an_elf.yaml --out ${OUT}/bad_elf)
rvp_scenario_test(bad.set_value 2 "--set cpu.clock=fast: bad value for 'clock'"
                  run ${RVP_SCENARIOS}/hello.yaml --set cpu.clock=fast)
rvp_scenario_test(bad.set_key 2 "unknown key 'clok' in 'cpu'; allowed: clock"
                  run ${RVP_SCENARIOS}/hello.yaml --set cpu.clok=1MHz)
rvp_scenario_test(bad.option 2 "" run ${RVP_SCENARIOS}/hello.yaml --no-such-option)

# The report, host section aside, is a function of the scenario and seed.
add_test(NAME scenario.report_deterministic
         COMMAND ${CMAKE_COMMAND} -DROBOT_VP=$<TARGET_FILE:robot-vp> -DSCENARIO=${RVP_SCENARIOS}/irq_demo.yaml
                 -DOUT=${OUT}/determinism -P ${CMAKE_CURRENT_SOURCE_DIR}/report_deterministic.cmake)
