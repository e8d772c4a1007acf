# videoio for the video-file output; the top level finds OpenCV without it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_library(rvp_ch7301c STATIC ch7301c.cpp)
target_link_libraries(rvp_ch7301c PUBLIC rvp_model_common rvp_i2c ${OpenCV_LIBS})
