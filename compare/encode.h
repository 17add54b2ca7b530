// Image encoding shared by compare's image writers (images.cpp,
// diff_image.cpp): internal to the compare module.
#pragma once

#include <string>

#include "src/imageio.h"

namespace shadediff::compare {

// Encodes `request` in memory through OIIO (the image I/O module,
// src/imageio.h), then writes the bytes to `path` through writeOutput
// (through links, into devices, `-` is stdout; a regular file is replaced
// atomically), so no half-written file is left. Throws Error(BadInput)
// naming `path` when encoding fails.
void encodeAndWrite(const std::string& path, const imageio::EncodeRequest& request);

}  // namespace shadediff::compare
