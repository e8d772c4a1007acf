# What every model uses, below models/ (models <- platform <- CLI), including nothing above it.
# Configuration keys and input errors are plain C++, so the references (rtl/*/ref) and the world
# link them without SystemC; logging, run control and the timeline tracer need the kernel's time.
# Every input file is read and every output file written through input_file / output_file; every
# figure shown to people is formatted by number_format.
add_library(rvp_config STATIC config.cpp input_file.cpp output_file.cpp number_format.cpp)
target_include_directories(rvp_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_config PRIVATE fmt::fmt)

add_library(rvp_core STATIC log.cpp run_control.cpp tracer.cpp)
target_link_libraries(rvp_core PUBLIC rvp_config PkgConfig::SystemC)

# Checksums of the input files reports name (replay's calibration).
add_library(rvp_sha256 STATIC sha256.cpp)
target_link_libraries(rvp_sha256 PUBLIC rvp_config)
