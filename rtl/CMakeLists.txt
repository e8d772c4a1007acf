# RTL cores and their C++ reference models, one folder each; common/ holds the shared frame type.
add_subdirectory(common)
add_subdirectory(harris)
add_subdirectory(stereo)
add_subdirectory(ekf)
