// The difference of two frames as a float image at the input's size, for
// other tools (tev, Nuke, oiiotool): `compare --diff` and idiff's `-o`.
#pragma once

#include <span>
#include <string>

#include "src/image/frame.h"

namespace shadediff::compare {

struct DifferenceImageOptions {
    // true: |test - ref| per channel (compare --diff, idiff -o -abs);
    // false: ref - test, signed, as idiff -o writes it (its first image
    // minus its second).
    bool absolute = true;
    float scale = 1.0f;  // every value is multiplied by it (idiff -scale)
    // The channels written: 3 (R G B) or 4 (R G B A).
    int channels = 4;
    // Adds a channel "Y": the luminance difference |Y(test) - Y(ref)|
    // (absolute) or Y(ref) - Y(test), times scale, Rec. 709 weights.
    bool luminance = true;
    // Empty, or one byte per pixel: where 0, every channel is written as 0.
    std::span<const std::uint8_t> mask;
};

// Writes the difference by extension: .exr (float32, zip; channels R G B
// [A] [Y]), .tif/.tiff (float32), or any format OIIO writes (converted by
// OIIO to what the format holds, as idiff does), through writeOutput
// (src/util/files.h). Throws Error(SizeMismatch) when the sizes differ,
// Error(Usage) for an unknown extension, Error(BadInput) "cannot write
// PATH: reason".
void writeDifferenceImage(const Frame& ref, const Frame& test,
                          const DifferenceImageOptions& options, const std::string& path);

// Throws what writeDifferenceImage would for the path, before any work.
void checkDifferenceImagePath(const std::string& path);

}  // namespace shadediff::compare
