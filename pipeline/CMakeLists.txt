# shadediff::pipeline — the jobs: render dispatch, run, sweep. Composes the
# renderers and compare; plain structs in and out, progress as a callback,
# nothing printed.
add_library(shadediff_pipeline STATIC render.cpp run.cpp sweep.cpp)
add_library(shadediff::pipeline ALIAS shadediff_pipeline)
shadediff_export_folder(shadediff_pipeline pipeline)
target_link_libraries(shadediff_pipeline
    PUBLIC shadediff::core shadediff::raytrace shadediff::raster shadediff::compare
    PRIVATE shadediff::warnings nlohmann_json::nlohmann_json)
