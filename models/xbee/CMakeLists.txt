add_library(rvp_xbee STATIC xbee_frame.cpp xbee_module.cpp xbee_link.cpp)
target_link_libraries(rvp_xbee PUBLIC rvp_model_common)
