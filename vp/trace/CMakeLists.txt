# Timeline traces (Chrome / Perfetto trace-event JSON): the writer the models' hooks call.
add_library(rvp_trace STATIC tracer.cpp)
target_link_libraries(rvp_trace PUBLIC rvp_model_common PkgConfig::SystemC)
