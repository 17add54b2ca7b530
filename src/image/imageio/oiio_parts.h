// The image I/O module's own pieces (src/image/imageio.h), built into
// libshadediff_imageio.so with OIIO:
//   backend.cpp     the table: encode, canWrite, header, yee, resize
//   frame_read.cpp  readFrame: open, map channels, decode (three paths)
//   exr_info.cpp    the attributes frame_exr.cpp writes, read back
#pragma once

#include <OpenImageIO/imageio.h>

#include <string>
#include <vector>

#include "src/image/frame.h"
#include "src/image/frame_parts.h"

namespace shadediff::frame_detail {

// The attributes encodeExr writes, read back from a file's spec.
void readExrInfo(const OIIO::ImageSpec& spec, FrameInfo& info);

// Depth values equal to the file's background depth become +inf.
void restoreBackgroundDepth(const OIIO::ImageSpec& spec, std::vector<float>& depth);

}  // namespace shadediff::frame_detail

namespace shadediff::imageio {

// frame.h's readFrame, with OIIO (frame_read.cpp).
Frame readFrameWithOiio(const std::string& path, FrameInfo* info);

}  // namespace shadediff::imageio
