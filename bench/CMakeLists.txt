# Benchmarks: speed is measured here, never in tests. bench/run runs them all.
add_executable(raytrace_bench raytrace_bench.cpp)
shadediff_uses_imageio(raytrace_bench)
target_link_libraries(raytrace_bench PRIVATE shadediff::core shadediff::raytrace shadediff::warnings)
target_compile_definitions(raytrace_bench PRIVATE
    SHADEDIFF_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

add_executable(raster_bench raster_bench.cpp)
shadediff_uses_imageio(raster_bench)
target_link_libraries(raster_bench PRIVATE shadediff::core shadediff::raster shadediff_glad
                      shadediff::warnings)
target_compile_definitions(raster_bench PRIVATE
    SHADEDIFF_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

add_executable(compare_bench compare_bench.cpp)
shadediff_uses_imageio(compare_bench)
target_link_libraries(compare_bench PRIVATE shadediff::core shadediff::warnings)
target_compile_definitions(compare_bench PRIVATE SHADEDIFF_CLI="$<TARGET_FILE:shadediff>")
add_dependencies(compare_bench shadediff)

# What compare's regions cost: the same 4096x4096 pair with and without ids.
add_executable(regions_bench regions_bench.cpp)
shadediff_uses_imageio(regions_bench)
target_link_libraries(regions_bench PRIVATE shadediff::core shadediff::compare shadediff::warnings)

# FLIP (compare/flip.h) against NVIDIA's reference tool, when its path is given.
add_executable(flip_bench flip_bench.cpp)
shadediff_uses_imageio(flip_bench)
target_link_libraries(flip_bench PRIVATE shadediff::core shadediff::compare shadediff::warnings)
target_compile_definitions(flip_bench PRIVATE SHADEDIFF_CLI="$<TARGET_FILE:shadediff>")
add_dependencies(flip_bench shadediff)

add_executable(scaling_bench scaling_bench.cpp)
shadediff_uses_imageio(scaling_bench)
target_link_libraries(scaling_bench PRIVATE shadediff::core shadediff::raster shadediff::raytrace
                      shadediff::report shadediff::warnings)

# Model loading: loadModel against tinyobjloader alone (linked directly).
add_executable(model_bench model_bench.cpp)
shadediff_uses_imageio(model_bench)
target_link_libraries(model_bench PRIVATE shadediff::core tinyobjloader::tinyobjloader
                      shadediff::warnings)
target_compile_definitions(model_bench PRIVATE
    SHADEDIFF_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")

# The main job (issue 19): `shadediff run teapot` as a process, the report and
# sweep's per-configuration overhead in this one.
add_executable(pipeline_bench pipeline_bench.cpp)
shadediff_uses_imageio(pipeline_bench)
target_link_libraries(pipeline_bench PRIVATE shadediff::core shadediff::pipeline shadediff::report
                      nlohmann_json::nlohmann_json shadediff::warnings)
target_compile_definitions(pipeline_bench PRIVATE SHADEDIFF_CLI="$<TARGET_FILE:shadediff>")
add_dependencies(pipeline_bench shadediff)

# shadediff explore's latency per kind of change (pipeline/explore.h).
add_executable(explore_bench explore_bench.cpp)
shadediff_uses_imageio(explore_bench)
target_link_libraries(explore_bench PRIVATE shadediff::core shadediff::pipeline shadediff::warnings)

foreach(bench raytrace_bench raster_bench compare_bench flip_bench scaling_bench model_bench
              pipeline_bench explore_bench)
    shadediff_export_folder(${bench} bench)
endforeach()

# shadediff.render against pipeline::renderFrame (issue 34), with the module.
if(SHADEDIFF_BUILD_PYTHON)
    add_executable(python_bench python_bench.cpp)
    shadediff_uses_imageio(python_bench)
    target_link_libraries(python_bench PRIVATE shadediff::core shadediff::pipeline
                          shadediff::warnings nlohmann_json::nlohmann_json)
    target_compile_definitions(python_bench PRIVATE
        SHADEDIFF_PYTHON="${SHADEDIFF_PYTHON_EXECUTABLE}"
        SHADEDIFF_PYTHON_PATH="${PROJECT_BINARY_DIR}/python"
        SHADEDIFF_PYTHON_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/python_render.py")
    add_dependencies(python_bench shadediff_python)
    shadediff_export_folder(python_bench bench)
endif()

# A class of 200 lab submissions through validate --submissions (docs/shader-interface.md).
add_executable(class_bench class_bench.cpp)
target_include_directories(class_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(class_bench PRIVATE shadediff::warnings nlohmann_json::nlohmann_json)
target_compile_definitions(class_bench PRIVATE SHADEDIFF_CLI="$<TARGET_FILE:shadediff>"
                           SHADEDIFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(class_bench shadediff)
