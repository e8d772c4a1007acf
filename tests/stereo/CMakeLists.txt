# Stereo matcher and triangulation references, on the real chessboard pairs of OpenCV's samples.
add_library(rvp_stereo_test_data STATIC chessboard_pairs.cpp match_evaluation.cpp)
target_link_libraries(rvp_stereo_test_data PUBLIC rvp_stereo_ref rvp_test_data opencv_imgcodecs)
target_include_directories(rvp_stereo_test_data PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(rvp_stereo_test_data PRIVATE RVP_BINARY_DIR="${CMAKE_BINARY_DIR}")

rvp_add_gtest(test_stereo_matcher SOURCES test_stereo_matcher.cpp LIBS rvp_stereo_test_data)
rvp_add_gtest(test_stereo_triangulation SOURCES test_stereo_triangulation.cpp LIBS rvp_stereo_test_data)
rvp_add_gtest(test_stereo_sample_data SOURCES test_stereo_sample_data.cpp LIBS rvp_stereo_test_data)
rvp_add_gtest(test_stereo_keys SOURCES test_stereo_keys.cpp LIBS rvp_stereo_ref)
rvp_add_gtest(test_stereo_pipeline SOURCES test_stereo_pipeline.cpp LIBS rvp_stereo_test_data rvp_harris_ref)
