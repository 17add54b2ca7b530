// RASTER_OR_SKIP: renders with the rasterizer, or skips the test when this
// machine cannot make a GL context at all (ctest reports it as skipped, never
// as passed). Shared by tests/raster_test.cpp and tests/extremes_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "raster/rasterizer.h"
#include "src/image/frame.h"
#include "src/util/error.h"

#define RASTER_OR_SKIP(frame, scene, options)                                 \
    Frame frame;                                                              \
    try {                                                                     \
        frame = raster::render(scene, options);                               \
    } catch (const Error& e) {                                                \
        if (std::string(e.what()).find("cannot create") != std::string::npos) \
            GTEST_SKIP() << "no GL context on this machine: " << e.what();    \
        throw;                                                                \
    }
