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
                                             // (EXR files: kExrBackgroundDepth)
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

// What an EXR file records beside the pixels, so that another tool can
// place, name and reproduce the view (docs/exr.md has the layout). Plain
// data; the caller fills what it knows (describeFrame in src/scene/frame_info.h
// fills all of it from a Scene), and what is empty is not written.
struct FrameInfo {
    std::string renderer;          // "raytrace" or "raster"
    std::string shading;           // the mode: "flat", "gouraud", "phong", "exact"
    std::string reflection;        // "phong", "blinn-phong", ...
    std::string sceneName;         // Scene::name
    std::string sceneFingerprint;  // fingerprint(scene), 16 lower-case hex digits
    // The camera, as OpenEXR's standard attributes define it (row-vector
    // Imath storage is glm's column-major storage of the same transform):
    bool hasCamera = false;
    glm::mat4 cameraFromWorld{1.0f};  // worldToCamera: left-handed, x right, y up, +z forward
    glm::mat4 ndcFromWorld{1.0f};     // worldToNDC: after the w divide, (0, 0) is the top-left
                                      // corner of the image and (1, 1) the bottom-right
    // Names for the Cryptomatte layers (empty: no layer of that kind).
    std::vector<std::string> objectNames;    // by Frame::objectId
    std::vector<std::string> materialNames;  // by materialId
    // Per pixel: index into materialNames, kNoHit where nothing was hit;
    // written as the exact channel id.material. Empty: none.
    std::vector<std::uint32_t> materialId;
    // Read back only: the file's Software attribute (written: softwareName()).
    std::string software;
};

// "shadediff VERSION" (the CMake project version): the EXR Software attribute.
std::string softwareName();

// Eye-space depth written to EXR where nothing was hit (+inf in Frame): a
// large finite value, because OIIO's idiff and oiiotool report the mean and
// RMS error of any pair whose silhouettes differ as "inf" otherwise (and
// Blender writes the same 1e10). The file names it in the attribute
// "shadediff/backgroundDepth"; readFrame turns it back into +inf.
inline constexpr float kExrBackgroundDepth = 1e10f;

// Writes by extension: .exr (float, every AOV as extra channels: R G B A,
// Z, N.X N.Y N.Z, id.object id.primitive [id.material] as 32-bit unsigned,
// Cryptomatte layers, attributes from `info`; docs/exr.md) or .png (8-bit
// sRGB-encoded RGBA view, clamped to [0, 1], no AOVs; for eyes only).
// EXR alpha is coverage: a frame with object ids whose alpha is 1
// everywhere (what the renderers produce today) is written with alpha 0
// where no object was hit; any other alpha is written as it is.
// Through writeOutput (src/util/files.h): links written through, FIFOs and
// devices written directly, regular files replaced atomically; on any
// failure nothing is left. Throws Error(BadInput) naming the path for an
// unknown extension or a path that cannot be written.
void writeFrame(const Frame& frame, const std::string& path, const FrameInfo& info = {});

// Writes interleaved 8-bit pixels (`channels` 1 to 4, already encoded for
// display, row 0 at the top) in the format of the path's extension (.png,
// .bmp, ...), through writeOutput, as writeFrame does.
void writeImage8(const std::string& path, int width, int height, int channels,
                 const std::uint8_t* pixels);

// Throws what writeFrame would for a bad extension, a missing directory or a
// directory in the way: lets a command fail before a long render, not after.
void checkOutputPath(const std::string& path);

// Reads any image OIIO reads. RGB(A) channels become rgba (alpha 1 when
// absent; greyscale is replicated); shadediff's AOV channels are read back
// when present. 8-bit sRGB files (PNG, JPEG, BMP...) are decoded to linear.
// Built-in paths ("builtin:...") are read from the binary. With `info`, the
// attributes writeFrame writes and the id.material channel are read back
// into it (what the file lacks stays empty). Depth equal to the file's
// "shadediff/backgroundDepth" becomes +inf again. Runs in the image I/O
// module (src/image/imageio.h): the first read in a process loads OIIO.
// Throws Error(BadInput) "cannot read PATH: reason"; Error(RenderFailure)
// when the module cannot be loaded.
Frame readFrame(const std::string& path, FrameInfo* info = nullptr);

// The sRGB transfer function (IEC 61966-2-1), linear -> encoded, for [0, 1].
float srgbEncode(float linear);
float srgbDecode(float encoded);

// A linear value as an 8-bit byte, clamped to [0, 1] (NaN -> 0): sRGB-encoded
// (round(255 * srgbEncode(v))), or not (alpha: round(255 * v)).
std::uint8_t srgbByte(float linear);
std::uint8_t linearByte(float v);

}  // namespace shadediff
