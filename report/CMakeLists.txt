# shadediff::report — what people read: plots (SVG, and PNG through librsvg),
# run.json and report.html (a mustache template, compiled in) from pipeline
# results; suite.json, junit.xml and index.html for suites. Reads results;
# renders no scene.
# The page templates (report/page.h renders them).
set(report_templates_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_report_templates.cpp)
shadediff_embed_files(OUTPUT ${report_templates_cpp} NAMESPACE shadediff::report_templates
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/report.html.mustache
                            ${CMAKE_CURRENT_SOURCE_DIR}/suite.html.mustache
                            ${CMAKE_CURRENT_SOURCE_DIR}/validate.html.mustache
                            ${CMAKE_CURRENT_SOURCE_DIR}/animate.html.mustache
                            ${CMAKE_CURRENT_SOURCE_DIR}/class.html.mustache)

add_library(shadediff_report STATIC animate_report.cpp appendf.cpp camera_json.cpp command_line.cpp
            compare_text.cpp explore_api.cpp page.cpp plot.cpp progress.cpp render_text.cpp
            run_report.cpp scene_json.cpp stability_text.cpp suite_files.cpp suite_report.cpp
            sweep_report.cpp validate_class_report.cpp validate_files.cpp validate_report.cpp
            video.cpp ${report_templates_cpp})
add_library(shadediff::report ALIAS shadediff_report)
shadediff_export_folder(shadediff_report report)
target_include_directories(shadediff_report SYSTEM PRIVATE ${KAINJOW_INCLUDE_DIR})
target_link_libraries(shadediff_report
    PUBLIC shadediff::core shadediff::pipeline nlohmann_json::nlohmann_json
    PRIVATE shadediff::warnings PkgConfig::RSVG
            PkgConfig::FFMPEG)
