# RTL cores and their C++ reference models, one folder each; common/ holds the shared frame type.
# rvp_verilate() (cmake/rvp_verilator.cmake) turns a core's Verilog into a library; all of them
# share the one Verilator runtime library it defines.
include(${CMAKE_SOURCE_DIR}/cmake/rvp_verilator.cmake)
add_subdirectory(common)
add_subdirectory(harris)
add_subdirectory(stereo)
add_subdirectory(ekf)
