cmake_minimum_required(VERSION 3.25)
project(robot_vp VERSION 0.1 LANGUAGES C CXX)

# Debian's SystemC 2.3.4 was built as C++17: any other standard fails to link.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
# -O2, not -O3: measured no faster on the ISS and the Verilated cores, and it builds quicker.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")

option(RVP_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(RVP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RVP_FIRMWARE "Cross-compile the RISC-V firmware" ON)
option(RVP_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; scripts/fuzz configures build/fuzz)" OFF)

find_program(CCACHE ccache)
if(CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE})
endif()

add_compile_options(-Wall -Wextra)
if(RVP_WERROR)
  add_compile_options(-Werror)
endif()
if(RVP_SANITIZE)
  # GCC 12 reports -Wmaybe-uninitialized falsely inside libstdc++ (std::regex, std::function) once
  # the sanitizers instrument the code; the normal build keeps the warning.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

if(RVP_FUZZ)
  # Coverage feedback and the sanitizers in every library the harnesses link; the harnesses add
  # libFuzzer's main (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(SystemC REQUIRED IMPORTED_TARGET systemc)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(Threads REQUIRED)

enable_testing()
include(GoogleTest)

set(RVP_VENV ${CMAKE_BINARY_DIR}/venv)
# OpenCV's sample images for the tests, benches and image textures; scripts/setup fetches them here.
set(RVP_TEST_DATA ${CMAKE_BINARY_DIR}/data/opencv-samples CACHE PATH
    "Folder of OpenCV's sample images (scripts/fetch-test-data, run by scripts/setup, fills it)")
set(RVP_FIRMWARE_DIR ${CMAKE_BINARY_DIR}/firmware/bin)

# rvp_add_gtest(name SOURCES ... LIBS ...): one GoogleTest executable, each test its own CTest
# test and process (SystemC allows one elaboration per process). gtest_main comes first so its
# main() wins over the one in libsystemc.
add_library(rvp_test_sc_main OBJECT tests/support/sc_main.cpp)
target_link_libraries(rvp_test_sc_main PRIVATE GTest::gtest)
# Where the test images are and what a test does without them (tests/support/test_data.h).
add_library(rvp_test_data STATIC tests/support/test_data.cpp)
target_include_directories(rvp_test_data PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_test_data PUBLIC GTest::gtest)
target_compile_definitions(rvp_test_data PRIVATE RVP_TEST_DATA="${RVP_TEST_DATA}")
function(rvp_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:rvp_test_sc_main>)
  target_link_libraries(${name} PRIVATE GTest::gtest_main GTest::gmock rvp_test_data ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE
    RVP_SOURCE_DIR="${CMAKE_SOURCE_DIR}" RVP_BINARY_DIR="${CMAKE_BINARY_DIR}" RVP_FIRMWARE_DIR="${RVP_FIRMWARE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)
endfunction()

add_subdirectory(core)
add_subdirectory(models)
add_subdirectory(rtl)
add_subdirectory(vp)
if(RVP_FIRMWARE)
  add_subdirectory(firmware)
endif()
add_subdirectory(tests)
