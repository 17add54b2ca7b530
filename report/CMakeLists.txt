# shadediff::report — what people read: plots (SVG, and PNG through librsvg),
# run.json and report.html (a mustache template, compiled in) from pipeline
# results; suite.json, junit.xml and index.html for suites. Reads results;
# renders no scene.
set(report_template_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_report.cpp)
shadediff_embed_files(OUTPUT ${report_template_cpp} NAMESPACE shadediff::report_template
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/report.html.mustache)
set(suite_template_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_suite_report.cpp)
shadediff_embed_files(OUTPUT ${suite_template_cpp} NAMESPACE shadediff::suite_template
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/suite.html.mustache)

set(validate_template_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_validate_report.cpp)
shadediff_embed_files(OUTPUT ${validate_template_cpp} NAMESPACE shadediff::validate_template
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/validate.html.mustache)

add_library(shadediff_report STATIC plot.cpp run_report.cpp sweep_report.cpp validate_report.cpp
            suite_report.cpp ${report_template_cpp} ${validate_template_cpp}
            ${suite_template_cpp})
add_library(shadediff::report ALIAS shadediff_report)
shadediff_export_folder(shadediff_report report)
target_include_directories(shadediff_report SYSTEM PRIVATE ${KAINJOW_INCLUDE_DIR})
target_link_libraries(shadediff_report
    PUBLIC shadediff::core shadediff::pipeline
    PRIVATE shadediff::warnings nlohmann_json::nlohmann_json PkgConfig::RSVG)
