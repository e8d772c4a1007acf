# Runs a scenario twice and checks that report.json is byte-identical once the host section (wall
# time, speed) is removed.
foreach(i 1 2)
  execute_process(COMMAND ${ROBOT_VP} run ${SCENARIO} --quiet --out ${OUT}/${i} RESULT_VARIABLE code
                  OUTPUT_QUIET TIMEOUT 600)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "run ${i} exited with ${code}")
  endif()
  file(READ ${OUT}/${i}/report.json report)
  string(JSON report REMOVE "${report}" host)
  set(report_${i} "${report}")
endforeach()
if(NOT report_1 STREQUAL report_2)
  message(FATAL_ERROR "reports differ between two runs of the same scenario and seed")
endif()
message(STATUS "reports identical (host section excluded)")
