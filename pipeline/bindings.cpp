#include "pipeline/bindings.h"

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "src/util/embedded.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/json_schema.h"

namespace shadediff::pipeline {

namespace bindings_schema {  // pipeline/bindings.schema.json, embedded (CMakeLists.txt)
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace bindings_schema

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using raster::LightList;
using raster::Quantity;

const JsonSchema& bindingsSchema() {
    static const JsonSchema schema(
        std::string(bindings_schema::kFiles[0].data, bindings_schema::kFiles[0].size));
    return schema;
}

// Every quantity by its bindings-file name (per-light ones without their list).
constexpr Quantity kQuantities[] = {
    Quantity::Zero,
    Quantity::One,
    Quantity::Model,
    Quantity::View,
    Quantity::Projection,
    Quantity::ModelView,
    Quantity::ModelViewProjection,
    Quantity::NormalMatrix,
    Quantity::NormalMatrixView,
    Quantity::Eye,
    Quantity::Ambient,
    Quantity::LightCount,
    Quantity::PointLightCount,
    Quantity::SpotLightCount,
    Quantity::DirectionalLightCount,
    Quantity::LightType,
    Quantity::LightPosition,
    Quantity::LightPositionView,
    Quantity::LightDirection,
    Quantity::LightDirectionView,
    Quantity::LightDiffuse,
    Quantity::LightSpecular,
    Quantity::LightAttenuation,
    Quantity::LightKc,
    Quantity::LightKl,
    Quantity::LightKq,
    Quantity::LightCosCutoff,
    Quantity::LightCosInner,
    Quantity::LightCutoffDegrees,
    Quantity::LightInnerDegrees,
    Quantity::LightExponent,
    Quantity::LightFalloff,
    Quantity::MaterialKa,
    Quantity::MaterialKd,
    Quantity::MaterialKs,
    Quantity::MaterialNs,
    Quantity::MaterialRoughness,
    Quantity::MaterialD,
    Quantity::Texture,
    Quantity::HasTexture,
};
constexpr LightList kLists[] = {LightList::All, LightList::Point, LightList::Spot,
                                LightList::Directional};

std::string quantityList() {
    std::string global, light, material;
    for (Quantity q : kQuantities) {
        std::string& s = raster::isLightQuantity(q)      ? light
                         : raster::isMaterialQuantity(q) ? material
                                                         : global;
        s += (s.empty() ? "" : ", ") + std::string(raster::toString(q));
    }
    return global +
           "; per light (lights[].X, point_lights[].X, spot_lights[].X, "
           "directional_lights[].X): " +
           light + "; material.X: " + material;
}

std::optional<Quantity> quantityNamed(const std::string& name) {
    for (Quantity q : kQuantities)
        if (name == raster::toString(q)) return q;
    return std::nullopt;
}

// "point_lights[].kc", "lights[0].position", "material.ns", "eye" into `b`;
// false when the text names no quantity.
bool parseQuantity(const std::string& text, raster::UniformBinding& b) {
    for (LightList list : kLists) {
        const std::string prefix = std::string(raster::toString(list)) + "[";
        if (text.rfind(prefix, 0) != 0) continue;
        const std::size_t close = text.find(']', prefix.size());
        if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != '.')
            return false;
        const std::string index = text.substr(prefix.size(), close - prefix.size());
        if (!index.empty()) {
            if (index.size() > 4 || index.find_first_not_of("0123456789") != std::string::npos)
                return false;
            b.lightIndex = std::stoi(index);
        }
        const auto q = quantityNamed(text.substr(close + 2));
        if (!q || !raster::isLightQuantity(*q)) return false;
        b.lights = list;
        b.quantity = *q;
        return true;
    }
    std::string name = text;
    const bool material = name.rfind("material.", 0) == 0;
    if (material) name = name.substr(9);
    const auto q = quantityNamed(name);
    if (!q || raster::isLightQuantity(*q)) return false;
    const bool isMaterial =
        raster::isMaterialQuantity(*q) || *q == Quantity::Texture || *q == Quantity::HasTexture;
    // ka, kd, ... only as material.ka; texture and has_texture either way.
    if (raster::isMaterialQuantity(*q) && !material) return false;
    if (material && !isMaterial) return false;
    b.quantity = *q;
    return true;
}

LightType lightTypeNamed(const std::string& s) {
    return s == "point" ? LightType::Point : s == "spot" ? LightType::Spot : LightType::Directional;
}

std::string resolve(const std::string& bindingsFile, const std::string& path) {
    if (path.empty() || fs::path(path).is_absolute()) return path;
    const fs::path dir = fs::path(bindingsFile).parent_path();
    return dir.empty() ? path : (dir / path).lexically_normal().string();
}

}  // namespace

Bindings parseBindings(const std::string& path, const std::string& text) {
    const json doc = parseJsonText(path, text, "a bindings file");
    const JsonLocations where(path, text);
    if (!doc.is_object()) throwBadInput(where.value(""), "a bindings file must be a JSON object");
    if (doc.contains("version") && doc["version"] != 1)
        throwBadInput(where.value("/version"),
                      "unsupported bindings version " + describeJson(doc["version"]) +
                          " (this shadediff reads shadediff-bindings/1: \"version\": 1)");
    bindingsSchema().validate(doc, where);
    Bindings b;
    b.file = path;
    b.program.bindingsFile = path;
    if (doc.contains("vertex")) b.vertexName = doc["vertex"].get<std::string>();
    if (doc.contains("fragment")) b.fragmentName = doc["fragment"].get<std::string>();
    b.vertexFile = resolve(path, b.vertexName);
    b.fragmentFile = resolve(path, b.fragmentName);
    if (doc.contains("shading"))
        b.shading = doc["shading"] == "gouraud" ? Shading::Gouraud : Shading::Phong;
    if (doc.contains("reflection"))
        b.reflection = doc["reflection"] == "phong" ? Reflection::Phong : Reflection::BlinnPhong;
    if (doc.contains("supports"))
        for (const json& s : doc["supports"]) b.supports.push_back(lightTypeNamed(s));
    else
        b.supports = {LightType::Point, LightType::Directional, LightType::Spot};
    for (const auto& [name, attribute] : doc["attributes"].items()) {
        const std::string a = attribute.get<std::string>();
        const raster::Attribute which = a == "position" ? raster::Attribute::Position
                                        : a == "normal" ? raster::Attribute::Normal
                                                        : raster::Attribute::Uv;
        b.program.attributes.push_back(
            {name, which, where.key(jsonPointerAppend("/attributes", name))});
    }
    b.program.output = doc["output"].get<std::string>();
    b.program.outputWhere = where.value("/output");
    for (const auto& [name, quantity] : doc["uniforms"].items()) {
        raster::UniformBinding u;
        u.name = name;
        u.quantityText = quantity.get<std::string>();
        const std::string pointer = jsonPointerAppend("/uniforms", name);
        u.where = where.value(pointer);
        if (!parseQuantity(u.quantityText, u))
            throwBadInput(u.where, "uniform '" + name + "': unknown quantity '" + u.quantityText +
                                       "' (the quantities: " + quantityList() + ")");
        const bool nameExpands = name.find("[]") != std::string::npos;
        const bool quantityExpands = raster::isLightQuantity(u.quantity) && u.lightIndex < 0;
        const bool constant = u.quantity == Quantity::Zero || u.quantity == Quantity::One;
        if (quantityExpands && !nameExpands)
            throwBadInput(u.where, "uniform '" + name + "' is bound to '" + u.quantityText +
                                       "', which expands over the lights, but the name has no "
                                       "[] to expand (write '" +
                                       name + "[]...' or give the light's index in the quantity)");
        if (nameExpands && !quantityExpands && !constant)
            throwBadInput(u.where, "uniform '" + name + "' expands over [] but '" + u.quantityText +
                                       "' is one value (use lights[].X, " +
                                       "point_lights[].X, ... or zero/one)");
        b.program.uniforms.push_back(std::move(u));
    }
    return b;
}

Bindings loadBindings(const std::string& path) { return parseBindings(path, readTextFile(path)); }

raster::BoundProgram loadProgram(const Bindings& b, const std::string& vertex,
                                 const std::string& fragment) {
    raster::BoundProgram p = b.program;
    p.vertexFile = vertex.empty() ? b.vertexFile : vertex;
    p.fragmentFile = fragment.empty() ? b.fragmentFile : fragment;
    if (p.vertexFile.empty())
        throwBadInput({b.file, 0, 0},
                      "no vertex stage: the bindings name no \"vertex\" and "
                      "there is no --vertex");
    if (p.fragmentFile.empty())
        throwBadInput({b.file, 0, 0},
                      "no fragment stage: the bindings name no \"fragment\" "
                      "and there is no --fragment");
    p.vertex = readTextFile(p.vertexFile);
    p.fragment = readTextFile(p.fragmentFile);
    return p;
}

std::string unsupportedLights(const std::vector<LightType>& supports,
                              const std::vector<Light>& lights) {
    bool missing = false;
    for (const Light& l : lights)
        missing = missing || std::find(supports.begin(), supports.end(), l.type) == supports.end();
    if (!missing) return {};
    std::string names;
    const LightType order[] = {LightType::Point, LightType::Directional, LightType::Spot};
    std::vector<std::string> have;
    for (LightType t : order)
        if (std::find(supports.begin(), supports.end(), t) != supports.end())
            have.push_back(t == LightType::Point  ? "point"
                           : t == LightType::Spot ? "spot"
                                                  : "directional");
    for (std::size_t i = 0; i < have.size(); ++i)
        names += (i == 0 ? "" : i + 1 == have.size() ? " and " : ", ") + have[i];
    return "your program handles " + names + " lights only";
}

}  // namespace shadediff::pipeline
