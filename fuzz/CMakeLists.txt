# Fuzz targets (docs/testing.md). Each fuzz_NAME.cpp defines
# LLVMFuzzerTestOneInput for one input format (scene JSON, OBJ + MTL,
# models, images, bindings files, explore's request bodies); fuzz/corpus/NAME holds its
# seeds and tests/fuzz-regressions/NAME the inputs that once found a bug.
#
# - SHADEDIFF_FUZZ (clang, build-fuzz): fuzz_NAME, linked with libFuzzer;
#   scripts/fuzz runs each for a bounded time.
# - Every other build with tests: fuzz_NAME_replay, the same code with
#   replay_main.cpp, and a ctest test fuzz.NAME that feeds it the seeds and
#   the regressions (with gcc, and under ASan + UBSan in build-asan).
set(fuzz_targets scene obj model image bindings explore)
set(fuzz_scene_libraries shadediff::core)
set(fuzz_obj_libraries shadediff::core)
set(fuzz_model_libraries shadediff::core)
set(fuzz_image_libraries shadediff::compare)
set(fuzz_bindings_libraries shadediff::pipeline)
set(fuzz_explore_libraries shadediff::report)

foreach(name ${fuzz_targets})
    if(SHADEDIFF_FUZZ)
        add_executable(fuzz_${name} fuzz_${name}.cpp)
        target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        set(target fuzz_${name})
    elseif(SHADEDIFF_BUILD_TESTS)
        add_executable(fuzz_${name}_replay fuzz_${name}.cpp replay_main.cpp)
        set(target fuzz_${name}_replay)
        add_test(NAME fuzz.${name}
                 COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                         ${PROJECT_SOURCE_DIR}/tests/fuzz-regressions/${name})
        if(SHADEDIFF_SANITIZE)
            set_tests_properties(fuzz.${name} PROPERTIES
                                 ENVIRONMENT "${SHADEDIFF_SANITIZER_ENVIRONMENT}")
        endif()
    else()
        continue()
    endif()
    target_link_libraries(${target} PRIVATE ${fuzz_${name}_libraries} shadediff::warnings)
    shadediff_export_folder(${target} fuzz)
    shadediff_uses_imageio(${target})
endforeach()
