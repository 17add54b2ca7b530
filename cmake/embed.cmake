# shadediff_embed_files(OUTPUT out.cpp NAMESPACE ns BASE dir FILES f1 f2 ...)
#
# Generates a C++ source that defines, in namespace NAMESPACE,
#   extern const EmbeddedFile kFiles[]; extern const size_t kFileCount;
# with each file's path relative to BASE and its bytes. Used for the built-in
# scenes (so the installed binary works from any folder) and the JSON schema.
function(shadediff_embed_files)
    cmake_parse_arguments(E "" "OUTPUT;NAMESPACE;BASE" "FILES" ${ARGN})
    add_custom_command(
        OUTPUT ${E_OUTPUT}
        COMMAND ${CMAKE_COMMAND} -DOUTPUT=${E_OUTPUT} -DNAMESPACE=${E_NAMESPACE}
                -DBASE=${E_BASE} "-DFILES=${E_FILES}"
                -P ${PROJECT_SOURCE_DIR}/cmake/embed_script.cmake
        DEPENDS ${E_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_script.cmake
        COMMENT "Embedding ${E_NAMESPACE} files"
        VERBATIM)
endfunction()
