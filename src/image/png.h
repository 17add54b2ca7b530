// PNG encoding of 8-bit pictures (compare's heatmaps, maps and side by side,
// writeFrame's PNG views), deflated on several threads. Internal to
// shadediff's modules (core and compare).
//
// libpng deflates one zlib stream on one thread, which made writing a
// 4096x4096 heatmap of noise most of a compare's serial time (issue 17). The
// rows are cut into strips of about 1 MiB, each strip is deflated on its own
// (raw deflate, ended by a sync flush, so the strips concatenate into one
// valid zlib stream; the Adler-32 checksums are combined), and each strip is
// written as its own IDAT chunk. The strips do not depend on the number of
// threads, so the bytes of the file do not either.
#pragma once

#include <cstdint>
#include <vector>

namespace shadediff {

struct PngOptions {
    int level = 1;    // zlib level, 0 (store) to 9
    int threads = 0;  // 0 = every hardware thread
};

// The PNG file of `pixels`: width x height, `channels` (1: grey, 3: RGB,
// 4: RGBA) 8-bit samples per pixel, rows top to bottom, tagged sRGB (sRGB,
// gAMA and cHRM chunks, as OIIO writes them). No row filter (PNG filter
// type 0): the pictures are flat or smooth, where filters gain nothing.
// Throws Error(BadInput) for an invalid size or channel count.
std::vector<unsigned char> encodePng(const std::uint8_t* pixels, int width, int height,
                                     int channels, const PngOptions& options = {});

}  // namespace shadediff
