// Frame file I/O (OpenEXR writes EXR, src/image/png.h PNG; OpenImageIO 2.4, in the
// image I/O module src/image/imageio.h, the other formats and every read): the
// common parts and the writers
// (the pieces: frame_parts.h).
//
// Conventions, shared by writeFrame and readFrame:
// - Alpha is stored as it is in Frame::rgba: never encoded, never
//   (un)premultiplied. OIIO by default divides RGB by alpha when it writes PNG
//   (even without a declared alpha channel) and multiplies when it reads PNG
//   or TIFF; "oiio:UnassociatedAlpha" = 1 on both sides switches that off.
//   (EXR alone writes coverage where the frame has none: frame.h.)
// - 8-bit files hold sRGB-encoded colour computed here with srgbEncode, not
//   with ImageBufAlgo::colorconvert: OIIO 2.4's built-in "linear" -> "sRGB"
//   uses a fast pow approximation (errors up to ~7e-6) that rounds ~0.05% of
//   values to the neighbouring byte, and it would change with $OCIO.
// - EXR keeps everything, bit-exact but for the background depth and alpha
//   (docs/exr.md): float32 R G B A [Z] [N.X N.Y N.Z], uint32 [id.object
//   id.primitive id.material], [Cryptomatte layers], zip (lossless).
// - Writes encode the whole file in memory (OpenEXR for EXR, src/image/png.h for
//   PNG, OIIO for the other formats, each into a vector, so no writer ever
//   needs a file name), then hand the bytes to writeOutput
//   (src/util/files.h): links written through, FIFOs and devices written
//   directly, regular files replaced atomically (temporary, fsync, rename).
#include "src/image/frame.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <string_view>

#include "src/image/frame_parts.h"
#include "src/image/imageio.h"
#include "src/image/png.h"
#include "src/util/error.h"
#include "src/util/files.h"

#ifndef SHADEDIFF_VERSION
#error "SHADEDIFF_VERSION is set by src/CMakeLists.txt"
#endif

namespace shadediff {

std::string softwareName() { return std::string("shadediff ") + SHADEDIFF_VERSION; }

void Frame::allocateAovs() {
    const std::size_t n = pixelCount();
    depth.assign(n, std::numeric_limits<float>::infinity());
    normal.assign(n, glm::vec3(0.0f));
    objectId.assign(n, kNoHit);
    primitiveId.assign(n, kNoHit);
}

// IEC 61966-2-1. Computed in double so the float result is correctly rounded
// in practice. Outside [0, 1] the pieces of the curve are simply extended
// (negative inputs use the linear segment); NaN stays NaN.
float srgbEncode(float linear) {
    const double x = linear;
    if (x <= 0.0031308) return float(12.92 * x);
    return float(1.055 * std::pow(x, 1.0 / 2.4) - 0.055);
}

std::uint8_t srgbByte(float linear) {
    if (!(linear > 0.0f)) return 0;
    if (linear >= 1.0f) return 255;
    return std::uint8_t(std::lround(255.0f * srgbEncode(linear)));
}

std::uint8_t linearByte(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return std::uint8_t(std::lround(255.0f * v));
}

float srgbDecode(float encoded) {
    const double e = encoded;
    if (e <= 0.04045) return float(e / 12.92);
    return float(std::pow((e + 0.055) / 1.055, 2.4));
}

namespace frame_detail {

std::string lowerCase(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// OIIO error text as one line; never empty.
std::string oneLine(std::string reason) {
    while (!reason.empty() && std::isspace(static_cast<unsigned char>(reason.back())))
        reason.pop_back();
    std::string out;
    for (char c : reason) {
        if (c == '\n')
            out += "; ";
        else
            out += c;
    }
    return out.empty() ? "unknown error" : out;
}

Error writeError(const std::string& path, const std::string& reason) {
    return Error(ExitCode::BadInput, "cannot write " + path + ": " + reason);
}

Error readError(const std::string& path, const std::string& reason) {
    return Error(ExitCode::BadInput, "cannot read " + path + ": " + oneLine(reason));
}

}  // namespace frame_detail

namespace {

namespace fs = std::filesystem;
using namespace frame_detail;

// How a file format is written.
struct OutputFormat {
    const char* extension;  // lower case, with the dot
    bool srgb8;             // true: 8-bit sRGB-encoded; false: float32 linear
    int channels;           // 3 (RGB) or 4 (RGBA)
    bool aovs;              // AOVs become extra channels (EXR only)
};

constexpr OutputFormat kOutputFormats[] = {
    {".exr", false, 4, true},   {".png", true, 4, false},  {".tif", false, 4, false},
    {".tiff", false, 4, false}, {".hdr", false, 3, false},  // RGBE: OIIO refuses alpha
    {".bmp", true, 4, false},   {".jpg", true, 3, false},   // JPEG has no alpha
    {".jpeg", true, 3, false},
};

void checkFrame(const Frame& frame, const FrameInfo& info, const std::string& path) {
    const std::size_t n = frame.pixelCount();
    auto planeOk = [n](std::size_t size) { return size == 0 || size == n; };
    if (frame.width <= 0 || frame.height <= 0)
        throw writeError(path, "empty frame (" + std::to_string(frame.width) + "x" +
                                   std::to_string(frame.height) + ")");
    if (frame.rgba.size() != n || !planeOk(frame.depth.size()) || !planeOk(frame.normal.size()) ||
        !planeOk(frame.objectId.size()) || !planeOk(frame.primitiveId.size()))
        throw writeError(path, "invalid frame: a pixel plane does not have width*height entries");
    if (!planeOk(info.materialId.size()))
        throw writeError(path, "invalid frame info: " + std::to_string(info.materialId.size()) +
                                   " material ids for " + std::to_string(n) + " pixels");
}

// The bytes to hand to writeOutput.
void writeBytes(const std::string& path, const std::vector<unsigned char>& encoded) {
    writeOutput(path,
                std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()),
                OutputKind::Binary);
}

// Encodes `request` (format named by its extension) through OIIO and writes it.
void encodeWithOiio(const std::string& path, imageio::EncodeRequest request) {
    request.format = request.extension.substr(1);
    imageio::writeEncoded(path, request);
}

// The format `path`'s extension names; throws for an unknown one.
const OutputFormat& outputFormat(const std::string& path) {
    const std::string extension = lowerCase(fs::path(path).extension().string());
    for (const OutputFormat& f : kOutputFormats)
        if (extension == f.extension) return f;
    // Not a file problem: what was asked for does not exist (docs/design.md: usage, 64).
    std::string known;  // every extension that works, from the table
    for (const OutputFormat& f : kOutputFormats)
        known += (known.empty() ? "" : ", ") + std::string(f.extension);
    if (extension.empty())
        throw Error(ExitCode::Usage, "cannot write " + path + ": no file extension (use " + known +
                                         "; .exr keeps the AOVs)");
    throw Error(ExitCode::Usage, "cannot write " + path + ": unknown image format \"" +
                                     fs::path(path).extension().string() + "\" (use " + known +
                                     "; .exr keeps the AOVs)");
}

// PNGs (src/image/png.h: alpha stored as it is, never premultiplied): zlib level
// 1, as the EXRs.
PngOptions pngOptions() {
    PngOptions o;
    o.level = 1;
    return o;
}

}  // namespace

void checkOutputPath(const std::string& path) {
    outputFormat(path);
    resolveOutput(path, OutputKind::Binary);
}

void writeImage8(const std::string& path, int width, int height, int channels,
                 const std::uint8_t* pixels) {
    if (width <= 0 || height <= 0 || channels < 1 || channels > 4 || !pixels)
        throw writeError(path, "invalid image");
    const std::string extension = lowerCase(fs::path(path).extension().string());
    if (extension.size() < 2) throw writeError(path, "no file extension to choose a format by");
    if (extension == ".png" && channels != 2) {
        writeBytes(path, encodePng(pixels, width, height, channels, pngOptions()));
        return;
    }
    imageio::EncodeRequest r;
    r.extension = extension;
    r.width = width;
    r.height = height;
    r.channels = channels;
    r.pixels = pixels;
    r.strings = {{"oiio:ColorSpace", "sRGB"}};
    encodeWithOiio(path, std::move(r));
}

void writeFrame(const Frame& frame, const std::string& path, const FrameInfo& info) {
    const OutputFormat& format = outputFormat(path);
    checkFrame(frame, info, path);

    if (format.aovs) {
        std::vector<unsigned char> encoded;
        try {
            encoded = encodeExr(frame, info);
        } catch (const std::exception& e) {
            throw writeError(path, oneLine(e.what()));
        }
        writeBytes(path, encoded);
        return;
    }

    // Pixels in the file's layout.
    const std::size_t n = frame.pixelCount();
    const int nch = format.channels;
    imageio::EncodeRequest r;
    r.extension = format.extension;
    r.width = frame.width;
    r.height = frame.height;
    r.channels = nch;
    std::vector<float> floats;
    std::vector<std::uint8_t> bytes;
    if (format.srgb8) {
        bytes.resize(n * nch);
        for (std::size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c) bytes[i * nch + c] = srgbByte(frame.rgba[i][c]);
            if (nch == 4) bytes[i * nch + 3] = linearByte(frame.rgba[i].a);
        }
        if (format.extension == std::string(".png")) {
            writeBytes(path, encodePng(bytes.data(), frame.width, frame.height, nch, pngOptions()));
            return;
        }
        r.strings = {{"oiio:ColorSpace", "sRGB"}};
        r.pixels = bytes.data();
    } else {
        r.floats = true;
        r.strings = {{"oiio:ColorSpace", "linear"}, {"compression", "zip:1"}};  // zip as the EXRs
        floats.resize(n * nch);
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < nch; ++c) floats[i * nch + c] = frame.rgba[i][c];
        r.pixels = floats.data();
    }
    r.ints = {{"oiio:UnassociatedAlpha", 1}};
    encodeWithOiio(path, std::move(r));
}

// In the image I/O module (src/image/imageio.h, imageio/frame_read.cpp).
Frame readFrame(const std::string& path, FrameInfo* info) {
    return imageio::backend().readFrame(path, info);
}

}  // namespace shadediff
