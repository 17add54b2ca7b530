# shadediff::compare — metrics, masks, attribution, heatmaps, JSON. Depends on
# core only, never on a renderer.
find_package(Threads REQUIRED)
find_package(Freetype REQUIRED)

# The heatmaps' colour tables, sampled from OIIO's colour maps at build time
# (compare/colormaps.h): drawing a heatmap then needs no OIIO call.
add_executable(shadediff_colormaps_gen tools/colormaps_gen.cpp)
shadediff_export_folder(shadediff_colormaps_gen compare)
target_link_libraries(shadediff_colormaps_gen PRIVATE shadediff::core OpenImageIO::OpenImageIO
                                                      $<BUILD_INTERFACE:shadediff::warnings>)
set(colormaps_cpp ${CMAKE_CURRENT_BINARY_DIR}/colormaps.cpp)
add_custom_command(OUTPUT ${colormaps_cpp}
    # Run at build time, sanitized in sanitizer builds: OIIO's own
    # allocations at exit are not this tool's leaks.
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
            $<TARGET_FILE:shadediff_colormaps_gen> ${colormaps_cpp}
    DEPENDS shadediff_colormaps_gen
    COMMENT "Sampling OIIO's colour maps into colormaps.cpp")

add_library(shadediff_compare STATIC colormap_magma256.cpp compare.cpp coverage.cpp diff_image.cpp figures.cpp flip.cpp images.cpp json.cpp
            perceptual.cpp read.cpp regions.cpp select.cpp text.cpp ${colormaps_cpp})
add_library(shadediff::compare ALIAS shadediff_compare)
shadediff_export_folder(shadediff_compare compare)
target_link_libraries(shadediff_compare
    PUBLIC shadediff::core nlohmann_json::nlohmann_json
    PRIVATE $<BUILD_INTERFACE:shadediff::warnings> Freetype::Freetype Threads::Threads)
