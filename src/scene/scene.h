// The scene model: plain data, world space, every field with its default.
// Produced by loadScene() (scene_loader.h) from a JSON scene file; consumed by
// both renderers. Nothing here knows about Embree or OpenGL.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "src/scene/texture.h"
#include "src/util/error.h"

namespace shadediff {

// Output image. Colours are linear RGB, unbounded.
struct ImageSettings {
    int width = 512;                         // pixels, >= 1
    int height = 512;                        // pixels, >= 1
    glm::vec3 background{0.0f, 0.0f, 0.0f};  // linear RGB of pixels that hit nothing
};

// A pinhole camera exactly as gluLookAt + gluPerspective define it.
struct Camera {
    glm::vec3 position{0.0f, 0.0f, 5.0f};  // world space: the eye
    glm::vec3 target{0.0f, 0.0f, 0.0f};    // world space: the point looked at
    glm::vec3 up{0.0f, 1.0f, 0.0f};        // world space, not parallel to target - position
    float fovYDeg = 45.0f;                 // vertical field of view, degrees, in (0, 180)
    float near = 0.1f;                     // eye-space distance of the near plane, > 0
    float far = 100.0f;                    // eye-space distance of the far plane, > near
};

enum class LightType { Point, Directional, Spot };

// How a spot light's cone edge falls off (docs/design.md, "spot light").
enum class SpotFalloff {
    Hard,        // s = 1 inside the cone, 0 outside
    Smoothstep,  // s = smoothstep(cos cutoff, cos inner, cos theta)
    Exponent,    // s = (cos theta)^exponent inside the cone (legacy OpenGL)
};

struct Light {
    LightType type = LightType::Point;
    glm::vec3 position{0.0f};                // world space; point and spot
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // world space, unit length; directional
                                             // (light travels along it) and spot (cone axis)
    glm::vec3 diffuse{1.0f};                 // Id: linear RGB radiant intensity (color * intensity)
    glm::vec3 specular{1.0f};                // Is: linear RGB (color * intensity)
    glm::vec3 attenuation{0.0f, 0.0f, 1.0f};  // (kc, kl, kq): a = 1/(kc + kl d + kq d^2), d in
                                              // world units; not all zero; point and spot only
    float cutoffDeg = 30.0f;                  // spot: cone half-angle, degrees, in [0, 90]
    SpotFalloff falloff = SpotFalloff::Hard;  // spot
    float innerDeg = 0.0f;                    // spot, Smoothstep: full-intensity half-angle,
                                              // degrees, in [0, cutoffDeg]
    float exponent = 0.0f;                    // spot, Exponent: >= 0
    SourceLocation where;                     // where the light was defined
};

// The lecture's material, as MTL defines it.
struct Material {
    std::string name;
    glm::vec3 ka{0.8f};  // ambient reflectance, linear RGB, >= 0 (scene default: = kd)
    glm::vec3 kd{0.8f};  // diffuse reflectance, linear RGB, >= 0
    glm::vec3 ks{0.5f};  // specular reflectance, linear RGB, >= 0
    float ns = 32.0f;    // specular exponent, >= 0
    float d = 1.0f;      // opacity in [0, 1] (MTL "d"; 1 = opaque)
    int illum = 2;       // MTL illumination model: 0 kd only, 1 ambient + diffuse, 2 all
    // Roughness in (0, 1] (MTL "Pr"): Cook-Torrance's Beckmann r, Oren-Nayar's
    // sigma in radians; (Blinn-)Phong do not use it.
    float roughness = 0.3f;
    std::string mapKd;     // diffuse texture path (resolved, may be "builtin:..."), or empty
    int texture = -1;      // index into Scene::textures of mapKd, or -1 (untextured)
    SourceLocation where;  // where it was defined (scene file or MTL file)
};

enum class ObjectType { Plane, Cube, Sphere, Cylinder, Torus, Teapot, Mesh };
const char* toString(ObjectType type);

// An indexed triangle mesh in world space. All per-vertex arrays have the same
// length; a vertex is one (position, normal, texcoord) combination, as GL wants.
struct Mesh {
    std::vector<glm::vec3> positions;      // world space
    std::vector<glm::vec3> normals;        // world space, unit length: the shading normals
    std::vector<glm::vec2> texcoords;      // (u, v), v up; empty when the mesh has none
    std::vector<glm::uvec3> triangles;     // vertex indices, counter-clockwise = front
    std::vector<std::uint32_t> materials;  // per triangle: index into Scene::materials
};

// The true surface behind a procedural object's tessellation, which the ray
// tracer's `exact` shading mode renders (docs/design.md, "The exact surface, per
// primitive"). Every shape is given in object space, in the frame the
// primitive's mesh is built in (primitives.h) before its transform.
enum class ExactKind {
    Faces,     // plane, cube: flat faces, which the tessellation already is exactly
    Sphere,    // |p - center| = radius
    Cylinder,  // x^2 + z^2 = radius^2 for |y| <= height / 2; caps: the discs y = +-height / 2
    Torus,     // (sqrt(x^2 + z^2) - majorRadius)^2 + y^2 = minorRadius^2 (around Y)
    Teapot,    // Newell's 32 bicubic Bezier patches
};

// A bicubic Bezier patch: control point [4 a + b] weighs B_a(u) B_b(v), with
// the cubic Bernstein polynomials B_k(t) = C(3, k) t^k (1 - t)^(3 - k) and
// (u, v) in [0, 1]^2. Object space.
using BezierPatch = std::array<glm::dvec3, 16>;

struct ExactSurface {
    ExactKind kind = ExactKind::Faces;
    glm::dvec3 center{0.0};     // sphere: object space
    double radius = 1.0;        // sphere, cylinder: object units, > 0
    double height = 1.0;        // cylinder: object units along Y, centred on the origin, > 0
    bool caps = true;           // cylinder: closed by its two discs
    double majorRadius = 1.0;   // torus: the ring about the Y axis, object units, > 0
    double minorRadius = 0.25;  // torus: the tube, object units, in (0, majorRadius]
    // Teapot: makeTeapot's patches in its order and orientation (dP/du x dP/dv
    // points out of the teapot; (u, v) are the mesh's texture coordinates).
    std::vector<BezierPatch> patches;
    glm::dmat4 worldFromObject{1.0};  // the object's transform (T R S), in double
    glm::dmat4 objectFromWorld{1.0};  // its inverse
};

// worldFromObject = T * R * S: scale first, then rotate (X, then Y, then Z,
// about the object's axes), then translate.
struct Transform {
    glm::vec3 translate{0.0f};  // world units
    glm::vec3 rotateDeg{0.0f};  // degrees about X, Y, Z
    glm::vec3 scale{1.0f};      // per axis, each != 0
};
glm::mat4 worldFromObject(const Transform& t);
glm::dmat4 worldFromObjectDouble(const Transform& t);  // the same in double precision

struct Object {
    std::string name;  // from the scene, or "<type>#<index>"
    ObjectType type = ObjectType::Mesh;
    Transform transform;
    Mesh mesh;  // already in world space
    // The surface `exact` shading renders; unset for meshes (OBJ), whose
    // triangles are all there is.
    std::optional<ExactSurface> exact;
    std::string file;      // mesh: the OBJ file it came from (resolved)
    SourceLocation where;  // where it was defined in the scene file
};

// What `exact` mode renders an object against, in a few words for reports:
// "analytic sphere" (or "analytic ellipsoid" under a non-uniform scale),
// "quadric cylinder with flat caps" (or "open quadric cylinder"), "quartic
// torus", "Newell's 32 Bezier patches", "its flat faces" (plane, cube), "the
// mesh itself" (OBJ meshes: there exact equals phong).
const char* exactReferenceName(const Object& object);

// The reflection models of docs/design.md ("The shading model"), by their
// scene-file and CLI names: "phong", "blinn-phong", "cook-torrance",
// "oren-nayar".
enum class Reflection { Phong, BlinnPhong, CookTorrance, OrenNayar };
enum class Shading { Flat, Gouraud, Phong, Exact };
// Gouraud colour interpolation: perspective-correct (default) or in screen
// space (GL `noperspective`, the historic variant).
enum class Interpolation { Perspective, Screen };
const char* toString(Reflection r);     // "phong", "blinn-phong", "cook-torrance", "oren-nayar"
const char* toString(Shading s);        // "flat", "gouraud", "phong", "exact"
const char* toString(Interpolation i);  // "perspective", "screen"

// Every value of each enum, in declaration order: what the scene file, the
// CLI and the sweep accept, by toString's names.
inline constexpr Reflection kReflections[] = {Reflection::Phong, Reflection::BlinnPhong,
                                              Reflection::CookTorrance, Reflection::OrenNayar};
inline constexpr Shading kShadings[] = {Shading::Flat, Shading::Gouraud, Shading::Phong,
                                        Shading::Exact};
inline constexpr Interpolation kInterpolations[] = {Interpolation::Perspective,
                                                    Interpolation::Screen};

// The inverse of toString over `values`: nullopt for any other name.
template <typename E, std::size_t N>
std::optional<E> parseEnum(std::string_view name, const E (&values)[N]) {
    for (E v : values)
        if (name == toString(v)) return v;
    return std::nullopt;
}
// "phong, blinn-phong": the names, for messages and help texts.
template <typename E, std::size_t N>
std::string enumNames(const E (&values)[N]) {
    std::string s;
    for (E v : values) s += (s.empty() ? "" : ", ") + std::string(toString(v));
    return s;
}

struct RenderSettings {
    Reflection reflection = Reflection::BlinnPhong;
    Shading shading = Shading::Phong;
    Interpolation interpolation = Interpolation::Perspective;
    int spp = 1;           // ray tracer samples per pixel, >= 1
    int msaa = 1;          // rasterizer samples per pixel: 1, 2, 4 (8, 16 where supported)
    bool twoSided = true;  // negate N on back faces (facing from the geometric normal)
};

struct Scene {
    int version = 1;
    std::string name;         // default: the file's stem
    std::string description;  // one line: what to look at
    std::string file;         // the scene file (resolved; "builtin:..." if built in)
    ImageSettings image;
    Camera camera;
    glm::vec3 ambient{0.05f};  // Ia: linear RGB ambient light
    std::vector<Light> lights;
    std::vector<Material> materials;  // [0] is the default material
    std::vector<Texture> textures;    // every distinct map_Kd, loaded once
    std::vector<Object> objects;
    RenderSettings render;
    std::vector<std::string> warnings;  // loader warnings, "FILE:LINE: text"

    std::size_t triangleCount() const;
};

// A 64-bit FNV-1a hash of everything that decides a rendered image: image,
// camera, ambient, lights, materials (texture paths by name), every object's
// world-space mesh and exact surface, and the render settings. Names,
// descriptions, file paths and warnings do not enter. Equal scenes hash
// equal across runs and machines of the same endianness (a cache key, not a
// security hash).
std::uint64_t fingerprint(const Scene& scene);

// Axis-aligned bounds in world space; empty() when nothing was added.
struct Bounds {
    glm::vec3 min{std::numeric_limits<float>::infinity()};
    glm::vec3 max{-std::numeric_limits<float>::infinity()};
    bool empty() const { return min.x > max.x; }
    void add(const glm::vec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
};
Bounds bounds(const Mesh& mesh);

// The material each vertex is shaded with where the model runs per vertex
// (gouraud): that of the last triangle, in index order, that uses the vertex.
// Both renderers use this rule.
std::vector<std::uint32_t> vertexMaterials(const Mesh& mesh);
Bounds bounds(const Scene& scene);

}  // namespace shadediff
