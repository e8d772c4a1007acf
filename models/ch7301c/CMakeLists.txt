# PNG and video files go through rvp_image's codecs module (rtl/common/image_codecs.h).
add_library(rvp_ch7301c STATIC ch7301c.cpp)
target_link_libraries(rvp_ch7301c PUBLIC rvp_model_common rvp_i2c rvp_image opencv_core opencv_imgproc)
