# The Python module (docs/python.md): `import shadediff`, a pybind11
# extension over the same library targets the CLI uses, built for Debian's
# interpreter (/usr/bin/python3: Debian's numpy and pytest import there).
#
# Build tree: build/python/shadediff/ is the package (PYTHONPATH=build/python).
# Installed: the package into the interpreter's site folder under the
# install prefix (SHADEDIFF_PYTHON_INSTALL_DIR), with its own copy of the
# image I/O module beside the extension, where the extension looks first.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_Development.Module_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 CONFIG QUIET)
endif()
if(NOT Python3_Development.Module_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR
        "The Python module (import shadediff) needs pybind11 and the Python headers for "
        "${Python3_EXECUTABLE}: python3-dev found: ${Python3_Development.Module_FOUND}, "
        "pybind11-dev found: ${pybind11_FOUND}. Run scripts/setup (it installs pybind11-dev "
        "python3-dev python3-numpy python3-pytest), or configure with "
        "-DSHADEDIFF_BUILD_PYTHON=OFF to build without it.")
endif()

# The interpreter, for bench/python_bench.
set(SHADEDIFF_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the module's interpreter")

# The libraries the extension links are static: built position-independent
# so that they link into a shared object (core already is, for the image
# I/O module).
set_target_properties(shadediff_raytrace shadediff_raster shadediff_compare shadediff_pipeline
                      shadediff_report PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(package_dir ${PROJECT_BINARY_DIR}/python/shadediff)
# Scene.check() is `shadediff check --json`, the same code (report/scene_json.h).
pybind11_add_module(shadediff_python MODULE NO_EXTRAS binding/module.cpp binding/frame.cpp
                    binding/scene.cpp binding/compare.cpp binding/jobs.cpp)
shadediff_export_folder(shadediff_python python)
shadediff_uses_imageio(shadediff_python)
target_link_libraries(shadediff_python PRIVATE shadediff::core shadediff::raytrace
                      shadediff::raster shadediff::compare shadediff::pipeline shadediff::report
                      shadediff::warnings nlohmann_json::nlohmann_json)
set_target_properties(shadediff_python PROPERTIES
    OUTPUT_NAME _shadediff
    LIBRARY_OUTPUT_DIRECTORY ${package_dir})
# The package's Python files, and the image I/O module beside the extension.
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shadediff/*.py)
foreach(source ${python_sources})
    get_filename_component(name ${source} NAME)
    configure_file(${source} ${package_dir}/${name} COPYONLY)
endforeach()
add_custom_command(TARGET shadediff_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:shadediff_imageio> ${package_dir}/
    VERBATIM)

# Debian's interpreter reads /usr/lib/python3/dist-packages for the /usr
# prefix and PREFIX/lib/python3.X/dist-packages for /usr/local. The prefix is
# the one of the install itself (cpack installs the .deb's tree under a
# staging folder ending in /usr), so the folder is chosen at install time;
# SHADEDIFF_PYTHON_INSTALL_DIR, when set, fixes it.
set(python_versioned_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
if(CMAKE_INSTALL_PREFIX MATCHES "/usr$")
    set(python_site lib/python3/dist-packages)
else()
    set(python_site ${python_versioned_site})
endif()
set(SHADEDIFF_PYTHON_INSTALL_DIR "" CACHE STRING
    "Where cmake --install puts the shadediff package, relative to the prefix (empty: by prefix)")
if(SHADEDIFF_PYTHON_INSTALL_DIR)
    set(python_site ${SHADEDIFF_PYTHON_INSTALL_DIR})
endif()
install(CODE "
    set(site \"${SHADEDIFF_PYTHON_INSTALL_DIR}\")
    if(NOT site)
        if(CMAKE_INSTALL_PREFIX MATCHES \"/usr$\")
            set(site lib/python3/dist-packages)
        else()
            set(site ${python_versioned_site})
        endif()
    endif()
    if(NOT IS_ABSOLUTE \"\${site}\")
        set(site \"\${CMAKE_INSTALL_PREFIX}/\${site}\")
    endif()
    file(INSTALL DESTINATION \"\${site}/shadediff\" TYPE SHARED_LIBRARY FILES
         \"$<TARGET_FILE:shadediff_python>\" \"$<TARGET_FILE:shadediff_imageio>\")
    file(INSTALL DESTINATION \"\${site}/shadediff\" TYPE FILE FILES ${python_sources})
")

# The tests: pytest under the same interpreter (Debian python3-pytest), with
# the CLI of the same build for the documents the module must equal. Not in
# sanitizer builds (the module is not built there).
if(SHADEDIFF_BUILD_TESTS)
    enable_testing()  # this folder is added before the top level enables ctest
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                    RESULT_VARIABLE python_test_modules OUTPUT_QUIET ERROR_QUIET)
    if(NOT python_test_modules EQUAL 0)
        message(FATAL_ERROR
            "The Python module's tests need numpy and pytest for ${Python3_EXECUTABLE} "
            "(Debian python3-numpy python3-pytest; scripts/setup installs them), or configure "
            "with -DSHADEDIFF_BUILD_PYTHON=OFF.")
    endif()
    add_test(NAME python_module
             COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                     SHADEDIFF_CLI=$<TARGET_FILE:shadediff> LP_NUM_THREADS=2
                     SHADEDIFF_BUILD_DIR=${PROJECT_BINARY_DIR}
                     SHADEDIFF_PYTHON_SITE=${python_site}
                     ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_module PROPERTIES TIMEOUT 600)
endif()

# The notebooks (docs/notebooks/): executed from a fresh kernel and rendered
# to HTML with their outputs in build/docs/notebooks/, so that they cannot
# rot (Debian jupyter-nbconvert, python3-ipykernel, python3-matplotlib).
if(SHADEDIFF_BUILD_TESTS)
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import nbconvert, ipykernel, matplotlib"
                    RESULT_VARIABLE notebook_modules OUTPUT_QUIET ERROR_QUIET)
    if(NOT notebook_modules EQUAL 0)
        message(FATAL_ERROR
            "The notebooks' tests need nbconvert, ipykernel and matplotlib for "
            "${Python3_EXECUTABLE} (Debian jupyter-nbconvert python3-ipykernel "
            "python3-matplotlib; scripts/setup installs them), or configure with "
            "-DSHADEDIFF_BUILD_PYTHON=OFF.")
    endif()
    file(GLOB notebooks CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/notebooks/*.ipynb)
    foreach(notebook ${notebooks})
        get_filename_component(name ${notebook} NAME_WE)
        add_test(NAME notebook_${name}
                 COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python
                         LP_NUM_THREADS=2
                         ${Python3_EXECUTABLE} -m nbconvert --to html --execute
                         --ExecutePreprocessor.timeout=300
                         --output-dir ${PROJECT_BINARY_DIR}/docs/notebooks ${notebook}
                 WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}/docs/notebooks)
        set_tests_properties(notebook_${name} PROPERTIES TIMEOUT 600)
    endforeach()
endif()
