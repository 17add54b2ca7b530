# The shadediff executable: parse the command line, call the pipeline,
# print. Nothing else.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(shadediff ${cli_sources})
shadediff_export_folder(shadediff cli)
shadediff_uses_imageio(shadediff)
target_link_libraries(shadediff PRIVATE CLI11::CLI11 shadediff::core shadediff::raytrace shadediff::raster
                      shadediff::compare shadediff::pipeline shadediff::report shadediff::serve
                      shadediff::warnings nlohmann_json::nlohmann_json)
