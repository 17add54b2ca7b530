// The EXR layout (frame_parts.h; docs/exr.md for users): channels, alpha as
// coverage, the background depth, Cryptomatte layers and header attributes.
// Written with OpenEXR itself, each channel read straight from the frame's
// planes; read back through OIIO (imageio/frame_read.cpp, imageio/exr_info.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <nlohmann/json.hpp>

#include "src/image/cryptomatte.h"
#include "src/image/frame_parts.h"

namespace shadediff::frame_detail {
namespace {

// Cryptomatte layer names, as Arnold, Blender and others call them.
constexpr const char* kCryptoObject = "CryptoObject";
constexpr const char* kCryptoMaterial = "CryptoMaterial";

// True when the frame has object ids but no coverage in its alpha (1
// everywhere): the EXR's alpha is then 0 where no object was hit.
bool alphaFromIds(const Frame& frame) {
    return !frame.objectId.empty() && std::all_of(frame.rgba.begin(), frame.rgba.end(),
                                                  [](const glm::vec4& p) { return p.a == 1.0f; });
}

std::string nameOf(const std::vector<std::string>& names, std::uint32_t id) {
    return id < names.size() ? names[id] : "#" + std::to_string(id);
}

std::string jsonArray(const std::vector<std::string>& names) {
    return nlohmann::json(names).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The file in memory: OpenEXR writes the pixels, then seeks back to fill in
// the table of line-block offsets.
class MemoryStream : public Imf::OStream {
public:
    MemoryStream() : Imf::OStream("memory") {}
    void write(const char c[], int n) override {
        const std::size_t end = position_ + std::size_t(n);
        if (end > bytes.size()) bytes.resize(end);
        std::memcpy(bytes.data() + position_, c, std::size_t(n));
        position_ = end;
    }
    std::uint64_t tellp() override { return position_; }
    void seekp(std::uint64_t pos) override { position_ = std::size_t(pos); }

    std::vector<unsigned char> bytes;

private:
    std::size_t position_ = 0;
};

// One Cryptomatte layer: rank 0 is the pixel's id with coverage `coverage`,
// rank 1 is empty (the frames hold one id per pixel).
struct CryptoLayer {
    const char* type;
    const std::vector<std::uint32_t>* ids;  // per pixel, kNoHit: nothing
    const std::vector<std::string>* names;  // by id
};

// The layer's rank-0 planes (float id, coverage) into `id` and `cover`, and
// its attributes into `header`.
void cryptoLayer(const CryptoLayer& layer, const std::vector<float>& coverage,
                 std::vector<float>& id, std::vector<float>& cover, Imf::Header& header) {
    std::vector<std::string> manifestNames = *layer.names;
    std::unordered_map<std::uint32_t, float> idCache;
    auto idFor = [&](std::uint32_t i) {
        auto [it, inserted] = idCache.emplace(i, 0.0f);
        if (inserted) {
            const std::string name = nameOf(*layer.names, i);
            if (i >= layer.names->size()) manifestNames.push_back(name);
            it->second = cryptomatte::idOf(name);
        }
        return it->second;
    };
    const std::size_t n = layer.ids->size();
    id.resize(n);
    cover.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t v = (*layer.ids)[i];
        const bool hit = v != kNoHit;
        id[i] = hit ? idFor(v) : 0.0f;
        cover[i] = hit ? coverage[i] : 0.0f;
    }
    const std::string prefix =
        std::string("cryptomatte/") + cryptomatte::layerKey(layer.type) + "/";
    header.insert(prefix + "name", Imf::StringAttribute(layer.type));
    header.insert(prefix + "hash", Imf::StringAttribute("MurmurHash3_32"));
    header.insert(prefix + "conversion", Imf::StringAttribute("uint32_to_float32"));
    header.insert(prefix + "manifest", Imf::StringAttribute(cryptomatte::manifest(manifestNames)));
}

// Local time as EXR's capDate writes it.
std::string captureDate() {
    const std::time_t now = std::time(nullptr);
    std::tm local{};
    localtime_r(&now, &local);
    char s[32];
    std::strftime(s, sizeof s, "%Y:%m:%d %H:%M:%S", &local);
    return s;
}

void addAttributes(const FrameInfo& info, Imf::Header& header) {
    header.insert("Software", Imf::StringAttribute(softwareName()));
    header.insert(kCaptureDate, Imf::StringAttribute(captureDate()));
    const std::pair<const char*, const std::string*> strings[] = {
        {kRendererAttribute, &info.renderer},
        {kShadingAttribute, &info.shading},
        {kReflectionAttribute, &info.reflection},
        {kSceneAttribute, &info.sceneName},
        {kFingerprintAttribute, &info.sceneFingerprint}};
    for (const auto& [name, value] : strings)
        if (!value->empty()) header.insert(name, Imf::StringAttribute(*value));
    if (info.hasCamera) {
        // glm's column-major storage of a column-vector transform is Imath's
        // row-major storage of the same row-vector transform.
        auto matrix = [](const glm::mat4& m) {
            Imath::M44f out;
            std::memcpy(&out[0][0], &m[0][0], sizeof(float) * 16);
            return Imf::M44fAttribute(out);
        };
        header.insert(kWorldToCamera, matrix(info.cameraFromWorld));
        header.insert(kWorldToNdc, matrix(info.ndcFromWorld));
    }
    if (!info.objectNames.empty())
        header.insert(kObjectsAttribute, Imf::StringAttribute(jsonArray(info.objectNames)));
    if (!info.materialNames.empty())
        header.insert(kMaterialsAttribute, Imf::StringAttribute(jsonArray(info.materialNames)));
}

// OpenEXR's worker threads compress the line blocks: one per core, set once.
void startExrThreads() {
    static const bool started = [] {
        Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
        return true;
    }();
    (void)started;
}

}  // namespace

std::vector<unsigned char> encodeExr(const Frame& frame, const FrameInfo& info) {
    const std::size_t n = frame.pixelCount();
    const int w = frame.width;
    const bool cryptoObject = !frame.objectId.empty() && !info.objectNames.empty();
    const bool cryptoMaterial = info.materialId.size() == n && !info.materialNames.empty();

    Imf::Header header(frame.width, frame.height);
    // zip (lossless, per 16 scanlines) at zlib level 1: run writes nine of
    // these, and level 1 took ~0.5 s of CPU off `run teapot` (with PNGs at
    // level 1 too, docs/performance.md) for a run folder 7% larger.
    header.compression() = Imf::ZIP_COMPRESSION;
    header.zipCompressionLevel() = 1;
    addAttributes(info, header);
    if (frame.hasDepth())
        header.insert(kBackgroundDepthAttribute, Imf::FloatAttribute(kExrBackgroundDepth));

    // Each channel is a slice: a base pointer and strides, in bytes, into
    // the frame's own planes where the file holds them as they are, and
    // into planes made here where it does not (derived alpha, background
    // depth, Cryptomatte). Rank 1 of each Cryptomatte layer is zero: one
    // row of zeros read for every row (a y stride of 0; OpenEXR steps
    // through a row by its x stride, which must not be 0).
    Imf::FrameBuffer slices;
    auto add = [&](const std::string& name, Imf::PixelType type, const void* base,
                   std::size_t xStride) {
        header.channels().insert(name, Imf::Channel(type));
        slices.insert(name, Imf::Slice(type, static_cast<char*>(const_cast<void*>(base)), xStride,
                                       xStride * std::size_t(w)));
    };
    const float* rgba = &frame.rgba[0][0];
    const char* rgb[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) add(rgb[c], Imf::FLOAT, rgba + c, sizeof(glm::vec4));

    // Alpha as written, which is also the Cryptomatte coverage.
    const bool derived = alphaFromIds(frame);
    std::vector<float> alpha(n);
    for (std::size_t i = 0; i < n; ++i)
        alpha[i] = derived ? (frame.objectId[i] != kNoHit ? 1.0f : 0.0f) : frame.rgba[i].a;
    add("A", Imf::FLOAT, alpha.data(), sizeof(float));

    std::vector<float> depth;
    if (frame.hasDepth()) {
        depth.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const float d = frame.depth[i];
            depth[i] = d == std::numeric_limits<float>::infinity() ? kExrBackgroundDepth : d;
        }
        add(kDepthChannel, Imf::FLOAT, depth.data(), sizeof(float));
    }
    if (frame.hasNormal())
        for (int c = 0; c < 3; ++c)
            add(kNormalChannels[c], Imf::FLOAT, &frame.normal[0][c], sizeof(glm::vec3));
    if (!frame.objectId.empty())
        add(kObjectIdChannel, Imf::UINT, frame.objectId.data(), sizeof(std::uint32_t));
    if (!frame.primitiveId.empty())
        add(kPrimitiveIdChannel, Imf::UINT, frame.primitiveId.data(), sizeof(std::uint32_t));
    if (!info.materialId.empty())
        add(kMaterialIdChannel, Imf::UINT, info.materialId.data(), sizeof(std::uint32_t));

    const std::vector<float> zeroRow(std::size_t(w), 0.0f);
    std::vector<float> cryptoPlanes[2][2];  // [object, material][id, coverage]
    const CryptoLayer layers[2] = {{kCryptoObject, &frame.objectId, &info.objectNames},
                                   {kCryptoMaterial, &info.materialId, &info.materialNames}};
    const bool wanted[2] = {cryptoObject, cryptoMaterial};
    for (int k = 0; k < 2; ++k) {
        if (!wanted[k]) continue;
        cryptoLayer(layers[k], alpha, cryptoPlanes[k][0], cryptoPlanes[k][1], header);
        const std::string type = layers[k].type;
        add(type + "00.R", Imf::FLOAT, cryptoPlanes[k][0].data(), sizeof(float));
        add(type + "00.G", Imf::FLOAT, cryptoPlanes[k][1].data(), sizeof(float));
        for (const char* c : {"00.B", "00.A"}) {
            header.channels().insert(type + c, Imf::Channel(Imf::FLOAT));
            slices.insert(
                type + c,
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(zeroRow.data())),
                           sizeof(float), 0));
        }
    }

    startExrThreads();
    MemoryStream stream;
    stream.bytes.reserve(n * 16);  // about what zip keeps of a rendered frame's channels
    {
        Imf::OutputFile file(stream, header);
        file.setFrameBuffer(slices);
        file.writePixels(frame.height);
    }  // the destructor writes the line-block offsets
    return std::move(stream.bytes);
}

}  // namespace shadediff::frame_detail
