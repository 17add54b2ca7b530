# Third-party libraries, all from Debian packages (scripts/setup installs them).

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(OpenImageIO REQUIRED)
# EXR files are written with OpenEXR itself (src/image/frame_exr.cpp): each channel
# read straight from a frame's planes, with no interleaved copy.
find_package(OpenEXR CONFIG REQUIRED)
# PLY, STL and glTF models (src/mesh/model_loader.cpp); Debian's libassimp-dev.
find_package(assimp REQUIRED)
# CLI11 through the CMake package Debian ships (/usr/share/cmake/CLI11):
# CLI11::CLI11. valijson's (/usr/share/cmake/valijson) is not used: its target
# defines VALIJSON_USE_EXCEPTIONS=1, which changes how the scene validator
# reports errors; the header path below keeps valijson's default.
find_package(CLI11 CONFIG REQUIRED)

# OIIO 2.4's exported target lists /usr/include/opencv4, which Debian does not
# ship unless OpenCV is installed: point it at /usr/include only.
foreach(_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
    if(TARGET ${_oiio_target})
        set_target_properties(${_oiio_target} PROPERTIES
            INTERFACE_INCLUDE_DIRECTORIES "/usr/include"
            INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "")
    endif()
endforeach()

# Header-only libraries without (usable) CMake configs.
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
find_path(KAINJOW_INCLUDE_DIR kainjow/mustache.hpp REQUIRED)

# librsvg renders the plots' SVG to PNG (src/plot.cpp).
find_package(PkgConfig REQUIRED)
# The rasterizer's headless GL (raster/): Mesa's OSMesa and libglvnd's EGL.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# pangocairo and fontconfig: only to release their caches at exit under
# AddressSanitizer (src/plot.cpp).
pkg_check_modules(RSVG REQUIRED IMPORTED_TARGET librsvg-2.0 cairo pangocairo fontconfig)

# FFmpeg's libraries encode and decode the animations' videos (report/video.cpp).
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libswscale libavutil)

# cpp-httplib: the local web server of `shadediff explore` (serve/explore_server.cpp).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# MurmurHash3 (x86, 32-bit) for the Cryptomatte ids in EXR files
# (src/image/cryptomatte.cpp): the hash the Cryptomatte specification names.
pkg_check_modules(MURMURHASH REQUIRED IMPORTED_TARGET libmurmurhash)
