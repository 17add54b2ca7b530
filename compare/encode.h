// Image encoding shared by compare's image writers (images.cpp,
// diff_image.cpp): internal to the compare module.
#pragma once

#include <OpenImageIO/imageio.h>

#include <string>

namespace shadediff::compare {

// Encodes `pixels` (laid out as `spec` says: size, channels, spec.format) as
// OIIO's format `oiioFormat` in memory, then writes the bytes to `path`
// through writeOutput (through links, into devices, `-` is stdout; a regular
// file is replaced atomically), so no half-written file is left. `extension`
// (".png") names the in-memory file for the encoder. Throws Error(BadInput)
// naming `path` when encoding fails.
void encodeAndWrite(const std::string& path, const std::string& oiioFormat,
                    const std::string& extension, const OIIO::ImageSpec& spec, const void* pixels);

}  // namespace shadediff::compare
