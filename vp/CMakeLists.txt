add_subdirectory(world)
add_subdirectory(report)
add_subdirectory(host_bridge)
add_subdirectory(calibrate)

add_library(rvp_scenario STATIC scenario/scenario.cpp)
target_include_directories(rvp_scenario PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_scenario PUBLIC rvp_config rvp_world yaml-cpp nlohmann_json::nlohmann_json)

# What the scenario's world gives the SoC's sensors, behind the interfaces the models declare.
add_library(rvp_world_sources STATIC platform/world_sources.cpp)
target_link_libraries(rvp_world_sources PUBLIC rvp_world rvp_ov7720 rvp_encoders)

add_library(rvp_platform STATIC platform/soc.cpp platform/bus_devices.cpp platform/corner_latency.cpp)
target_link_libraries(rvp_platform PUBLIC rvp_ekf_ref rvp_cpu rvp_bus rvp_memory rvp_clint rvp_plic rvp_uart rvp_simctl
                      rvp_host_bridge rvp_sccb rvp_ov7720 rvp_cam_rx rvp_ddr2 rvp_harris_core rvp_encoders rvp_ekf_device
                      rvp_i2c rvp_ch7301c rvp_dvi_out rvp_xbee rvp_world_sources)

add_library(rvp_replay STATIC replay/replay.cpp replay/replay_csv.cpp)
target_link_libraries(rvp_replay PUBLIC rvp_scenario rvp_world rvp_harris_ref rvp_stereo_ref rvp_ekf_ref rvp_sha256 rvp_html_report
                                         opencv_imgproc)

# The SLAM firmware's link to the VP: its parameters from the scenario, its report against the ground truth.
# The interface of firmware links (vp/run/firmware_link.h) and their registry.
add_library(rvp_firmware_link STATIC run/firmware_link.cpp)
target_link_libraries(rvp_firmware_link PUBLIC rvp_platform rvp_scenario)

add_library(rvp_slam_link STATIC slam/slam_link.cpp slam/top_view.cpp)
target_include_directories(rvp_slam_link PUBLIC ${CMAKE_SOURCE_DIR}/firmware/slam ${CMAKE_SOURCE_DIR}/firmware/stereo)
target_link_libraries(rvp_slam_link PUBLIC rvp_firmware_link rvp_replay rvp_ekf_engine_ref rvp_world fmt::fmt opencv_imgproc
                      PkgConfig::SystemC)

# The XBee firmware link sees the SoC, which holds the host bridge: a target above both.
add_library(rvp_xbee_firmware_link STATIC host_bridge/xbee_firmware_link.cpp)
target_link_libraries(rvp_xbee_firmware_link PUBLIC rvp_firmware_link rvp_host_bridge)

# report.json and the terminal summary of a run (vp/report/run_report.h).
add_library(rvp_run_report STATIC report/run_report.cpp)
target_link_libraries(rvp_run_report PUBLIC rvp_scenario rvp_model_common rvp_html_report PRIVATE fmt::fmt)

# One run as an object (vp/run/session.h). attach_tracer (cli/trace_attach.cpp) is the session's.
add_library(rvp_session STATIC run/session.cpp run/source_line.cpp run/gdb_monitor.cpp run/run_estimate.cpp cli/trace_attach.cpp)
target_link_libraries(rvp_session PUBLIC rvp_firmware_link rvp_slam_link rvp_xbee_firmware_link rvp_run_report rvp_gdb
                      rvp_core)

# The commit robot-vp is built from (`robot-vp --version`): version.cpp is rewritten at every build
# only when the commit or the tree's state changes (cmake/version_stamp.cmake), so a commit recompiles
# that one file and relinks; configure time would miss commits made after it.
set(RVP_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/build_version.cpp)
add_custom_target(rvp_version_stamp
                  BYPRODUCTS ${RVP_VERSION_CPP}
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${RVP_VERSION_CPP}
                          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version_stamp.cmake
                  VERBATIM)
add_library(rvp_version STATIC cli/version.cpp ${RVP_VERSION_CPP})
target_include_directories(rvp_version PUBLIC ${CMAKE_SOURCE_DIR})
add_dependencies(rvp_version rvp_version_stamp)

add_executable(robot-vp cli/main.cpp cli/commands.cpp cli/ddr2_trace.cpp cli/exit_codes.cpp cli/run_folder.cpp
                        cli/test_runner.cpp cli/report_diff.cpp cli/new_firmware.cpp)
target_link_libraries(robot-vp PRIVATE rvp_session rvp_platform rvp_scenario rvp_replay rvp_slam_link rvp_calibrate
                      rvp_html_report rvp_version rvp_sha256 yaml-cpp
                      CLI11::CLI11 fmt::fmt rvp_core)
target_compile_definitions(robot-vp PRIVATE RVP_DEFAULT_FIRMWARE_DIR="${RVP_FIRMWARE_DIR}")
# new-firmware: where skeletons find the firmware SDK (firmware/CMakeLists.txt stages it) and the tree.
set_property(SOURCE cli/new_firmware.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             RVP_DEFAULT_SDK_PREFIX="${CMAKE_BINARY_DIR}" RVP_DEFAULT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
