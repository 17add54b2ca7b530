# The shadediff executable: parse the command line, call the modules, print.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(shadediff ${cli_sources})
shadediff_export_folder(shadediff cli)
target_include_directories(shadediff SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
target_include_directories(shadediff SYSTEM PRIVATE ${KAINJOW_INCLUDE_DIR})
target_link_libraries(shadediff PRIVATE shadediff::core shadediff::raytrace shadediff::raster
                      shadediff::compare shadediff::report shadediff::warnings
                      nlohmann_json::nlohmann_json)

# The report template, compiled into the binary.
set(report_template_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_report.cpp)
shadediff_embed_files(OUTPUT ${report_template_cpp} NAMESPACE shadediff::report_template
                      BASE ${PROJECT_SOURCE_DIR}/report
                      FILES ${PROJECT_SOURCE_DIR}/report/report.html.mustache)
target_sources(shadediff PRIVATE ${report_template_cpp})
