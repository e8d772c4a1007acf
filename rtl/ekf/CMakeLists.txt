# ekf: the thesis's EKF-SLAM as a C++ reference model (ref/), and later the RTL engine.
# Plain C++17, no SystemC: also the reference for the RV32F firmware and the hardware engine.
add_library(rvp_ekf_ref STATIC
  ref/ekf.cpp
  ref/ekf_params.cpp
  ref/ekf_keys.cpp
  ref/ekf_params_from_config.cpp)
target_include_directories(rvp_ekf_ref PUBLIC ${CMAKE_SOURCE_DIR}/rtl ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_ekf_ref PUBLIC rvp_config)

# Update time per measurement at 100 landmarks (issue target: < 1 ms).
add_executable(bench_reference_ekf ref/bench_reference_ekf.cpp)
target_link_libraries(bench_reference_ekf PRIVATE rvp_ekf_ref)
