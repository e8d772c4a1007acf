# harris: bit-accurate colour Harris reference model (ref/) and, later, its RTL.
add_library(rvp_harris_ref STATIC
  ref/datapath.cpp
  ref/harris_ref.cpp
  ref/float_model.cpp
  ref/harris_keys.cpp)
target_include_directories(rvp_harris_ref PUBLIC ${CMAKE_SOURCE_DIR}/rtl)
target_link_libraries(rvp_harris_ref PUBLIC rvp_image rvp_config)
# GCC 12 at -O2 (very-cheap vectoriser cost model) leaves the frame loops scalar; -O3 vectorises
# them: stage 1 + 2 measured about 4x faster, which keeps the reference within 2x of cornerHarris.
set_source_files_properties(ref/harris_ref.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Release>:-O3>")

# Speed of the reference next to OpenCV's cornerHarris (scripts/bench reference runs it).
add_executable(bench_reference_harris ref/bench/harris_ref_bench.cpp)
target_link_libraries(bench_reference_harris PRIVATE rvp_harris_ref CLI11::CLI11 nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_compile_definitions(bench_reference_harris PRIVATE RVP_SHARED_DATA="${RVP_SHARED_DATA}")
