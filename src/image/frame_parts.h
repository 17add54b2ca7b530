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

#include "src/image/frame.h"
#include "src/util/error.h"

namespace shadediff::frame_detail {

// Channel names of shadediff's AOVs in EXR files.
inline constexpr const char* kDepthChannel = "Z";
inline constexpr const char* kNormalChannels[3] = {"N.X", "N.Y", "N.Z"};
inline constexpr const char* kObjectIdChannel = "id.object";
inline constexpr const char* kPrimitiveIdChannel = "id.primitive";
inline constexpr const char* kMaterialIdChannel = "id.material";

// Header attributes (strings unless said otherwise).
inline constexpr const char* kRendererAttribute = "shadediff/renderer";
inline constexpr const char* kShadingAttribute = "shadediff/shading";
inline constexpr const char* kReflectionAttribute = "shadediff/reflection";
inline constexpr const char* kSceneAttribute = "shadediff/scene";
inline constexpr const char* kFingerprintAttribute = "shadediff/sceneFingerprint";
inline constexpr const char* kObjectsAttribute = "shadediff/objects";      // JSON array, by id
inline constexpr const char* kMaterialsAttribute = "shadediff/materials";  // JSON array, by id
// OpenEXR's standard camera attributes (m44f) and capture date (string,
// "YYYY:MM:DD HH:MM:SS", local time, as OIIO's "DateTime" reads it).
inline constexpr const char* kWorldToCamera = "worldToCamera";
inline constexpr const char* kWorldToNdc = "worldToNDC";
inline constexpr const char* kCaptureDate = "capDate";
// What OIIO calls the first when it reads a file (it maps the name).
inline constexpr const char* kOiioWorldToCamera = "worldtocamera";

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

// Checks a file that claims to be a PNG or an EXR before OIIO opens it
// (frame_container.cpp, called by imageio/frame_read.cpp); any other file is
// left to OIIO.
void checkContainer(const std::string& path);

}  // namespace shadediff::frame_detail
