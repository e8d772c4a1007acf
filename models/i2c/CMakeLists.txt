add_library(rvp_i2c STATIC i2c.cpp)
target_link_libraries(rvp_i2c PUBLIC rvp_model_common)
