find_package(GTest REQUIRED)
include(GoogleTest)

# One test program; each tests/*_test.cpp holds the tests of one module part.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(shadediff_tests ${test_sources})
shadediff_uses_imageio(shadediff_tests)
shadediff_export_folder(shadediff_tests tests)
target_link_libraries(shadediff_tests PRIVATE shadediff::core shadediff::raytrace shadediff::raster
                      shadediff::compare shadediff::pipeline shadediff::report shadediff::warnings
                      GTest::gtest GTest::gtest_main OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json
                      PkgConfig::HTTPLIB)
target_include_directories(shadediff_tests SYSTEM PRIVATE ${VALIJSON_INCLUDE_DIR})
target_compile_definitions(shadediff_tests PRIVATE
    SHADEDIFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHADEDIFF_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
    SHADEDIFF_CLI="$<TARGET_FILE:shadediff>"
    SHADEDIFF_IMAGEIO_BUILT="$<TARGET_FILE:shadediff_imageio>"
    $<$<BOOL:${SHADEDIFF_SANITIZE}>:SHADEDIFF_SANITIZED=1>)
add_dependencies(shadediff_tests shadediff)
# A test that calls GTEST_SKIP (no GL context on the machine) is reported by
# ctest as skipped, never as passed.
gtest_discover_tests(shadediff_tests DISCOVERY_TIMEOUT 60
                     WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# Sanitized builds (cmake/sanitize.cmake): every discovered test runs with the
# sanitizers' options. gtest_discover_tests flattens list-valued PROPERTIES, so
# the ENVIRONMENT list is set by a script ctest includes after the discovered
# tests (the list of their names is shadediff_tests_TESTS).
if(SHADEDIFF_SANITIZE)
    set(sanitizer_environment_script ${CMAKE_CURRENT_BINARY_DIR}/sanitizer_environment.cmake)
    # Sweep.ReusesTheCachedReference... runs `shadediff sweep` with cached
    # references, a process that has the image I/O module (OIIO) loaded beside
    # Embree, llvmpipe and librsvg: at its exit LeakSanitizer's tracer crashes
    # (SIGSEGV) while it scans the threads' TLS (glibc 2.36, GCC 12's LSan),
    # before it reports anything; without TLS as roots it reports fontconfig's
    # and the loader's TLS-held caches. That one process runs without the leak
    # check (ASan's other checks stay on); the sweep's code is leak-checked by
    # the other sweep tests, in process and as a command without the cache.
    string(REPLACE "detect_leaks=1" "detect_leaks=0" no_leak_check_environment
                   "${SHADEDIFF_SANITIZER_ENVIRONMENT}")
    file(WRITE ${sanitizer_environment_script}
         "set_tests_properties(\${shadediff_tests_TESTS} PROPERTIES ENVIRONMENT\n"
         "    [==[${SHADEDIFF_SANITIZER_ENVIRONMENT}]==])\n"
         "set_tests_properties(Sweep.ReusesTheCachedReferenceAndAnUnmetTargetIsExit2\n"
         "    PROPERTIES ENVIRONMENT [==[${no_leak_check_environment}]==])\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${sanitizer_environment_script})
endif()

# Layering (docs/design.md, cmake/layering.cmake). Each probe is one include,
# compiled with the include path of one target alone (EXCLUDE_FROM_ALL: built
# only by its test). A wrong include must fail with "No such file"; the
# control (raster including core) must compile. And every include in the
# module folders is checked against the allowed folders.
set(layering_targets_core shadediff_core)
set(layering_targets_raster shadediff_raster)
set(layering_targets_raytrace shadediff_raytrace)
set(layering_targets_compare shadediff_compare)
set(layering_targets_pipeline shadediff_pipeline)
set(layering_targets_report shadediff_report)
foreach(probe raster_includes_raytrace raytrace_includes_raster compare_includes_raster
              compare_includes_raytrace core_includes_compare core_includes_pipeline
              pipeline_includes_report report_includes_serve raster_includes_core)
    string(REGEX MATCH "^[a-z]+" module ${probe})
    add_library(layering_probe_${probe} OBJECT EXCLUDE_FROM_ALL layering/probe_${probe}.cpp)
    target_include_directories(layering_probe_${probe} PRIVATE
        $<TARGET_PROPERTY:${layering_targets_${module}},INTERFACE_INCLUDE_DIRECTORIES>)
    add_test(NAME layering.${probe}
             COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}
                     --target layering_probe_${probe})
    if(probe STREQUAL "raster_includes_core")
        continue()  # the control: must build (exit 0)
    endif()
    file(STRINGS layering/probe_${probe}.cpp include REGEX "^#include")
    string(REGEX REPLACE "^#include \"(.*)\"$" "\\1" header "${include}")
    set_tests_properties(layering.${probe} PROPERTIES
        PASS_REGULAR_EXPRESSION "${header}: No such file or directory")
endforeach()
add_test(NAME layering.sources
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_includes.cmake)

# The shipped suite (scenes/suite.json, docs/suite.md) as CI runs it: two
# shards, then their merge (which exits with the whole suite's code). The
# merged suite.json, junit.xml and index.html stay in suite-shipped/merged.
set(suite_shipped_dir ${CMAKE_CURRENT_BINARY_DIR}/suite-shipped)
foreach(shard 1 2)
    add_test(NAME suite.shipped.shard${shard}
             COMMAND ${CMAKE_COMMAND} -E env LP_NUM_THREADS=1
                     $<TARGET_FILE:shadediff> suite ${PROJECT_SOURCE_DIR}/scenes/suite.json
                     --shard ${shard}/2 --threads 1 -o ${suite_shipped_dir}/shard-${shard})
    set_tests_properties(suite.shipped.shard${shard} PROPERTIES FIXTURES_SETUP suite_shipped
                         TIMEOUT 1200)
endforeach()
add_test(NAME suite.shipped.merge
         COMMAND $<TARGET_FILE:shadediff> suite merge ${suite_shipped_dir}/shard-1
                 ${suite_shipped_dir}/shard-2 -o ${suite_shipped_dir}/merged)
set_tests_properties(suite.shipped.merge PROPERTIES FIXTURES_REQUIRED suite_shipped)
if(SHADEDIFF_SANITIZE)
    set_tests_properties(suite.shipped.shard1 suite.shipped.shard2 suite.shipped.merge
                         PROPERTIES ENVIRONMENT "${SHADEDIFF_SANITIZER_ENVIRONMENT}")
endif()
# Packaging (cmake/install.cmake): install into the build tree, then a
# separate project finds and links shadediff::compare (tests/package). Not in
# a sanitizer build: its installed libraries carry ASan + UBSan calls that a
# consumer built without the same flags cannot link; the plain build tests
# the package.
if(NOT SHADEDIFF_SANITIZE)
    add_test(NAME package_consumer
             COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                     -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run.cmake)
    set_tests_properties(package_consumer PROPERTIES TIMEOUT 300)
    add_test(NAME package_deb
             COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DVERSION=${PROJECT_VERSION}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/package/deb.cmake)
    set_tests_properties(package_deb PROPERTIES TIMEOUT 300)
endif()
# scripts/demo and scripts/gallery run the binary scripts/paths.sh names: it
# must be the one this build makes (the demo broke when cli/ moved).
add_test(NAME scripts_find_the_binary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts_paths.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_BINARY_DIR} $<TARGET_FILE:shadediff>)
add_test(NAME bash_completion
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/completion_test.sh
                 $<TARGET_FILE:shadediff> ${PROJECT_SOURCE_DIR}/cli/completion.bash)

# The repository stands alone (nothing refers to the folder beside it), the README stays
# short, the docs' relative links resolve, and cli/ stays thin: its functions short, its
# lines at most 1,200.
foreach(check alone readme links cli cli_lines)
    add_test(NAME repository.${check}
             COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCHECK=${check}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/repository_check.cmake)
endforeach()

# The explore page in Debian's Chromium, driven by puppeteer-core (npm,
# installed into tests/browser/node_modules by scripts/setup); skipped (77)
# where it is not installed. Not under the sanitizers: it tests the page.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE AND NOT SHADEDIFF_SANITIZE)
    add_test(NAME Browser.Explore
             COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/explore.mjs
                     $<TARGET_FILE:shadediff>)
    set_tests_properties(Browser.Explore PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The job-array recipes on a real Slurm cluster (tests/slurm, docs/scale.md):
# label `slurm`, one at a time (one node). scripts/test runs the plain pass
# inside scripts/slurm-cluster, which sets SLURM_CONF; without a cluster they
# skip. Not in a sanitizer build: the cluster runs in the plain pass only.
if(NOT SHADEDIFF_SANITIZE)
    add_executable(shadediff_slurm_tests slurm/slurm_test.cpp)
    target_link_libraries(shadediff_slurm_tests PRIVATE shadediff::pipeline shadediff::warnings
                          GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
    shadediff_export_folder(shadediff_slurm_tests tests)
    target_compile_definitions(shadediff_slurm_tests PRIVATE
        SHADEDIFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SHADEDIFF_CLI="$<TARGET_FILE:shadediff>")
    add_dependencies(shadediff_slurm_tests shadediff)
    gtest_discover_tests(shadediff_slurm_tests TEST_PREFIX "slurm." DISCOVERY_TIMEOUT 60
                         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                         PROPERTIES LABELS slurm RESOURCE_LOCK slurm_cluster TIMEOUT 600
                                    SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
endif()
