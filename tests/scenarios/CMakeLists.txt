# Scenario regressions: robot-vp runs shipped scenario files and bad input, checked by exit code
# and output.
set(RVP_SCENARIOS ${CMAKE_SOURCE_DIR}/scenarios)
set(BAD ${CMAKE_CURRENT_SOURCE_DIR}/bad)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/out)

rvp_cli_test(scenario.hello 0 "Hello from robot-vp.*2/2 expectations hold"
             run ${RVP_SCENARIOS}/hello.yaml --out ${OUT}/hello)
rvp_cli_test(scenario.irq_demo 0 "irq_demo done.*5/5 expectations hold"
             run ${RVP_SCENARIOS}/irq_demo.yaml --out ${OUT}/irq_demo)
# fault.yaml expects its own trap: the run passes (stdout), the trap report is printed (stderr).
rvp_cli_test(scenario.fault_trap_report 0
             "PASS  trap mcause 5 mtval 0x30000000.*in main\\+0x16 at [^ ]*firmware/fault/main.c:18.*unhandled trap: load access fault \\(mcause 5.*pc 0x[0-9a-f]+  instruction 0x[0-9a-f]+.*mtval 0x30000000.*x2  sp   0x0000fff0"
             run ${RVP_SCENARIOS}/fault.yaml --out ${OUT}/fault)
# dma_fault expects its bus error (run.stop equals bus_error): the run passes, the error is named.
rvp_cli_test(scenario.dma_fault_bus_error 0
             "bus_error: soc.harris: DMA bus error: FRAME_ADDR = 0x[0-9a-f]+ with 128 bytes lies outside DDR2 \\[0x80000000, 0x90000000\\)"
             run ${RVP_SCENARIOS}/dma_fault.yaml --out ${OUT}/dma_fault)
rvp_cli_test(scenario.expectation_fails 1 "FAIL  uart.tx_text contains"
             run ${RVP_SCENARIOS}/hello.yaml --out ${OUT}/hello_fail --set firmware=gdb_demo)
rvp_cli_test(scenario.time_limit 3 "time_limit: time limit of 10us reached"
             run ${RVP_SCENARIOS}/hello.yaml --out ${OUT}/hello_short --set time_limit=10us)
# Every shipped scenario stays valid.
file(GLOB shipped_scenarios CONFIGURE_DEPENDS ${RVP_SCENARIOS}/*.yaml)
rvp_cli_test(scenario.check_all 0 "corner_budget.yaml: ok.*hello.yaml: ok" check ${shipped_scenarios})
rvp_cli_test(scenario.list_cpu 0 "cpu.quantum  time .*default '10us'" list cpu)
rvp_cli_test(scenario.show_config 0 "quantum: 2us  # --set cpu.quantum=2us"
             run ${RVP_SCENARIOS}/hello.yaml --show-config --set cpu.quantum=2us)

# The corner budget (issue 4): cameras, capture, DDR2, Harris RTL and firmware, every frame's
# breakdown summing to its total. The TLM core gives the same clock counts in ideal memory.
rvp_cli_test(scenario.corner_budget_ideal 0 "corner_budget done.*7/7 expectations hold"
             run ${RVP_SCENARIOS}/corner_budget_ideal.yaml --out ${OUT}/corner_budget_ideal)
rvp_cli_test(scenario.corner_budget_ideal_tlm 0 "corner_budget done.*7/7 expectations hold"
             run ${RVP_SCENARIOS}/corner_budget_ideal.yaml --set harris.model=tlm --out ${OUT}/corner_budget_ideal_tlm)
rvp_cli_test(scenario.corner_budget 0 "corner budget per frame.*cam_right.*stereo frame 3.*7/7 expectations hold"
             run ${RVP_SCENARIOS}/corner_budget.yaml --out ${OUT}/corner_budget)
rvp_cli_test(scenario.corner_budget_fmax 0 "corner_budget done.*5/5 expectations hold"
             run ${RVP_SCENARIOS}/corner_budget_fmax.yaml --out ${OUT}/corner_budget_fmax)
# harris.min_corners: each run of the core with fewer corners is warned about before the
# expectations and counted in the summary line (the 6 runs find 26-ish corners each, none 100000).
rvp_cli_test(scenario.harris_min_corners_warns 0
             "robot-vp: warning: Harris run 0 \\(frame at 0x[0-9a-f]+, started at [0-9.]+ s\\): [0-9]+ corners, fewer than harris.min_corners = 100000.*Harris run 5 .*7/7 expectations hold; 6 warnings; report"
             run ${RVP_SCENARIOS}/corner_budget_ideal.yaml --set harris.min_corners=100000 --out ${OUT}/harris_min_corners)

# Bad input: exit 2 with FILE:LINE:COL and what is allowed.
rvp_cli_test(bad.unknown_key 2 "unknown_key.yaml:5:3: unknown key 'quantom' in 'cpu'; allowed: quantum"
             check ${BAD}/unknown_key.yaml)
rvp_cli_test(bad.list_as_key 2 "list_as_key.yaml:5:3: a key of 'cpu' must be a single value, not a list"
             check ${BAD}/list_as_key.yaml)
rvp_cli_test(bad.unit 2 "bad_unit.yaml:4:12: bad value for 'quantum' \\(time\\): unknown time unit 'parsecs'"
             check ${BAD}/bad_unit.yaml)
rvp_cli_test(bad.range 2 "out_of_range.yaml:4:9: value '8MiB' for 'size' is out of range \\(allowed: 4KiB .. 1MiB\\)"
             check ${BAD}/out_of_range.yaml)
rvp_cli_test(bad.malformed_yaml 2 "malformed.yaml:[0-9]+:[0-9]+: malformed YAML"
             check ${BAD}/malformed.yaml)
rvp_cli_test(bad.missing_firmware 2 "missing_firmware.yaml:1:1: missing required key 'firmware'"
             run ${BAD}/missing_firmware.yaml)
rvp_cli_test(bad.unknown_section 2 "unknown_section.yaml:3:1: unknown key 'expekt'; allowed: expect"
             check ${BAD}/unknown_section.yaml)
rvp_cli_test(bad.expectation 2 "bad_expectation.yaml:5:5: unknown key 'approx' in expectation"
             check ${BAD}/bad_expectation.yaml)
rvp_cli_test(bad.choice 2 "bad_choice.yaml:4:10: bad value for 'model' \\(choice\\): 'fast' is not one of: functional"
             check ${BAD}/bad_choice.yaml)
rvp_cli_test(bad.elf 2 "not_an_elf.elf: " run ${BAD}/not_an_elf.yaml --out ${OUT}/bad_elf)
rvp_cli_test(bad.set_value 2 "--set cpu.clock=fast: bad value for 'clock'"
             run ${RVP_SCENARIOS}/hello.yaml --set cpu.clock=fast)
rvp_cli_test(bad.set_key 2 "unknown key 'clok' in 'cpu'; allowed: clock"
             run ${RVP_SCENARIOS}/hello.yaml --set cpu.clok=1MHz)
rvp_cli_test(bad.option 2 "" run ${RVP_SCENARIOS}/hello.yaml --no-such-option)
rvp_cli_test(bad.tlm_check_env 2 "RVP_TLM_CHECK is 'yes'; allowed values: 0 \\(off\\), 1" run
             ${RVP_SCENARIOS}/hello.yaml --out ${OUT}/bad_tlm_check_env)
set_tests_properties(bad.tlm_check_env PROPERTIES ENVIRONMENT "RVP_TLM_CHECK=yes")

# The report, host section aside, is a function of the scenario and seed.
add_test(NAME scenario.report_deterministic
         COMMAND ${CMAKE_COMMAND} -DROBOT_VP=$<TARGET_FILE:robot-vp> -DSCENARIO=${RVP_SCENARIOS}/irq_demo.yaml
                 -DOUT=${OUT}/determinism -P ${CMAKE_CURRENT_SOURCE_DIR}/report_deterministic.cmake)
rvp_cli_test(bad.ddr2_contradicting_timings 2
             "ddr2.tRC = 55ns \\(.*ddr2_trc.yaml:6:[0-9]+\\) is less than ddr2.tRAS \\+ ddr2.tRP = 50ns \\+ 15ns"
             run ${BAD}/ddr2_trc.yaml --out ${OUT}/bad_ddr2)
rvp_cli_test(bad.harris_onchip_clocks 2
             "harris_onchip_clocks.yaml:4:10: harris.store = onchip .*harris.stage1_clock \\(429 MHz\\) must equal harris.stage2_clock \\(365 MHz\\)"
             run ${BAD}/harris_onchip_clocks.yaml --out ${OUT}/bad_harris)
# DMA limits no engine can have: at the origin of what set them (here the preset key).
rvp_cli_test(bad.harris_dma_read_ahead 2
             "harris_dma_read_ahead.yaml:4:8: harris.dma = simple \\(harris.dma_read_ahead\\) is 64 B but harris.dma_outstanding = 4 reads"
             run ${BAD}/harris_dma_read_ahead.yaml --out ${OUT}/bad_harris_dma)
rvp_cli_test(bad.ekf_dma_read_ahead 2
             "ekf_dma_read_ahead.yaml:5:19: ekf.dma_read_ahead is 100 B: the read-ahead buffer holds whole 64-byte lines"
             run ${BAD}/ekf_dma_read_ahead.yaml --out ${OUT}/bad_ekf_dma)
# A write queue outside 0 .. 1024: the config layer's range error, at the --set.
rvp_cli_test(bad.cam_rx_write_queue 2
             "--set cam_rx_left.write_queue=-1.*'write_queue' is out of range \\(allowed: 0 .. 1024\\)"
             run ${RVP_SCENARIOS}/hello.yaml --set cam_rx_left.write_queue=-1 --out ${OUT}/bad_cam_rx_write_queue)
# The SoC's core has one absolute THRESHOLD register (rtl/harris/README.md "Threshold modes on the SoC").
rvp_cli_test(bad.harris_threshold_mode_on_the_soc 2
             "--set harris.threshold_mode=count: harris.threshold_mode = count: the SoC's core compares R with its one THRESHOLD register.*robot-vp replay runs relative and count"
             run ${RVP_SCENARIOS}/hello.yaml --set harris.threshold_mode=count --out ${OUT}/bad_harris_threshold_mode)
rvp_cli_test(bad.harris_dma_burst 2
             "--set harris.dma_burst=60B: harris.dma_burst is 60 B: a burst is whole beats of the 64-bit DDR2 rank"
             run ${RVP_SCENARIOS}/hello.yaml --set harris.dma_burst=60B --out ${OUT}/bad_harris_burst)

# The closed loop (issue 5): the SLAM firmware on the whole SoC, its pose and map against the ground
# truth. The TLM cores compute bit for bit as the RTL does, so they must give the same estimates.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
function(rvp_slam_scenario name scenario expectations)
  rvp_cli_test(scenario.${name} 0 "SLAM timeline.*${expectations}/${expectations} expectations hold"
               run ${RVP_SCENARIOS}/${scenario}.yaml --out ${OUT}/${name})
  rvp_cli_test(scenario.${name}_tlm 0 "SLAM timeline.*${expectations}/${expectations} expectations hold"
               run ${RVP_SCENARIOS}/${scenario}.yaml --set harris.model=tlm --set ekf.model=tlm --out ${OUT}/${name}_tlm)
  set_tests_properties(scenario.${name} PROPERTIES FIXTURES_SETUP ${name}_rtl TIMEOUT 900)
  set_tests_properties(scenario.${name}_tlm PROPERTIES FIXTURES_SETUP ${name}_tlm TIMEOUT 900)
  add_test(NAME scenario.${name}_same_estimates
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/compare_estimates.py
                   ${OUT}/${name}/report.json ${OUT}/${name}_tlm/report.json)
  set_tests_properties(scenario.${name}_same_estimates PROPERTIES FIXTURES_REQUIRED "${name}_rtl;${name}_tlm")
endfunction()
rvp_slam_scenario(door_approach door_approach 5)
rvp_slam_scenario(room_loop room_loop 9)
# slam.accelerate = association (issue 16): the association unit decides; every pose, landmark and
# association outcome must equal the software path's (door_approach, room_loop).
rvp_slam_scenario(door_approach_rt door_approach_rt 5)
add_test(NAME scenario.door_approach_rt_estimates_of_the_software_path
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/compare_estimates.py
                 ${OUT}/door_approach/report.json ${OUT}/door_approach_rt/report.json)
set_tests_properties(scenario.door_approach_rt_estimates_of_the_software_path
                     PROPERTIES FIXTURES_REQUIRED "door_approach_rtl;door_approach_rt_rtl")
rvp_cli_test(scenario.room_loop_association_tlm 0 "SLAM timeline.*9/9 expectations hold"
             run ${RVP_SCENARIOS}/room_loop.yaml --set harris.model=tlm --set ekf.model=tlm
             --set slam.accelerate=association --out ${OUT}/room_loop_association_tlm)
set_tests_properties(scenario.room_loop_association_tlm PROPERTIES FIXTURES_SETUP room_loop_association_tlm TIMEOUT 900)
# The unit frees the CPU sooner, so the robot takes keyframe 86 one camera frame earlier (measured);
# up to there every pose and association outcome must be the software path's.
add_test(NAME scenario.room_loop_association_estimates_of_the_software_path
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/compare_estimates.py
                 ${OUT}/room_loop_tlm/report.json ${OUT}/room_loop_association_tlm/report.json
                 --same-frames-prefix 80)
set_tests_properties(scenario.room_loop_association_estimates_of_the_software_path
                     PROPERTIES FIXTURES_REQUIRED "room_loop_tlm;room_loop_association_tlm")
rvp_cli_test(bad.slam_accelerate 2
             "--set slam.accelerate=matching: bad value for 'accelerate' \\(choice\\): 'matching' is not one of: none, association"
             run ${RVP_SCENARIOS}/door_approach.yaml --set slam.accelerate=matching --out ${OUT}/bad_slam_accelerate)
# The DVI monitor off (slam.monitor = false): no scan-out, and the robot estimates exactly what it
# does with the monitor on (only DDR2 and CPU timing differ).
rvp_cli_test(scenario.door_approach_no_monitor 0 "SLAM timeline.*5/5 expectations hold"
             run ${RVP_SCENARIOS}/door_approach.yaml --set harris.model=tlm --set ekf.model=tlm --set slam.monitor=false
             --out ${OUT}/door_approach_no_monitor)
set_tests_properties(scenario.door_approach_no_monitor PROPERTIES FIXTURES_SETUP door_approach_no_monitor TIMEOUT 900)
add_test(NAME scenario.door_approach_monitor_changes_no_estimate
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/compare_estimates.py
                 ${OUT}/door_approach_tlm/report.json ${OUT}/door_approach_no_monitor/report.json)
set_tests_properties(scenario.door_approach_monitor_changes_no_estimate
                     PROPERTIES FIXTURES_REQUIRED "door_approach_tlm;door_approach_no_monitor")

# harris.subpixel = centroid on the SoC path: the core writes its corner map to DDR2 and the firmware
# refines each corner on it. Measured on the door: mean landmark error 19.7 -> 7.1 mm; 0.6 leaves
# room for a change elsewhere that moves both runs (rtl/harris/README.md "Sub-pixel").
rvp_cli_test(scenario.door_approach_subpixel 0 "SLAM timeline.*5/5 expectations hold"
             run ${RVP_SCENARIOS}/door_approach.yaml --set harris.model=tlm --set ekf.model=tlm
             --set harris.subpixel=centroid --out ${OUT}/door_approach_subpixel)
set_tests_properties(scenario.door_approach_subpixel PROPERTIES FIXTURES_SETUP door_approach_subpixel TIMEOUT 900)
add_test(NAME scenario.door_approach_subpixel_sharpens_the_map
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/compare_landmark_error.py
                 ${OUT}/door_approach_tlm/report.json ${OUT}/door_approach_subpixel/report.json 0.6)
set_tests_properties(scenario.door_approach_subpixel_sharpens_the_map
                     PROPERTIES FIXTURES_REQUIRED "door_approach_tlm;door_approach_subpixel")

# SLAM bad input: the run goes on and the report warns; the firmware's limits are exit 2.
set(SLAM ${CMAKE_CURRENT_SOURCE_DIR}/slam)
rvp_cli_test(slam.state_full 0 "4/4 expectations hold" run ${SLAM}/state_full.yaml --out ${OUT}/slam_state_full)
rvp_cli_test(slam.leaves_world 0 "3/3 expectations hold" run ${SLAM}/leaves_world.yaml --out ${OUT}/slam_leaves_world)
rvp_cli_test(slam.no_texture 0 "4/4 expectations hold" run ${SLAM}/no_texture.yaml --out ${OUT}/slam_no_texture)
rvp_cli_test(bad.slam_max_landmarks 2 "ekf.max_landmarks = 200: the SLAM firmware holds at most 100 landmarks"
             run ${RVP_SCENARIOS}/door_approach.yaml --set ekf.max_landmarks=200 --set ekf.sigma=ddr2 --out ${OUT}/bad_slam_n)
# The same N with the store on chip: it does not fit the EKF_BRAM window.
rvp_cli_test(bad.ekf_bram_too_small 2 "ekf.max_landmarks = 200 with ekf.sigma = bram \\(.*door_approach.yaml:[0-9]+:[0-9]+\\) needs a"
             run ${RVP_SCENARIOS}/door_approach.yaml --set ekf.max_landmarks=200 --out ${OUT}/bad_ekf_bram)
rvp_cli_test(bad.slam_landmark_init 2 "ekf.landmark_init = kalman_large_prior: the SLAM firmware implements inverse_jacobian only"
             run ${RVP_SCENARIOS}/door_approach.yaml --set ekf.landmark_init=kalman_large_prior --out ${OUT}/bad_slam_init)
