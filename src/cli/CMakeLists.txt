# The shadediff executable: parse the command line, call the modules, print.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(shadediff ${cli_sources})
target_include_directories(shadediff SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(shadediff PRIVATE shadediff::core shadediff::raytrace shadediff::compare
                      shadediff::warnings)
