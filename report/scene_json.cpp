#include "report/scene_json.h"
#include "report/appendf.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::report {
namespace {

using json = nlohmann::ordered_json;

json vec3(glm::vec3 v) { return json::array({v.x, v.y, v.z}); }

// `text` broken at spaces into lines of at most `columns`, every line after
// the first indented by `indent` (a word longer than a line stands alone).
std::string wrap(const std::string& text, std::size_t indent, std::size_t columns) {
    std::string out, line;
    std::istringstream words(text);
    const std::size_t room = columns > indent + 20 ? columns - indent : 20;
    for (std::string word; words >> word;) {
        if (!line.empty() && line.size() + 1 + word.size() > room) {
            out += line + "\n" + std::string(indent, ' ');
            line.clear();
        }
        line += (line.empty() ? "" : " ") + word;
    }
    return out + line;
}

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

std::string fmt(glm::vec3 v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%g, %g, %g)", v.x, v.y, v.z);
    return buf;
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

std::string builtinScenesText(std::size_t columns) {
    std::size_t width = 0;
    std::vector<std::pair<std::string, std::string>> rows;
    for (const BuiltinScene& s : builtinScenes()) {
        Scene scene = loadScene(s.path);
        rows.emplace_back(s.name, scene.description);
        width = std::max(width, s.name.size());
    }
    std::string out;
    for (const auto& [name, description] : rows)
        appendf(out, "%-*s  %s\n", int(width), name.c_str(),
                wrap(description, width + 2, columns).c_str());
    return out;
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

std::string checkText(const Scene& s) {
    std::string out;
    appendf(out, "scene %s (%s)\n", s.name.c_str(), s.file.c_str());
    if (!s.description.empty()) appendf(out, "  %s\n", s.description.c_str());
    const Camera& c = s.camera;
    appendf(out, "image %dx%d, background %s\n", s.image.width, s.image.height,
            fmt(s.image.background).c_str());
    appendf(out, "camera at %s looking at %s, up %s, fov_y %g deg, near %g, far %g\n",
            fmt(c.position).c_str(), fmt(c.target).c_str(), fmt(c.up).c_str(), c.fovYDeg, c.near,
            c.far);
    appendf(out, "render %s shading, %s reflection, spp %d, msaa %d, %s\n",
            toString(s.render.shading), toString(s.render.reflection), s.render.spp, s.render.msaa,
            s.render.twoSided ? "two-sided" : "one-sided");
    appendf(out, "lights %zu, ambient %s\n", s.lights.size(), fmt(s.ambient).c_str());
    for (std::size_t i = 0; i < s.lights.size(); ++i) {
        const Light& l = s.lights[i];
        appendf(out, "  [%zu] %-11s", i, lightName(l.type));
        if (l.type != LightType::Directional) appendf(out, " at %s", fmt(l.position).c_str());
        if (l.type != LightType::Point) appendf(out, " towards %s", fmt(l.direction).c_str());
        appendf(out, ", Id %s, Is %s", fmt(l.diffuse).c_str(), fmt(l.specular).c_str());
        if (l.type != LightType::Directional)
            appendf(out, ", attenuation %s", fmt(l.attenuation).c_str());
        if (l.type == LightType::Spot) {
            appendf(out, ", cutoff %g deg", l.cutoffDeg);
            if (l.falloff == SpotFalloff::Smoothstep) appendf(out, ", inner %g deg", l.innerDeg);
            if (l.falloff == SpotFalloff::Exponent) appendf(out, ", exponent %g", l.exponent);
        }
        appendf(out, "\n");
    }
    appendf(out, "materials %zu\n", s.materials.size());
    for (const Material& m : s.materials) {
        appendf(out, "  %-20s ka %s kd %s ks %s ns %g roughness %g d %g illum %d%s%s\n",
                m.name.c_str(), fmt(m.ka).c_str(), fmt(m.kd).c_str(), fmt(m.ks).c_str(), m.ns,
                m.roughness, m.d, m.illum, m.mapKd.empty() ? "" : " map_kd ", m.mapKd.c_str());
    }
    appendf(out, "objects %zu, triangles %zu\n", s.objects.size(), s.triangleCount());
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const Object& o = s.objects[i];
        appendf(out, "  [%zu] %-8s %-16s %8zu triangles %7zu vertices", i, toString(o.type),
                o.name.c_str(), o.mesh.triangles.size(), o.mesh.positions.size());
        if (o.exact && o.exact->kind == ExactKind::Sphere)
            appendf(out, ", analytic r %g", o.exact->radius);
        if (!o.file.empty()) appendf(out, ", %s", o.file.c_str());
        appendf(out, "\n");
    }
    Bounds b = bounds(s);
    if (!b.empty()) appendf(out, "bounds %s .. %s\n", fmt(b.min).c_str(), fmt(b.max).c_str());
    if (!s.warnings.empty()) appendf(out, "warnings %zu (on stderr)\n", s.warnings.size());
    return out;
}

}  // namespace shadediff::report
