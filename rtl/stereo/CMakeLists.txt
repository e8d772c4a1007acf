# stereo: C++ reference models of the stereo matcher and the triangulation (RTL later).
add_library(rvp_stereo_ref STATIC
  ref/stereo_matcher.cpp
  ref/calibration.cpp
  ref/bouguet_refit.cpp
  ref/triangulation.cpp
  ref/stereo_keys.cpp)
target_include_directories(rvp_stereo_ref PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_stereo_ref PUBLIC rvp_image rvp_config Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d PRIVATE yaml-cpp)
target_compile_definitions(rvp_stereo_ref PUBLIC
  RVP_STEREO_THESIS_CALIBRATION="${CMAKE_CURRENT_SOURCE_DIR}/ref/thesis_calibration.yml"
  RVP_STEREO_OPENCV_SAMPLES_RIG="${CMAKE_CURRENT_SOURCE_DIR}/ref/opencv_samples_rig.yml")

add_executable(bench_reference_stereo ref/bench/bench_reference_stereo.cpp)
target_link_libraries(bench_reference_stereo PRIVATE rvp_stereo_ref opencv_imgcodecs)
target_compile_definitions(bench_reference_stereo PRIVATE RVP_TEST_DATA="${RVP_TEST_DATA}")
