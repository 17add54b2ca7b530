#include "pipeline/manifest.h"

#include <fnmatch.h>
#include <glob.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "pipeline/run.h"
#include "src/util/embedded.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/json_locations.h"
#include "src/util/json_schema.h"

namespace shadediff::pipeline {

namespace manifest_schema {  // pipeline/manifest.schema.json, embedded (CMakeLists.txt)
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace manifest_schema

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

const JsonSchema& manifestSchema() {
    static const JsonSchema schema(embeddedText(
        {manifest_schema::kFiles, manifest_schema::kFileCount}, "manifest.schema.json", "suite"));
    return schema;
}

// The keys a list expands, in expansion order (the last varies fastest).
constexpr const char* kAxes[] = {"scene", "renderer", "shading", "reflection",
                                 "size",  "msaa",     "spp",     "against"};

// A manifest value with the pointer it was written at (in the case or in
// the defaults), so every later check points at the user's line.
struct Field {
    const json* value = nullptr;
    std::string pointer;
};

// What a glob names, sorted: without a '/', built-in scenes ("teapot-*");
// with one, scene files relative to the manifest ("./*.json",
// "scenes/*.json"; JSON files but the manifest itself). A plain name is itself.
std::vector<std::string> expandSceneGlob(const std::string& manifest, const std::string& pattern) {
    if (pattern.find_first_of("*?[") == std::string::npos) return {pattern};
    std::set<std::string> out;
    if (pattern.find('/') == std::string::npos) {
        for (const BuiltinScene& s : builtinScenes())
            if (fnmatch(pattern.c_str(), s.name.c_str(), 0) == 0) out.insert(s.name);
        return {out.begin(), out.end()};
    }
    const fs::path base = fs::absolute(manifest).parent_path();
    glob_t g{};
    if (!isBuiltinPath(manifest) && glob((base / pattern).c_str(), 0, nullptr, &g) == 0)
        for (std::size_t i = 0; i < g.gl_pathc; ++i) {
            const fs::path p = g.gl_pathv[i];
            std::error_code ec;
            if (p.extension() == ".json" && fs::is_regular_file(p, ec) &&
                !fs::equivalent(p, manifest, ec))
                out.insert(fs::relative(p, base).generic_string());
        }
    globfree(&g);
    return {out.begin(), out.end()};
}

// The values of one axis: a list's elements, a glob's matches, or the one value.
std::vector<json> axisValues(const std::string& manifest, const std::string& key, const json& v,
                             const SourceLocation& at) {
    std::vector<json> values;
    for (const json& e : v.is_array() ? v : json::array({v})) {
        if (key != "scene") {
            values.push_back(e);
            continue;
        }
        const std::vector<std::string> names = expandSceneGlob(manifest, e.get<std::string>());
        if (names.empty())
            throwBadInput(at, "scene pattern " + e.dump() + " matches no built-in scene or file");
        for (const std::string& n : names) values.emplace_back(n);
    }
    return values;
}

std::string valueText(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// The name a scene value gives {scene}: a built-in name, or a file's stem.
std::string sceneLabel(const std::string& scene) {
    return fs::path(scene).extension() == ".json" ? fs::path(scene).stem().string() : scene;
}

std::string resolveScene(const std::string& manifest, const std::string& scene,
                         const SourceLocation& at) {
    std::error_code ec;
    const std::string relative = resolveRelative(manifest, scene);
    if (!isBuiltinPath(relative) && fs::is_regular_file(relative, ec)) return relative;
    if (scene.find('/') == std::string::npos)
        if (std::optional<std::string> builtin = resolveSceneArgument(scene);
            builtin && isBuiltinPath(*builtin))
            return *builtin;
    std::string names;
    for (const BuiltinScene& s : builtinScenes()) names += (names.empty() ? "" : ", ") + s.name;
    throwBadInput(at, "no scene file " + relative + " and no built-in scene \"" + scene +
                          "\" (built-in: " + names + ")");
}

template <typename E, std::size_t N>
E enumValue(const json& v, const E (&values)[N]) {
    return *parseEnum(v.get<std::string>(), values);  // the schema admits only these names
}

// `pattern` with its {key} placeholders replaced by `values`; `used` gets
// the keys it named.
std::string substitute(const std::string& pattern, const std::map<std::string, std::string>& values,
                       const SourceLocation& at, std::set<std::string>& used) {
    static const std::regex placeholder(R"(\{([a-z_]+)\})");
    std::string out;
    std::size_t last = 0;
    for (auto it = std::sregex_iterator(pattern.begin(), pattern.end(), placeholder);
         it != std::sregex_iterator(); ++it) {
        const std::string key = (*it)[1];
        const auto v = values.find(key);
        if (v == values.end()) {
            std::string known;
            for (const auto& [k, value] : values) known += (known.empty() ? "" : ", ") + k;
            throwBadInput(at, "unknown placeholder {" + key + "} (known: " + known + ")");
        }
        out += pattern.substr(last, std::size_t(it->position()) - last) + v->second;
        last = std::size_t(it->position() + it->length());
        used.insert(key);
    }
    return out + pattern.substr(last);
}

// The case's name: its placeholders substituted; keys that vary in this case
// but are not named are appended as "-value", so expansions get distinct names.
std::string caseName(const std::string& pattern, const std::map<std::string, std::string>& values,
                     const std::set<std::string>& varying, const SourceLocation& at) {
    std::set<std::string> used;
    std::string name = substitute(pattern, values, at, used);
    for (const char* key : kAxes)
        if (varying.count(key) && !used.count(key)) name += "-" + values.at(key);
    static const std::regex allowed("[A-Za-z0-9._+-]+");
    if (!std::regex_match(name, allowed))
        throwBadInput(at, "case name \"" + name +
                              "\" has characters other than letters, digits and . _ + - (it "
                              "names a folder and a JUnit test case)");
    return name;
}

// One combination of axis values into a case; returns false when the
// combination cannot run (raster + exact, twin of a ray tracer, pixel error
// against a twin), with `why` saying so.
bool makeCase(const std::string& manifest, const std::map<std::string, Field>& fields,
              const std::map<std::string, json>& axis, const JsonLocations& where, SuiteCase& c,
              std::string& why) {
    auto at = [&](const std::string& key) {
        const auto f = fields.find(key);
        return where.value(f == fields.end() ? "" : f->second.pointer);
    };
    auto plain = [&](const std::string& key) -> const json* {
        const auto f = fields.find(key);
        return f == fields.end() ? nullptr : f->second.value;
    };
    if (!axis.count("scene"))
        throwBadInput(at("name"), "case has no \"scene\" (nor do the defaults)");
    c.scene = axis.at("scene").get<std::string>();
    c.sceneFile = resolveScene(manifest, c.scene, at("scene"));
    if (axis.count("renderer")) c.renderer = enumValue(axis.at("renderer"), kRenderers);
    if (axis.count("shading")) c.shading = enumValue(axis.at("shading"), kShadings);
    if (axis.count("reflection")) {
        c.reflection = enumValue(axis.at("reflection"), kReflections);
        c.reflectionSet = true;
    }
    if (axis.count("size"))
        std::sscanf(axis.at("size").get<std::string>().c_str(), "%dx%d", &c.width, &c.height);
    if (axis.count("msaa") && c.renderer == Renderer::Raster) c.msaa = axis.at("msaa").get<int>();
    if (axis.count("spp") && c.renderer == Renderer::Raytrace) c.spp = axis.at("spp").get<int>();
    if (axis.count("against")) c.against = enumValue(axis.at("against"), kAgainst);
    if (const json* v = plain("metric")) c.metric = enumValue(*v, kSuiteMetrics);
    if (const json* v = plain("mask")) c.mask = enumValue(*v, kSuiteMasks);
    if (const json* v = plain("fail_percent")) c.failPercent = v->get<double>();
    if (const json* v = plain("flip")) {
        if (v->contains("mean")) c.flipRule.failMean = v->at("mean").get<double>();
        if (v->contains("percentile")) {
            c.flipRule.percentile = v->at("percentile")[0].get<double>();
            c.flipRule.percentileThreshold = v->at("percentile")[1].get<double>();
        }
    }
    if (c.renderer == Renderer::Raster && c.shading == Shading::Exact) {
        why = "the rasterizer has no exact shading";
        return false;
    }
    if (c.against == Against::Twin && c.renderer != Renderer::Raster) {
        why = "a twin is the ray tracer's copy of a raster render; this case ray traces";
        return false;
    }
    if (c.against == Against::Twin && c.metric == SuiteMetric::Pixel) {
        why = "a twin samples where the rasterizer did: only the shading error applies";
        return false;
    }
    if (const json* v = plain("fail")) {
        c.fail = v->get<double>();
    } else if (c.against == Against::Exact) {
        why = "a case against exact needs \"fail\" (its bound: the mode's error is not zero)";
        throwBadInput(at("name"), why);
    } else {
        c.fail = kDefaultFailTwin;
    }
    return true;
}

}  // namespace

const char* toString(Against a) {
    return a == Against::Exact ? "exact" : a == Against::Twin ? "twin" : "golden";
}
const char* toString(SuiteMetric m) { return m == SuiteMetric::Shading ? "shading" : "pixel"; }
const char* toString(SuiteMask m) { return m == SuiteMask::Interior ? "interior" : "all"; }

std::string describeCase(const SuiteCase& c) {
    std::string s = std::string(toString(c.renderer)) + " " + toString(c.shading) + " " +
                    (c.reflectionSet ? toString(c.reflection) : "scene-reflection");
    s += " " + (c.width > 0 ? std::to_string(c.width) + "x" + std::to_string(c.height)
                            : std::string("scene-size"));
    if (c.msaa > 0) s += " msaa=" + std::to_string(c.msaa);
    if (c.spp > 0) s += " spp=" + std::to_string(c.spp);
    char bound[64];
    std::snprintf(bound, sizeof bound, "%g", c.fail);
    s += " vs " + std::string(toString(c.against));
    if (c.against == Against::Golden) s += " " + c.golden;
    s += " (" + std::string(c.against == Against::Golden ? "image" : toString(c.metric)) + ", " +
         toString(c.mask) + ") <= " + bound;
    if (c.failPercent > 0) {
        char p[32];
        std::snprintf(p, sizeof p, "%g", c.failPercent);
        s += " on all but " + std::string(p) + "%";
    }
    return s;
}

Manifest loadManifestFromText(const std::string& path, const std::string& text) {
    const json doc = parseJsonText(path, text, "a manifest");
    const JsonLocations where(path, text);
    if (!doc.is_object()) throwBadInput(where.value(""), "a manifest must be a JSON object");
    if (doc.contains("version") && doc["version"] != 1)
        throwBadInput(where.value("/version"), "unsupported manifest version " +
                                                   describeJson(doc["version"]) +
                                                   " (this shadediff reads version 1)");
    manifestSchema().validate(doc, where);

    Manifest m;
    m.file = path;
    m.description = doc.value("description", "");
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char ch : text) h = (h ^ ch) * 1099511628211ull;
    m.fingerprint = h;

    std::map<std::string, int> lines;  // case name -> its line, for duplicates
    const json& cases = doc["cases"];
    for (std::size_t i = 0; i < cases.size(); ++i) {
        const std::string casePointer = "/cases/" + std::to_string(i);
        std::map<std::string, Field> fields;
        if (doc.contains("defaults"))
            for (const auto& [key, v] : doc["defaults"].items())
                fields[key] = {&v, jsonPointerAppend("/defaults", key)};
        for (const auto& [key, v] : cases[i].items())
            fields[key] = {&v, jsonPointerAppend(casePointer, key)};
        const SourceLocation nameAt = where.value(casePointer + "/name");

        // The cartesian product of the axes, the last varying fastest.
        std::vector<std::map<std::string, json>> combos(1);
        std::set<std::string> varying;
        for (const char* key : kAxes) {
            const auto f = fields.find(key);
            if (f == fields.end()) continue;
            const std::vector<json> values =
                axisValues(path, key, *f->second.value, where.value(f->second.pointer));
            if (values.size() > 1) varying.insert(key);
            std::vector<std::map<std::string, json>> next;
            for (const auto& c : combos)
                for (const json& v : values) {
                    next.push_back(c);
                    next.back()[key] = v;
                }
            combos = std::move(next);
        }
        for (const auto& axis : combos) {
            SuiteCase c;
            c.line = nameAt.line;
            std::string why;
            if (!makeCase(path, fields, axis, where, c, why)) {
                if (combos.size() == 1) throwBadInput(nameAt, why);
                continue;  // an expansion's combination that cannot run
            }
            std::map<std::string, std::string> values;
            for (const auto& [key, v] : axis) values[key] = valueText(v);
            values["scene"] = sceneLabel(c.scene);
            values["renderer"] = toString(c.renderer);
            values["shading"] = toString(c.shading);
            values["against"] = toString(c.against);
            c.name = caseName(cases[i]["name"].get<std::string>(), values, varying, nameAt);
            values["name"] = c.name;
            std::set<std::string> used;
            if (const auto f = fields.find("golden"); f != fields.end())
                c.golden =
                    resolveRelative(path, substitute(f->second.value->get<std::string>(), values,
                                                     where.value(f->second.pointer), used));
            else
                c.golden = resolveRelative(path, "goldens/" + c.name + ".exr");
            if (const auto [it, fresh] = lines.emplace(c.name, c.line); !fresh)
                throwBadInput(nameAt, "duplicate case name \"" + c.name + "\" (first at line " +
                                          std::to_string(it->second) + ")");
            c.order = int(m.cases.size());
            m.cases.push_back(std::move(c));
        }
    }
    return m;
}

Manifest loadManifest(const std::string& path) {
    std::string text;
    try {
        text = readTextFile(path);
    } catch (const Error& e) {
        throw Error(ExitCode::BadInput, e.where(), e.message());
    }
    return loadManifestFromText(path, text);
}

}  // namespace shadediff::pipeline
