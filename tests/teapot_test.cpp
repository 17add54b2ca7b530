// Tests of makeTeapot() / teapotTriangles() (src/scene/teapot.cpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>

#include "src/scene/primitives.h"
#include "src/util/error.h"

#ifndef SHADEDIFF_MODELS_DIR
#define SHADEDIFF_MODELS_DIR "models"  // relative to the project root
#endif

namespace shadediff {
namespace {

constexpr std::size_t kPatchCount = 32;

// The bounds primitives.h promises, object space.
const glm::vec3 kMin{-3.0f, 0.0f, -2.0f};
const glm::vec3 kMax{3.434f, 3.15f, 2.0f};
// The surface's true largest x: the spout's tip, the cubic 3.3, 3.525, 3.45, 3.2 at its maximum
// (t = 0.41003). Every other bound is a control point on the surface.
constexpr float kTrueMaxX = 3.4340751f;

struct Box {
    glm::vec3 min{std::numeric_limits<float>::infinity()};
    glm::vec3 max{-std::numeric_limits<float>::infinity()};
};
Box boxOf(const Mesh& mesh) {
    Box box;
    for (const glm::vec3& p : mesh.positions) {
        box.min = glm::min(box.min, p);
        box.max = glm::max(box.max, p);
    }
    return box;
}

glm::vec3 geometricNormal(const Mesh& mesh, const glm::uvec3& tri) {
    const glm::vec3& a = mesh.positions[tri.x];
    return glm::cross(mesh.positions[tri.y] - a, mesh.positions[tri.z] - a);
}

// Collapsed patch edges (lid top, bottom centre) give triangles with two coincident corners.
bool degenerate(const Mesh& mesh, const glm::uvec3& tri) {
    return glm::length(geometricNormal(mesh, tri)) < 1e-9f;
}

TEST(Teapot, TriangleCountFollowsFormula) {
    for (int t : {1, 2, 3, 5, 8, 16}) {
        SCOPED_TRACE("tessellation " + std::to_string(t));
        const auto tt = static_cast<std::size_t>(t);
        EXPECT_EQ(teapotTriangles(t), 64 * tt * tt);
        const Mesh mesh = makeTeapot(t);
        EXPECT_EQ(mesh.triangles.size(), teapotTriangles(t));
        // Not welded: every patch has its own (t+1)^2 grid.
        const std::size_t vertices = kPatchCount * (tt + 1) * (tt + 1);
        EXPECT_EQ(mesh.positions.size(), vertices);
        EXPECT_EQ(mesh.normals.size(), vertices);
        EXPECT_EQ(mesh.texcoords.size(), vertices);
        EXPECT_TRUE(mesh.materials.empty());
        for (const glm::uvec3& tri : mesh.triangles) {
            ASSERT_LT(std::max({tri.x, tri.y, tri.z}), vertices);
        }
    }
}

TEST(Teapot, RejectsBadTessellation) {
    for (int t : {0, -1, 1025}) {
        SCOPED_TRACE("tessellation " + std::to_string(t));
        try {
            makeTeapot(t);
            ADD_FAILURE() << "makeTeapot did not throw";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ExitCode::BadInput);
            EXPECT_NE(e.message().find("tessellation"), std::string::npos) << e.message();
        }
        EXPECT_THROW(teapotTriangles(t), Error);
    }
}

TEST(Teapot, BoundsAtSixteen) {
    const Box box = boxOf(makeTeapot(16));
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(box.min[k], kMin[k], 1e-3f) << "axis " << k;
        EXPECT_NEAR(box.max[k], kMax[k], 1e-3f) << "axis " << k;
    }
    // Spout towards +X, handle towards -X.
    EXPECT_GT(box.max.x, -box.min.x);
}

// Grid points lie on the surface, so no tessellation exceeds the surface's true bounds, and a fine
// one reaches them.
TEST(Teapot, BoundsConvergeToSurface) {
    const glm::vec3 trueMax{kTrueMaxX, kMax.y, kMax.z};
    for (int t : {1, 2, 3, 4, 7, 10, 100}) {
        SCOPED_TRACE("tessellation " + std::to_string(t));
        const Box box = boxOf(makeTeapot(t));
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(box.min[k], kMin[k] - 1e-5f) << "axis " << k;
            EXPECT_LE(box.max[k], trueMax[k] + 1e-5f) << "axis " << k;
            if (t == 100) {
                EXPECT_NEAR(box.min[k], kMin[k], 1e-5f) << "axis " << k;
                EXPECT_NEAR(box.max[k], trueMax[k], 1e-5f) << "axis " << k;
            }
        }
    }
}

TEST(Teapot, NormalsAreUnitAndFinite) {
    for (int t : {1, 2, 3, 4, 7, 16, 33}) {
        SCOPED_TRACE("tessellation " + std::to_string(t));
        const Mesh mesh = makeTeapot(t);
        for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
            const glm::vec3& n = mesh.normals[i];
            ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z))
                << "vertex " << i;
            ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f) << "vertex " << i;
            const glm::vec2& uv = mesh.texcoords[i];
            ASSERT_TRUE(uv.x >= 0.0f && uv.x <= 1.0f && uv.y >= 0.0f && uv.y <= 1.0f)
                << "vertex " << i;
        }
    }
}

// Where a patch collapses to a point, the normal is the axis.
TEST(Teapot, NormalsOnTheAxisAtLidTopAndBottomCentre) {
    const Mesh mesh = makeTeapot(8);
    int top = 0;
    int bottom = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        const glm::vec3& n = mesh.normals[i];
        if (glm::length(p - glm::vec3(0.0f, 3.15f, 0.0f)) < 1e-5f) {
            ++top;
            EXPECT_NEAR(glm::length(n - glm::vec3(0.0f, 1.0f, 0.0f)), 0.0f, 1e-6f)
                << "vertex " << i;
        }
        if (glm::length(p) < 1e-5f) {
            ++bottom;
            EXPECT_NEAR(glm::length(n - glm::vec3(0.0f, -1.0f, 0.0f)), 0.0f, 1e-6f)
                << "vertex " << i;
        }
    }
    // Four patches meet at each point, 9 grid vertices each at t = 8.
    EXPECT_EQ(top, 4 * 9);
    EXPECT_EQ(bottom, 4 * 9);
}

// Outwards, judged part by part from positions alone (the parts' extents in object space).
TEST(Teapot, NormalsPointOutwards) {
    const Mesh mesh = makeTeapot(16);
    int body = 0, rim = 0, lid = 0, knob = 0, bottom = 0, handle = 0, spout = 0;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        SCOPED_TRACE("vertex " + std::to_string(i));
        const glm::vec3& p = mesh.positions[i];
        const glm::vec3& n = mesh.normals[i];
        const glm::vec3 radial{p.x, 0.0f, p.z};  // from the axis
        const float r = glm::length(radial);
        if (p.y > 0.2f && p.y < 2.35f && std::abs(p.x) < 1.4f && r > 1.45f) {
            ++body;  // between bottom and rim, clear of handle and spout
            EXPECT_GT(glm::dot(n, radial), 0.0f);
        } else if (p.y > 2.4f && r > 1.39f && r < 1.51f) {
            ++rim;  // a convex lip: away from the middle of its chord
            const glm::vec3 chordMiddle = glm::vec3(0.0f, 2.4f, 0.0f) + (1.45f / r) * radial;
            EXPECT_GT(glm::dot(n, p - chordMiddle), 0.0f);
        } else if (p.y > 2.45f && r > 0.45f && r < 1.35f) {
            ++lid;  // away from a point below the lid
            EXPECT_GT(glm::dot(n, p - glm::vec3(0.0f, 2.0f, 0.0f)), 0.0f);
        } else if (p.y > 3.1f) {
            ++knob;
            EXPECT_GT(n.y, 0.0f);
        } else if (p.y < 0.14f) {
            ++bottom;  // away from a point above the bottom
            EXPECT_GT(glm::dot(n, p - glm::vec3(0.0f, 1.0f, 0.0f)), 0.0f);
        } else if (p.x < -2.05f && std::abs(p.z) > 0.02f) {
            ++handle;  // a tube symmetric about z = 0, convex cross-sections
            EXPECT_GT(n.z * p.z, 0.0f);
        } else if (p.x > 2.1f && p.y < 2.35f && std::abs(p.z) > 0.02f) {
            ++spout;  // likewise, below its lip
            EXPECT_GT(n.z * p.z, 0.0f);
        }
    }
    // Every part was looked at.
    EXPECT_GT(body, 500);
    EXPECT_GT(rim, 100);
    EXPECT_GT(lid, 200);
    EXPECT_GT(knob, 50);
    EXPECT_GT(bottom, 500);
    EXPECT_GT(handle, 200);
    EXPECT_GT(spout, 200);
}

// Calls f(i, j) for every i indexing `a` and j indexing `b` with a[i] and b[j] within `tolerance`
// (a sweep over x); when a and b are the same vector, once per unordered pair, never i == j.
template <typename F>
void forCoincident(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b,
                   float tolerance, F&& f) {
    auto byX = [](const std::vector<glm::vec3>& points) {
        std::vector<std::size_t> order(points.size());
        for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(),
                  [&](std::size_t i, std::size_t j) { return points[i].x < points[j].x; });
        return order;
    };
    const bool same = &a == &b;
    const std::vector<std::size_t> oa = byX(a);
    const std::vector<std::size_t> ob = same ? oa : byX(b);
    std::size_t start = 0;
    for (std::size_t k = 0; k < oa.size(); ++k) {
        const glm::vec3& p = a[oa[k]];
        while (start < ob.size() && b[ob[start]].x < p.x - tolerance) ++start;
        for (std::size_t m = same ? k + 1 : start; m < ob.size(); ++m) {
            const glm::vec3& q = b[ob[m]];
            if (q.x > p.x + tolerance) break;
            if (glm::length(p - q) <= tolerance) f(oa[k], ob[m]);
        }
    }
}

// The teapot is smooth across the patches' shared edges, so normals of coincident vertices agree;
// this carries the part checks above to the patches they don't look at (spout tip, knob
// underside, rim's inside).
TEST(Teapot, NormalsAgreeAcrossPatchEdges) {
    const Mesh mesh = makeTeapot(8);
    // The one crease: the handle's lower end touches the body at one of the body's control
    // points, a corner of two handle patches, not a shared edge.
    const glm::vec3 handleTouchesBody{-2.0f, 0.9f, 0.0f};
    int pairs = 0;
    forCoincident(mesh.positions, mesh.positions, 1e-5f, [&](std::size_t a, std::size_t b) {
        const glm::vec3& p = mesh.positions[a];
        if (glm::length(p - handleTouchesBody) < 1e-5f) return;
        ++pairs;
        EXPECT_GT(glm::dot(mesh.normals[a], mesh.normals[b]), 0.999f)
            << "vertices " << a << " and " << b << " at " << p.x << ", " << p.y << ", " << p.z;
    });
    EXPECT_GT(pairs, 32 * 4 * 8);  // every patch has neighbours on at least two sides
}

// Counter-clockwise seen from outside: each triangle's geometric normal agrees with its vertex
// normals, and its texture coordinates turn the same way (textures are not mirrored). From t = 6
// on: on coarser grids the spout's lip turns through more than a right angle within one cell, so
// no flat triangle there can agree with all three of its vertex normals.
TEST(Teapot, WindingMatchesNormals) {
    for (int t : {6, 16}) {
        SCOPED_TRACE("tessellation " + std::to_string(t));
        const Mesh mesh = makeTeapot(t);
        int degenerateCount = 0;
        for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
            const glm::uvec3& tri = mesh.triangles[k];
            if (degenerate(mesh, tri)) {
                ++degenerateCount;
                continue;
            }
            const glm::vec3 g = geometricNormal(mesh, tri);
            for (unsigned v : {tri.x, tri.y, tri.z}) {
                ASSERT_GT(glm::dot(g, mesh.normals[v]), 0.0f) << "triangle " << k;
            }
            const glm::vec2 du = mesh.texcoords[tri.y] - mesh.texcoords[tri.x];
            const glm::vec2 dv = mesh.texcoords[tri.z] - mesh.texcoords[tri.x];
            ASSERT_GT(du.x * dv.y - du.y * dv.x, 0.0f) << "triangle " << k;
        }
        // One per grid cell along the lid's top and the bottom's centre: 8 patches, t cells.
        EXPECT_EQ(degenerateCount, 8 * t);
    }
}

// The same patches as the published tessellation in models/teapot.obj (t = 10, welded,
// degenerate triangles dropped): the same points, both ways.
TEST(Teapot, MatchesThePublishedModel) {
    const std::string path = std::string(SHADEDIFF_MODELS_DIR) + "/teapot.obj";
    std::ifstream in(path);
    ASSERT_TRUE(in) << "the reference model is missing: " << path;
    std::vector<glm::vec3> reference;
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("v ", 0) != 0) continue;
        std::istringstream fields(line.substr(2));
        glm::vec3 p;
        fields >> p.x >> p.y >> p.z;
        reference.push_back(p);
    }
    ASSERT_GT(reference.size(), 1000u);

    const Mesh mesh = makeTeapot(10);
    auto allMatched = [](const std::vector<glm::vec3>& from, const std::vector<glm::vec3>& to) {
        std::vector<bool> matched(from.size(), false);
        forCoincident(from, to, 1e-5f, [&](std::size_t i, std::size_t) { matched[i] = true; });
        return std::count(matched.begin(), matched.end(), false);
    };
    EXPECT_EQ(allMatched(reference, mesh.positions), 0) << "reference points off the mesh";
    EXPECT_EQ(allMatched(mesh.positions, reference), 0) << "mesh points not in the reference";
}

}  // namespace
}  // namespace shadediff
