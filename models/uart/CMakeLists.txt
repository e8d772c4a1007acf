add_library(rvp_uart STATIC uart.cpp)
target_link_libraries(rvp_uart PUBLIC rvp_model_common)
