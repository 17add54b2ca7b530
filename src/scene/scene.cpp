#include "src/scene/scene.h"

#include <glm/gtc/matrix_transform.hpp>

namespace shadediff {

const char* toString(ObjectType type) {
    switch (type) {
        case ObjectType::Plane:
            return "plane";
        case ObjectType::Cube:
            return "cube";
        case ObjectType::Sphere:
            return "sphere";
        case ObjectType::Cylinder:
            return "cylinder";
        case ObjectType::Torus:
            return "torus";
        case ObjectType::Teapot:
            return "teapot";
        case ObjectType::Mesh:
            return "mesh";
    }
    return "?";
}

const char* toString(Reflection r) {
    switch (r) {
        case Reflection::Phong:
            return "phong";
        case Reflection::BlinnPhong:
            return "blinn-phong";
        case Reflection::CookTorrance:
            return "cook-torrance";
        case Reflection::OrenNayar:
            return "oren-nayar";
    }
    return "?";
}

const char* toString(Shading s) {
    switch (s) {
        case Shading::Flat:
            return "flat";
        case Shading::Gouraud:
            return "gouraud";
        case Shading::Phong:
            return "phong";
        case Shading::Exact:
            return "exact";
    }
    return "?";
}

const char* toString(Interpolation i) {
    return i == Interpolation::Perspective ? "perspective" : "screen";
}

glm::mat4 worldFromObject(const Transform& t) {
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t.translate);
    // R = Rz * Ry * Rx: a vector is rotated about X first.
    m = glm::rotate(m, glm::radians(t.rotateDeg.z), glm::vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(t.rotateDeg.y), glm::vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(t.rotateDeg.x), glm::vec3(1, 0, 0));
    return glm::scale(m, t.scale);
}

glm::dmat4 worldFromObjectDouble(const Transform& t) {
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(t.translate));
    m = glm::rotate(m, glm::radians(double(t.rotateDeg.z)), glm::dvec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(double(t.rotateDeg.y)), glm::dvec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(double(t.rotateDeg.x)), glm::dvec3(1, 0, 0));
    return glm::scale(m, glm::dvec3(t.scale));
}

const char* exactReferenceName(const Object& object) {
    if (!object.exact) return "the mesh itself";
    const ExactSurface& e = *object.exact;
    switch (e.kind) {
        case ExactKind::Faces:
            return "its flat faces";
        case ExactKind::Sphere: {
            const glm::vec3 s = glm::abs(object.transform.scale);
            return s.x == s.y && s.y == s.z ? "analytic sphere" : "analytic ellipsoid";
        }
        case ExactKind::Cylinder:
            return e.caps ? "quadric cylinder with flat caps" : "open quadric cylinder";
        case ExactKind::Torus:
            return "quartic torus";
        case ExactKind::Teapot:
            return "Newell's 32 Bezier patches";
    }
    return "?";
}

std::size_t Scene::triangleCount() const {
    std::size_t n = 0;
    for (const Object& o : objects) n += o.mesh.triangles.size();
    return n;
}

namespace {

struct Fnv1a {
    std::uint64_t h = 1469598103934665603ull;
    void bytes(const void* data, std::size_t n) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
    }
    // Each value hashed field by field: no struct padding enters.
    void f(float v) { bytes(&v, sizeof v); }
    void d(double v) { bytes(&v, sizeof v); }
    void d(const glm::dvec3& a) { d(a.x), d(a.y), d(a.z); }
    void d(const glm::dmat4& m) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) d(m[c][r]);
    }
    void i(std::int64_t v) { bytes(&v, sizeof v); }
    void v(const glm::vec2& a) { f(a.x), f(a.y); }
    void v(const glm::vec3& a) { f(a.x), f(a.y), f(a.z); }
    void s(const std::string& a) {
        i(std::int64_t(a.size()));
        bytes(a.data(), a.size());
    }
    template <typename T>
    void array(const std::vector<T>& a) {
        i(std::int64_t(a.size()));
        if (!a.empty()) bytes(a.data(), a.size() * sizeof(T));
    }
};

}  // namespace

std::uint64_t fingerprint(const Scene& scene) {
    static_assert(sizeof(glm::vec3) == 12 && sizeof(glm::uvec3) == 12 && sizeof(glm::vec2) == 8);
    Fnv1a h;
    h.i(scene.image.width), h.i(scene.image.height), h.v(scene.image.background);
    const Camera& c = scene.camera;
    h.v(c.position), h.v(c.target), h.v(c.up), h.f(c.fovYDeg), h.f(c.near), h.f(c.far);
    h.v(scene.ambient);
    h.i(std::int64_t(scene.lights.size()));
    for (const Light& l : scene.lights) {
        h.i(int(l.type)), h.v(l.position), h.v(l.direction), h.v(l.diffuse), h.v(l.specular);
        h.v(l.attenuation), h.f(l.cutoffDeg), h.i(int(l.falloff)), h.f(l.innerDeg);
        h.f(l.exponent);
    }
    h.i(std::int64_t(scene.materials.size()));
    for (const Material& m : scene.materials) {
        h.v(m.ka), h.v(m.kd), h.v(m.ks), h.f(m.ns), h.f(m.d), h.i(m.illum), h.s(m.mapKd),
            h.f(m.roughness);
        h.i(m.texture);
    }
    h.i(std::int64_t(scene.textures.size()));
    for (const Texture& t : scene.textures) {
        h.i(t.width), h.i(t.height);
        h.array(t.texels);
    }
    h.i(std::int64_t(scene.objects.size()));
    for (const Object& o : scene.objects) {
        h.i(int(o.type));
        h.array(o.mesh.positions), h.array(o.mesh.normals), h.array(o.mesh.texcoords);
        h.array(o.mesh.triangles), h.array(o.mesh.materials);
        h.i(o.exact.has_value());
        if (o.exact) {
            const ExactSurface& e = *o.exact;
            h.i(int(e.kind)), h.d(e.center), h.d(e.radius), h.d(e.height), h.i(e.caps);
            h.d(e.majorRadius), h.d(e.minorRadius);
            h.i(std::int64_t(e.patches.size()));
            for (const BezierPatch& p : e.patches)
                for (const glm::dvec3& q : p) h.d(q);
            h.d(e.worldFromObject), h.d(e.objectFromWorld);
        }
    }
    const RenderSettings& r = scene.render;
    h.i(int(r.reflection)), h.i(int(r.shading)), h.i(int(r.interpolation)), h.i(r.spp);
    h.i(r.msaa), h.i(r.twoSided);
    return h.h;
}

Bounds bounds(const Mesh& mesh) {
    Bounds b;
    for (const glm::vec3& p : mesh.positions) b.add(p);
    return b;
}

std::vector<std::uint32_t> vertexMaterials(const Mesh& mesh) {
    std::vector<std::uint32_t> out(mesh.positions.size(), 0);
    for (std::size_t t = 0; t < mesh.triangles.size() && t < mesh.materials.size(); ++t)
        for (int k = 0; k < 3; ++k) out[mesh.triangles[t][k]] = mesh.materials[t];
    return out;
}

Bounds bounds(const Scene& scene) {
    Bounds b;
    for (const Object& o : scene.objects)
        for (const glm::vec3& p : o.mesh.positions) b.add(p);
    return b;
}

}  // namespace shadediff
