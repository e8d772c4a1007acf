rvp_add_gtest(test_config SOURCES test_config.cpp LIBS rvp_config)
rvp_add_gtest(test_sha256 SOURCES test_sha256.cpp LIBS rvp_sha256)
rvp_add_gtest(test_number_format SOURCES test_number_format.cpp LIBS rvp_config)
