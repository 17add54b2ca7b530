#include "cli/scene_json.h"

#include <cstdio>

#include "src/error.h"
#include "src/files.h"
#include "src/scene_loader.h"

namespace shadediff::cli {
namespace {

using json = nlohmann::ordered_json;

json vec3(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }

const char* lightName(LightType t) {
    return t == LightType::Point ? "point" : t == LightType::Directional ? "directional" : "spot";
}

json lightJson(const Light& l) {
    json j = {{"type", lightName(l.type)}};
    if (l.type != LightType::Directional) j["position"] = vec3(l.position);
    if (l.type != LightType::Point) j["direction"] = vec3(l.direction);
    j["diffuse"] = vec3(l.diffuse);
    j["specular"] = vec3(l.specular);
    if (l.type != LightType::Directional) j["attenuation"] = vec3(l.attenuation);
    if (l.type == LightType::Spot) {
        j["cutoff_deg"] = l.cutoffDeg;
        if (l.falloff == SpotFalloff::Smoothstep) j["inner_deg"] = l.innerDeg;
        if (l.falloff == SpotFalloff::Exponent) j["exponent"] = l.exponent;
    }
    return j;
}

}  // namespace

json builtinScenesJson() {
    json list = json::array();
    for (const BuiltinScene& s : builtinScenes()) {
        const Scene scene = loadScene(s.path);
        list.push_back({{"name", s.name}, {"description", scene.description}, {"path", s.path}});
    }
    return list;
}

json checkJson(const Scene& s) {
    const Camera& c = s.camera;
    json lights = json::array();
    for (const Light& l : s.lights) lights.push_back(lightJson(l));
    json materials = json::array();
    for (const Material& m : s.materials)
        materials.push_back({{"name", m.name},
                             {"ka", vec3(m.ka)},
                             {"kd", vec3(m.kd)},
                             {"ks", vec3(m.ks)},
                             {"ns", m.ns},
                             {"roughness", m.roughness},
                             {"d", m.d},
                             {"illum", m.illum},
                             {"map_kd", m.mapKd.empty() ? json(nullptr) : json(m.mapKd)}});
    json objects = json::array();
    for (const Object& o : s.objects)
        objects.push_back({{"type", toString(o.type)},
                           {"name", o.name},
                           {"triangles", o.mesh.triangles.size()},
                           {"vertices", o.mesh.positions.size()},
                           {"file", o.file.empty() ? json(nullptr) : json(o.file)}});
    const Bounds b = bounds(s);
    char print[17];
    std::snprintf(print, sizeof print, "%016llx", static_cast<unsigned long long>(fingerprint(s)));
    return {
        {"schema", "shadediff-check/1"},
        {"name", s.name},
        {"file", s.file},
        {"description", s.description},
        {"fingerprint", print},
        {"image",
         {{"width", s.image.width},
          {"height", s.image.height},
          {"background", vec3(s.image.background)}}},
        {"camera",
         {{"position", vec3(c.position)},
          {"target", vec3(c.target)},
          {"up", vec3(c.up)},
          {"fov_y_deg", c.fovYDeg},
          {"near", c.near},
          {"far", c.far}}},
        {"render",
         {{"shading", toString(s.render.shading)},
          {"reflection", toString(s.render.reflection)},
          {"spp", s.render.spp},
          {"msaa", s.render.msaa},
          {"two_sided", s.render.twoSided}}},
        {"ambient", vec3(s.ambient)},
        {"lights", lights},
        {"materials", materials},
        {"objects", objects},
        {"triangles", s.triangleCount()},
        {"bounds", b.empty() ? json(nullptr) : json({{"min", vec3(b.min)}, {"max", vec3(b.max)}})},
        {"warnings", s.warnings},
    };
}

std::string builtinSceneText(const std::string& name) {
    const std::string bare =
        name.size() > 5 && name.ends_with(".json") ? name.substr(0, name.size() - 5) : name;
    for (const BuiltinScene& s : builtinScenes())
        if (s.name == bare) return readFile(s.path);
    throw Error(ExitCode::BadInput,
                "scene show: no built-in scene \"" + name + "\" (shadediff scenes lists them)");
}

}  // namespace shadediff::cli
