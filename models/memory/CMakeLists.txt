add_library(rvp_memory STATIC memory.cpp)
target_link_libraries(rvp_memory PUBLIC rvp_model_common)
