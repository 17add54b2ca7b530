# The layering of docs/design.md ("Modules and data flow"), enforced by the build.
#
# Every module lives in a top-level folder (src = core, raytrace, raster,
# compare, pipeline, report, cli) and includes its headers as "folder/x.h".
# A target must see only the folders of the targets it links, so the project
# root is never an include path. Instead each target exports a folder of its
# own in the build tree that holds one link, named after its source folder:
#
#   build/include/raster/raster -> <source>/raster
#
# A file that includes "raytrace/raytracer.h" therefore compiles only in a
# target that links shadediff::raytrace; in raster it fails with "No such file
# or directory" (tests/layering: the probes that show it).
function(shadediff_export_folder target folder)
    set(root ${PROJECT_BINARY_DIR}/include/${folder})
    file(MAKE_DIRECTORY ${root})
    if(NOT EXISTS ${root}/${folder})
        file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
    endif()
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE")
        target_include_directories(${target} PRIVATE ${root})
    else()
        # Installed, the headers are include/shadediff/<folder>/ (cmake/install.cmake).
        target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${root}>
                                                    $<INSTALL_INTERFACE:include/shadediff>)
    endif()
endfunction()
