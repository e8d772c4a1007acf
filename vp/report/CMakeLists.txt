# report.html from the report.json object (vp/report/README.md).
add_library(rvp_html_report STATIC html_report.cpp replay_html_report.cpp memory_figures.cpp)
target_include_directories(rvp_html_report PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(rvp_html_report PUBLIC rvp_config nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
