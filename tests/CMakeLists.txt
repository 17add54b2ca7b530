find_package(GTest REQUIRED)
include(GoogleTest)

# One test program; each tests/*_test.cpp holds the tests of one module part.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(shadediff_tests ${test_sources})
shadediff_export_folder(shadediff_tests tests)
target_link_libraries(shadediff_tests PRIVATE shadediff::core shadediff::raytrace shadediff::raster
                      shadediff::compare shadediff::report shadediff::warnings
                      GTest::gtest GTest::gtest_main OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
target_include_directories(shadediff_tests SYSTEM PRIVATE ${VALIJSON_INCLUDE_DIR})
target_compile_definitions(shadediff_tests PRIVATE
    SHADEDIFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHADEDIFF_MODELS_DIR="${PROJECT_SOURCE_DIR}/../shared/models"
    SHADEDIFF_CLI="$<TARGET_FILE:shadediff>")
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
    file(WRITE ${sanitizer_environment_script}
         "set_tests_properties(\${shadediff_tests_TESTS} PROPERTIES ENVIRONMENT\n"
         "    [==[${SHADEDIFF_SANITIZER_ENVIRONMENT}]==])\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${sanitizer_environment_script})
endif()
