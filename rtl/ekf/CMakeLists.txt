# ekf: the thesis's EKF-SLAM as a C++ reference model (ref/), and later the RTL engine.
# Plain C++17, no SystemC: also the reference for the RV32F firmware and the hardware engine.
add_library(rvp_ekf_ref STATIC
  ref/ekf.cpp
  ref/ekf_params.cpp
  ref/ekf_keys.cpp
  ref/ekf_params_from_config.cpp)
target_include_directories(rvp_ekf_ref PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_ekf_ref PUBLIC rvp_config)

# Update time per measurement at 100 landmarks (issue target: < 1 ms).
add_executable(bench_reference_ekf ref/bench_reference_ekf.cpp)
target_link_libraries(bench_reference_ekf PRIVATE rvp_ekf_ref)

# ---- The EKF engine (issue 5): its exact C++ model (engine/), the Verilog (verilog/), Verilated,
# and the C++ driver around it (rtl_model/) ----
# Plain C++17 model of the engine's float units, arithmetic order, cycles and store traffic: what
# the SystemC device's TLM mode and the firmware tests link.
add_library(rvp_ekf_engine_ref STATIC ref/ekf_engine_ref.cpp ref/ekf_assoc_ref.cpp)
target_include_directories(rvp_ekf_engine_ref PUBLIC ${CMAKE_SOURCE_DIR})

set(RVP_EKF_VERILOG
  verilog/ekf_engine.v
  verilog/ekf_fp_mul.v
  verilog/ekf_fp_add.v
  verilog/ekf_ram.v)
rvp_verilate(rvp_ekf_verilated TOP ekf_engine SOURCES ${RVP_EKF_VERILOG})
# The float units alone, for the unit tests (pair by pair against f32_add / f32_mul).
rvp_verilate(rvp_ekf_fp_verilated TOP ekf_fp_units
  SOURCES verilog/ekf_fp_units.v verilog/ekf_fp_mul.v verilog/ekf_fp_add.v)

# The association unit (issue 16): beside the engine on the same store port.
rvp_verilate(rvp_ekf_assoc_verilated TOP ekf_assoc
  SOURCES verilog/ekf_assoc.v verilog/ekf_fp_div.v verilog/ekf_fp_mul.v verilog/ekf_fp_add.v verilog/ekf_ram.v)

add_library(rvp_ekf_rtl STATIC rtl_model/ekf_rtl.cpp rtl_model/ekf_assoc_rtl.cpp)
target_link_libraries(rvp_ekf_rtl PUBLIC rvp_ekf_engine_ref PRIVATE rvp_ekf_verilated rvp_ekf_assoc_verilated)

# Verilated clocks per wall second at UPDATE n = 303 with an ideal memory.
add_executable(bench_ekf_rtl rtl_model/bench_ekf_rtl.cpp)
target_link_libraries(bench_ekf_rtl PRIVATE rvp_ekf_rtl)
