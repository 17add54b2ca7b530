#include "src/scene/primitives.h"

#include <cmath>
#include <utility>

#include <glm/gtc/constants.hpp>

namespace shadediff {
namespace {

// Adds a vertex; returns its index.
std::uint32_t addVertex(Mesh& m, glm::vec3 p, glm::vec3 n, glm::vec2 uv) {
    m.positions.push_back(p);
    m.normals.push_back(glm::normalize(n));
    m.texcoords.push_back(uv);
    return std::uint32_t(m.positions.size() - 1);
}

// A (columns+1) x (rows+1) vertex grid from f(u, v) -> {position, normal},
// u, v in [0, 1]. Triangles (i,j) (i+1,j) (i,j+1) are counter-clockwise seen
// from the side the normal points to when cross(dP/du, dP/dv) points there.
template <typename F>
void addGrid(Mesh& m, int columns, int rows, F&& f) {
    std::uint32_t base = std::uint32_t(m.positions.size());
    for (int j = 0; j <= rows; ++j) {
        for (int i = 0; i <= columns; ++i) {
            glm::vec2 uv(float(i) / float(columns), float(j) / float(rows));
            auto [p, n] = f(uv.x, uv.y);
            addVertex(m, p, n, uv);
        }
    }
    auto at = [&](int i, int j) { return base + std::uint32_t(j * (columns + 1) + i); };
    for (int j = 0; j < rows; ++j) {
        for (int i = 0; i < columns; ++i) {
            m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i, j + 1));
            m.triangles.emplace_back(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
        }
    }
}

constexpr float kTwoPi = glm::two_pi<float>();

}  // namespace

Mesh makePlane(glm::vec2 size, int subdivisions) {
    Mesh m;
    // u runs along +X, v along -Z, so cross(dP/du, dP/dv) = +Y.
    addGrid(m, subdivisions, subdivisions, [&](float u, float v) {
        glm::vec3 p((u - 0.5f) * size.x, 0.0f, (0.5f - v) * size.y);
        return std::pair(p, glm::vec3(0, 1, 0));
    });
    return m;
}

std::size_t planeTriangles(int subdivisions) {
    return 2 * std::size_t(subdivisions) * std::size_t(subdivisions);
}

Mesh makeCube(glm::vec3 size) {
    Mesh m;
    const glm::vec3 h = 0.5f * size;
    // Each face: outward normal n, "up" axis v in the face; u = cross(v, n)
    // makes cross(u, v) = n, so (-u-v) (+u-v) (+u+v) winds counter-clockwise.
    const std::pair<glm::vec3, glm::vec3> faces[6] = {
        {{1, 0, 0}, {0, 1, 0}},  {{-1, 0, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 1, 0}},
        {{0, 0, -1}, {0, 1, 0}}, {{0, 1, 0}, {0, 0, -1}}, {{0, -1, 0}, {0, 0, 1}},
    };
    for (const auto& [n, v] : faces) {
        glm::vec3 u = glm::cross(v, n);
        std::uint32_t a = addVertex(m, h * (n - u - v), n, {0, 0});
        std::uint32_t b = addVertex(m, h * (n + u - v), n, {1, 0});
        std::uint32_t c = addVertex(m, h * (n + u + v), n, {1, 1});
        std::uint32_t d = addVertex(m, h * (n - u + v), n, {0, 1});
        m.triangles.emplace_back(a, b, c);
        m.triangles.emplace_back(a, c, d);
    }
    return m;
}

Mesh makeSphere(float radius, int segments, int rings) {
    Mesh m;
    // theta from the north pole (+Y) down, phi around Y; P = r (sin t sin p,
    // cos t, sin t cos p). cross(dP/dtheta, dP/dphi) points outwards.
    auto point = [&](int ring, int segment) {
        float theta = glm::pi<float>() * float(ring) / float(rings);
        float phi = kTwoPi * float(segment) / float(segments);
        glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta),
                    std::sin(theta) * std::cos(phi));
        if (ring == 0) n = glm::vec3(0, 1, 0);
        if (ring == rings) n = glm::vec3(0, -1, 0);
        glm::vec2 uv(float(segment) / float(segments), 1.0f - float(ring) / float(rings));
        return addVertex(m, radius * n, n, uv);
    };
    // Interior rings 1 .. rings-1, the seam column duplicated for texcoords.
    std::vector<std::vector<std::uint32_t>> grid(rings + 1);
    for (int i = 1; i < rings; ++i)
        for (int j = 0; j <= segments; ++j) grid[i].push_back(point(i, j));
    for (int j = 0; j < segments; ++j) {
        // Pole fans: one pole vertex per segment, at the segment's middle u.
        std::uint32_t north = addVertex(m, glm::vec3(0, radius, 0), glm::vec3(0, 1, 0),
                                        {(float(j) + 0.5f) / float(segments), 1.0f});
        m.triangles.emplace_back(north, grid[1][j], grid[1][j + 1]);
        std::uint32_t south = addVertex(m, glm::vec3(0, -radius, 0), glm::vec3(0, -1, 0),
                                        {(float(j) + 0.5f) / float(segments), 0.0f});
        m.triangles.emplace_back(grid[rings - 1][j], south, grid[rings - 1][j + 1]);
    }
    for (int i = 1; i + 1 < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            m.triangles.emplace_back(grid[i][j], grid[i + 1][j], grid[i][j + 1]);
            m.triangles.emplace_back(grid[i + 1][j], grid[i + 1][j + 1], grid[i][j + 1]);
        }
    }
    return m;
}

std::size_t sphereTriangles(int segments, int rings) {
    return 2 * std::size_t(segments) * std::size_t(rings - 1);
}

Mesh makeCylinder(float radius, float height, int segments, bool caps) {
    Mesh m;
    const float h = 0.5f * height;
    // Side: P = (r sin p, y, r cos p); u = phi / 2 pi, v up.
    addGrid(m, segments, 1, [&](float u, float v) {
        float phi = kTwoPi * u;
        glm::vec3 n(std::sin(phi), 0.0f, std::cos(phi));
        return std::pair(glm::vec3(radius * n.x, -h + v * height, radius * n.z), n);
    });
    if (caps) {
        for (float side : {1.0f, -1.0f}) {
            glm::vec3 n(0, side, 0);
            std::uint32_t centre = addVertex(m, glm::vec3(0, side * h, 0), n, {0.5f, 0.5f});
            std::uint32_t first = std::uint32_t(m.positions.size());
            for (int j = 0; j <= segments; ++j) {
                float phi = kTwoPi * float(j) / float(segments);
                glm::vec2 d(std::sin(phi), std::cos(phi));
                addVertex(m, glm::vec3(radius * d.x, side * h, radius * d.y), n, 0.5f + 0.5f * d);
            }
            for (int j = 0; j < segments; ++j) {
                std::uint32_t a = first + std::uint32_t(j), b = a + 1;
                if (side > 0)
                    m.triangles.emplace_back(centre, a, b);
                else
                    m.triangles.emplace_back(centre, b, a);
            }
        }
    }
    return m;
}

std::size_t cylinderTriangles(int segments, bool caps) {
    return (caps ? 4 : 2) * std::size_t(segments);
}

Mesh makeTorus(float majorRadius, float minorRadius, int segments, int rings) {
    Mesh m;
    // phi around Y (u), psi around the tube (v):
    // P = ((R + r cos psi) sin phi, r sin psi, (R + r cos psi) cos phi).
    addGrid(m, segments, rings, [&](float u, float v) {
        float phi = kTwoPi * u, psi = kTwoPi * v;
        glm::vec3 n(std::cos(psi) * std::sin(phi), std::sin(psi), std::cos(psi) * std::cos(phi));
        float w = majorRadius + minorRadius * std::cos(psi);
        return std::pair(
            glm::vec3(w * std::sin(phi), minorRadius * std::sin(psi), w * std::cos(phi)), n);
    });
    return m;
}

std::size_t torusTriangles(int segments, int rings) {
    return 2 * std::size_t(segments) * std::size_t(rings);
}

void transformMesh(Mesh& mesh, const glm::mat4& worldFromObject) {
    const glm::mat3 linear(worldFromObject);
    const glm::mat3 normalFromObject = glm::transpose(glm::inverse(linear));
    for (glm::vec3& p : mesh.positions) p = glm::vec3(worldFromObject * glm::vec4(p, 1.0f));
    for (glm::vec3& n : mesh.normals) {
        glm::vec3 t = normalFromObject * n;
        float len = glm::length(t);
        n = len > 0.0f ? t / len : n;
    }
    if (glm::determinant(linear) < 0.0f)
        for (glm::uvec3& t : mesh.triangles) std::swap(t.y, t.z);
}

}  // namespace shadediff
