# shadediff::compare — metrics, masks, attribution, heatmaps, JSON. Depends on
# core only, never on a renderer.
find_package(Threads REQUIRED)
add_library(shadediff_compare STATIC compare.cpp diff_image.cpp figures.cpp images.cpp json.cpp
            perceptual.cpp read.cpp select.cpp)
add_library(shadediff::compare ALIAS shadediff_compare)
shadediff_export_folder(shadediff_compare compare)
target_link_libraries(shadediff_compare
    PUBLIC shadediff::core nlohmann_json::nlohmann_json
    PRIVATE $<BUILD_INTERFACE:shadediff::warnings> OpenImageIO::OpenImageIO
            Threads::Threads)
