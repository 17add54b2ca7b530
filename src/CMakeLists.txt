# shadediff::core — scene model, loaders, primitives, camera, frame I/O, and
# (src/shading) the one shading model shared by both renderers. Includes
# nothing of the modules above it.

file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/shading/*.cpp)
file(GLOB builtin_scene_files CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/scenes/*.json
     ${PROJECT_SOURCE_DIR}/scenes/models/*)
# scenes/suite.json is the shipped suite manifest (docs/suite.md), not a scene.
list(FILTER builtin_scene_files EXCLUDE REGEX "/scenes/suite\\.json$")

set(embedded_scenes_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenes.cpp)
shadediff_embed_files(OUTPUT ${embedded_scenes_cpp} NAMESPACE shadediff::builtin
                      BASE ${PROJECT_SOURCE_DIR}/scenes FILES ${builtin_scene_files})
set(embedded_schema_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_schema.cpp)
shadediff_embed_files(OUTPUT ${embedded_schema_cpp} NAMESPACE shadediff::schema
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/scene.schema.json)

set(embedded_shaders_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
shadediff_embed_files(OUTPUT ${embedded_shaders_cpp} NAMESPACE shadediff::shaders
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}/shading
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/shading/model.glsl
                            ${CMAKE_CURRENT_SOURCE_DIR}/shading/texture.glsl)

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
add_library(shadediff_core STATIC ${core_sources} ${embedded_scenes_cpp} ${embedded_schema_cpp}
            ${embedded_shaders_cpp})
add_library(shadediff::core ALIAS shadediff_core)
shadediff_export_folder(shadediff_core src)
target_include_directories(shadediff_core SYSTEM PRIVATE ${VALIJSON_INCLUDE_DIR})
target_link_libraries(shadediff_core
    PUBLIC glm::glm
    PRIVATE $<BUILD_INTERFACE:shadediff::warnings> nlohmann_json::nlohmann_json tinyobjloader::tinyobjloader
            assimp::assimp OpenImageIO::OpenImageIO OpenEXR::OpenEXR PkgConfig::MURMURHASH
            Threads::Threads ZLIB::ZLIB)
# "shadediff VERSION" (src/version.h): the EXR Software attribute.
target_compile_definitions(shadediff_core PRIVATE SHADEDIFF_VERSION="${PROJECT_VERSION}")
