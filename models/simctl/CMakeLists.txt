add_library(rvp_simctl STATIC simctl.cpp)
target_link_libraries(rvp_simctl PUBLIC rvp_model_common)
# Timeline trace hooks (vp/trace): a null tracer when tracing is off.
target_link_libraries(rvp_simctl PUBLIC rvp_trace)
