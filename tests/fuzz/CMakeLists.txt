# Fuzzing the loaders (issue 18): libFuzzer harnesses, built only in the clang tree scripts/fuzz
# configures (RVP_FUZZ), and in every build the regression tests of what they found.
if(RVP_FUZZ)
  add_library(rvp_fuzz_input STATIC fuzz_input.cpp)
  target_include_directories(rvp_fuzz_input PUBLIC ${CMAKE_SOURCE_DIR})
  target_compile_definitions(rvp_fuzz_input PRIVATE RVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_library(rvp_fuzz_sc_main OBJECT fuzz_sc_main.cpp)

  # rvp_add_fuzzer(name SOURCES ... LIBS ...): a libFuzzer executable fuzz_<name>.
  function(rvp_add_fuzzer name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(fuzz_${name} ${ARG_SOURCES} $<TARGET_OBJECTS:rvp_fuzz_sc_main>)
    target_link_libraries(fuzz_${name} PRIVATE rvp_fuzz_input ${ARG_LIBS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_property(GLOBAL APPEND PROPERTY RVP_FUZZERS fuzz_${name})
  endfunction()

  rvp_add_fuzzer(scenario SOURCES fuzz_scenario.cpp LIBS rvp_scenario rvp_platform rvp_slam_link atomic)  # Verilator runtime
  rvp_add_fuzzer(world SOURCES fuzz_world.cpp LIBS rvp_world)
  rvp_add_fuzzer(elf SOURCES fuzz_elf.cpp LIBS rvp_cpu)
  rvp_add_fuzzer(calibration SOURCES fuzz_calibration.cpp LIBS rvp_stereo_ref)
  rvp_add_fuzzer(ddr2_trace SOURCES fuzz_ddr2_trace.cpp ${CMAKE_SOURCE_DIR}/vp/cli/ddr2_trace.cpp
                 LIBS rvp_ddr2 rvp_stereo_ref CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)  # commands.h: calibration types
  rvp_add_fuzzer(xbee_frame SOURCES fuzz_xbee_frame.cpp LIBS rvp_xbee)
  get_property(fuzzers GLOBAL PROPERTY RVP_FUZZERS)
  add_custom_target(fuzzers DEPENDS ${fuzzers})
endif()

# What the fuzzers found, through the real loaders in the normal build.
rvp_add_gtest(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS rvp_stereo_ref)
