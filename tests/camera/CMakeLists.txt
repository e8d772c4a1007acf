# Cameras, SCCB controller and capture DMA: one test file per model, plus the camera_demo
# scenario and its bad-input case through robot-vp.
rvp_add_gtest(test_ov7720 SOURCES test_ov7720.cpp LIBS rvp_ov7720 opencv_imgcodecs)
rvp_add_gtest(test_sccb SOURCES test_sccb.cpp LIBS rvp_sccb rvp_ov7720)
rvp_add_gtest(test_cam_rx SOURCES test_cam_rx.cpp LIBS rvp_cam_rx rvp_ov7720 rvp_memory rvp_ddr2 opencv_imgcodecs)

set(camera_scenarios ${CMAKE_SOURCE_DIR}/scenarios)
set(camera_bad ${CMAKE_CURRENT_SOURCE_DIR}/bad)
set(camera_out ${CMAKE_CURRENT_BINARY_DIR}/out)

rvp_cli_test(scenario.camera_demo 0 "camera_demo done.*expectations hold"
             run ${camera_scenarios}/camera_demo.yaml --out ${camera_out}/camera_demo)
# An image of the wrong size: exit 2, naming the file and the size the camera needs.
rvp_cli_test(bad.camera_image_size 2 "tiny.pgm: image is 4x3, the OV7720 source needs 640x480"
             run ${camera_bad}/wrong_size_image.yaml --out ${camera_out}/bad_image)
