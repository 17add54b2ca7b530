# A project of its own that uses an installed shadediff: what
# tests/package/run.cmake configures and builds against a staging prefix.
cmake_minimum_required(VERSION 3.25)
project(shadediff_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(shadediff 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE shadediff::compare)
