# `robot-vp calibrate`: chessboard stereo pairs -> a calibration file (OpenCV does the fitting).
add_library(rvp_calibrate STATIC stereo_calibrate.cpp calibrate_command.cpp)
target_include_directories(rvp_calibrate PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_calibrate PUBLIC rvp_stereo_ref rvp_config CLI11::CLI11 opencv_core opencv_imgproc opencv_calib3d)
