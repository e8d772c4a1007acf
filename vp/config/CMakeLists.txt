add_library(rvp_config STATIC config.cpp)
target_include_directories(rvp_config PUBLIC ${CMAKE_SOURCE_DIR})
