# Runs robot-vp again and checks that its trace is byte for byte the one given (traces are a
# function of the scenario and seed only):
#   cmake -DCMD=<;-list writing SECOND> -DFIRST=<file> -DSECOND=<file> -P same_trace.cmake
execute_process(COMMAND ${CMD} RESULT_VARIABLE code OUTPUT_QUIET ERROR_VARIABLE err TIMEOUT 600)
if(NOT code STREQUAL "0")
  message(FATAL_ERROR "exit code ${code}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${FIRST} ${SECOND} RESULT_VARIABLE differ)
if(differ)
  message(FATAL_ERROR "${SECOND} differs from ${FIRST}: the same run gave another trace")
endif()
message(STATUS "${SECOND} is identical to ${FIRST}")
