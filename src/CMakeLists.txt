# shadediff::core — scene model, loaders, primitives, camera, frame I/O, and
# (src/shading) the one shading model shared by both renderers. Includes
# nothing of the modules above it.

# The folders, lowest first (tests/layering/check_includes.cmake holds each to
# the ones below it): util, image, scene, shading, mesh, load.
set(core_folders util image scene shading mesh load)
set(core_sources "")
foreach(folder ${core_folders})
    file(GLOB folder_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
    list(APPEND core_sources ${folder_sources})
endforeach()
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
                      BASE ${CMAKE_CURRENT_SOURCE_DIR}/load
                      FILES ${CMAKE_CURRENT_SOURCE_DIR}/load/scene.schema.json)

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
            assimp::assimp OpenEXR::OpenEXR PkgConfig::MURMURHASH Threads::Threads ZLIB::ZLIB
            ${CMAKE_DL_LIBS})
# Also linked into the image I/O module below, a shared object.
set_target_properties(shadediff_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# "shadediff VERSION" (src/version.h): the EXR Software attribute.
target_compile_definitions(shadediff_core PRIVATE SHADEDIFF_VERSION="${PROJECT_VERSION}")

# The image I/O module (src/image/imageio.h): everything that needs OpenImageIO,
# opened with dlopen on first use, so that a process that reads no image
# and writes only EXR and PNG never loads OIIO's 261 libraries. It carries
# its own copy of the core functions it calls (RTLD_LOCAL). Built where an
# executable one folder below the build tree finds it as an installed one
# finds it from bin/: SHADEDIFF_IMAGEIO_RELATIVE from the executable's folder.
include(GNUInstallDirs)
set(imageio_install_dir ${CMAKE_INSTALL_LIBDIR}/shadediff)
file(RELATIVE_PATH imageio_relative ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/shadediff)
add_library(shadediff_imageio MODULE image/imageio/backend.cpp image/imageio/exr_info.cpp
            image/imageio/frame_read.cpp)
target_link_libraries(shadediff_imageio PRIVATE shadediff::core OpenImageIO::OpenImageIO
                      nlohmann_json::nlohmann_json $<BUILD_INTERFACE:shadediff::warnings>)
get_filename_component(imageio_build_dir ${PROJECT_BINARY_DIR}/bin/${imageio_relative} ABSOLUTE)
set_target_properties(shadediff_imageio PROPERTIES
    PREFIX "lib"
    LIBRARY_OUTPUT_DIRECTORY ${imageio_build_dir}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(shadediff_core PRIVATE
    SHADEDIFF_IMAGEIO_RELATIVE="${imageio_relative}/libshadediff_imageio.so"
    SHADEDIFF_IMAGEIO_INSTALLED="${CMAKE_INSTALL_FULL_LIBDIR}/shadediff/libshadediff_imageio.so")
install(TARGETS shadediff_imageio LIBRARY DESTINATION ${imageio_install_dir})

# Every executable that may read an image depends on the module being built.
function(shadediff_uses_imageio target)
    add_dependencies(${target} shadediff_imageio)
endfunction()
