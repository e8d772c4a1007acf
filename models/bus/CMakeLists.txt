add_library(rvp_bus STATIC router.cpp)
target_link_libraries(rvp_bus PUBLIC rvp_model_common)
