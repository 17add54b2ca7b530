# shadediff::pipeline — the jobs: render dispatch, run, sweep, validate,
# suite. Composes the renderers and compare; plain structs in and out,
# progress as a callback, nothing printed.
set(validate_files_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_validate.cpp)
shadediff_embed_files(OUTPUT ${validate_files_cpp} NAMESPACE shadediff::validate_files
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/diagnosis.glsl
                            ${CMAKE_CURRENT_SOURCE_DIR}/shaders/template.frag
                            ${CMAKE_CURRENT_SOURCE_DIR}/shaders/template_gouraud.vert
                            ${CMAKE_CURRENT_SOURCE_DIR}/shaders/template_gouraud.frag)
set(embedded_manifest_schema_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_manifest_schema.cpp)
shadediff_embed_files(OUTPUT ${embedded_manifest_schema_cpp}
                      NAMESPACE shadediff::pipeline::manifest_schema
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/manifest.schema.json)
find_package(TBB REQUIRED)  # run's tasks (renders, writes and comparisons overlap)
set(embedded_bindings_schema_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_bindings_schema.cpp)
shadediff_embed_files(OUTPUT ${embedded_bindings_schema_cpp}
                      NAMESPACE shadediff::pipeline::bindings_schema
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/bindings.schema.json)
add_library(shadediff_pipeline STATIC animate.cpp bindings.cpp command_options.cpp comparison.cpp
            compare_images.cpp
            explore.cpp render.cpp run.cpp scene_argument.cpp shard.cpp stability.cpp sweep.cpp
            sweep_axes.cpp validate.cpp validate_class.cpp validate_request.cpp manifest.cpp
            suite.cpp ${validate_files_cpp} ${embedded_manifest_schema_cpp}
            ${embedded_bindings_schema_cpp})
add_library(shadediff::pipeline ALIAS shadediff_pipeline)
shadediff_export_folder(shadediff_pipeline pipeline)
target_link_libraries(shadediff_pipeline
    PUBLIC shadediff::core shadediff::raytrace shadediff::raster shadediff::compare
    PRIVATE shadediff::warnings nlohmann_json::nlohmann_json TBB::tbb)
