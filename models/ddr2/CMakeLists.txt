# DDR2 controller + MT4HTF3264HY-53E timing model. The controller (ddr2_timing, ddr2_controller) is
# plain C++; ddr2.cpp wraps it as the TLM target.
add_library(rvp_ddr2 STATIC ddr2_timing.cpp ddr2_controller.cpp mig_controller.cpp ddr2_initiator_stats.cpp ddr2.cpp)
target_include_directories(rvp_ddr2 PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_ddr2 PUBLIC rvp_model_common rvp_core PkgConfig::SystemC nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt)

# Speed: controller accesses per wall second and SystemC transactions per second through the model.
add_executable(bench_ddr2 bench/ddr2_bench.cpp)
target_link_libraries(bench_ddr2 PRIVATE rvp_ddr2)
