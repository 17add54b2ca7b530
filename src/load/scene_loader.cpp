#include "src/load/scene_loader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "src/mesh/model_loader.h"
#include "src/mesh/obj_loader.h"
#include "src/scene/framing.h"
#include "src/scene/primitives.h"
#include "src/util/files.h"
#include "src/util/json_locations.h"
#include "src/util/json_schema.h"
#include "src/util/limits.h"
#include "src/util/memory.h"

namespace shadediff {
namespace {

using json = nlohmann::json;

// The scene schema, with the keys of two forms and the enums of two "type"s
// (lights and objects, told apart by the path).
const JsonSchema& sceneSchema() {
    static const JsonSchema schema(
        sceneSchemaText(),
        {{"/lights", "\"rig\" or an array of lights"},
         {"/camera/frame", "\"all\" or a non-empty array of object names"}},
        [](const std::string& pointer, const std::vector<std::string>& matches) {
            for (const std::string& m : matches)
                if ((pointer.rfind("/lights/", 0) == 0) ==
                    (m.find("\"spot\"") != std::string::npos))
                    return m;
            return matches.front();
        });
    return schema;
}

// ---- reading validated values ---------------------------------------------------

// A JSON object with its pointer, so checks after the schema can still point
// at the offending line.
struct Node {
    const json& j;
    std::string pointer;
    const JsonLocations& where;
    // Set when the JSON is the scene built for a bare model file (loadScene
    // of a model): messages then name that file, without line or JSON path.
    const std::string* modelFile = nullptr;

    bool has(const char* key) const { return j.is_object() && j.contains(key); }
    Node operator[](const char* key) const {
        return {j.at(key), jsonPointerAppend(pointer, key), where, modelFile};
    }
    Node operator[](std::size_t i) const {
        return {j.at(i), jsonPointerAppend(pointer, std::to_string(i)), where, modelFile};
    }
    SourceLocation loc() const {
        return modelFile ? SourceLocation{*modelFile, 0, 0} : where.value(pointer);
    }
    // Errors name the JSON path, then what is wrong.
    [[noreturn]] void fail(const std::string& message) const {
        if (modelFile) throwBadInput(loc(), message);
        throwBadInput(loc(), (pointer.empty() ? "the top level" : pointer) + ": " + message);
    }

    float number(const char* key, float fallback) const {
        if (!has(key)) return fallback;
        float v = j.at(key).get<float>();
        if (!std::isfinite(v)) (*this)[key].fail("out of float range: " + describeJson(j.at(key)));
        return v;
    }
    int integer(const char* key, int fallback) const {
        return has(key) ? j.at(key).get<int>() : fallback;
    }
    bool boolean(const char* key, bool fallback) const {
        return has(key) ? j.at(key).get<bool>() : fallback;
    }
    std::string string(const char* key, const std::string& fallback) const {
        return has(key) ? j.at(key).get<std::string>() : fallback;
    }
    glm::vec3 vec3(const char* key, glm::vec3 fallback) const {
        if (!has(key)) return fallback;
        const json& a = j.at(key);
        glm::vec3 v(a[0].get<float>(), a[1].get<float>(), a[2].get<float>());
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
            (*this)[key].fail("out of float range: " + describeJson(a));
        return v;
    }
};

std::string quoteList(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "\"" : ", \"") + n + "\"";
    return out;
}

bool parallel(glm::vec3 a, glm::vec3 b) {
    return glm::length(glm::cross(a, b)) <= 1e-6f * glm::length(a) * glm::length(b);
}

// The camera as the file gives it; with "frame", position, target, near and
// far are left for frameScene to compute once the objects are built.
Camera readCamera(const Node& n) {
    Camera c;
    if (!n.has("camera")) return c;
    Node cam = n["camera"];
    if (cam.has("frame")) {
        for (const char* key : {"position", "target", "near", "far"})
            if (cam.has(key))
                cam[key].fail(std::string("\"") + key +
                              "\" cannot be given with \"frame\", which computes position, "
                              "target, near and far");
        c.up = cam.vec3("up", c.up);
        if (glm::length(c.up) == 0.0f) cam["up"].fail("up is zero");
        c.fovYDeg = cam.number("fov_y_deg", c.fovYDeg);
        return c;
    }
    c.position = cam.vec3("position", c.position);
    c.target = cam.vec3("target", c.target);
    c.up = cam.vec3("up", c.up);
    c.fovYDeg = cam.number("fov_y_deg", c.fovYDeg);
    c.near = cam.number("near", c.near);
    c.far = cam.number("far", c.far);
    if (c.near >= c.far) {
        Node at = cam.has("far") ? cam["far"] : cam["near"];
        at.fail("near (" + describeJson(c.near) + ") must be less than far (" +
                describeJson(c.far) + ")");
    }
    glm::vec3 view = c.target - c.position;
    if (glm::length(view) == 0.0f)
        (cam.has("target") ? cam["target"] : cam).fail("target equals the camera position");
    if (glm::length(c.up) == 0.0f) (cam.has("up") ? cam["up"] : cam).fail("up is zero");
    if (parallel(c.up, view))
        (cam.has("up") ? cam["up"] : cam)
            .fail("up " + describeJson(std::vector<float>{c.up.x, c.up.y, c.up.z}) +
                  " is parallel to the view direction (target - position)");
    return c;
}

Light readLight(const Node& n) {
    Light l;
    l.where = n.loc();
    std::string type = n.string("type", "point");
    l.type = type == "point"         ? LightType::Point
             : type == "directional" ? LightType::Directional
                                     : LightType::Spot;
    glm::vec3 color = n.vec3("color", glm::vec3(1.0f));
    float intensity = n.number("intensity", 1.0f);
    l.diffuse = n.vec3("diffuse", color) * intensity;
    l.specular = n.vec3("specular", color) * intensity;
    l.position = n.vec3("position", l.position);
    if (n.has("direction")) {
        glm::vec3 d = n.vec3("direction", l.direction);
        if (glm::length(d) == 0.0f) n["direction"].fail("direction is zero");
        l.direction = glm::normalize(d);
    }
    if (n.has("attenuation")) {
        l.attenuation = n.vec3("attenuation", l.attenuation);
        if (l.attenuation == glm::vec3(0.0f))
            n["attenuation"].fail(
                "attenuation (kc, kl, kq) is all zero: the light would be infinite");
    }
    if (l.type == LightType::Spot) {
        l.cutoffDeg = n.number("cutoff_deg", l.cutoffDeg);
        if (n.has("inner_deg") && n.has("exponent"))
            n["exponent"].fail("a spot light takes inner_deg or exponent, not both");
        if (n.has("inner_deg")) {
            l.falloff = SpotFalloff::Smoothstep;
            l.innerDeg = n.number("inner_deg", 0.0f);
            if (l.innerDeg > l.cutoffDeg)
                n["inner_deg"].fail("inner_deg (" + describeJson(l.innerDeg) +
                                    ") must not exceed cutoff_deg (" + describeJson(l.cutoffDeg) +
                                    ")");
        } else if (n.has("exponent")) {
            l.falloff = SpotFalloff::Exponent;
            l.exponent = n.number("exponent", 0.0f);
        }
    }
    return l;
}

Material readMaterial(const std::string& name, const Node& n, const std::string& sceneFile) {
    Material m;
    m.name = name;
    m.where = n.where.key(n.pointer);
    m.kd = n.vec3("kd", m.kd);
    m.ka = n.vec3("ka", m.kd);
    m.ks = n.vec3("ks", m.ks);
    m.ns = n.number("ns", m.ns);
    m.d = n.number("d", m.d);
    m.illum = n.integer("illum", m.illum);
    m.roughness = n.number("roughness", m.roughness);
    if (n.has("map_kd")) {
        m.mapKd = resolveRelative(sceneFile, n.string("map_kd", ""));
        if (!fileExists(m.mapKd)) n["map_kd"].fail("cannot read texture " + m.mapKd);
    }
    return m;
}

Transform readTransform(const Node& object) {
    Transform t;
    if (!object.has("transform")) return t;
    Node n = object["transform"];
    t.translate = n.vec3("translate", t.translate);
    t.rotateDeg = n.vec3("rotate_deg", t.rotateDeg);
    if (n.has("scale")) {
        const json& s = n.j.at("scale");
        t.scale = s.is_number() ? glm::vec3(s.get<float>()) : n.vec3("scale", t.scale);
        if (t.scale.x == 0.0f || t.scale.y == 0.0f || t.scale.z == 0.0f)
            n["scale"].fail("scale must not be zero on any axis: " + describeJson(s));
    }
    return t;
}

ObjectType objectType(const std::string& s) {
    if (s == "plane") return ObjectType::Plane;
    if (s == "cube") return ObjectType::Cube;
    if (s == "sphere") return ObjectType::Sphere;
    if (s == "cylinder") return ObjectType::Cylinder;
    if (s == "torus") return ObjectType::Torus;
    if (s == "teapot") return ObjectType::Teapot;
    return ObjectType::Mesh;
}

// What the scene loaded so far is estimated to need (LoadOptions::maxMemoryBytes).
struct MemoryBudget {
    std::uint64_t limit = 0;      // bytes; 0: no limit (nothing could be read)
    bool fromSystem = true;       // limit is the memory available, not a setting
    std::uint64_t triangles = 0;  // objects before this one
    std::uint64_t bytes = 0;      // estimate for all of the above
};

// The end of a memory-limit message: the limit and how to change it.
std::string memoryLimitText(const MemoryBudget& budget) {
    return (budget.fromSystem ? "more than the memory available, " + formatBytes(budget.limit)
                              : "more than the limit of " + formatBytes(budget.limit)) +
           "; set SHADEDIFF_MAX_MEMORY (bytes, e.g. 64G) to " +
           (budget.fromSystem ? "allow more" : "change the limit");
}

MemoryBudget memoryBudget(const LoadOptions& options) {
    MemoryBudget budget;
    budget.fromSystem = options.maxMemoryBytes == 0;
    budget.limit = budget.fromSystem ? availableMemoryBytes() : options.maxMemoryBytes;
    return budget;
}

// What is wrong with a width x height image under `budget`'s limit (its
// pixels alone), or "".
std::string imageMemoryProblem(int width, int height, const MemoryBudget& budget) {
    const std::uint64_t bytes = std::uint64_t(width) * std::uint64_t(height) * kBytesPerPixel;
    if (!budget.limit || bytes <= budget.limit) return {};
    return "a " + std::to_string(width) + " x " + std::to_string(height) + " image needs about " +
           formatBytes(bytes) + " (" + std::to_string(kBytesPerPixel) +
           " bytes a pixel, either renderer), " + memoryLimitText(budget);
}

void checkTriangleBudget(const Node& n, std::size_t triangles, MemoryBudget& budget,
                         std::uint64_t bytesPerTriangle = kBytesPerTriangle) {
    if (triangles > kMaxObjectTriangles)
        n.fail("object would have " + std::to_string(triangles) + " triangles (limit " +
               std::to_string(kMaxObjectTriangles) + ")");
    const std::uint64_t bytes = budget.bytes + std::uint64_t(triangles) * bytesPerTriangle;
    if (budget.limit && bytes > budget.limit)
        n.fail("this object's " + std::to_string(triangles) +
               " triangles would bring the scene to " +
               std::to_string(budget.triangles + triangles) + " triangles and about " +
               formatBytes(bytes) + " (" + std::to_string(bytesPerTriangle) +
               " bytes a triangle and " + std::to_string(kBytesPerPixel) +
               " a pixel, either renderer), " + memoryLimitText(budget) +
               (bytesPerTriangle == kBytesPerObjTriangle ? ", or use a smaller mesh"
                                                         : ", or lower the tessellation"));
    budget.bytes = bytes;
    budget.triangles += triangles;
}

// Where an image-size error points: /image/width, else /image/height, else
// /image, else the top level.
Node imageNode(const Node& root) {
    if (!root.has("image")) return root;
    Node image = root["image"];
    return image.has("width") ? image["width"] : image.has("height") ? image["height"] : image;
}

// Index of material `name` in scene.materials, or an error listing the known ones.
std::uint32_t materialIndex(const Scene& scene, const Node& at, const std::string& name) {
    std::vector<std::string> known;
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        if (scene.materials[i].name == name) return std::uint32_t(i);
        if (scene.materials[i].where.file == scene.file) known.push_back(scene.materials[i].name);
    }
    at.fail("unknown material \"" + name + "\"" +
            (known.empty() ? std::string(" (the scene defines none)")
                           : " (known: " + quoteList(known) + ")"));
}

Object readObject(Scene& scene, const Node& n, std::size_t index, double tess,
                  MemoryBudget& budget) {
    auto scaled = [tess](int count, int minimum) {
        return scaledTessellation(count, tess, minimum);
    };
    Object o;
    o.type = objectType(n.string("type", "mesh"));
    o.name = n.string("name", std::string(toString(o.type)) + "#" + std::to_string(index));
    o.where = n.loc();
    o.transform = readTransform(n);
    std::uint32_t material = 0;
    if (n.has("material")) material = materialIndex(scene, n["material"], n.string("material", ""));

    switch (o.type) {
        case ObjectType::Plane: {
            glm::vec2 size(1.0f);
            if (n.has("size")) size = {n.j["size"][0].get<float>(), n.j["size"][1].get<float>()};
            int s = scaled(n.integer("subdivisions", 1), 1);
            checkTriangleBudget(n, planeTriangles(s), budget);
            o.mesh = makePlane(size, s);
            o.exact = ExactSurface{};  // flat faces: the tessellation is exact
            break;
        }
        case ObjectType::Cube: {
            checkTriangleBudget(n, 12, budget);
            glm::vec3 size(1.0f);
            if (n.has("size"))
                size = n.j["size"].is_number() ? glm::vec3(n.j["size"].get<float>())
                                               : n.vec3("size", size);
            o.mesh = makeCube(size);
            o.exact = ExactSurface{};  // flat faces: the tessellation is exact
            break;
        }
        case ObjectType::Sphere: {
            glm::vec3 centre = n.vec3("center", glm::vec3(0.0f));
            float radius = n.number("radius", 1.0f);
            int segments = scaled(n.integer("segments", 32), 3);
            int rings = scaled(n.integer("rings", 16), 2);
            checkTriangleBudget(n, sphereTriangles(segments, rings), budget);
            o.mesh = makeSphere(radius, segments, rings);
            for (glm::vec3& p : o.mesh.positions) p += centre;
            // Under any transform, a non-uniform scale included (an ellipsoid),
            // the exact surface is the sphere in object space.
            o.exact = ExactSurface{};
            o.exact->kind = ExactKind::Sphere;
            o.exact->center = glm::dvec3(centre);
            o.exact->radius = radius;
            break;
        }
        case ObjectType::Cylinder: {
            int segments = scaled(n.integer("segments", 32), 3);
            bool caps = n.boolean("caps", true);
            checkTriangleBudget(n, cylinderTriangles(segments, caps), budget);
            const float radius = n.number("radius", 0.5f), height = n.number("height", 1.0f);
            o.mesh = makeCylinder(radius, height, segments, caps);
            o.exact = ExactSurface{};
            o.exact->kind = ExactKind::Cylinder;
            o.exact->radius = radius;
            o.exact->height = height;
            o.exact->caps = caps;
            break;
        }
        case ObjectType::Torus: {
            int segments = scaled(n.integer("segments", 48), 3);
            int rings = scaled(n.integer("rings", 24), 3);
            float major = n.number("major_radius", 1.0f), minor = n.number("minor_radius", 0.25f);
            if (minor > major)
                n["minor_radius"].fail("minor_radius (" + describeJson(minor) +
                                       ") must not exceed major_radius (" + describeJson(major) +
                                       "): the torus would intersect itself");
            checkTriangleBudget(n, torusTriangles(segments, rings), budget);
            o.mesh = makeTorus(major, minor, segments, rings);
            o.exact = ExactSurface{};
            o.exact->kind = ExactKind::Torus;
            o.exact->majorRadius = major;
            o.exact->minorRadius = minor;
            break;
        }
        case ObjectType::Teapot: {
            int t = scaled(n.integer("tessellation", 8), 1);
            checkTriangleBudget(n, teapotTriangles(t), budget);
            o.mesh = makeTeapot(t);
            o.exact = ExactSurface{};
            o.exact->kind = ExactKind::Teapot;
            o.exact->patches = teapotPatches();
            break;
        }
        case ObjectType::Mesh: {
            o.file = resolveRelative(scene.file, n.string("file", ""));
            if (!fileExists(o.file)) n["file"].fail("cannot read mesh " + o.file);
            if (!n.modelFile &&
                o.file == resolveRelative(scene.file,
                                          std::filesystem::path(scene.file).filename().string()))
                n["file"].fail("the mesh file is this scene file itself");
            if (!modelFormatOf(o.file))
                n["file"].fail("mesh " + o.file + " is not a model file (" + kModelExtensions +
                               ")");
            Model obj = loadModel(o.file, [&](std::size_t elements) {
                checkTriangleBudget(n["file"], elements, budget, kBytesPerObjTriangle);
            });
            for (std::string& w : obj.warnings) scene.warnings.push_back(std::move(w));
            // One rule for every format: a model file without a triangle is bad
            // input (an empty file, comments only, points or lines only).
            if (obj.mesh.triangles.empty()) n["file"].fail("mesh " + o.file + " has no triangles");
            // MTL materials join the scene's list as "FILE:NAME".
            std::vector<std::uint32_t> remap(obj.materials.size());
            std::string stem = std::filesystem::path(o.file).filename().string();
            for (std::size_t i = 0; i < obj.materials.size(); ++i) {
                Material m = std::move(obj.materials[i]);
                m.name = stem + ":" + m.name;
                remap[i] = std::uint32_t(scene.materials.size());
                scene.materials.push_back(std::move(m));
            }
            o.mesh = std::move(obj.mesh);
            bool override = n.has("material");
            for (std::uint32_t& id : o.mesh.materials)
                id = (override || id == kNoMaterial || id >= remap.size()) ? material : remap[id];
            break;
        }
    }
    if (o.type != ObjectType::Mesh) o.mesh.materials.assign(o.mesh.triangles.size(), material);
    transformMesh(o.mesh, worldFromObject(o.transform));
    if (o.exact) {
        o.exact->worldFromObject = worldFromObjectDouble(o.transform);
        o.exact->objectFromWorld = glm::inverse(o.exact->worldFromObject);
    }
    return o;
}

template <typename E, std::size_t N>
E enumValue(const Node& n, const char* key, E fallback, const E (&values)[N]) {
    if (!n.has(key)) return fallback;
    // The schema admits only the names of `values`.
    return parseEnum(n.string(key, ""), values).value_or(fallback);
}

RenderSettings readRender(const Node& root) {
    RenderSettings r;
    if (!root.has("render")) return r;
    Node n = root["render"];
    r.reflection = enumValue(n, "reflection", r.reflection, kReflections);
    r.shading = enumValue(n, "shading", r.shading, kShadings);
    r.interpolation = enumValue(n, "interpolation", r.interpolation, kInterpolations);
    r.spp = n.integer("spp", r.spp);
    r.msaa = n.integer("msaa", r.msaa);
    r.twoSided = n.boolean("two_sided", r.twoSided);
    return r;
}

// Loads every distinct map_Kd once into Scene::textures and points the
// materials at them. A texture that cannot be decoded is an error at the
// material that names it; a textured object without texture coordinates is
// a warning (it samples the texel at (0, 0)).
void loadTextures(Scene& scene) {
    for (Material& m : scene.materials) {
        if (m.mapKd.empty()) continue;
        for (std::size_t i = 0; i < scene.textures.size(); ++i)
            if (scene.textures[i].file == m.mapKd) m.texture = int(i);
        if (m.texture >= 0) continue;
        try {
            scene.textures.push_back(loadTexture(m.mapKd));
        } catch (const Error& e) {
            throwBadInput(m.where,
                          std::string(e.what()) + " (map_Kd of material \"" + m.name + "\")");
        }
        m.texture = int(scene.textures.size() - 1);
    }
    for (const Object& o : scene.objects) {
        if (!o.mesh.texcoords.empty()) continue;
        for (std::uint32_t id : o.mesh.materials)
            if (id < scene.materials.size() && scene.materials[id].texture >= 0) {
                scene.warnings.push_back(formatDiagnostic(
                    o.where, "object \"" + o.name +
                                 "\" has no texture coordinates but material \"" +
                                 scene.materials[id].name +
                                 "\" is textured: it samples the texel at (0, 0)"));
                break;
            }
    }
}

// `"camera": {"frame": "all" | [names]}` and `"lights": "rig"`
// (docs/scene-format.md, "Framing and the light rig"), once the objects are
// built: the camera framed to the bounding sphere of the named objects (all,
// for "all"), the rig scaled to the same sphere (every object's when the
// camera is not framed) and placed relative to the camera.
void frameScene(Scene& scene, const Node& root) {
    const bool frame = root.has("camera") && root["camera"].has("frame");
    const bool rig = root.has("lights") && root["lights"].j.is_string();
    if (!frame && !rig) return;
    std::vector<const Mesh*> meshes;
    if (frame && root["camera"]["frame"].j.is_array()) {
        const Node names = root["camera"]["frame"];
        for (std::size_t i = 0; i < names.j.size(); ++i) {
            const std::string name = names.j[i].get<std::string>();
            std::vector<std::string> known;
            bool found = false;
            for (const Object& o : scene.objects) {
                if (o.name == name) {
                    meshes.push_back(&o.mesh);
                    found = true;
                }
                known.push_back(o.name);
            }
            if (!found)
                names[i].fail("unknown object \"" + name + "\"" +
                              (known.empty() ? std::string(" (the scene has none)")
                                             : " (objects: " + quoteList(known) + ")"));
        }
    } else {
        for (const Object& o : scene.objects) meshes.push_back(&o.mesh);
    }
    const BoundingSphere sphere = boundingSphere(meshes);
    const Node at = frame ? root["camera"]["frame"] : root["lights"];
    if (const std::string problem = framingProblem(sphere); !problem.empty()) at.fail(problem);
    if (const std::string warning = framingWarning(sphere); !warning.empty())
        scene.warnings.push_back(formatDiagnostic(at.loc(), warning));
    if (frame)
        scene.camera = frameCamera(sphere, scene.camera.up, scene.camera.fovYDeg,
                                   float(scene.image.width) / float(scene.image.height));
    if (rig) scene.lights = lightRig(sphere, scene.camera);
}

// ---- writing scenes back (modelSceneText) -------------------------------------

using ordered_json = nlohmann::ordered_json;

// The shortest decimal that reads back as the same float (the loader reads
// a double and converts it), else the float's exact double value.
ordered_json number(float v) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    if (ec == std::errc()) {
        const double shortest = std::strtod(std::string(buf, end).c_str(), nullptr);
        if (float(shortest) == v) return shortest;
    }
    return double(v);
}

ordered_json vec(glm::vec3 v) { return {number(v.x), number(v.y), number(v.z)}; }

ordered_json cameraJson(const Camera& c) {
    return {{"position", vec(c.position)},    {"target", vec(c.target)}, {"up", vec(c.up)},
            {"fov_y_deg", number(c.fovYDeg)}, {"near", number(c.near)},  {"far", number(c.far)}};
}

ordered_json lightJson(const Light& l) {
    ordered_json j;
    j["type"] = l.type == LightType::Point         ? "point"
                : l.type == LightType::Directional ? "directional"
                                                   : "spot";
    if (l.type != LightType::Directional) j["position"] = vec(l.position);
    if (l.type != LightType::Point) j["direction"] = vec(l.direction);
    j["diffuse"] = vec(l.diffuse);
    j["specular"] = vec(l.specular);
    if (l.type != LightType::Directional && l.attenuation != glm::vec3(0.0f, 0.0f, 1.0f))
        j["attenuation"] = vec(l.attenuation);
    if (l.type == LightType::Spot) {
        j["cutoff_deg"] = number(l.cutoffDeg);
        if (l.falloff == SpotFalloff::Smoothstep) j["inner_deg"] = number(l.innerDeg);
        if (l.falloff == SpotFalloff::Exponent) j["exponent"] = number(l.exponent);
    }
    return j;
}

// `j` indented by two spaces a level, as dump(2) does, except that arrays of
// numbers and strings stay on one line ("position": [0, 1, 2]).
void writeJson(const ordered_json& j, int indent, std::string& out) {
    const std::string pad(std::size_t(indent) + 2, ' ');
    if (j.is_object() && !j.empty()) {
        out += "{\n";
        std::size_t i = 0;
        for (const auto& [key, value] : j.items()) {
            out += pad + ordered_json(key).dump() + ": ";
            writeJson(value, indent + 2, out);
            out += ++i < j.size() ? ",\n" : "\n";
        }
        out += std::string(std::size_t(indent), ' ') + "}";
    } else if (j.is_array() && std::any_of(j.begin(), j.end(), [](const ordered_json& e) {
                   return e.is_structured();
               })) {
        out += "[\n";
        for (std::size_t i = 0; i < j.size(); ++i) {
            out += pad;
            writeJson(j[i], indent + 2, out);
            out += i + 1 < j.size() ? ",\n" : "\n";
        }
        out += std::string(std::size_t(indent), ' ') + "]";
    } else if (j.is_array()) {
        out += "[";
        for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
        out += "]";
    } else {
        out += j.dump();
    }
}

}  // namespace

int scaledTessellation(int count, double factor, int minimum) {
    const double v = std::round(double(count) * factor);
    // Beyond any triangle budget; keeps the int conversion defined.
    if (!(v < 1e9)) return 1000000000;
    return std::max(minimum, int(v));
}

std::string imageMemoryProblem(int width, int height, const LoadOptions& options) {
    return imageMemoryProblem(width, height, memoryBudget(options));
}

LoadOptions withEnvironmentLimits(LoadOptions base) {
    if (auto v = environmentCount("SHADEDIFF_MAX_IMAGE_PIXELS", false)) {
        if (*v == 0)
            throw Error(ExitCode::Usage, "SHADEDIFF_MAX_IMAGE_PIXELS=0: the limit must be >= 1");
        base.maxImagePixels = *v;
    }
    if (auto v = environmentCount("SHADEDIFF_MAX_MEMORY", true)) base.maxMemoryBytes = *v;
    return base;
}

namespace {

// The JSON scene `text`; `modelFile` is set when it is the scene built for
// that bare model file (Node::modelFile).
Scene loadSceneJson(const std::string& path, const std::string& text, const LoadOptions& options,
                    const std::string* modelFile) {
    if (!(options.tessellation > 0.0) || !std::isfinite(options.tessellation))
        throw Error(ExitCode::Usage, "the tessellation factor must be a positive number, got " +
                                         std::to_string(options.tessellation));
    if (options.maxImagePixels == 0)
        throw Error(ExitCode::Usage, "the image pixel limit must be at least 1");
    const json doc = parseJsonText(path, text, "a scene");
    JsonLocations where(path, text);
    if (!doc.is_object()) throwBadInput(where.value(""), "a scene file must be a JSON object");
    if (doc.contains("version") && doc["version"] != 1)
        throwBadInput(where.value("/version"), "unsupported scene version " +
                                                   describeJson(doc["version"]) +
                                                   " (this shadediff reads version 1)");
    sceneSchema().validate(doc, where);

    Node root{doc, "", where, modelFile};
    Scene scene;
    scene.file = path;
    scene.name = root.string(
        "name", std::filesystem::path(isBuiltinPath(path) ? path.substr(8) : path).stem().string());
    scene.description = root.string("description", "");
    if (root.has("image")) {
        Node image = root["image"];
        scene.image.width = image.integer("width", scene.image.width);
        scene.image.height = image.integer("height", scene.image.height);
        scene.image.background = image.vec3("background", scene.image.background);
    }
    if (const std::uint64_t pixels = std::uint64_t(scene.image.width) * scene.image.height;
        pixels > options.maxImagePixels) {
        const Node at = imageNode(root);
        at.fail(std::to_string(scene.image.width) + " x " + std::to_string(scene.image.height) +
                " = " + std::to_string(pixels) + " pixels is more than the limit of " +
                std::to_string(options.maxImagePixels) + " pixels" +
                (options.maxImagePixels == kDefaultMaxImagePixels ? " (16384 x 16384)" : "") +
                "; set SHADEDIFF_MAX_IMAGE_PIXELS to raise it");
    }
    MemoryBudget budget = memoryBudget(options);
    budget.bytes = std::uint64_t(scene.image.width) * scene.image.height * kBytesPerPixel;
    if (const std::string problem =
            imageMemoryProblem(scene.image.width, scene.image.height, budget);
        !problem.empty())
        imageNode(root).fail(problem);
    scene.camera = readCamera(root);
    scene.ambient = root.vec3("ambient", scene.ambient);
    if (root.has("lights") && root["lights"].j.is_array()) {
        Node lights = root["lights"];
        for (std::size_t i = 0; i < lights.j.size(); ++i)
            scene.lights.push_back(readLight(lights[i]));
    }

    Material fallback;
    fallback.name = "default";
    fallback.where = {path, 0, 0};
    scene.materials.push_back(fallback);
    if (root.has("materials")) {
        Node materials = root["materials"];
        for (const auto& [name, value] : materials.j.items()) {
            Node m{value, jsonPointerAppend(materials.pointer, name), where, modelFile};
            Material mat = readMaterial(name, m, path);
            if (name == "default")
                scene.materials[0] = std::move(mat);
            else
                scene.materials.push_back(std::move(mat));
        }
    }
    scene.render = readRender(root);
    if (root.has("mtllib")) {
        // MTL materials for primitives: named "FILE:NAME", as an OBJ's are.
        Node libs = root["mtllib"];
        std::vector<Node> entries;
        if (libs.j.is_string())
            entries.push_back(libs);
        else
            for (std::size_t i = 0; i < libs.j.size(); ++i) entries.push_back(libs[i]);
        for (const Node& e : entries) {
            const std::string file = resolveRelative(path, e.j.get<std::string>());
            if (!fileExists(file)) e.fail("cannot read material library " + file);
            const std::string stem = std::filesystem::path(file).filename().string();
            for (Material& m : loadMtl(file, scene.warnings)) {
                m.name = stem + ":" + m.name;
                scene.materials.push_back(std::move(m));
            }
        }
    }

    Node objects = root["objects"];
    for (std::size_t i = 0; i < objects.j.size(); ++i)
        scene.objects.push_back(readObject(scene, objects[i], i, options.tessellation, budget));
    if (scene.objects.empty())
        scene.warnings.push_back(formatDiagnostic(objects.loc(), "the scene has no objects"));
    frameScene(scene, root);
    loadTextures(scene);
    return scene;
}

}  // namespace

Scene loadScene(const std::string& path, const LoadOptions& options) {
    if (modelFormatOf(path)) {
        const std::string name = std::filesystem::path(path).filename().string();
        return loadSceneJson(path, modelSceneText(path, name), options, &path);
    }
    return loadSceneFromText(path, readTextFile(path), options);
}

Scene loadSceneFromText(const std::string& path, const std::string& text,
                        const LoadOptions& options) {
    return loadSceneJson(path, text, options, nullptr);
}

std::string modelSceneText(const std::string& modelPath, const std::string& file,
                           const Scene* resolved) {
    const std::string name =
        std::filesystem::path(isBuiltinPath(modelPath) ? modelPath.substr(8) : modelPath)
            .stem()
            .string();
    const std::optional<ModelFormat> format = modelFormatOf(modelPath);
    ordered_json doc;
    doc["version"] = 1;
    doc["name"] = name;
    doc["description"] = std::filesystem::path(file).filename().string() + " (" +
                         (format ? toString(*format) : "model") +
                         "): a three-quarter view framed to its bounds, the default light rig";
    const ImageSettings image;
    doc["image"] = {{"width", image.width}, {"height", image.height}};
    if (resolved) {
        doc["camera"] = cameraJson(resolved->camera);
        doc["lights"] = ordered_json::array();
        for (const Light& l : resolved->lights) doc["lights"].push_back(lightJson(l));
    } else {
        doc["camera"] = {{"frame", "all"}};
        doc["lights"] = "rig";
    }
    doc["objects"] = ordered_json::array({{{"type", "mesh"}, {"name", name}, {"file", file}}});
    std::string text;
    writeJson(doc, 0, text);
    return text + "\n";
}

}  // namespace shadediff
