# harris: bit-accurate colour Harris reference model (ref/) and, later, its RTL.
add_library(rvp_harris_ref STATIC
  ref/datapath.cpp
  ref/harris_ref.cpp
  ref/float_model.cpp
  ref/harris_keys.cpp)
target_include_directories(rvp_harris_ref PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_harris_ref PUBLIC rvp_image rvp_config)
# GCC 12 at -O2 (very-cheap vectoriser cost model) leaves the frame loops scalar; -O3 vectorises
# them: stage 1 + 2 measured about 4x faster, which keeps the reference within 2x of cornerHarris.
set_source_files_properties(ref/harris_ref.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>")

# Speed of the reference next to OpenCV's cornerHarris (scripts/bench reference runs it).
add_executable(bench_reference_harris ref/bench/harris_ref_bench.cpp)
target_link_libraries(bench_reference_harris PRIVATE rvp_harris_ref CLI11::CLI11 nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_compile_definitions(bench_reference_harris PRIVATE RVP_TEST_DATA="${RVP_TEST_DATA}")

# ---- The Verilog cores (verilog/), Verilated, and the C++ driver around them (rtl_model/) ----
set(RVP_HARRIS_VERILOG
  verilog/harris_core.v
  verilog/harris_stage1.v
  verilog/harris_stage1_datapath.v
  verilog/harris_s1_gradient.v
  verilog/harris_stage2.v
  verilog/harris_stage2_datapath.v
  verilog/harris_s2_weighted_sum.v
  verilog/harris_nms.v
  verilog/harris_window5.v
  verilog/harris_line_buffers.v
  verilog/harris_stream_position.v
  verilog/harris_flag_delay.v)
rvp_verilate(rvp_harris_verilated TOP harris_core SOURCES ${RVP_HARRIS_VERILOG})
# One variant per split pass (harris_core.v's HARRIS_WITHOUT_* macros): a Stage1 pass clocks only
# stage 1, a Stage2 pass only stage 2 and the NMS, where the whole core evaluates both on every clock.
rvp_verilate(rvp_harris_verilated_stage1 TOP harris_core PREFIX Vharris_core_stage1 SOURCES ${RVP_HARRIS_VERILOG}
             VERILATOR_ARGS -DHARRIS_WITHOUT_STAGE2)
rvp_verilate(rvp_harris_verilated_stage2 TOP harris_core PREFIX Vharris_core_stage2 SOURCES ${RVP_HARRIS_VERILOG}
             VERILATOR_ARGS -DHARRIS_WITHOUT_STAGE1)
# The waveform variant (robot-vp --wave harris): same Verilog with FST tracing, class Vharris_core_fst.
rvp_verilate(rvp_harris_verilated_fst TOP harris_core PREFIX Vharris_core_fst TRACE_FST SOURCES ${RVP_HARRIS_VERILOG})

# The cycle formula alone (header only, no Verilator): for the TLM model of the core.
add_library(rvp_harris_cycles INTERFACE)
target_include_directories(rvp_harris_cycles INTERFACE ${CMAKE_SOURCE_DIR})

add_library(rvp_harris_rtl STATIC rtl_model/harris_rtl.cpp rtl_model/harris_rtl_frame.cpp)
target_link_libraries(rvp_harris_rtl PUBLIC rvp_harris_ref rvp_harris_cycles PRIVATE rvp_harris_verilated rvp_harris_verilated_stage1
                      rvp_harris_verilated_stage2 rvp_harris_verilated_fst)

add_executable(bench_harris_rtl rtl_model/bench_harris_rtl.cpp)
target_link_libraries(bench_harris_rtl PRIVATE rvp_harris_rtl CLI11::CLI11 nlohmann_json::nlohmann_json)
