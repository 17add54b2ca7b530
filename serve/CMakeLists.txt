# shadediff::serve — local web servers over pipeline sessions (cpp-httplib):
# `shadediff explore`'s page and JSON API (report/explore_api.h). Between
# report and cli: it serves what report writes; the CLI only starts it.
# The page is compiled in (it works offline).
set(explore_files_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_explore.cpp)
shadediff_embed_files(OUTPUT ${explore_files_cpp} NAMESPACE shadediff::explore_files
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/explore.html)
add_library(shadediff_serve STATIC explore_server.cpp ${explore_files_cpp})
add_library(shadediff::serve ALIAS shadediff_serve)
shadediff_export_folder(shadediff_serve serve)
target_link_libraries(shadediff_serve
    PUBLIC shadediff::core shadediff::pipeline shadediff::report
    PRIVATE shadediff::warnings nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
