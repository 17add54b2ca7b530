cmake_minimum_required(VERSION 3.25)
project(shadediff VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SHADEDIFF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHADEDIFF_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The Python module (python/, docs/python.md); not in sanitizer builds: an
# ASan-instrumented extension does not load into an uninstrumented python3
# (nor in fuzzing builds).
if(SHADEDIFF_SANITIZE OR SHADEDIFF_FUZZ)
    option(SHADEDIFF_BUILD_PYTHON "Build the Python module (import shadediff)" OFF)
else()
    option(SHADEDIFF_BUILD_PYTHON "Build the Python module (import shadediff)" ON)
endif()

# One INTERFACE target carries the warning flags for every module.
add_library(shadediff_warnings INTERFACE)
add_library(shadediff::warnings ALIAS shadediff_warnings)
target_compile_options(shadediff_warnings INTERFACE -Wall -Wextra)
# GCC 12's -Wrestrict fires inside libstdc++'s own std::string concatenation
# (GCC bug 105329, a false positive); it is not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(shadediff_warnings INTERFACE -Wno-restrict)
endif()

include(cmake/dependencies.cmake)
include(cmake/sanitize.cmake)
include(cmake/embed.cmake)
include(cmake/layering.cmake)

add_subdirectory(src)
add_subdirectory(raytrace)
add_subdirectory(raster)
add_subdirectory(compare)
add_subdirectory(pipeline)
add_subdirectory(report)
add_subdirectory(serve)
add_subdirectory(cli)
if(SHADEDIFF_BUILD_PYTHON)
    add_subdirectory(python)
endif()
include(cmake/install.cmake)

if(SHADEDIFF_BUILD_BENCH)
    add_subdirectory(bench)
endif()

if(SHADEDIFF_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
