add_library(rvp_plic STATIC plic.cpp)
target_link_libraries(rvp_plic PUBLIC rvp_model_common)
