// The attributes frame_exr.cpp writes, read back from the spec OIIO reads
// (part of the image I/O module, src/image/imageio.h).
#include "src/image/imageio/oiio_parts.h"

#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

namespace shadediff::frame_detail {

using OIIO::ImageSpec;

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
    info.hasCamera = readMatrix(spec, kOiioWorldToCamera, info.cameraFromWorld) &&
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
