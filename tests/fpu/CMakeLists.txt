# rvp_fpu32 normally comes from models/cpu (which includes fpu32.cmake); until that folder does,
# define it here so this folder configures on its own.
if(NOT TARGET rvp_fpu32)
  include(${CMAKE_SOURCE_DIR}/models/cpu/fpu32.cmake)
endif()

set(fpu32_test_sources test_fpu32_corner_cases.cpp test_fpu32_exact_oracle.cpp)
# The host oracle drives x86-64 SSE/FMA3 instructions directly.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  list(APPEND fpu32_test_sources test_fpu32_host_oracle.cpp)
endif()
rvp_add_gtest(test_fpu32 SOURCES ${fpu32_test_sources} LIBS rvp_fpu32)

# Throughput measurement, not a test: ns per operation on normal operands.
add_executable(bench_fpu32 bench_fpu32.cpp)
target_link_libraries(bench_fpu32 PRIVATE rvp_fpu32)
