# scripts/sweep (issue 7): grid expansion, results.csv, resume, failed points, plots, bad input,
# the Slurm script, an --hosts file and the shipped studies. Each case of test_sweep.py is one test.
# The plots need matplotlib: the venv scripts/setup makes in the build tree (or the source tree's
# build/venv); the sweep re-runs itself under it when python3 on PATH lacks matplotlib.
set(rvp_sweep_python "")
foreach(candidate ${CMAKE_BINARY_DIR}/venv/bin/python ${CMAKE_SOURCE_DIR}/build/venv/bin/python)
  if(NOT rvp_sweep_python AND EXISTS ${candidate})
    set(rvp_sweep_python ${candidate})
  endif()
endforeach()
if(NOT rvp_sweep_python)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    set(rvp_sweep_python ${Python3_EXECUTABLE})
  endif()
endif()

if(rvp_sweep_python)
  foreach(case grid_2x2 resume failed_point exit_codes plot index bad_input slurm hosts studies)
    add_test(NAME sweep.${case}
             COMMAND ${rvp_sweep_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep.py ${case}
                     ${CMAKE_CURRENT_BINARY_DIR}/out/${case})
    # The sweep runs the robot-vp of this build tree.
    set_tests_properties(sweep.${case} PROPERTIES TIMEOUT 300 ENVIRONMENT "ROBOT_VP_BUILD=${CMAKE_BINARY_DIR}")
  endforeach()
else()
  message(WARNING "tests/sweep: no Python interpreter found; the sweep tests are not added")
endif()
