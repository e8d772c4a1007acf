# Image files go through rvp_image_codecs, a module image_codecs.cpp loads on first use: OpenCV's
# imgcodecs and videoio bring about 220 shared libraries that would cost every process ~0.1 s of CPU
# at start-up (image_codecs.h). So no target of robot-vp links them.
# videoio (the DVI video file) only here; the top level finds OpenCV without it.
find_package(OpenCV REQUIRED COMPONENTS videoio)
add_library(rvp_image_codecs MODULE image_codecs_module.cpp)
target_include_directories(rvp_image_codecs PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_image_codecs PRIVATE opencv_core opencv_imgcodecs opencv_videoio)

add_library(rvp_image STATIC image555.cpp stereo_folder.cpp image_codecs.cpp)
target_include_directories(rvp_image PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_image PUBLIC rvp_config opencv_core opencv_imgproc PRIVATE ${CMAKE_DL_LIBS})
set_source_files_properties(image_codecs.cpp PROPERTIES
                            COMPILE_DEFINITIONS "RVP_IMAGE_CODECS_MODULE=\"$<TARGET_FILE:rvp_image_codecs>\"")
add_dependencies(rvp_image rvp_image_codecs)
