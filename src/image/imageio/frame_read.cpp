// readFrame (frame.h), in the image I/O module (src/image/imageio.h): open the file (built-in bytes
// or a checked file), find which channel is what, then decode by one of three paths:
// - direct: a linear file of exactly R G B [A] is read into Frame::rgba;
// - native: what writeFrame writes (float32 channels, uint32 ids) is read in
//   chunks of rows in its own types;
// - converted: anything else, through float, colour decoded to linear.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <new>
#include <string_view>

#include "src/image/imageio/oiio_parts.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/memory.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using namespace frame_detail;
using OIIO::ImageSpec;
using OIIO::TypeDesc;

bool startsWithNoCase(std::string_view s, std::string_view prefix) {
    return s.size() >= prefix.size() &&
           lowerCase(std::string(s.substr(0, prefix.size()))) == lowerCase(std::string(prefix));
}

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

// An open image and what keeps its input alive.
struct OpenImage {
    std::string bytes;                                      // a built-in file's bytes
    std::unique_ptr<OIIO::Filesystem::IOMemReader> memory;  // reads `bytes`; outlives `in`
    std::unique_ptr<OIIO::ImageInput> in;
};

// Opens `path`: a built-in file from memory, a file on disk after its
// container checks. Throws for what cannot be read or is not a flat 2D image.
OpenImage openImage(const std::string& path) {
    OpenImage image;
    ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);  // alpha as stored (frame.cpp)
    if (isBuiltinPath(path)) {
        image.bytes = readFile(path);
        image.memory =
            std::make_unique<OIIO::Filesystem::IOMemReader>(image.bytes.data(), image.bytes.size());
        // By extension, with the bytes as its input (OIIO's open() with an
        // ioproxy still wants the name to be a file).
        image.in = OIIO::ImageInput::create(fs::path(path).extension().string(), false, &config,
                                            image.memory.get());
        ImageSpec opened, withProxy = config;
        void* proxy = image.memory.get();
        withProxy.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
        if (image.in && !image.in->open(path, opened, withProxy)) {
            const std::string why = image.in->geterror();
            throw readError(path, why.empty() ? "cannot decode the built-in file" : why);
        }
    } else {
        std::error_code ec;
        if (fs::is_directory(path, ec)) throw readError(path, "is a directory");
        if (!fs::exists(path, ec) && !ec) throw readError(path, "no such file");
        checkContainer(path);
        image.in = OIIO::ImageInput::open(path, &config);
    }
    if (!image.in) throw readError(path, OIIO::geterror());
    const ImageSpec& spec = image.in->spec();
    if (spec.deep) throw readError(path, "deep images are not supported");
    if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1 || spec.nchannels <= 0)
        throw readError(path, "unsupported image size " + std::to_string(spec.width) + "x" +
                                  std::to_string(spec.height) + "x" + std::to_string(spec.depth) +
                                  " with " + std::to_string(spec.nchannels) + " channels");
    return image;
}

// Which channel is what; -1 where absent.
struct ChannelMap {
    int colour[3];
    int alpha;
    int depth;
    int normal[3];
    bool hasNormal;
    int objectId, primitiveId, materialId;
    double decoding;  // colourDecoding of the colour channels
    bool isAov(int c) const {
        return c == depth || c == objectId || c == primitiveId || c == materialId ||
               (hasNormal && (c == normal[0] || c == normal[1] || c == normal[2]));
    }
};

// Colour: channels R G B, else Y, else the first three (or the one, then
// replicated) channels that are not alpha or an AOV.
ChannelMap mapChannels(const ImageSpec& spec, const std::string& path) {
    ChannelMap m;
    m.alpha = spec.alpha_channel >= 0 ? spec.alpha_channel : spec.channelindex("A");
    m.depth = spec.channelindex(kDepthChannel);
    for (int c = 0; c < 3; ++c) m.normal[c] = spec.channelindex(kNormalChannels[c]);
    m.hasNormal = m.normal[0] >= 0 && m.normal[1] >= 0 && m.normal[2] >= 0;
    m.objectId = spec.channelindex(kObjectIdChannel);
    m.primitiveId = spec.channelindex(kPrimitiveIdChannel);
    m.materialId = spec.channelindex(kMaterialIdChannel);
    const int rgb[3] = {spec.channelindex("R"), spec.channelindex("G"), spec.channelindex("B")};
    std::copy_n(rgb, 3, m.colour);
    if (rgb[0] < 0 || rgb[1] < 0 || rgb[2] < 0) {
        std::vector<int> rest;  // channels that are not alpha or an AOV
        for (int c = 0; c < spec.nchannels; ++c)
            if (c != m.alpha && !m.isAov(c)) rest.push_back(c);
        const int y = spec.channelindex("Y");
        if (y >= 0 && y != m.alpha)
            m.colour[0] = m.colour[1] = m.colour[2] = y;  // luminance (+ chroma ignored)
        else if (rest.size() >= 3)
            std::copy_n(rest.begin(), 3, m.colour);
        else if (!rest.empty())
            m.colour[0] = m.colour[1] = m.colour[2] = rest[0];  // greyscale
        else
            throw readError(path, "no colour channels");
    }
    m.decoding = colourDecoding(spec, m.colour[0]);
    return m;
}

// The frame, sized, its rgba allocated (huge pages advised).
Frame allocateFrame(const ImageSpec& spec, const std::string& path) {
    Frame frame;
    try {
        frame.width = spec.width;
        frame.height = spec.height;
        frame.rgba.reserve(frame.pixelCount());
        adviseHugePages(frame.rgba.data(), frame.pixelCount() * sizeof(glm::vec4));
        frame.rgba.resize(frame.pixelCount(), glm::vec4(0.0f));
    } catch (const std::bad_alloc&) {
        throw readError(path, "image too large (" + std::to_string(spec.width) + "x" +
                                  std::to_string(spec.height) + ")");
    }
    return frame;
}

// A linear file holding exactly R G B [A], in that order, is read straight
// into frame.rgba: no second copy of the pixels (256 MB less memory to touch
// for a 4096x4096 RGBA float EXR).
bool isDirect(const ImageSpec& spec, const ChannelMap& m) {
    const int nch = spec.nchannels;
    return m.decoding == 0.0 && m.colour[0] == 0 && m.colour[1] == 1 && m.colour[2] == 2 &&
           ((nch == 4 && m.alpha == 3) || (nch == 3 && m.alpha < 0));
}

// What writeFrame writes (float32 channels, 32-bit integer ids).
bool isNative(const ImageSpec& spec, const ChannelMap& m) {
    if (m.decoding != 0.0) return false;
    for (int c = 0; c < spec.nchannels; ++c) {
        const TypeDesc t = spec.channelformat(c);
        const bool id = c == m.objectId || c == m.primitiveId || c == m.materialId;
        if (id ? t != OIIO::TypeUInt32 : t != OIIO::TypeFloat) return false;
    }
    return true;
}

void readDirect(OIIO::ImageInput& in, Frame& frame, const std::string& path) {
    const int nch = in.spec().nchannels;
    if (!in.read_image(0, 0, 0, nch, OIIO::TypeFloat, frame.rgba.data(), sizeof(glm::vec4)))
        throw readError(path, in.geterror());
    if (nch == 3)
        for (glm::vec4& p : frame.rgba) p.a = 1.0f;
}

// Reads in chunks of rows in the channels' native types: the file is decoded
// once, and no full-size copy of every channel is made. (The converted path
// decodes it three times and holds all channels as float as well.)
void readNative(OIIO::ImageInput& in, const ChannelMap& m, Frame& frame,
                std::vector<std::uint32_t>* materialId, const std::string& path) {
    const ImageSpec& spec = in.spec();
    const int nch = spec.nchannels;
    const std::size_t n = frame.pixelCount();
    if (m.depth >= 0) allocatePlane(frame.depth, n, 0.0f);
    if (m.hasNormal) allocatePlane(frame.normal, n, glm::vec3(0.0f));
    if (m.objectId >= 0) allocatePlane(frame.objectId, n, kNoHit);
    if (m.primitiveId >= 0) allocatePlane(frame.primitiveId, n, kNoHit);
    if (m.materialId >= 0 && materialId) materialId->assign(n, kNoHit);
    std::vector<std::size_t> offset(nch);
    std::size_t pixelBytes = 0;
    for (int c = 0; c < nch; ++c) {
        offset[c] = pixelBytes;
        pixelBytes += spec.channelformat(c).size();
    }
    auto word = [&](const unsigned char* p, int c, auto type) {
        decltype(type) v;
        std::memcpy(&v, p + offset[c], sizeof v);
        return v;
    };
    const int w = spec.width;
    const int rows = std::max(1, int((std::size_t(8) << 20) / (std::size_t(w) * pixelBytes)));
    std::vector<unsigned char> chunk(std::size_t(rows) * w * pixelBytes);
    for (int y0 = 0; y0 < spec.height; y0 += rows) {
        const int y1 = std::min(spec.height, y0 + rows);
        if (!in.read_scanlines(0, 0, spec.y + y0, spec.y + y1, 0, 0, nch, TypeDesc::UNKNOWN,
                               chunk.data()))
            throw readError(path, in.geterror());
        const std::size_t first = std::size_t(y0) * w, count = std::size_t(y1 - y0) * w;
        for (std::size_t k = 0; k < count; ++k) {
            const unsigned char* p = &chunk[k * pixelBytes];
            const std::size_t i = first + k;
            auto value = [&](int c) { return word(p, c, 0.0f); };
            auto id = [&](int c) { return word(p, c, std::uint32_t(0)); };
            frame.rgba[i] = glm::vec4(value(m.colour[0]), value(m.colour[1]), value(m.colour[2]),
                                      m.alpha >= 0 ? value(m.alpha) : 1.0f);
            if (m.depth >= 0) frame.depth[i] = value(m.depth);
            if (m.hasNormal)
                frame.normal[i] =
                    glm::vec3(value(m.normal[0]), value(m.normal[1]), value(m.normal[2]));
            if (m.objectId >= 0) frame.objectId[i] = id(m.objectId);
            if (m.primitiveId >= 0) frame.primitiveId[i] = id(m.primitiveId);
            if (m.materialId >= 0 && materialId) (*materialId)[i] = id(m.materialId);
        }
    }
}

// Any other file, through float. Integer channels arrive normalised to
// [0, 1]; colour is decoded to linear; ids are read in their own types.
void readConverted(OIIO::ImageInput& in, const ChannelMap& m, Frame& frame,
                   std::vector<std::uint32_t>* materialId, const std::string& path) {
    const int nch = in.spec().nchannels;
    const std::size_t n = frame.pixelCount();
    std::vector<float> pixels;
    try {
        pixels.resize(n * nch);
    } catch (const std::bad_alloc&) {
        throw readError(path, "image too large (" + std::to_string(frame.width) + "x" +
                                  std::to_string(frame.height) + ")");
    }
    if (!in.read_image(0, 0, 0, nch, OIIO::TypeFloat, pixels.data()))
        throw readError(path, in.geterror());
    const double decoding = m.decoding;
    auto decode = [decoding](float v) {
        if (decoding < 0.0) return srgbDecode(v);
        if (decoding > 0.0) return float(std::pow(double(v), decoding));
        return v;
    };
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = &pixels[i * nch];
        for (int c = 0; c < 3; ++c) frame.rgba[i][c] = decode(p[m.colour[c]]);
        frame.rgba[i].a = m.alpha >= 0 ? p[m.alpha] : 1.0f;
    }
    if (m.depth >= 0) {
        frame.depth.resize(n);
        for (std::size_t i = 0; i < n; ++i) frame.depth[i] = pixels[i * nch + m.depth];
    }
    if (m.hasNormal) {
        frame.normal.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) frame.normal[i][c] = pixels[i * nch + m.normal[c]];
    }
    pixels = {};
    const std::pair<int, std::vector<std::uint32_t>*> ids[] = {{m.objectId, &frame.objectId},
                                                               {m.primitiveId, &frame.primitiveId},
                                                               {m.materialId, materialId}};
    for (const auto& [channel, plane] : ids) {
        if (channel < 0 || !plane) continue;
        plane->resize(n);
        readIds(in, channel, *plane, path);
    }
}

}  // namespace

// Float (half, float, double) files are taken as linear. Integer files
// (UINT8, UINT16, ...; normalised to [0, 1] by OIIO) are decoded to linear:
// by srgbDecode when oiio:ColorSpace is "sRGB", unset or unknown; by v^gamma
// when it is "GammaCorrected<gamma>" (PNG gAMA); not at all when it is
// "linear". Alpha is never decoded, and is 1 when the file has none. Only
// subimage 0 is read.
Frame imageio::readFrameWithOiio(const std::string& path, FrameInfo* info) {
    OpenImage image = openImage(path);
    OIIO::ImageInput& in = *image.in;
    const ImageSpec spec = in.spec();
    const ChannelMap channels = mapChannels(spec, path);
    Frame frame = allocateFrame(spec, path);
    std::vector<std::uint32_t>* materialId = info ? &info->materialId : nullptr;
    if (info) {
        *info = FrameInfo{};
        readExrInfo(spec, *info);
    }
    if (isDirect(spec, channels))
        readDirect(in, frame, path);
    else if (isNative(spec, channels))
        readNative(in, channels, frame, materialId, path);
    else
        readConverted(in, channels, frame, materialId, path);
    restoreBackgroundDepth(spec, frame.depth);
    return frame;
}

}  // namespace shadediff
