// The EXR layout (frame_parts.h; docs/exr.md for users): channels, alpha as
// coverage, the background depth, Cryptomatte layers and header attributes.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/cryptomatte.h"
#include "src/frame_parts.h"

namespace shadediff::frame_detail {
namespace {

using OIIO::ImageSpec;
using OIIO::TypeDesc;

// Cryptomatte layer names, as Arnold, Blender and others call them.
constexpr const char* kCryptoObject = "CryptoObject";
constexpr const char* kCryptoMaterial = "CryptoMaterial";

// Header attributes (strings unless said otherwise).
constexpr const char* kRendererAttribute = "shadediff/renderer";
constexpr const char* kShadingAttribute = "shadediff/shading";
constexpr const char* kReflectionAttribute = "shadediff/reflection";
constexpr const char* kSceneAttribute = "shadediff/scene";
constexpr const char* kFingerprintAttribute = "shadediff/sceneFingerprint";
constexpr const char* kObjectsAttribute = "shadediff/objects";      // JSON array, by id
constexpr const char* kMaterialsAttribute = "shadediff/materials";  // JSON array, by id
// OIIO's names for OpenEXR's worldToCamera and worldToNDC (OIIO maps the
// first, passes the second through).
constexpr const char* kWorldToCamera = "worldtocamera";
constexpr const char* kWorldToNdc = "worldToNDC";

// The channel list being built: name and format of each, in file order.
struct Channels {
    std::vector<std::string> names;
    std::vector<TypeDesc> formats;
    int add(const std::string& name, TypeDesc format) {
        names.push_back(name);
        formats.push_back(format);
        return int(names.size()) - 1;
    }
};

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

// One Cryptomatte layer: rank 0 is the pixel's id with coverage `coverage`,
// rank 1 is empty (the frames hold one id per pixel).
struct CryptoLayer {
    const char* type;
    const std::vector<std::uint32_t>* ids;  // per pixel, kNoHit: nothing
    const std::vector<std::string>* names;  // by id
    int firstChannel = -1;                  // TYPE00.R; .G .B .A follow
};

// Fills the layer's four channels, and adds its attributes to `spec`.
void writeCryptoLayer(const CryptoLayer& layer, const std::vector<float>& coverage, std::size_t nch,
                      std::vector<std::uint32_t>& words, ImageSpec& spec) {
    std::vector<std::string> manifestNames = *layer.names;
    std::unordered_map<std::uint32_t, float> idCache;
    auto idFor = [&](std::uint32_t id) {
        auto [it, inserted] = idCache.emplace(id, 0.0f);
        if (inserted) {
            const std::string name = nameOf(*layer.names, id);
            if (id >= layer.names->size()) manifestNames.push_back(name);
            it->second = cryptomatte::idOf(name);
        }
        return it->second;
    };
    for (std::size_t i = 0; i < layer.ids->size(); ++i) {
        std::uint32_t* w = &words[i * nch + std::size_t(layer.firstChannel)];
        const std::uint32_t id = (*layer.ids)[i];
        const bool hit = id != kNoHit;
        w[0] = std::bit_cast<std::uint32_t>(hit ? idFor(id) : 0.0f);
        w[1] = std::bit_cast<std::uint32_t>(hit ? coverage[i] : 0.0f);
        w[2] = w[3] = 0;  // rank 1: id 0, coverage 0
    }
    const std::string prefix =
        std::string("cryptomatte/") + cryptomatte::layerKey(layer.type) + "/";
    spec.attribute(prefix + "name", layer.type);
    spec.attribute(prefix + "hash", "MurmurHash3_32");
    spec.attribute(prefix + "conversion", "uint32_to_float32");
    spec.attribute(prefix + "manifest", cryptomatte::manifest(manifestNames));
}

void addAttributes(const FrameInfo& info, ImageSpec& spec) {
    spec.attribute("Software", softwareName());
    const std::pair<const char*, const std::string*> strings[] = {
        {kRendererAttribute, &info.renderer},
        {kShadingAttribute, &info.shading},
        {kReflectionAttribute, &info.reflection},
        {kSceneAttribute, &info.sceneName},
        {kFingerprintAttribute, &info.sceneFingerprint}};
    for (const auto& [name, value] : strings)
        if (!value->empty()) spec.attribute(name, *value);
    if (info.hasCamera) {
        // glm's column-major storage of a column-vector transform is Imath's
        // row-major storage of the same row-vector transform.
        spec.attribute(kWorldToCamera, OIIO::TypeMatrix44, &info.cameraFromWorld[0][0]);
        spec.attribute(kWorldToNdc, OIIO::TypeMatrix44, &info.ndcFromWorld[0][0]);
    }
    if (!info.objectNames.empty()) spec.attribute(kObjectsAttribute, jsonArray(info.objectNames));
    if (!info.materialNames.empty())
        spec.attribute(kMaterialsAttribute, jsonArray(info.materialNames));
}

// The channels of `frame` (and of `info`'s material ids and names), in file
// order: R G B A, then each AOV present, then the Cryptomatte layers.
Channels exrChannels(const Frame& frame, const FrameInfo& info, bool cryptoObject,
                     bool cryptoMaterial, int firstCrypto[2]) {
    Channels ch;
    for (const char* c : {"R", "G", "B", "A"}) ch.add(c, OIIO::TypeFloat);
    if (frame.hasDepth()) ch.add(kDepthChannel, OIIO::TypeFloat);
    if (frame.hasNormal())
        for (const char* c : kNormalChannels) ch.add(c, OIIO::TypeFloat);
    if (!frame.objectId.empty()) ch.add(kObjectIdChannel, OIIO::TypeUInt32);
    if (!frame.primitiveId.empty()) ch.add(kPrimitiveIdChannel, OIIO::TypeUInt32);
    if (!info.materialId.empty()) ch.add(kMaterialIdChannel, OIIO::TypeUInt32);
    const bool wanted[2] = {cryptoObject, cryptoMaterial};
    const char* types[2] = {kCryptoObject, kCryptoMaterial};
    for (int k = 0; k < 2; ++k) {
        firstCrypto[k] = -1;
        if (!wanted[k]) continue;
        for (const char* c : {"R", "G", "B", "A"}) {
            const int index = ch.add(std::string(types[k]) + "00." + c, OIIO::TypeFloat);
            if (firstCrypto[k] < 0) firstCrypto[k] = index;
        }
    }
    return ch;
}

}  // namespace

ExrImage exrImage(const Frame& frame, const FrameInfo& info) {
    const std::size_t n = frame.pixelCount();
    const bool cryptoObject = !frame.objectId.empty() && !info.objectNames.empty();
    const bool cryptoMaterial = info.materialId.size() == n && !info.materialNames.empty();
    int firstCrypto[2];
    const Channels ch = exrChannels(frame, info, cryptoObject, cryptoMaterial, firstCrypto);
    const std::size_t nch = ch.names.size();

    ExrImage out;
    out.spec = ImageSpec(frame.width, frame.height, int(nch), OIIO::TypeFloat);
    out.spec.channelnames = ch.names;
    out.spec.alpha_channel = 3;
    out.spec.z_channel = frame.hasDepth() ? 4 : -1;
    if (std::any_of(ch.formats.begin(), ch.formats.end(),
                    [](TypeDesc t) { return t != OIIO::TypeFloat; }))
        out.spec.channelformats = ch.formats;
    // zip (lossless, per 16 scanlines) at zlib level 1: run writes eight
    // of these, and level 1 took ~0.5 s of CPU off `run teapot` (with PNGs
    // at level 1 too, README Performance) for a run folder 7% larger.
    out.spec.attribute("compression", "zip:1");
    addAttributes(info, out.spec);
    if (frame.hasDepth()) out.spec.attribute(kBackgroundDepthAttribute, kExrBackgroundDepth);

    // Alpha as written, which is also the Cryptomatte coverage.
    const bool derived = alphaFromIds(frame);
    std::vector<float> alpha(n);
    for (std::size_t i = 0; i < n; ++i)
        alpha[i] = derived ? (frame.objectId[i] != kNoHit ? 1.0f : 0.0f) : frame.rgba[i].a;

    out.words.resize(n * nch);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t* w = &out.words[i * nch];
        for (int c = 0; c < 3; ++c) *w++ = std::bit_cast<std::uint32_t>(frame.rgba[i][c]);
        *w++ = std::bit_cast<std::uint32_t>(alpha[i]);
        if (frame.hasDepth()) {
            const float d = frame.depth[i];
            *w++ = std::bit_cast<std::uint32_t>(
                d == std::numeric_limits<float>::infinity() ? kExrBackgroundDepth : d);
        }
        if (frame.hasNormal())
            for (int c = 0; c < 3; ++c) *w++ = std::bit_cast<std::uint32_t>(frame.normal[i][c]);
        if (!frame.objectId.empty()) *w++ = frame.objectId[i];
        if (!frame.primitiveId.empty()) *w++ = frame.primitiveId[i];
        if (!info.materialId.empty()) *w++ = info.materialId[i];
    }
    if (cryptoObject)
        writeCryptoLayer({kCryptoObject, &frame.objectId, &info.objectNames, firstCrypto[0]}, alpha,
                         nch, out.words, out.spec);
    if (cryptoMaterial)
        writeCryptoLayer({kCryptoMaterial, &info.materialId, &info.materialNames, firstCrypto[1]},
                         alpha, nch, out.words, out.spec);
    return out;
}

namespace {

std::vector<std::string> namesFromJson(const std::string& text) {
    std::vector<std::string> names;
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (!j.is_array()) return names;
    for (const nlohmann::json& e : j) names.push_back(e.is_string() ? e.get<std::string>() : "");
    return names;
}

// A 4x4 float matrix attribute into `m`; false when absent or of another type.
bool readMatrix(const ImageSpec& spec, const char* name, glm::mat4& m) {
    const OIIO::ParamValue* p = spec.find_attribute(name, OIIO::TypeMatrix44);
    if (!p) return false;
    std::memcpy(&m[0][0], p->data(), sizeof(float) * 16);
    return true;
}

}  // namespace

void readExrInfo(const ImageSpec& spec, FrameInfo& info) {
    info.software = spec.get_string_attribute("Software");
    info.renderer = spec.get_string_attribute(kRendererAttribute);
    info.shading = spec.get_string_attribute(kShadingAttribute);
    info.reflection = spec.get_string_attribute(kReflectionAttribute);
    info.sceneName = spec.get_string_attribute(kSceneAttribute);
    info.sceneFingerprint = spec.get_string_attribute(kFingerprintAttribute);
    info.hasCamera = readMatrix(spec, kWorldToCamera, info.cameraFromWorld) &&
                     readMatrix(spec, kWorldToNdc, info.ndcFromWorld);
    info.objectNames = namesFromJson(spec.get_string_attribute(kObjectsAttribute));
    info.materialNames = namesFromJson(spec.get_string_attribute(kMaterialsAttribute));
}

void restoreBackgroundDepth(const ImageSpec& spec, std::vector<float>& depth) {
    const OIIO::ParamValue* p = spec.find_attribute(kBackgroundDepthAttribute, OIIO::TypeFloat);
    if (!p) return;
    const float background = p->get_float();
    for (float& d : depth)
        if (d == background) d = std::numeric_limits<float>::infinity();
}

}  // namespace shadediff::frame_detail
