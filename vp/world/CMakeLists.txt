# The scenario's 3-D world, trajectory, stereo rig and renderer (no SystemC).
add_library(rvp_world STATIC
  yaml_reader.cpp
  stereo_rig.cpp
  texture.cpp
  world.cpp
  trajectory.cpp
  renderer.cpp
  scene.cpp)
target_include_directories(rvp_world PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_world PUBLIC rvp_image rvp_config rvp_stereo_ref yaml-cpp Eigen3::Eigen opencv_imgproc
                      Threads::Threads)
# Image textures not beside the scenario are looked up in the OpenCV sample images scripts/setup
# fetches into the build tree (RVP_TEST_DATA), so room.yaml's aloeL.jpg needs no path.
target_compile_definitions(rvp_world PRIVATE RVP_WORLD_IMAGE_FALLBACK="${RVP_TEST_DATA}")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE rvp_world)
target_compile_definitions(bench_render PRIVATE RVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
