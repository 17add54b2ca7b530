// Frame: what a renderer produces and compare consumes. Linear float RGBA,
// row 0 at the top, with optional AOV planes. Plain data.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace shadediff {

// Object/primitive id of a pixel that hit nothing.
inline constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;

struct Frame {
    int width = 0;                // pixels
    int height = 0;               // pixels
    std::vector<glm::vec4> rgba;  // linear RGBA, unclamped, width*height, row-major
    // AOVs: each is empty or has width*height entries.
    std::vector<float> depth;                // eye-space depth, positive; +inf where no hit
    std::vector<glm::vec3> normal;           // world-space shading normal; 0 where no hit
    std::vector<std::uint32_t> objectId;     // index into Scene::objects, kNoHit where no hit
    std::vector<std::uint32_t> primitiveId;  // triangle index within the object, kNoHit

    Frame() = default;
    Frame(int w, int h) : width(w), height(h), rgba(std::size_t(w) * h, glm::vec4(0.0f)) {}

    std::size_t pixelCount() const { return std::size_t(width) * height; }
    std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
    glm::vec4& at(int x, int y) { return rgba[index(x, y)]; }
    const glm::vec4& at(int x, int y) const { return rgba[index(x, y)]; }
    bool hasDepth() const { return !depth.empty(); }
    bool hasNormal() const { return !normal.empty(); }
    bool hasIds() const { return !objectId.empty() && !primitiveId.empty(); }
    // Sizes AOV planes to the frame, filled with their "no hit" values.
    void allocateAovs();
};

// Writes by extension: .exr (float, every AOV as extra channels: R G B A,
// Z, N.X N.Y N.Z, id.object id.primitive as 32-bit unsigned) or .png (8-bit
// sRGB-encoded RGBA view, clamped to [0, 1], no AOVs). Atomic: writes a
// temporary beside `path` and renames it; on any failure nothing is left.
// Throws Error(BadInput) naming the path for an unknown extension or a path
// that cannot be written.
void writeFrame(const Frame& frame, const std::string& path);

// Writes interleaved 8-bit pixels (`channels` 1 to 4, already encoded for
// display, row 0 at the top) in the format of the path's extension (.png,
// .bmp, ...), atomically, as writeFrame does.
void writeImage8(const std::string& path, int width, int height, int channels,
                 const std::uint8_t* pixels);

// Throws what writeFrame would for a bad extension, a missing directory or a
// directory in the way: lets a command fail before a long render, not after.
void checkOutputPath(const std::string& path);

// Reads any image OIIO reads. RGB(A) channels become rgba (alpha 1 when
// absent; greyscale is replicated); shadediff's AOV channels are read back
// when present. 8-bit sRGB files (PNG, JPEG, BMP...) are decoded to linear.
// Built-in paths ("builtin:...") are read from the binary.
// Throws Error(BadInput) "cannot read PATH: reason".
Frame readFrame(const std::string& path);

// The sRGB transfer function (IEC 61966-2-1), linear -> encoded, for [0, 1].
float srgbEncode(float linear);
float srgbDecode(float encoded);

}  // namespace shadediff
