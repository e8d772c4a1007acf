# The user's contract under bad input (issue 18): every input path answers a bad input with exit 2
# and where it is, nothing hangs or reaches SystemC's "uncaught exception", outputs are written
# whole or fail with exit 3, and a run's verdict includes the firmware's exit code and its trap.
# Each case is a reproducer of a reported failure; its comment says what happened before.
set(CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
set(IN ${CMAKE_CURRENT_BINARY_DIR}/inputs)  # made by the fixture below
set(SCENARIOS ${CMAKE_SOURCE_DIR}/scenarios)
set(HELLO ${SCENARIOS}/hello.yaml)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# The checked reader and the whole-or-nothing writer every loader and output goes through.
rvp_add_gtest(test_files SOURCES test_files.cpp LIBS rvp_config)
# The trap report's source line, against binutils' readelf on the built firmware.
find_program(RVP_CONTRACT_READELF riscv64-unknown-elf-readelf)
rvp_add_gtest(test_source_line SOURCES test_source_line.cpp LIBS rvp_session)
target_compile_definitions(test_source_line
                           PRIVATE RVP_READELF="$<$<BOOL:${RVP_CONTRACT_READELF}>:${RVP_CONTRACT_READELF}>")

# Special files, hand-assembled ELFs and a truncated JPEG, made at test time.
add_executable(make_contract_inputs make_contract_inputs.cpp)
target_link_libraries(make_contract_inputs PRIVATE ${OpenCV_LIBS})
add_test(NAME contract.inputs COMMAND make_contract_inputs ${IN})
set_tests_properties(contract.inputs PROPERTIES FIXTURES_SETUP contract_inputs)

# rvp_contract_test(name exit_code match [MAX_LINES n] [ABSENT file] COMMAND cmd...): `cmd` with
# its exit code and output checked (tests/scenarios/expect_run.cmake); robot-vp is $<TARGET_FILE:robot-vp>.
function(rvp_contract_test name exit_code match)
  cmake_parse_arguments(T "" "MAX_LINES;ABSENT;TIMEOUT" "COMMAND" ${ARGN})
  string(REPLACE ";" "\\;" match_escaped "${match}")
  set(extra)
  if(DEFINED T_MAX_LINES)
    list(APPEND extra -DMAX_LINES=${T_MAX_LINES})
  endif()
  if(DEFINED T_ABSENT)
    list(APPEND extra -DABSENT=${T_ABSENT})
  endif()
  add_test(NAME contract.${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${T_COMMAND}" -DEXIT=${exit_code} "-DMATCH=${match_escaped}" ${extra}
                   -P ${CMAKE_SOURCE_DIR}/tests/scenarios/expect_run.cmake)
  if(NOT DEFINED T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set_tests_properties(contract.${name} PROPERTIES TIMEOUT ${T_TIMEOUT} FIXTURES_REQUIRED contract_inputs)
endfunction()
set(VP $<TARGET_FILE:robot-vp>)

# --- Special files and sizes: refused before a byte is read (they were SystemC's "(E549) uncaught
# exception", a bad_alloc or a hang). ---
rvp_contract_test(firmware_directory 2 "firmware_directory.yaml:4:11: .*: cannot open firmware: it is a directory, not a regular file"
                  COMMAND ${VP} run ${CASES}/firmware_directory.yaml --out ${OUT}/firmware_directory)
rvp_contract_test(firmware_dev_zero 2 "firmware_dev_zero.yaml:3:11: /dev/zero: cannot open firmware: it is a character device"
                  COMMAND ${VP} run ${CASES}/firmware_dev_zero.yaml --out ${OUT}/firmware_dev_zero)
rvp_contract_test(firmware_dev_urandom 2 "--set firmware=/dev/urandom: /dev/urandom: cannot open firmware: it is a character device"
                  COMMAND ${VP} run ${HELLO} --set firmware=/dev/urandom --out ${OUT}/firmware_dev_urandom)
rvp_contract_test(firmware_proc_self_mem 2 "/proc/self/mem: cannot read firmware: Input/output error"
                  COMMAND ${VP} run ${HELLO} --set firmware=/proc/self/mem --out ${OUT}/firmware_proc_self_mem)
rvp_contract_test(firmware_fifo 2 "fifo: cannot open firmware: it is a FIFO \\(named pipe\\), not a regular file"
                  COMMAND ${VP} run ${HELLO} --set firmware=${IN}/fifo --out ${OUT}/firmware_fifo TIMEOUT 30)
rvp_contract_test(firmware_symlink_loop 2 "loop_a: cannot open firmware: too many levels of symbolic links \\(a symlink loop\\)"
                  COMMAND ${VP} run ${HELLO} --set firmware=${IN}/loop_a --out ${OUT}/firmware_symlink_loop)
rvp_contract_test(firmware_long_name 2 "firmware_long_name.yaml:3:11: .*ffff.elf: cannot open firmware: the name is longer than the system allows \\(255 bytes a name"
                  COMMAND ${VP} run ${CASES}/firmware_long_name.yaml --out ${OUT}/firmware_long_name)
rvp_contract_test(world_directory 2 "world_directory.yaml:3:8: .*: cannot open world file: it is a directory"
                  COMMAND ${VP} check ${CASES}/world_directory.yaml)
rvp_contract_test(world_proc_self_mem 2 "world_proc_mem.yaml:4:8: /proc/self/mem: cannot read world file: Input/output error"
                  COMMAND ${VP} check ${CASES}/world_proc_mem.yaml)
rvp_contract_test(world_fifo 2 "world_fifo.yaml:3:8: .*fifo: cannot open world file: it is a FIFO"
                  COMMAND ${VP} check ${IN}/world_fifo.yaml TIMEOUT 30)
rvp_contract_test(texture_symlink_loop 2 "texture_loop.yaml:[0-9]+:[0-9]+: .*texture.file: .*loop_a: cannot open texture: too many levels of symbolic links"
                  COMMAND ${VP} check ${IN}/texture_loop.yaml)
# A PNG header claiming 65535 x 65535 pixels, as camera image, texture and replay image.
rvp_contract_test(camera_image_huge 2 "huge.png: the image's header says 65535x65535 pixels; at most 16384 a side"
                  COMMAND ${VP} run ${CASES}/huge_camera_image.yaml --out ${OUT}/camera_image_huge)
rvp_contract_test(texture_huge 2 "huge_texture.yaml:[0-9]+:[0-9]+: .*texture.file: .*huge.png: the texture's header says 65535x65535"
                  COMMAND ${VP} check ${CASES}/huge_texture.yaml)
rvp_contract_test(replay_image_huge 2 "left01.png: the image's header says 65535x65535"
                  COMMAND ${VP} replay ${CASES}/huge_pair --calibration ${CMAKE_SOURCE_DIR}/rtl/stereo/ref/thesis_calibration.yml
                          --out ${OUT}/replay_image_huge)
rvp_contract_test(calibration_fifo 2 "fifo: cannot open calibration file: it is a FIFO"
                  COMMAND ${VP} replay ${CMAKE_SOURCE_DIR}/tests/replay/bad/wrong_size --calibration ${IN}/fifo
                          --out ${OUT}/calibration_fifo TIMEOUT 30)
# p_memsz 0xFFFFFFFF: zero-filled in 64 KiB pieces until the block RAM ends, not 4 GiB at once.
rvp_contract_test(elf_memsz_4g 2 "memsz_4g.elf: segment 0x00000000 - 0xfffffffe lies outside mapped memory"
                  COMMAND ${VP} run ${HELLO} --set firmware=${IN}/memsz_4g.elf --out ${OUT}/elf_memsz_4g TIMEOUT 30)
rvp_contract_test(replay_out_names_a_file 2 "--out .*a_file: cannot write the replay's output there: it exists and is not a directory"
                  COMMAND ${VP} replay ${SCENARIOS}/door_replay.yaml --out ${IN}/a_file)

# --- Hangs. ---
# A cycle of 1e12: the idle refresh jump covers the gap at once (it was a catch-up loop).
rvp_contract_test(ddr2_trace_far_cycle 0 "2 accesses .* over 1000000000012 cycles"
                  COMMAND ${VP} ddr2 trace ${CASES}/far_cycle.trace TIMEOUT 30)
rvp_contract_test(ddr2_trace_cycle_beyond_2_53 2 "cycle_2_63.trace:2: cycle 9223372036854775807 is beyond the largest allowed, 2\\^53"
                  COMMAND ${VP} ddr2 trace ${CASES}/cycle_2_63.trace TIMEOUT 30)
rvp_contract_test(ddr2_trace_commands_of_a_long_gap 2 "--commands would list 480769230 refreshes; at most 10000000"
                  COMMAND ${VP} ddr2 trace ${CASES}/far_cycle.trace --commands ${OUT}/far_cycle_commands.txt TIMEOUT 30)

# --- Outputs: written whole or exit 3 with the reason; checked before the run. ---
# report.json larger than the file-size limit: EFBIG part-way, as a full disk fails (exit 0 before).
rvp_contract_test(report_write_fails 3 "report.json: cannot write the report: File too large"
                  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/file_size_limit.sh 8 ${VP} run ${HELLO} --out ${OUT}/report_write_fails)
rvp_contract_test(ddr2_trace_json_to_dev_full 3 "/dev/full: cannot write the statistics \\(--json\\): No space left on device"
                  COMMAND ${VP} ddr2 trace ${CMAKE_SOURCE_DIR}/models/ddr2/examples/camera_and_cpu.trace --json /dev/full)
rvp_contract_test(xbee_record_to_dev_full 3 "/dev/full: cannot write the XBee record \\(xbee_host.record\\): No space left on device"
                  COMMAND ${VP} run ${SCENARIOS}/xbee_replay.yaml --set xbee_host.demo_run_time=1s
                          --set xbee_host.record=/dev/full --out ${OUT}/xbee_record_to_dev_full TIMEOUT 300)
# A DVI frame that cannot be written ends the run with the reason (imwrite's failure was only logged).
rvp_contract_test(dvi_frame_write_fails 3 "error: .*dvi_000000.png: cannot write the DVI frame: it is a directory \\(in soc.dvi_out.scanner\\)"
                  COMMAND ${VP} run ${SCENARIOS}/dvi_demo.yaml --out ${IN}/dvi_out)
# An --out that cannot be a folder is found before the simulation (it was found after it).
rvp_contract_test(out_names_a_file 2 "--out .*a_file: cannot write the run's files there: it exists and is not a directory"
                  COMMAND ${VP} run ${SCENARIOS}/door_approach.yaml --out ${IN}/a_file TIMEOUT 60)
# A failed run leaves no earlier run's report behind (the fixture put one there).
rvp_contract_test(stale_report_removed 2 "overlapping.elf: PT_LOAD segments" ABSENT ${IN}/stale_out/report.json
                  COMMAND ${VP} run ${HELLO} --set firmware=${IN}/overlapping.elf --out ${IN}/stale_out)
add_test(NAME contract.interrupted_by_sigterm
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_run.py $<TARGET_FILE:robot-vp>
                 ${SCENARIOS}/door_approach.yaml ${OUT}/interrupted_sigterm SIGTERM)
add_test(NAME contract.interrupted_by_sigint
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_run.py $<TARGET_FILE:robot-vp>
                 ${SCENARIOS}/door_approach.yaml ${OUT}/interrupted_sigint SIGINT)
# A TCP client that resets its connection: SIGPIPE killed the run without a report.
add_test(NAME contract.xbee_tcp_client_reset
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/tcp_reset.py $<TARGET_FILE:robot-vp>
                 ${CASES}/xbee_tcp.yaml ${OUT}/xbee_tcp_client_reset)
set_tests_properties(contract.interrupted_by_sigterm contract.interrupted_by_sigint contract.xbee_tcp_client_reset
                     PROPERTIES TIMEOUT 300)

# --- Silently accepted before. ---
rvp_contract_test(duplicate_key 2 "duplicate_key.yaml:7:3: key 'quantum' appears twice in this mapping \\(first at line 5, column 3\\)"
                  COMMAND ${VP} check ${CASES}/duplicate_key.yaml)
rvp_contract_test(duplicate_world_key 2 "duplicate_world_key.yaml:5:63: key 'height' appears twice in this mapping \\(first at line 5, column 49\\)"
                  COMMAND ${VP} check ${CASES}/duplicate_world_key.yaml)
rvp_contract_test(elf_overlapping_segments 2 "overlapping.elf: PT_LOAD segments 0x00000000 - 0x000000ff and 0x00000080 - 0x0000017f overlap"
                  COMMAND ${VP} run ${HELLO} --set firmware=${IN}/overlapping.elf --out ${OUT}/elf_overlapping_segments)
rvp_contract_test(truncated_jpeg 2 "truncated.jpg: the image is a truncated JPEG"
                  COMMAND ${VP} run ${CASES}/truncated_camera_image.yaml --set cam_left.images=${IN}/truncated.jpg
                          --out ${OUT}/truncated_jpeg)
rvp_contract_test(real_beyond_double 2 "--set matcher.a=1e400: bad value for 'a' \\(real\\): '1e400' is beyond the range of a number"
                  COMMAND ${VP} run ${HELLO} --set matcher.a=1e400 --out ${OUT}/real_beyond_double)
rvp_contract_test(seed_beyond_64_bits 2 "--seed: seed '99999999999999999999' is beyond 64 bits"
                  COMMAND ${VP} run ${HELLO} --seed 99999999999999999999 --out ${OUT}/seed_beyond_64_bits)
rvp_contract_test(integer_leading_zero 2 "--set cpu.cpi_load=010: bad value for 'cpi_load' \\(integer\\): '010' has a leading zero"
                  COMMAND ${VP} run ${HELLO} --set cpu.cpi_load=010 --out ${OUT}/integer_leading_zero)
rvp_contract_test(xbee_replay_negative_time 2 "negative_time.replay:2: time -5ms is negative"
                  COMMAND ${VP} run ${SCENARIOS}/xbee_replay.yaml --set xbee_host.replay=${CASES}/negative_time.replay
                          --out ${OUT}/xbee_replay_negative_time)
rvp_contract_test(xbee_replay_directory 2 "xbee_host.replay: .*: cannot open replay file: it is a directory"
                  COMMAND ${VP} run ${SCENARIOS}/xbee_replay.yaml --set xbee_host.replay=${CASES} --out ${OUT}/xbee_replay_directory)
# `check` passes nothing `run` refuses.
rvp_contract_test(check_not_an_elf 2 "not_an_elf.elf: not an ELF file"
                  COMMAND ${VP} check ${CMAKE_SOURCE_DIR}/tests/scenarios/bad/not_an_elf.yaml)
rvp_contract_test(check_missing_camera_image 2 "no_such_image.png: cannot open image: no such file"
                  COMMAND ${VP} check ${CASES}/missing_camera_image.yaml)
# A name is never a path: `name: ../../x` wrote its report outside out/.
rvp_contract_test(name_escapes_out 2 "name_escapes.yaml:2:7: name '../../escaped' is not a plain name"
                  COMMAND ${VP} check ${CASES}/name_escapes.yaml)
# Messages keep their line and column for files with no content.
rvp_contract_test(empty_scenario 2 "empty.yaml:1:1: the scenario file holds no keys" COMMAND ${VP} check ${CASES}/empty.yaml)
rvp_contract_test(cr_only_scenario 2 "cr_only.yaml:1:1: " COMMAND ${VP} check ${CASES}/cr_only.yaml)
rvp_contract_test(truncated_scenario 2 "truncated.yaml:2:[0-9]+: malformed YAML" COMMAND ${VP} check ${CASES}/truncated.yaml)

# --- The verdict includes the firmware's exit code and its trap. ---
# No expectations and a firmware exit 7: it was "pass" with exit code 0.
rvp_contract_test(firmware_exit_7_fails 1 "FAIL  run.exit_code equals 0 \\(value: 7\\).*no_expect: firmware exit 7"
                  COMMAND ${VP} run ${CASES}/no_expect.yaml --set firmware=${IN}/exit_7.elf --out ${OUT}/firmware_exit_7_fails)
rvp_contract_test(firmware_exit_7_expected 0 "PASS  run.exit_code equals 7.*1/1 expectations hold"
                  COMMAND ${VP} run ${CASES}/exit_7_expected.yaml --set firmware=${IN}/exit_7.elf --out ${OUT}/firmware_exit_7_expected)
rvp_contract_test(trap_wrong_mcause 1 "FAIL  trap mcause 2 \\(value: \\{.*\"mcause\":5"
                  COMMAND ${VP} run ${CASES}/trap_wrong_mcause.yaml --out ${OUT}/trap_wrong_mcause)
rvp_contract_test(trap_not_expected 3 "trap: unhandled trap: load access fault.*1/1 expectations hold"
                  COMMAND ${VP} run ${CASES}/trap_not_expected.yaml --out ${OUT}/trap_not_expected)
rvp_contract_test(trap_bad_register 2 "trap_bad_register.yaml:5:23: unknown key 'mepc' in trap; allowed: pc, mtval, mcause"
                  COMMAND ${VP} check ${CASES}/trap_bad_register.yaml)

# --- Noise: a trap loop with mtvec in unmapped memory wrote 120,000 warning lines per 5 ms. ---
rvp_contract_test(trap_loop_warnings_bounded 3 "instruction fetch error at 0x30000000 \\(pc 0x30000000\\) \\(shown 10 times; more like it are counted"
                  MAX_LINES 40
                  COMMAND ${VP} run ${HELLO} --set firmware=${IN}/trap_loop.elf --set time_limit=5ms --out ${OUT}/trap_loop)

# --- --quiet: the verdict line and the failing expectations, nothing else. ---
rvp_contract_test(quiet_failing_run 1 "^  FAIL  uart.tx_text contains \"Hello from robot-vp\" [^\n]*\nrobot-vp: hello: firmware exit 0 [^\n]*1/2 expectations hold"
                  MAX_LINES 2
                  COMMAND ${VP} run ${HELLO} --set firmware=gdb_demo --quiet --out ${OUT}/quiet_failing_run)
# Not the trap report, the warning before it or the firmware's console.
rvp_contract_test(quiet_trap_run 0 "^robot-vp: fault: trap: unhandled trap: load access fault at pc 0x00000064 [^\n]*3/3 expectations hold"
                  MAX_LINES 1
                  COMMAND ${VP} run ${SCENARIOS}/fault.yaml --quiet --out ${OUT}/quiet_trap_run)

# --- Expectations name metrics the scenario's platform produces, in their units. ---
rvp_contract_test(check_unknown_metric 2 "unknown_metric.yaml:5:5: metric 'uart.tx_txt' is not one this platform produces; nearest: uart.tx_text"
                  COMMAND ${VP} check ${CASES}/unknown_metric.yaml)
rvp_contract_test(check_metric_unit 2 "metric_unit.yaml:5:5: 'cpu.instructions above 10ms': the value is a time but cpu.instructions has no unit"
                  COMMAND ${VP} check ${CASES}/metric_unit.yaml)
rvp_contract_test(check_metric_section 2 "metric_section.yaml:7:5: metric 'cpu' is a section, not a value; its metrics include: cpu.instructions"
                  COMMAND ${VP} check ${CASES}/metric_section.yaml)
# The catalogue: a model's metric with its unit, a list, a mapping keyed by the run, a link's section.
rvp_contract_test(list_metrics 0 "\ncpu.wfi_time_s  \\[s\\]\n.*\nplic.requests.\\*\n.*\nharris.run_records.N\n.*\nslam.\\*\n"
                  COMMAND ${VP} list --metrics)

# --- CI: `robot-vp test` (exit codes, JUnit read by a real XML parser, TAP 13, -j 2), the --set runs'
# own output folders and the command line in report.json, `robot-vp diff`, --version and every
# subcommand's exit-code list (ci_commands.py says what each case checks). ---
foreach(case runner tap parallel set_folders diff version)
  add_test(NAME contract.ci.${case}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/ci_commands.py $<TARGET_FILE:robot-vp>
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/ci ${case})
  set_tests_properties(contract.ci.${case} PROPERTIES TIMEOUT 300)
endforeach()

# --- Honest progress (issue 19): estimates, the progress line, waveform windows. ---
include(${CMAKE_CURRENT_SOURCE_DIR}/progress_tests.cmake)
