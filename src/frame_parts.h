// The pieces of frame I/O (frame.h), one concern per file:
//   frame.cpp            Frame, sRGB, the output formats, writeFrame, writeImage8
//   frame_exr.cpp        the EXR layout: channels, Cryptomatte layers and
//                        attributes written (OpenEXR), and the attributes read back
//   frame_container.cpp  PNG and EXR container checks made before OIIO opens
//                        a file (fuzz findings)
//   frame_read.cpp       readFrame: open, map channels, decode (three paths)
// Internal to core: only src/frame*.cpp include this.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "src/error.h"
#include "src/frame.h"

namespace shadediff::frame_detail {

// Channel names of shadediff's AOVs in EXR files.
inline constexpr const char* kDepthChannel = "Z";
inline constexpr const char* kNormalChannels[3] = {"N.X", "N.Y", "N.Z"};
inline constexpr const char* kObjectIdChannel = "id.object";
inline constexpr const char* kPrimitiveIdChannel = "id.primitive";
inline constexpr const char* kMaterialIdChannel = "id.material";

// EXR attribute naming the depth written where nothing was hit.
inline constexpr const char* kBackgroundDepthAttribute = "shadediff/backgroundDepth";

std::string lowerCase(std::string s);

// OIIO error text as one line; never empty.
std::string oneLine(std::string reason);

Error writeError(const std::string& path, const std::string& reason);
Error readError(const std::string& path, const std::string& reason);

// The whole EXR file of `frame`, in memory (OpenEXR, zip at zlib level 1).
// Throws what OpenEXR throws (std::exception) when it cannot encode.
std::vector<unsigned char> encodeExr(const Frame& frame, const FrameInfo& info);

// The attributes exrImage writes, read back from a file's spec.
void readExrInfo(const OIIO::ImageSpec& spec, FrameInfo& info);

// Depth values equal to the file's background depth become +inf.
void restoreBackgroundDepth(const OIIO::ImageSpec& spec, std::vector<float>& depth);

// Checks a file that claims to be a PNG or an EXR before OIIO opens it
// (frame_container.cpp); any other file is left to OIIO.
void checkContainer(const std::string& path);

}  // namespace shadediff::frame_detail
