# shadediff::pipeline — the jobs: render dispatch, run, sweep, suite. Composes
# the renderers and compare; plain structs in and out, progress as a
# callback, nothing printed.
set(embedded_manifest_schema_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_manifest_schema.cpp)
shadediff_embed_files(OUTPUT ${embedded_manifest_schema_cpp}
                      NAMESPACE shadediff::pipeline::manifest_schema
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/manifest.schema.json)
add_library(shadediff_pipeline STATIC render.cpp run.cpp sweep.cpp manifest.cpp suite.cpp
            ${embedded_manifest_schema_cpp})
add_library(shadediff::pipeline ALIAS shadediff_pipeline)
shadediff_export_folder(shadediff_pipeline pipeline)
target_link_libraries(shadediff_pipeline
    PUBLIC shadediff::core shadediff::raytrace shadediff::raster shadediff::compare
    PRIVATE shadediff::warnings nlohmann_json::nlohmann_json)
