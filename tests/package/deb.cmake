# ctest package_deb: the .deb from the plain build, unpacked with dpkg -x,
# runs the main job; its control file names the shared libraries it needs.
#   cmake -DBUILD_DIR=... -DVERSION=... -P deb.cmake
cmake_minimum_required(VERSION 3.20)
set(work ${BUILD_DIR}/package-deb)
file(REMOVE_RECURSE ${work})
file(MAKE_DIRECTORY ${work})
execute_process(COMMAND cpack -G DEB -B ${work} --config ${BUILD_DIR}/CPackConfig.cmake
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cpack failed (${rc}):\n${out}")
endif()
execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE arch
                OUTPUT_STRIP_TRAILING_WHITESPACE)
set(deb ${work}/shadediff_${VERSION}_${arch}.deb)
if(NOT EXISTS ${deb})
    file(GLOB made ${work}/*.deb)
    message(FATAL_ERROR "no ${deb}; cpack made: ${made}")
endif()
execute_process(COMMAND dpkg-deb --field ${deb} Depends OUTPUT_VARIABLE depends
                OUTPUT_STRIP_TRAILING_WHITESPACE)
foreach(lib libembree3 libtbb libosmesa6 libopenexr)
    if(NOT depends MATCHES "${lib}")
        message(FATAL_ERROR "Depends does not name ${lib}: ${depends}")
    endif()
endforeach()
execute_process(COMMAND dpkg -x ${deb} ${work}/root RESULT_VARIABLE rc)
foreach(f usr/bin/shadediff usr/share/doc/shadediff/copyright usr/share/man/man1/shadediff.1
          usr/share/bash-completion/completions/shadediff)
    if(NOT EXISTS ${work}/root/${f})
        message(FATAL_ERROR "the package lacks /${f}")
    endif()
endforeach()
file(GLOB_RECURSE module ${work}/root/usr/lib*/libshadediff_imageio.so)
if(NOT module)
    message(FATAL_ERROR "the package lacks libshadediff_imageio.so")
endif()
execute_process(COMMAND ${work}/root/usr/bin/shadediff run teapot -o ${work}/run
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT EXISTS ${work}/run/report.html)
    message(FATAL_ERROR "shadediff run teapot from the unpacked package: exit ${rc}\n${out}")
endif()
# PNG output goes through the image I/O module the package carries.
execute_process(COMMAND ${work}/root/usr/bin/shadediff compare ${work}/run/reference.png
                        ${work}/run/reference.png RESULT_VARIABLE rc OUTPUT_VARIABLE out
                        ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "compare of two PNGs from the unpacked package: exit ${rc}\n${out}")
endif()
# The Python module, where Debian's python3 reads packages for /usr.
file(GLOB extension ${work}/root/usr/lib/python3/dist-packages/shadediff/_shadediff*.so)
if(NOT extension)
    message(FATAL_ERROR "the package lacks the Python module in /usr/lib/python3/dist-packages")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env
                        PYTHONPATH=${work}/root/usr/lib/python3/dist-packages /usr/bin/python3 -c
                        "import shadediff; print(shadediff.render('teapot', size=(16, 12)).colour.shape)"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "12, 16, 4")
    message(FATAL_ERROR "import shadediff from the unpacked package: exit ${rc}\n${out}")
endif()
message(STATUS "${deb}: Depends: ${depends}")
file(REMOVE_RECURSE ${work}/root ${work}/run ${work}/_CPack_Packages)
