# shadediff::report — what people read: plots (SVG, and PNG through librsvg),
# the report view and its mustache template. Reads results; renders nothing.
add_library(shadediff_report STATIC plot.cpp)
add_library(shadediff::report ALIAS shadediff_report)
shadediff_export_folder(shadediff_report report)
target_link_libraries(shadediff_report
    PUBLIC shadediff::core
    PRIVATE shadediff::warnings PkgConfig::RSVG)
