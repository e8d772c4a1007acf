add_library(rvp_sccb STATIC sccb.cpp)
target_link_libraries(rvp_sccb PUBLIC rvp_model_common)
