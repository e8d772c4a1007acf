# EKF engine: float units against the host, execute() against a float transcription of
# rtl/ekf/ref/ekf.cpp's loops, and (when built) the Verilated RTL against execute().
rvp_add_gtest(test_ekf_engine_model
  SOURCES test_f32_units.cpp test_engine_execute.cpp test_engine_layout.cpp
  LIBS rvp_ekf_engine_ref)
# The host's float is the reference here: no fused multiply-add may creep in.
target_compile_options(test_ekf_engine_model PRIVATE -ffp-contract=off)

# The Verilated engine and float units against the C++ model (rtl/ekf/verilog, rtl/ekf/rtl_model).
rvp_add_gtest(test_ekf_rtl SOURCES test_ekf_rtl.cpp LIBS rvp_ekf_rtl rvp_ekf_fp_verilated)

# The association unit (issue 16): divider, Verilated unit against associate(), cycle formula.
rvp_add_gtest(test_ekf_assoc SOURCES test_ekf_assoc.cpp LIBS rvp_ekf_rtl)
target_compile_options(test_ekf_assoc PRIVATE -ffp-contract=off)
