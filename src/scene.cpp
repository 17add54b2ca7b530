#include "src/scene.h"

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

const char* toString(Reflection r) { return r == Reflection::Phong ? "phong" : "blinn-phong"; }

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

std::size_t Scene::triangleCount() const {
    std::size_t n = 0;
    for (const Object& o : objects) n += o.mesh.triangles.size();
    return n;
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
