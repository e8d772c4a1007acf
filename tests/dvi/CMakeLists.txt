# The DVI path: one test file per model (I2C controller, CH7301C, scan-out), and the dvi_demo
# scenario end to end through robot-vp.
rvp_add_gtest(test_i2c SOURCES test_i2c.cpp LIBS rvp_i2c rvp_ch7301c rvp_dvi_out rvp_ddr2)
rvp_add_gtest(test_ch7301c SOURCES test_ch7301c.cpp LIBS rvp_i2c rvp_ch7301c rvp_dvi_out rvp_ddr2)
rvp_add_gtest(test_dvi_out SOURCES test_dvi_out.cpp LIBS rvp_i2c rvp_ch7301c rvp_dvi_out rvp_ddr2 opencv_imgcodecs)


# The firmware's drawing library and the demo's test picture, built natively.
set(dvi_firmware ${CMAKE_SOURCE_DIR}/firmware)
add_library(rvp_dvi_drawing STATIC ${dvi_firmware}/drivers/framebuffer.c ${dvi_firmware}/dvi_demo/test_picture.c)
target_include_directories(rvp_dvi_drawing PUBLIC ${CMAKE_SOURCE_DIR} ${dvi_firmware}/drivers ${dvi_firmware}/dvi_demo)
rvp_add_gtest(test_framebuffer SOURCES test_framebuffer.cpp LIBS rvp_dvi_drawing)

set(dvi_out_dir ${CMAKE_CURRENT_BINARY_DIR}/out)
rvp_cli_test(scenario.dvi_demo 0 "dvi_demo done.*expectations hold"
             run ${CMAKE_SOURCE_DIR}/scenarios/dvi_demo.yaml --out ${dvi_out_dir}/dvi_demo)
# The picture the demo scanned out, pixel by pixel against the one this test draws itself; only
# after the scenario (not a gtest_discover case: it needs the scenario's PNG).
add_executable(test_dvi_demo_picture test_dvi_demo_picture.cpp $<TARGET_OBJECTS:rvp_test_sc_main>)
target_link_libraries(test_dvi_demo_picture PRIVATE GTest::gtest_main rvp_dvi_drawing rvp_ch7301c opencv_imgcodecs)
add_test(NAME scenario.dvi_demo_picture COMMAND test_dvi_demo_picture)
set_tests_properties(scenario.dvi_demo_picture PROPERTIES DEPENDS scenario.dvi_demo FIXTURES_REQUIRED dvi_demo_png
                     ENVIRONMENT "RVP_DVI_DEMO_PNG=${dvi_out_dir}/dvi_demo/dvi_000002.png")
set_tests_properties(scenario.dvi_demo PROPERTIES FIXTURES_SETUP dvi_demo_png)
