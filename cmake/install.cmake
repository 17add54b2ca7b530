# `cmake --install`: the shadediff binary, the core and compare libraries
# with their headers, an exported CMake package (find_package(shadediff),
# then shadediff::core / shadediff::compare), a man page made by help2man
# from the CLI's own --help, and bash completion. tests/package builds a
# consumer against an install into the build tree.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SHADEDIFF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/shadediff)

install(TARGETS shadediff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(shadediff_core PROPERTIES EXPORT_NAME core)
set_target_properties(shadediff_compare PROPERTIES EXPORT_NAME compare)
install(TARGETS shadediff_core shadediff_compare EXPORT shadediffTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Headers keep their folder, as the code includes them: "src/image/frame.h".
foreach(folder src compare)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/
            DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/shadediff/${folder}
            FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT shadediffTargets NAMESPACE shadediff:: DESTINATION ${SHADEDIFF_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/shadediffConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/shadediffConfig.cmake
                              INSTALL_DESTINATION ${SHADEDIFF_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/shadediffConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/shadediffConfig.cmake
              ${PROJECT_BINARY_DIR}/shadediffConfigVersion.cmake
        DESTINATION ${SHADEDIFF_CMAKE_DIR})

# The man page, from `shadediff --help` and `--version` (Debian help2man).
find_program(HELP2MAN help2man)
if(HELP2MAN)
    set(man_page ${PROJECT_BINARY_DIR}/shadediff.1)
    add_custom_command(
        OUTPUT ${man_page}
        COMMAND ${HELP2MAN} --no-info --no-discard-stderr --section 1
                --name "render a scene by ray casting and rasterization and show where they differ"
                --output ${man_page} $<TARGET_FILE:shadediff>
        DEPENDS shadediff
        COMMENT "Generating the man page (help2man)"
        VERBATIM)
    add_custom_target(shadediff_man ALL DEPENDS ${man_page})
    install(FILES ${man_page} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
    message(WARNING "help2man not found (scripts/setup installs it): no man page")
endif()

install(FILES ${PROJECT_SOURCE_DIR}/cli/completion.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME shadediff)

# A Debian package from the plain build: `cpack -G DEB` in the build folder
# makes shadediff_VERSION_amd64.deb with everything above under /usr, the
# licence as the Debian copyright file, and Depends from dpkg-shlibdeps
# (dpkg-dev, installed by scripts/setup). ctest's package_deb builds it,
# unpacks it with dpkg -x and runs `shadediff run teapot` from that tree.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME shadediff)
set(CPACK_PACKAGE_VENDOR "the shadediff authors")
set(CPACK_PACKAGE_CONTACT "the shadediff authors <shadediff@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "render a scene by ray casting and rasterization and show where they differ")
set(CPACK_PACKAGE_DESCRIPTION
    "shadediff renders one 3D scene two ways, a reference by Embree ray casting and OpenGL
 rasterization, with the same local illumination model, and shows per pixel where and
 why the two differ: regions by surface, attribution, heatmaps, JSON and an HTML report.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # shadediff_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
