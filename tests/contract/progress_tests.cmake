# Honest progress (issue 19), included by CMakeLists.txt: what robot-vp says before a long run and
# during it, and a waveform window the core never runs in.

# The estimate for a long RTL run (room_loop), for a transaction-level trace of it, and its figure
# within a factor of 3 of a real run's CPU time (door_approach for 1.5 s with its RTL cores).
add_test(NAME contract.progress.estimate
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/progress_check.py ${VP} ${SCENARIOS}
                 ${OUT}/progress_estimate estimate)
set_tests_properties(contract.progress.estimate PROPERTIES TIMEOUT 900)
# On a terminal: the progress line carries an ETA and console lines never run into it.
add_test(NAME contract.progress.terminal
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/progress_check.py ${VP} ${SCENARIOS}
                 ${OUT}/progress_terminal terminal)
set_tests_properties(contract.progress.terminal PROPERTIES TIMEOUT 300)

# A --wave window in which the Harris core is never clocked exits 1 and says so (it used to write
# an empty harris.fst silently): a time window before corner_budget's first run, a run window past
# its last run. The message names the runs the core made.
rvp_contract_test(wave_time_window_idle 1
                  "--wave harris:0ms..1ms: the Harris core was never clocked in that window, so harris.fst holds no cycle; the core ran 6 times \\(runs 0 to 5\\), from [0-9.]+ ms"
                  COMMAND ${VP} run ${SCENARIOS}/corner_budget.yaml --wave harris:0ms..1ms --out ${OUT}/wave_time_window_idle
                  TIMEOUT 600)
# Before it runs, the estimate is said: four runs of FST would be about 1 GB (the firmware exits
# after run 5, so the time limit's estimate is an upper bound).
rvp_contract_test(wave_run_window_idle 1
                  "robot-vp: corner_budget: this run will take about [^\n]* and write about 1.0 GB \\(harris.fst 1.0 GB\\); measured speeds: corner_budget.yaml .*--wave harris:6..9: the Harris core was never clocked in that window"
                  COMMAND ${VP} run ${SCENARIOS}/corner_budget.yaml --wave harris:6..9 --out ${OUT}/wave_run_window_idle
                  TIMEOUT 600)
# Windows the core does run in (exit 0, cycles in the FST): tests/report (report.wave_*).
