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
target_link_libraries(rvp_replay PUBLIC rvp_scenario rvp_world rvp_harris_ref rvp_stereo_ref rvp_ekf_ref rvp_sha256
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
add_library(rvp_session STATIC run/session.cpp run/source_line.cpp cli/trace_attach.cpp)
target_link_libraries(rvp_session PUBLIC rvp_firmware_link rvp_slam_link rvp_xbee_firmware_link rvp_run_report rvp_gdb
                      rvp_core)

add_executable(robot-vp cli/main.cpp cli/commands.cpp cli/ddr2_trace.cpp)
target_link_libraries(robot-vp PRIVATE rvp_session rvp_platform rvp_scenario rvp_replay rvp_slam_link rvp_calibrate
                      rvp_html_report
                      CLI11::CLI11 fmt::fmt rvp_core)
target_compile_definitions(robot-vp PRIVATE RVP_DEFAULT_FIRMWARE_DIR="${RVP_FIRMWARE_DIR}")
