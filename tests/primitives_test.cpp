// Procedural primitives: triangle-count formulas, unit outward normals,
// counter-clockwise fronts, closed where they should be.
#include <gtest/gtest.h>

#include <map>

#include "src/scene/primitives.h"

namespace shadediff {
namespace {

// Every undirected edge (by welded position) and how many triangles use it.
std::map<std::pair<std::tuple<float, float, float>, std::tuple<float, float, float>>, int> edgeUse(
    const Mesh& m) {
    auto key = [&](std::uint32_t i) {
        glm::vec3 p = m.positions[i];
        // Weld positions that differ only by float noise at seams.
        auto q = [](float v) { return std::round(v * 1e4f) / 1e4f; };
        return std::tuple(q(p.x), q(p.y), q(p.z));
    };
    std::map<std::pair<std::tuple<float, float, float>, std::tuple<float, float, float>>, int> use;
    for (const glm::uvec3& t : m.triangles) {
        for (int e = 0; e < 3; ++e) {
            auto a = key(t[e]), b = key(t[(e + 1) % 3]);
            if (a == b) continue;  // collapsed edge of a degenerate triangle
            use[a < b ? std::pair(a, b) : std::pair(b, a)]++;
        }
    }
    return use;
}

bool closed(const Mesh& m) {
    for (const auto& [edge, count] : edgeUse(m))
        if (count != 2) return false;
    return true;
}

// Unit normals, consistent arrays, fronts agree with the vertex normals, and
// normals point away from `inside` (where given).
void expectWellFormed(const Mesh& m, std::optional<glm::vec3> inside = std::nullopt) {
    ASSERT_EQ(m.positions.size(), m.normals.size());
    ASSERT_EQ(m.positions.size(), m.texcoords.size());
    for (std::size_t i = 0; i < m.normals.size(); ++i) {
        ASSERT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f) << i;
        if (inside && glm::length(m.positions[i] - *inside) > 1e-4f) {
            EXPECT_GT(glm::dot(m.normals[i], m.positions[i] - *inside), 0.0f) << i;
        }
    }
    for (const glm::uvec3& t : m.triangles) {
        ASSERT_LT(std::max({t.x, t.y, t.z}), m.positions.size());
        glm::vec3 g =
            glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
        if (glm::length(g) < 1e-9f) continue;
        glm::vec3 n = m.normals[t.x] + m.normals[t.y] + m.normals[t.z];
        EXPECT_GT(glm::dot(g, n), 0.0f) << "triangle winds clockwise";
    }
}

TEST(Primitives, PlaneFormulaAndNormals) {
    for (int s : {1, 2, 7}) {
        Mesh m = makePlane({4, 2}, s);
        EXPECT_EQ(m.triangles.size(), planeTriangles(s));
        EXPECT_EQ(m.triangles.size(), std::size_t(2 * s * s));
        expectWellFormed(m);
        for (const glm::vec3& n : m.normals) EXPECT_EQ(n, glm::vec3(0, 1, 0));
        Bounds b = bounds(m);
        EXPECT_EQ(b.min, glm::vec3(-2, 0, -1));
        EXPECT_EQ(b.max, glm::vec3(2, 0, 1));
    }
}

TEST(Primitives, CubeIsClosedWithFaceNormals) {
    Mesh m = makeCube({1, 2, 3});
    EXPECT_EQ(m.triangles.size(), kCubeTriangles);
    expectWellFormed(m, glm::vec3(0));
    EXPECT_TRUE(closed(m));
    Bounds b = bounds(m);
    EXPECT_EQ(b.min, glm::vec3(-0.5f, -1.0f, -1.5f));
    EXPECT_EQ(b.max, glm::vec3(0.5f, 1.0f, 1.5f));
}

TEST(Primitives, SphereFormulaClosedExactNormals) {
    for (auto [seg, rings] : {std::pair(3, 2), std::pair(8, 3), std::pair(32, 16)}) {
        Mesh m = makeSphere(2.0f, seg, rings);
        EXPECT_EQ(m.triangles.size(), sphereTriangles(seg, rings));
        EXPECT_EQ(m.triangles.size(), std::size_t(2 * seg * (rings - 1)));
        expectWellFormed(m, glm::vec3(0));
        EXPECT_TRUE(closed(m)) << seg << "x" << rings;
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            EXPECT_NEAR(glm::length(m.positions[i]), 2.0f, 1e-5f);
            // The exact normal of a sphere is its radial direction.
            EXPECT_NEAR(glm::distance(m.normals[i], m.positions[i] / 2.0f), 0.0f, 1e-5f);
        }
    }
}

TEST(Primitives, CylinderFormulaClosedWithCaps) {
    for (int seg : {3, 16}) {
        Mesh capped = makeCylinder(0.5f, 2.0f, seg, true);
        EXPECT_EQ(capped.triangles.size(), cylinderTriangles(seg, true));
        EXPECT_EQ(capped.triangles.size(), std::size_t(4 * seg));
        expectWellFormed(capped);
        EXPECT_TRUE(closed(capped));
        Mesh open = makeCylinder(0.5f, 2.0f, seg, false);
        EXPECT_EQ(open.triangles.size(), std::size_t(2 * seg));
        EXPECT_FALSE(closed(open));
        for (std::size_t i = 0; i < open.positions.size(); ++i) {
            glm::vec3 radial(open.positions[i].x, 0, open.positions[i].z);
            EXPECT_NEAR(glm::distance(open.normals[i], radial / 0.5f), 0.0f, 1e-5f);
        }
    }
}

TEST(Primitives, TorusFormulaClosedExactNormals) {
    Mesh m = makeTorus(1.0f, 0.25f, 24, 12);
    EXPECT_EQ(m.triangles.size(), torusTriangles(24, 12));
    EXPECT_EQ(m.triangles.size(), std::size_t(2 * 24 * 12));
    expectWellFormed(m);
    EXPECT_TRUE(closed(m));
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        glm::vec3 p = m.positions[i];
        glm::vec3 ringPoint = glm::normalize(glm::vec3(p.x, 0, p.z));  // on the main ring
        EXPECT_NEAR(glm::distance(p, ringPoint), 0.25f, 1e-5f);
        EXPECT_NEAR(glm::distance(m.normals[i], (p - ringPoint) / 0.25f), 0.0f, 1e-4f);
    }
}

TEST(Primitives, TransformUsesInverseTransposeForNormals) {
    Mesh m = makeSphere(1.0f, 16, 8);
    glm::mat4 scale = worldFromObject(Transform{{0, 0, 0}, {0, 0, 0}, {2, 1, 1}});
    Mesh t = m;
    transformMesh(t, scale);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        // Ellipsoid x^2/4 + y^2 + z^2 = 1: gradient (x/4, y, z) is the normal.
        glm::vec3 p = t.positions[i];
        glm::vec3 expected = glm::normalize(glm::vec3(p.x / 4, p.y, p.z));
        EXPECT_NEAR(glm::distance(t.normals[i], expected), 0.0f, 1e-5f);
    }
}

TEST(Primitives, MirroringTransformKeepsFrontsCounterClockwise) {
    Mesh m = makeCube({1, 1, 1});
    transformMesh(m, worldFromObject(Transform{{0, 0, 0}, {0, 0, 0}, {-1, 1, 1}}));
    expectWellFormed(m, glm::vec3(0));
}

}  // namespace
}  // namespace shadediff
