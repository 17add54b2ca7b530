// Hector Yee's perceptual metric (A Perceptual Metric for Production
// Testing, 2004) through OIIO's ImageBufAlgo::compare_Yee: what `idiff -p`
// and `shadediff compare --perceptual` count.
#pragma once

#include <cstdint>
#include <span>

#include "src/image/frame.h"

namespace shadediff::compare {

struct PerceptualOptions {
    // compare_Yee's free parameters, at idiff's values (OIIO's defaults).
    float luminance = 100.0f;   // adaptation luminance of the room, cd/m^2
    float fieldOfView = 45.0f;  // of the display, degrees
    // Empty, or one byte per pixel, 0 = not compared: those pixels of the
    // test are given the reference's values before the metric runs (the
    // metric looks at neighbourhoods, so it cannot skip pixels), so they
    // cannot fail.
    std::span<const std::uint8_t> mask;
    int threads = 0;  // 0: all cores
};

struct PerceptualResult {
    std::uint64_t failures = 0;  // pixels the metric finds visibly different
    double percent = 0;          // 100 * failures / compared pixels
    double maxError = 0;         // compare_Yee's largest error
    int maxX = 0, maxY = 0;      // where
};

// The metric on R G B (alpha is not looked at, as in idiff -p) of two frames
// of the same size. Throws Error(SizeMismatch) when the sizes differ,
// Error(RenderFailure) "compare: perceptual metric: ..." when OIIO fails.
PerceptualResult perceptualCompare(const Frame& ref, const Frame& test,
                                   const PerceptualOptions& options = {});

}  // namespace shadediff::compare
