add_library(rvp_clint STATIC clint.cpp)
target_link_libraries(rvp_clint PUBLIC rvp_model_common)
