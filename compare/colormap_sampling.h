// The heatmaps' colour tables as OIIO makes them: ImageBufAlgo::color_map
// sampled at kColormapSize evenly spaced points of [0, 1], as 8-bit sRGB.
// Used at build time (compare/tools/colormaps_gen.cpp writes the tables
// compare/images.cpp uses, so drawing a heatmap never loads OIIO) and by the
// test that checks those tables against OIIO at run time. Header-only and
// outside the compare library: the library itself does not link OIIO for this.
#pragma once

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compare/colormaps.h"
#include "src/image/frame.h"

namespace shadediff::compare::colormap_sampling {

// OIIO's map `oiioName` (whose values are linear: sRGB-encoded here), or,
// with nullopt, Moreland's cool-warm knots (already sRGB). nullopt when OIIO
// fails.
inline std::optional<ColormapTable> sample(const char* oiioName) {
    OIIO::ImageBuf ramp(OIIO::ImageSpec(kColormapSize, 1, 1, OIIO::TypeFloat));
    for (int i = 0; i < kColormapSize; ++i) {
        const float t = float(i) / float(kColormapSize - 1);
        ramp.setpixel(i, 0, &t, 1);
    }
    OIIO::ImageBuf mapped;
    if (oiioName) {
        mapped = OIIO::ImageBufAlgo::color_map(ramp, 0, oiioName);
    } else {
        std::vector<float> knots;
        for (const auto& k : kCoolWarmKnots)
            for (float v : k) knots.push_back(v / 255.0f);
        mapped = OIIO::ImageBufAlgo::color_map(ramp, 0, int(kCoolWarmKnots.size()), 3, knots);
    }
    if (mapped.has_error() || mapped.nchannels() < 3) return std::nullopt;
    ColormapTable table;
    for (int i = 0; i < kColormapSize; ++i) {
        float rgb[3];
        mapped.getpixel(i, 0, rgb, 3);
        for (int c = 0; c < 3; ++c) table[i][c] = oiioName ? srgbByte(rgb[c]) : linearByte(rgb[c]);
    }
    return table;
}

}  // namespace shadediff::compare::colormap_sampling
