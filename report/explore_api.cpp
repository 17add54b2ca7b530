#include "report/explore_api.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "src/scene/scene.h"
#include "src/util/error.h"
#include "src/util/json_schema.h"

namespace shadediff::report {
namespace {

using json = nlohmann::ordered_json;
using pipeline::ExploreParams;

constexpr std::pair<const char*, LightType> kLightTypes[] = {
    {"point", LightType::Point},
    {"directional", LightType::Directional},
    {"spot", LightType::Spot}};
const char* lightTypeName(LightType t) {
    for (const auto& [name, type] : kLightTypes)
        if (type == t) return name;
    return "point";
}

json figuresJson(const pipeline::ExploreFigures& f) {
    json j;
    j["max"] = f.max ? json(*f.max) : json(nullptr);
    j["rmse"] = f.rmse ? json(*f.rmse) : json(nullptr);
    j["pixels"] = f.pixels;
    return j;
}

double number(const json& v, const std::string& field, double lo, double hi, bool openLow) {
    if (!v.is_number()) throw BadField{field, "expected a number, got " + v.dump()};
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || (openLow && x <= lo) || x > hi) {
        char range[96];
        std::snprintf(range, sizeof range, "%s%g, %g]", openLow ? "(" : "[", lo, hi);
        throw BadField{field, v.dump() + " is out of range " + range};
    }
    return x;
}

template <typename E, std::size_t N>
E named(const json& v, const std::string& field, const E (&values)[N]) {
    if (v.is_string())
        if (const auto e = parseEnum(v.get<std::string>(), values)) return *e;
    throw BadField{field, v.dump() + " is not one of " + enumNames(values)};
}

void onlyFields(const json& o, const std::string& where, std::set<std::string> known) {
    for (const auto& [key, value] : o.items())
        if (!known.count(key))
            throw BadField{where.empty() ? key : where + "." + key, "unknown field"};
}

void parseMaterial(const json& m, ExploreParams& p) {
    if (!m.is_object()) throw BadField{"material", "expected an object"};
    onlyFields(m, "material", {"name", "ns", "roughness"});
    if (!m.contains("name") || !m["name"].is_string())
        throw BadField{"material.name", "expected the name of a material"};
    const auto it = p.materials.find(m["name"].get<std::string>());
    if (it == p.materials.end()) {
        std::string known;
        for (const auto& [name, e] : p.materials) known += (known.empty() ? "" : ", ") + name;
        throw BadField{"material.name",
                       m["name"].dump() + " is not a material of the scene (" + known + ")"};
    }
    if (m.contains("ns"))
        it->second.ns = float(number(m["ns"], "material.ns", 0, pipeline::kMaxExploreNs, false));
    if (m.contains("roughness"))
        it->second.roughness = float(number(m["roughness"], "material.roughness", 0, 1, false));
}

void parseLight(const json& l, ExploreParams& p, const Bounds& reach) {
    if (!l.is_object()) throw BadField{"light", "expected an object"};
    onlyFields(l, "light", {"index", "position", "type"});
    const double count = double(p.lights.size());
    if (count == 0) throw BadField{"light", "the scene has no light"};
    const int index =
        l.contains("index") ? int(number(l["index"], "light.index", 0, count - 1, false)) : 0;
    if (l.contains("index") && l["index"].get<double>() != double(index))
        throw BadField{"light.index", l["index"].dump() + " is not a whole number"};
    auto& edit = p.lights[std::size_t(index)];
    if (l.contains("type")) {
        const json& t = l["type"];
        bool found = false;
        for (const auto& [name, type] : kLightTypes)
            if (t.is_string() && t.get<std::string>() == name) edit.type = type, found = true;
        if (!found)
            throw BadField{"light.type", t.dump() + " is not one of point, directional, spot"};
    }
    if (l.contains("position")) {
        const json& pos = l["position"];
        if (!pos.is_array() || pos.size() != 3)
            throw BadField{"light.position", "expected [x, y, z]"};
        for (int c = 0; c < 3; ++c)
            edit.position[c] =
                float(number(pos[std::size_t(c)], "light.position[" + std::to_string(c) + "]",
                             reach.min[c], reach.max[c], false));
    }
}

}  // namespace

json exploreStateJson(const pipeline::ExploreSession& s, const ExploreParams& p) {
    json j;
    j["scene"] = s.scene().name;
    j["width"] = s.width();
    j["height"] = s.height();
    j["shading"] = toString(p.shading);
    j["reflection"] = toString(p.reflection);
    j["tessellation"] = p.tessellation;
    j["materials"] = json::array();
    for (const auto& [name, m] : p.materials)
        j["materials"].push_back({{"name", name}, {"ns", m.ns}, {"roughness", m.roughness}});
    j["lights"] = json::array();
    const Bounds reach = s.lightBounds();
    for (std::size_t i = 0; i < p.lights.size(); ++i) {
        const auto& l = p.lights[i];
        j["lights"].push_back({{"index", i},
                               {"type", lightTypeName(l.type)},
                               {"position", {l.position.x, l.position.y, l.position.z}}});
    }
    j["limits"] = {{"tessellation", {0, pipeline::kMaxExploreTessellation}},
                   {"ns", {0, pipeline::kMaxExploreNs}},
                   {"roughness", {0, 1}},
                   {"position_min", {reach.min.x, reach.min.y, reach.min.z}},
                   {"position_max", {reach.max.x, reach.max.y, reach.max.z}}};
    return j;
}

json exploreResultJson(const pipeline::ExploreResult& r, std::uint64_t generation) {
    json j;
    j["figures"] = {{"interior", figuresJson(r.interior)}, {"all", figuresJson(r.all)}};
    j["images"] = json::object();
    for (const char* name : {"raster", "reference", "heatmap", "attribution"})
        j["images"][name] = "/images/" + std::string(name) + ".png?g=" + std::to_string(generation);
    j["timings_ms"] = {{"raster", r.timings.raster},
                       {"reference", r.timings.reference},
                       {"compare", r.timings.compare},
                       {"encode", r.timings.encode},
                       {"total", r.timings.total}};
    j["reference_rendered"] = r.referenceRendered;
    j["generation"] = generation;
    return j;
}

json exploreFlipJson(const pipeline::ExploreSession::Flip& f, std::uint64_t generation) {
    json j;
    j["flip"] = {
        {"mean", f.mean ? json(*f.mean) : json(nullptr)}, {"pixels", f.pixels}, {"ms", f.ms}};
    j["generation"] = generation;
    return j;
}

std::optional<std::uint64_t> parseGeneration(const std::string& text) {
    if (text.empty() || text.size() > 19) return std::nullopt;
    std::uint64_t g = 0;
    for (const char c : text) {
        if (c < '0' || c > '9') return std::nullopt;
        g = g * 10 + std::uint64_t(c - '0');
    }
    return g;
}

ExploreParams parseExploreBody(const std::string& body, const ExploreParams& current,
                               const Bounds& lightReach) {
    if (body.size() > kMaxExploreBody)
        throw BadField{"body", std::to_string(body.size()) + " bytes, more than the limit of " +
                                   std::to_string(kMaxExploreBody)};
    json j;
    try {
        checkJsonDepth("body", body);  // the limit every user JSON has (docs/limits.md)
        j = json::parse(body);
    } catch (const Error& e) {
        throw BadField{"body", e.what()};
    } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999
        throw BadField{"body", std::string("invalid JSON: ") + e.what()};
    }
    if (!j.is_object()) throw BadField{"body", "expected a JSON object"};
    onlyFields(j, "", {"shading", "reflection", "tessellation", "material", "light"});
    ExploreParams p = current;
    if (j.contains("shading")) {
        static constexpr Shading kRaster[] = {Shading::Flat, Shading::Gouraud, Shading::Phong};
        p.shading = named(j["shading"], "shading", kRaster);
    }
    if (j.contains("reflection")) p.reflection = named(j["reflection"], "reflection", kReflections);
    if (j.contains("tessellation"))
        p.tessellation =
            number(j["tessellation"], "tessellation", 0, pipeline::kMaxExploreTessellation, true);
    if (j.contains("material")) parseMaterial(j["material"], p);
    if (j.contains("light")) parseLight(j["light"], p, lightReach);
    return p;
}

}  // namespace shadediff::report
