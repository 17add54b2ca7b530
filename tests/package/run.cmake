# ctest's package test: `cmake --install` the build into a staging prefix in
# the build tree, check what was installed, then configure, build and run
# tests/package/consumer against it with find_package(shadediff).
# -DBUILD_DIR=<the build> -DSOURCE_DIR=<the project>
set(prefix ${BUILD_DIR}/package-staging)
set(consumer ${BUILD_DIR}/package-consumer)
file(REMOVE_RECURSE ${prefix} ${consumer})

function(run)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
    endif()
    set(run_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/shadediff lib/libshadediff_core.a lib/libshadediff_compare.a
          lib/shadediff/libshadediff_imageio.so
          include/shadediff/src/image/frame.h include/shadediff/compare/compare.h
          lib/cmake/shadediff/shadediffConfig.cmake lib/cmake/shadediff/shadediffTargets.cmake
          share/man/man1/shadediff.1 share/bash-completion/completions/shadediff)
    if(NOT EXISTS ${prefix}/${f})
        message(FATAL_ERROR "not installed: ${f}")
    endif()
endforeach()

# The man page is the CLI's help: it lists the subcommands.
file(READ ${prefix}/share/man/man1/shadediff.1 man)
foreach(word compare render scenes)
    if(NOT man MATCHES "${word}")
        message(FATAL_ERROR "the man page does not mention ${word}")
    endif()
endforeach()

# The installed binary runs and reports the project's version.
run(${prefix}/bin/shadediff --version)
if(NOT run_output MATCHES "^shadediff ${VERSION}")
    message(FATAL_ERROR "--version printed \"${run_output}\", expected shadediff ${VERSION}")
endif()

# The installed binary finds its installed image I/O module (src/image/imageio.h):
# it writes a PNG without it, then reads it back with it.
file(MAKE_DIRECTORY ${consumer})
run(${prefix}/bin/shadediff render builtin:teapot.json --size 16x12 -o ${consumer}/t.png)
run(${prefix}/bin/shadediff compare ${consumer}/t.png ${consumer}/t.png)
if(NOT run_output MATCHES "PASS")
    message(FATAL_ERROR "the installed compare printed \"${run_output}\"")
endif()

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/consumer -B ${consumer}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run(${CMAKE_COMMAND} --build ${consumer})
run(${consumer}/consumer)
if(NOT run_output STREQUAL "pixels 8 over_fail 1 max 0.5 verdict fail\n")
    message(FATAL_ERROR "the consumer printed \"${run_output}\"")
endif()
message(STATUS "package: installed, found and linked from ${consumer}")
