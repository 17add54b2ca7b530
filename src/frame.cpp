// Frame file I/O through OpenImageIO 2.4.
//
// Conventions, shared by writeFrame and readFrame:
// - Alpha is stored as it is in Frame::rgba: never encoded, never
//   (un)premultiplied. OIIO by default divides RGB by alpha when it writes PNG
//   (even without a declared alpha channel) and multiplies when it reads PNG
//   or TIFF; "oiio:UnassociatedAlpha" = 1 on both sides switches that off.
// - 8-bit files hold sRGB-encoded colour computed here with srgbEncode, not
//   with ImageBufAlgo::colorconvert: OIIO 2.4's built-in "linear" -> "sRGB"
//   uses a fast pow approximation (errors up to ~7e-6) that rounds ~0.05% of
//   values to the neighbouring byte, and it would change with $OCIO.
// - EXR keeps everything, bit-exact: float32 R G B A [Z] [N.X N.Y N.Z]
//   [id.object id.primitive (uint32)], zip (lossless) compression.
// - Writes encode the whole file in memory (OIIO writes into a vector, so no
//   writer ever needs a file name), then hand the bytes to writeOutput
//   (src/files.h): links written through, FIFOs and devices written
//   directly, regular files replaced atomically (temporary, fsync, rename).
#include "src/frame.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <string_view>

#include <unistd.h>

#include "src/error.h"
#include "src/files.h"
#include "src/memory.h"

namespace shadediff {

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

float srgbDecode(float encoded) {
    const double e = encoded;
    if (e <= 0.04045) return float(e / 12.92);
    return float(std::pow((e + 0.055) / 1.055, 2.4));
}

namespace {

namespace fs = std::filesystem;
using OIIO::ImageSpec;
using OIIO::TypeDesc;

// Channel names of shadediff's AOVs in EXR files.
constexpr const char* kDepthChannel = "Z";
constexpr const char* kNormalChannels[3] = {"N.X", "N.Y", "N.Z"};
constexpr const char* kObjectIdChannel = "id.object";
constexpr const char* kPrimitiveIdChannel = "id.primitive";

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

std::string lowerCase(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool startsWithNoCase(std::string_view s, std::string_view prefix) {
    return s.size() >= prefix.size() &&
           lowerCase(std::string(s.substr(0, prefix.size()))) == lowerCase(std::string(prefix));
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

// A linear value as an sRGB-encoded byte: clamped to [0, 1] (NaN -> 0), then
// round(255 * srgbEncode(v)).
std::uint8_t encodeByte(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return std::uint8_t(std::lround(255.0f * srgbEncode(v)));
}

// A linear (alpha) value as a byte: clamped to [0, 1] (NaN -> 0), not encoded.
std::uint8_t linearByte(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    return std::uint8_t(std::lround(255.0f * v));
}

void checkFrame(const Frame& frame, const std::string& path) {
    const std::size_t n = frame.pixelCount();
    auto planeOk = [n](std::size_t size) { return size == 0 || size == n; };
    if (frame.width <= 0 || frame.height <= 0)
        throw writeError(path, "empty frame (" + std::to_string(frame.width) + "x" +
                                   std::to_string(frame.height) + ")");
    if (frame.rgba.size() != n || !planeOk(frame.depth.size()) || !planeOk(frame.normal.size()) ||
        !planeOk(frame.objectId.size()) || !planeOk(frame.primitiveId.size()))
        throw writeError(path, "invalid frame: a pixel plane does not have width*height entries");
}

// Encodes `pixels` (interleaved, in the spec's per-channel native formats) as
// a file of the format named by `extension`, in memory. Returns the empty
// string or OIIO's reason for the failure.
//
// In memory because OIIO 2.4's PNG writer ignores failed writes (a full disk
// gives a truncated file and success); writeOutput checks every write.
std::string encodeImage(const std::string& extension, const ImageSpec& spec, const void* pixels,
                        std::vector<unsigned char>& encoded) {
    OIIO::Filesystem::IOVecOutput memory(encoded);  // outlives `out`
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(extension.substr(1));
    if (!out) return oneLine(OIIO::geterror());
    if (!out->set_ioproxy(&memory)) return "cannot encode " + extension + " in memory";
    if (!out->open("image" + extension, spec)) return oneLine(out->geterror());
    // TypeUnknown: the buffer is in the native per-channel formats.
    bool ok = out->write_image(TypeDesc::UNKNOWN, pixels);
    ok = out->close() && ok;
    // Always fetched: OIIO also leaves messages after success, e.g. the TIFF
    // writer's "failed TIFFWriteCustomDirectory() of the Exif data".
    const std::string reason = out->geterror();
    return ok ? std::string() : oneLine(reason);
}

// The EXR channels: R G B A, then each AOV present. Every channel is 4 bytes
// (float32 or uint32), so one interleaved buffer of 32-bit words holds them.
ImageSpec exrSpec(const Frame& frame, std::vector<std::uint32_t>& words) {
    std::vector<std::string> names = {"R", "G", "B", "A"};
    if (frame.hasDepth()) names.push_back(kDepthChannel);
    if (frame.hasNormal())
        names.insert(names.end(), std::begin(kNormalChannels), std::end(kNormalChannels));
    const std::size_t floatChannels = names.size();
    if (!frame.objectId.empty()) names.push_back(kObjectIdChannel);
    if (!frame.primitiveId.empty()) names.push_back(kPrimitiveIdChannel);

    const std::size_t nch = names.size();
    ImageSpec spec(frame.width, frame.height, int(nch), OIIO::TypeFloat);
    spec.channelnames = names;
    spec.alpha_channel = 3;
    spec.z_channel = frame.hasDepth() ? 4 : -1;
    if (nch > floatChannels) {
        spec.channelformats.assign(nch, OIIO::TypeFloat);
        for (std::size_t c = floatChannels; c < nch; ++c) spec.channelformats[c] = OIIO::TypeUInt32;
    }
    spec.attribute("compression", "zip");

    words.resize(frame.pixelCount() * nch);
    for (std::size_t i = 0; i < frame.pixelCount(); ++i) {
        std::uint32_t* w = &words[i * nch];
        for (int c = 0; c < 4; ++c) *w++ = std::bit_cast<std::uint32_t>(frame.rgba[i][c]);
        if (frame.hasDepth()) *w++ = std::bit_cast<std::uint32_t>(frame.depth[i]);
        if (frame.hasNormal())
            for (int c = 0; c < 3; ++c) *w++ = std::bit_cast<std::uint32_t>(frame.normal[i][c]);
        if (!frame.objectId.empty()) *w++ = frame.objectId[i];
        if (!frame.primitiveId.empty()) *w++ = frame.primitiveId[i];
    }
    return spec;
}

}  // namespace

namespace {
// The format `path`'s extension names; throws for an unknown one.
const OutputFormat& outputFormat(const std::string& path) {
    const std::string extension = lowerCase(fs::path(path).extension().string());
    for (const OutputFormat& f : kOutputFormats)
        if (extension == f.extension) return f;
    if (extension.empty()) throw writeError(path, "no file extension (use .exr or .png)");
    throw writeError(path, "unknown image format \"" + fs::path(path).extension().string() +
                               "\" (use .exr or .png)");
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
    ImageSpec spec(width, height, channels, TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    std::vector<unsigned char> encoded;
    const std::string reason = encodeImage(extension, spec, pixels, encoded);
    if (!reason.empty()) throw writeError(path, reason);
    writeOutput(path,
                std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()),
                OutputKind::Binary);
}

void writeFrame(const Frame& frame, const std::string& path) {
    const OutputFormat* format = &outputFormat(path);
    const std::string extension = format->extension;
    checkFrame(frame, path);

    // Pixels in the file's layout.
    const std::size_t n = frame.pixelCount();
    const int nch = format->channels;
    ImageSpec spec;
    std::vector<std::uint32_t> words;
    std::vector<float> floats;
    std::vector<std::uint8_t> bytes;
    const void* pixels = nullptr;
    if (format->aovs) {
        spec = exrSpec(frame, words);
        pixels = words.data();
    } else if (format->srgb8) {
        spec = ImageSpec(frame.width, frame.height, nch, OIIO::TypeUInt8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        spec.attribute("oiio:UnassociatedAlpha", 1);
        bytes.resize(n * nch);
        for (std::size_t i = 0; i < n; ++i) {
            for (int c = 0; c < 3; ++c) bytes[i * nch + c] = encodeByte(frame.rgba[i][c]);
            if (nch == 4) bytes[i * nch + 3] = linearByte(frame.rgba[i].a);
        }
        pixels = bytes.data();
    } else {
        spec = ImageSpec(frame.width, frame.height, nch, OIIO::TypeFloat);
        spec.attribute("oiio:ColorSpace", "linear");
        spec.attribute("oiio:UnassociatedAlpha", 1);
        spec.attribute("compression", "zip");
        floats.resize(n * nch);
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < nch; ++c) floats[i * nch + c] = frame.rgba[i][c];
        pixels = floats.data();
    }

    std::vector<unsigned char> encoded;
    const std::string reason = encodeImage(extension, spec, pixels, encoded);
    if (!reason.empty()) throw writeError(path, reason);

    writeOutput(path,
                std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()),
                OutputKind::Binary);
}

namespace {

// Converts a channel value to an id: integers are taken as they are, floats
// are truncated; negative, non-finite or too large values become kNoHit.
std::uint32_t toId(double v) {
    if (!(v >= 0.0) || v >= 4294967296.0) return kNoHit;
    return std::uint32_t(v);
}

template <typename T>
void widenIds(OIIO::ImageInput& in, int channel, TypeDesc type, std::vector<std::uint32_t>& ids,
              const std::string& path) {
    std::vector<T> values(ids.size());
    // Requesting the channel's own type: no OIIO conversion (which would
    // rescale integers to the full range of the requested type).
    if (!in.read_image(0, 0, channel, channel + 1, type, values.data()))
        throw readError(path, in.geterror());
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = toId(double(values[i]));
}

// Reads one id channel of any type into `ids` (already sized).
void readIds(OIIO::ImageInput& in, int channel, std::vector<std::uint32_t>& ids,
             const std::string& path) {
    switch (in.spec().channelformat(channel).basetype) {
        case TypeDesc::UINT8:
            widenIds<std::uint8_t>(in, channel, TypeDesc::UINT8, ids, path);
            break;
        case TypeDesc::INT8:
            widenIds<std::int8_t>(in, channel, TypeDesc::INT8, ids, path);
            break;
        case TypeDesc::UINT16:
            widenIds<std::uint16_t>(in, channel, TypeDesc::UINT16, ids, path);
            break;
        case TypeDesc::INT16:
            widenIds<std::int16_t>(in, channel, TypeDesc::INT16, ids, path);
            break;
        case TypeDesc::UINT32:
            widenIds<std::uint32_t>(in, channel, TypeDesc::UINT32, ids, path);
            break;
        case TypeDesc::INT32:
            widenIds<std::int32_t>(in, channel, TypeDesc::INT32, ids, path);
            break;
        default:
            widenIds<float>(in, channel, TypeDesc::FLOAT, ids, path);
            break;  // half, float, double...
    }
}

// Sizes a fresh plane to n entries of `fill`, with huge pages advised.
template <typename T>
void allocatePlane(std::vector<T>& plane, std::size_t n, T fill) {
    plane.reserve(n);
    adviseHugePages(plane.data(), n * sizeof(T));
    plane.resize(n, fill);
}

// OIIO 2.4's PNG reader leaks a string whenever libpng's read comes up short
// (its read callback builds the message in a std::string, then libpng
// longjmps past the string's destructor; found by fuzz/fuzz_image, input in
// tests/fuzz-regressions/image). So a file with the PNG signature is checked
// here before OIIO opens it: its chunks, walked by their lengths, must reach
// IEND inside the file. Only the 8-byte chunk headers are read.
// `in` holds the whole file, `size` bytes, and starts with PNG's signature.
void checkPngChunks(const std::string& path, std::ifstream& in, std::uint64_t size) {
    std::uint64_t offset = 8;  // the signature
    for (;;) {
        // Each chunk: 4-byte big-endian length, 4-byte type, data, 4-byte CRC.
        unsigned char header[8];
        in.seekg(std::streamoff(offset));
        if (size - offset < 12 || !in.read(reinterpret_cast<char*>(header), sizeof header))
            throw readError(path, "truncated PNG: the file ends at byte " + std::to_string(size) +
                                      " before its IEND chunk");
        const std::uint64_t length =
            std::uint64_t(header[0]) << 24 | header[1] << 16 | header[2] << 8 | header[3];
        std::string type(reinterpret_cast<const char*>(header + 4), 4);
        if (type != "IEND")
            for (char& c : type)
                if (!std::isalpha(static_cast<unsigned char>(c))) c = '?';  // printable
        if (length > size - offset - 12)
            throw readError(path, "truncated PNG: chunk \"" + type + "\" at byte " +
                                      std::to_string(offset) + " has " + std::to_string(length) +
                                      " bytes of data, the file ends at byte " +
                                      std::to_string(size));
        if (type == "IEND") return;
        offset += 12 + length;
    }
}

// OpenEXR 3.1 allocates each header attribute at the size the file declares
// (up to 2 GiB) before it finds the file too short: a 431-byte file took 3.5 s
// and gigabytes to fail in OIIO's open (found by fuzz/fuzz_image, input in
// tests/fuzz-regressions/image). So a file with the EXR magic number has its
// header walked here first: every attribute (name, type, 4-byte size, value)
// must end inside the file. Headers only; the pixel data is OpenEXR's.
// `in` holds the whole file, `size` bytes; `start` is its first 8 bytes: the
// EXR magic number and the version field.
void checkExrHeader(const std::string& path, std::ifstream& in, std::uint64_t size,
                    const unsigned char (&start)[8]) {
    in.seekg(sizeof start);
    const bool multipart = start[5] & 0x10;  // version flags, bit 12
    const auto truncated = [&](const std::string& what) {
        return readError(
            path, "truncated EXR: " + what + ", the file ends at byte " + std::to_string(size));
    };
    // A nul-terminated name of at most 255 characters; "" ends a header.
    // Bytes other than printable ASCII are shown as '?'.
    const auto readName = [&](const char* what) {
        const std::uint64_t at = std::uint64_t(in.tellg());
        std::string name;
        for (char c; in.get(c);) {
            if (c == '\0') return name;
            if (name.size() == 255) break;
            name += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
        }
        throw truncated(std::string("the ") + what + " at byte " + std::to_string(at) +
                        " has no end within 255 bytes");
    };
    // A multi-part file has one header per part, each ended by an empty name,
    // and an empty header after the last.
    do {
        for (std::string name = readName("attribute name"); !name.empty();
             name = readName("attribute name")) {
            const std::string type = readName("attribute type");
            unsigned char b[4];
            if (!in.read(reinterpret_cast<char*>(b), 4))
                throw truncated("attribute \"" + name + "\" has no size");
            const std::int32_t length = std::int32_t(std::uint32_t(b[0]) | b[1] << 8 | b[2] << 16 |
                                                     std::uint32_t(b[3]) << 24);
            const std::uint64_t at = std::uint64_t(in.tellg());
            if (length < 0 || std::uint64_t(length) > size - at)
                throw truncated("attribute \"" + name + "\" (" + type + ") at byte " +
                                std::to_string(at) + " declares " + std::to_string(length) +
                                " bytes");
            in.seekg(std::streamoff(at + std::uint64_t(length)));
        }
    } while (multipart && in.peek() != 0 && in.peek() != std::char_traits<char>::eof());
}

// The checks above, for a file that claims to be a PNG or an EXR; any other
// file is left to OIIO.
void checkContainer(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    unsigned char start[8];
    if (!in.read(reinterpret_cast<char*>(start), sizeof start)) return;
    in.seekg(0, std::ios::end);
    const std::uint64_t size = std::uint64_t(in.tellg());
    if (std::memcmp(start, "\x89PNG\r\n\x1a\n", 8) == 0) checkPngChunks(path, in, size);
    if (std::memcmp(start, "\x76\x2f\x31\x01", 4) == 0) checkExrHeader(path, in, size, start);
}

bool isFloatType(TypeDesc t) {
    return t.basetype == TypeDesc::HALF || t.basetype == TypeDesc::FLOAT ||
           t.basetype == TypeDesc::DOUBLE;
}

// The decoding to linear that a colour channel of `spec` needs: 0 none, a
// negative value sRGB, a positive value that power (gamma).
double colourDecoding(const ImageSpec& spec, int channel) {
    if (isFloatType(spec.channelformat(channel))) return 0.0;  // float files are linear
    const std::string space = spec.get_string_attribute("oiio:ColorSpace");
    if (startsWithNoCase(space, "linear")) return 0.0;
    if (startsWithNoCase(space, "GammaCorrected")) {
        double gamma = spec.get_float_attribute("oiio:Gamma", 0.0f);
        if (!(gamma > 0.0)) gamma = std::atof(space.c_str() + std::strlen("GammaCorrected"));
        if (gamma > 0.0) return gamma;
    }
    return -1.0;  // "sRGB", unspecified or anything else
}

}  // namespace

// Colour: channels R G B, else Y, else the first three (or the one, then
// replicated) channels that are not alpha or an AOV. Float (half, float,
// double) files are taken as linear. Integer files (UINT8, UINT16, ...;
// normalised to [0, 1] by OIIO) are decoded to linear: by srgbDecode when
// oiio:ColorSpace is "sRGB", unset or unknown; by v^gamma when it is
// "GammaCorrected<gamma>" (PNG gAMA); not at all when it is "linear". Alpha
// is never decoded, and is 1 when the file has none. Only subimage 0 is read.
Frame readFrame(const std::string& path) {
    std::error_code ec;
    // Built-in files (textures of the built-in scenes) are decoded from memory.
    std::string bytes;
    std::unique_ptr<OIIO::Filesystem::IOMemReader> memory;  // outlives `in`
    if (isBuiltinPath(path)) {
        bytes = readFile(path);
        memory = std::make_unique<OIIO::Filesystem::IOMemReader>(bytes.data(), bytes.size());
    } else {
        if (fs::is_directory(path, ec)) throw readError(path, "is a directory");
        if (!fs::exists(path, ec) && !ec) throw readError(path, "no such file");
        checkContainer(path);
    }

    ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // alpha as stored, see top
    std::unique_ptr<OIIO::ImageInput> in;
    if (memory) {
        // By extension, with the bytes as its input (OIIO's open() with an
        // ioproxy still wants the name to be a file).
        in = OIIO::ImageInput::create(fs::path(path).extension().string(), false, &config,
                                      memory.get());
        ImageSpec opened, withProxy = config;
        void* proxy = memory.get();
        withProxy.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
        if (in && !in->open(path, opened, withProxy)) {
            const std::string why = in->geterror();
            throw readError(path, why.empty() ? "cannot decode the built-in file" : why);
        }
    } else {
        in = OIIO::ImageInput::open(path, &config);
    }
    if (!in) throw readError(path, OIIO::geterror());
    const ImageSpec spec = in->spec();
    if (spec.deep) throw readError(path, "deep images are not supported");
    if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1 || spec.nchannels <= 0)
        throw readError(path, "unsupported image size " + std::to_string(spec.width) + "x" +
                                  std::to_string(spec.height) + "x" + std::to_string(spec.depth) +
                                  " with " + std::to_string(spec.nchannels) + " channels");

    // Which channel is what.
    const int nch = spec.nchannels;
    int alpha = spec.alpha_channel >= 0 ? spec.alpha_channel : spec.channelindex("A");
    const int depth = spec.channelindex(kDepthChannel);
    int normal[3];
    for (int c = 0; c < 3; ++c) normal[c] = spec.channelindex(kNormalChannels[c]);
    const bool hasNormal = normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0;
    const int objectId = spec.channelindex(kObjectIdChannel);
    const int primitiveId = spec.channelindex(kPrimitiveIdChannel);
    int colour[3] = {spec.channelindex("R"), spec.channelindex("G"), spec.channelindex("B")};
    if (colour[0] < 0 || colour[1] < 0 || colour[2] < 0) {
        std::vector<int> rest;  // channels that are not alpha or an AOV
        for (int c = 0; c < nch; ++c) {
            const bool aov = c == depth || c == objectId || c == primitiveId ||
                             (hasNormal && (c == normal[0] || c == normal[1] || c == normal[2]));
            if (c != alpha && !aov) rest.push_back(c);
        }
        const int y = spec.channelindex("Y");
        if (y >= 0 && y != alpha)
            colour[0] = colour[1] = colour[2] = y;  // luminance (+ chroma ignored)
        else if (rest.size() >= 3)
            std::copy_n(rest.begin(), 3, colour);
        else if (!rest.empty())
            colour[0] = colour[1] = colour[2] = rest[0];  // greyscale
        else
            throw readError(path, "no colour channels");
    }

    const double decoding = colourDecoding(spec, colour[0]);
    // A linear file holding exactly R G B [A], in that order, is read straight
    // into frame.rgba: no second copy of the pixels (256 MB less memory to
    // touch for a 4096x4096 RGBA float EXR).
    const bool direct = decoding == 0.0 && colour[0] == 0 && colour[1] == 1 && colour[2] == 2 &&
                        ((nch == 4 && alpha == 3) || (nch == 3 && alpha < 0));
    // What writeFrame writes (float32 channels, 32-bit integer ids) is read
    // in chunks of rows in its native types: the file is decoded once, and
    // no full-size copy of every channel is made. (The general path decodes
    // it three times and holds all channels as float as well.)
    bool native = decoding == 0.0;
    for (int c = 0; c < nch && native; ++c) {
        const TypeDesc t = spec.channelformat(c);
        native = c == objectId || c == primitiveId ? t == OIIO::TypeUInt32 : t == OIIO::TypeFloat;
    }
    Frame frame;
    std::vector<float> pixels;
    try {
        frame.width = spec.width;
        frame.height = spec.height;
        frame.rgba.reserve(frame.pixelCount());
        adviseHugePages(frame.rgba.data(), frame.pixelCount() * sizeof(glm::vec4));
        frame.rgba.resize(frame.pixelCount(), glm::vec4(0.0f));
        if (!direct && !native) pixels.resize(frame.pixelCount() * nch);
    } catch (const std::bad_alloc&) {
        throw readError(path, "image too large (" + std::to_string(spec.width) + "x" +
                                  std::to_string(spec.height) + ")");
    }
    if (direct) {
        if (!in->read_image(0, 0, 0, nch, OIIO::TypeFloat, frame.rgba.data(), sizeof(glm::vec4)))
            throw readError(path, in->geterror());
        if (nch == 3)
            for (glm::vec4& p : frame.rgba) p.a = 1.0f;
        return frame;
    }
    if (native) {
        const std::size_t n = frame.pixelCount();
        if (depth >= 0) allocatePlane(frame.depth, n, 0.0f);
        if (hasNormal) allocatePlane(frame.normal, n, glm::vec3(0.0f));
        if (objectId >= 0) allocatePlane(frame.objectId, n, kNoHit);
        if (primitiveId >= 0) allocatePlane(frame.primitiveId, n, kNoHit);
        std::vector<std::size_t> offset(nch);
        std::size_t pixelBytes = 0;
        for (int c = 0; c < nch; ++c) {
            offset[c] = pixelBytes;
            pixelBytes += spec.channelformat(c).size();
        }
        auto value = [&](const unsigned char* p, int c) {
            float v;
            std::memcpy(&v, p + offset[c], sizeof v);
            return v;
        };
        auto id = [&](const unsigned char* p, int c) {
            std::uint32_t v;
            std::memcpy(&v, p + offset[c], sizeof v);
            return v;
        };
        const int w = spec.width;
        const int rows = std::max(1, int((std::size_t(8) << 20) / (std::size_t(w) * pixelBytes)));
        std::vector<unsigned char> chunk(std::size_t(rows) * w * pixelBytes);
        for (int y0 = 0; y0 < spec.height; y0 += rows) {
            const int y1 = std::min(spec.height, y0 + rows);
            if (!in->read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, nch, TypeDesc::UNKNOWN,
                                    chunk.data()))
                throw readError(path, in->geterror());
            const std::size_t first = std::size_t(y0) * w, count = std::size_t(y1 - y0) * w;
            for (std::size_t k = 0; k < count; ++k) {
                const unsigned char* p = &chunk[k * pixelBytes];
                const std::size_t i = first + k;
                frame.rgba[i] = glm::vec4(value(p, colour[0]), value(p, colour[1]),
                                          value(p, colour[2]), alpha >= 0 ? value(p, alpha) : 1.0f);
                if (depth >= 0) frame.depth[i] = value(p, depth);
                if (hasNormal)
                    frame.normal[i] =
                        glm::vec3(value(p, normal[0]), value(p, normal[1]), value(p, normal[2]));
                if (objectId >= 0) frame.objectId[i] = id(p, objectId);
                if (primitiveId >= 0) frame.primitiveId[i] = id(p, primitiveId);
            }
        }
        return frame;
    }
    // Integer channels arrive normalised to [0, 1].
    if (!in->read_image(0, 0, 0, nch, OIIO::TypeFloat, pixels.data()))
        throw readError(path, in->geterror());

    auto decode = [decoding](float v) {
        if (decoding < 0.0) return srgbDecode(v);
        if (decoding > 0.0) return float(std::pow(double(v), decoding));
        return v;
    };
    const std::size_t n = frame.pixelCount();
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = &pixels[i * nch];
        for (int c = 0; c < 3; ++c) frame.rgba[i][c] = decode(p[colour[c]]);
        frame.rgba[i].a = alpha >= 0 ? p[alpha] : 1.0f;
    }
    if (depth >= 0) {
        frame.depth.resize(n);
        for (std::size_t i = 0; i < n; ++i) frame.depth[i] = pixels[i * nch + depth];
    }
    if (hasNormal) {
        frame.normal.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) frame.normal[i][c] = pixels[i * nch + normal[c]];
    }
    if (objectId >= 0) {
        frame.objectId.resize(n);
        readIds(*in, objectId, frame.objectId, path);
    }
    if (primitiveId >= 0) {
        frame.primitiveId.resize(n);
        readIds(*in, primitiveId, frame.primitiveId, path);
    }
    return frame;
}

}  // namespace shadediff
