# robot-vp calibrate (vp/calibrate) and the longer OpenCV distortion models in the calibration
# loader, the reference's undistortion and the SoC path (refit or refuse), on the real chessboard
# pairs of OpenCV's samples (fetched into RVP_TEST_DATA by scripts/setup). Without them the area is
# one test that is skipped, or fails under CI=true where setup must have fetched them.
if(NOT EXISTS ${RVP_TEST_DATA}/left01.jpg)
  set(missing "${RVP_TEST_DATA}/left01.jpg is missing: run scripts/setup (it fetches OpenCV's sample images)")
  add_test(NAME calibrate.test_data
           COMMAND sh -c "if [ \"$CI\" = true ]; then echo 'CI=true: ${missing}'; exit 1; fi; echo 'skipped: ${missing}'")
  set_tests_properties(calibrate.test_data PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:")
  return()
endif()

add_library(rvp_calibrate_test_data STATIC opencv_rig.cpp)
target_link_libraries(rvp_calibrate_test_data PUBLIC rvp_stereo_test_data)
target_compile_definitions(rvp_calibrate_test_data PRIVATE RVP_BINARY_DIR="${CMAKE_BINARY_DIR}")

rvp_add_gtest(test_stereo_calibrate SOURCES test_stereo_calibrate.cpp LIBS rvp_calibrate rvp_calibrate_test_data
              opencv_imgcodecs)
rvp_add_gtest(test_distortion_models SOURCES test_distortion_models.cpp LIBS rvp_calibrate_test_data)
rvp_add_gtest(test_bouguet_refit SOURCES test_bouguet_refit.cpp LIBS rvp_calibrate_test_data)
rvp_add_gtest(test_soc_calibration_file SOURCES test_soc_calibration_file.cpp
              LIBS rvp_calibrate_test_data rvp_world rvp_replay rvp_slam_link)
rvp_add_gtest(test_calibrate_command SOURCES test_calibrate_command.cpp LIBS rvp_calibrate_test_data util)
target_compile_definitions(test_calibrate_command PRIVATE RVP_ROBOT_VP="$<TARGET_FILE:robot-vp>")
add_dependencies(test_calibrate_command robot-vp)

# Bad options: exit 2 with the reason.
set(DATA ${RVP_TEST_DATA})
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${OUT}/empty)
rvp_cli_test(calibrate_bad.no_images 2 "empty: no left\\*/right\\* images" calibrate ${OUT}/empty --out ${OUT}/c.yml)
rvp_cli_test(calibrate_bad.board 2 "--board '0x6': must be COLUMNSxROWS of inner corners" calibrate ${DATA}
             --board 0x6 --out ${OUT}/c.yml)
rvp_cli_test(calibrate_bad.square 2 "--square '-1': must be the side of one square, a length > 0" calibrate ${DATA}
             --square -1 --out ${OUT}/c.yml)
rvp_cli_test(calibrate_bad.out 2 "--out ${OUT}/no_such_folder/c.yml: cannot write: the folder" calibrate ${DATA}
             --out ${OUT}/no_such_folder/c.yml)
rvp_cli_test(calibrate_bad.model 2 "--model 'fisheye': not a distortion model; allowed: bouguet, bouguet5" calibrate
             ${DATA} --model fisheye --out ${OUT}/c.yml)

# End to end: OpenCV's rational model, as its stereo_calib sample fits it, from robot-vp calibrate;
# replay takes the file, a scenario (the SoC path) refuses it unless asked to refit.
set(RATIONAL ${OUT}/rational.yml)
rvp_cli_test(calibrate.rational 0 "13 of 13 pairs used.*model rational.*baseline [0-9.]+ mm" calibrate ${DATA}
             --model rational --out ${RATIONAL} --overlays ${OUT}/rational_overlays)
set_tests_properties(calibrate.rational PROPERTIES FIXTURES_SETUP calibrate_rational)
rvp_cli_test(calibrate.replay_rational 0 "replay opencv-samples: 13 frames" replay ${DATA} --calibration ${RATIONAL}
             --no-overlays --out ${OUT}/replay_rational)
set(CALIBRATION_FILE ${RATIONAL})
set(CALIBRATION_REFIT off)
configure_file(rational_soc.yaml.in ${OUT}/rational_soc.yaml @ONLY)
set(CALIBRATION_REFIT bouguet5)
configure_file(rational_soc.yaml.in ${OUT}/rational_soc_refit.yaml @ONLY)
rvp_cli_test(calibrate.soc_refuses_rational 2
             "rational_soc.yaml:[0-9]+:[0-9]+: stereo.calibration_file: D1 \\(the left camera\\) has k4 = .*Fix: "
             check ${OUT}/rational_soc.yaml)
rvp_cli_test(calibrate.soc_refit_rational 0 "left camera: .*rational.yml's 8-coefficient distortion refit to Bouguet's 5 \\(stereo.calibration_refit\\): max error [0-9.]+ px"
             check ${OUT}/rational_soc_refit.yaml)
set_tests_properties(calibrate.replay_rational calibrate.soc_refuses_rational calibrate.soc_refit_rational
                     PROPERTIES FIXTURES_REQUIRED calibrate_rational)
