// Scene-level extremes (issue 7): a scene scaled by 1e-4 and 1e4, a near/far
// ratio of 1e6, degenerate and sliver triangles, through both renderers.
// (Image size extremes, 1x1 and 4096x4096, are in raster_test.cpp.)
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "compare/compare.h"
#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "src/load/scene_loader.h"
#include "tests/agreement.h"
#include "tests/raster_or_skip.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;

raster::Options rasterOptions(const Scene& s, Shading mode) {
    raster::Options o;
    o.render = s.render;
    o.render.shading = mode;
    o.programCache = "none";
    return o;
}

Frame raytraced(const Scene& s, Shading mode) {
    raytrace::Options o;
    o.render = s.render;
    o.render.shading = mode;
    return raytrace::render(s, o);
}

// "%.9g": every float written survives the round trip through the JSON text.
std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}
std::string vec(double x, double y, double z, double s = 1.0) {
    return "[" + num(x * s) + ", " + num(y * s) + ", " + num(z * s) + "]";
}

using testing_support::agree;
using testing_support::Agreement;

// Every colour, normal and depth finite; depth +inf exactly where nothing was
// hit (the convention), positive elsewhere.
void expectFinite(const Frame& f, const std::string& what) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < f.pixelCount(); ++i) {
        const glm::vec4& c = f.rgba[i];
        bool ok = std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) &&
                  std::isfinite(c.a) && std::isfinite(f.normal[i].x) &&
                  std::isfinite(f.normal[i].y) && std::isfinite(f.normal[i].z);
        ok = ok && (f.objectId[i] == kNoHit ? std::isinf(f.depth[i])
                                            : std::isfinite(f.depth[i]) && f.depth[i] > 0);
        if (!ok && bad++ < 3)
            ADD_FAILURE() << what << ": pixel " << i % f.width << "," << i / f.width
                          << " is not finite: " << c.r << " " << c.g << " " << c.b << " depth "
                          << f.depth[i];
    }
    EXPECT_EQ(bad, 0u) << what;
}

// ---- scene scale -------------------------------------------------------------

// One scene with every length multiplied by `s`: positions, sizes, radii,
// translations, the camera's position, target, near and far, light positions.
// Point and spot attenuation (kc, kl, kq) becomes (kc, kl/s, kq/s^2), so that
// a = 1/(kc + kl d + kq d^2) is the same at the scaled distance d s: in exact
// arithmetic every pixel is the same and eye-space depth is multiplied by s.
std::string scaledScene(double s) {
    return R"({
  "image": {"width": 96, "height": 96, "background": [0.1, 0.1, 0.1]},
  "camera": {"position": )" +
           vec(0.5, 2.5, 4.5, s) + R"(, "target": )" + vec(0, 0.4, 0, s) +
           R"(, "fov_y_deg": 40, "near": )" + num(0.1 * s) + R"(, "far": )" + num(100 * s) +
           R"(},
  "ambient": [0.05, 0.05, 0.05],
  "lights": [
    {"type": "point", "position": )" +
           vec(1.5, 3, 2, s) + R"(, "intensity": 6, "attenuation": )" +
           vec(0.2, 0.3 / s, 0.5 / (s * s)) + R"(},
    {"type": "spot", "position": )" +
           vec(-2, 3, 1, s) + R"(, "direction": [2, -3, -1], "cutoff_deg": 30,
     "inner_deg": 20, "intensity": 8, "attenuation": )" +
           vec(0, 0, 1 / (s * s)) + R"(},
    {"type": "directional", "direction": [-1, -2, -1], "intensity": 0.3}
  ],
  "materials": {
    "a": {"kd": [0.7, 0.5, 0.3], "ks": [0.4, 0.4, 0.4], "ns": 40},
    "b": {"kd": [0.3, 0.6, 0.8], "ks": [0.6, 0.6, 0.6], "ns": 200}
  },
  "objects": [
    {"type": "plane", "size": )" +
           "[" + num(6 * s) + ", " + num(6 * s) + "]" + R"(, "subdivisions": 4, "material": "a"},
    {"type": "sphere", "center": )" +
           vec(-0.4, 0.6, 0, s) + R"(, "radius": )" + num(0.6 * s) +
           R"(, "material": "b"},
    {"type": "torus", "major_radius": )" +
           num(0.5 * s) + R"(, "minor_radius": )" + num(0.15 * s) +
           R"(, "material": "a",
     "transform": {"translate": )" +
           vec(1, 0.3, 0.8, s) + R"(, "rotate_deg": [60, 20, 0]}},
    {"type": "teapot", "tessellation": 4, "material": "b",
     "transform": {"translate": )" +
           vec(0.9, 0, -1, s) + R"(, "rotate_deg": [0, -30, 0], "scale": )" + num(0.25 * s) +
           R"(}}
  ]
})";
}

// The image at scale s, compared with the unit-scale image `unit` as `a`,
// is the unit-scale image to these bounds. Multiplying a coordinate by s = 1e+-4 (not a power of
// two) re-rounds it: a relative change of up to 2^-24 = 6e-8, the
// same at every magnitude, since float's relative precision does not
// depend on the exponent (nothing here comes near the denormals at
// 1e-38 or overflow at 3e38: the smallest length is near = 1e-5, the
// largest kq d^2 ~ 1e-8 * 1e9). The pipeline amplifies input rounding
// by its condition number: the specular pow with ns = 200 turns a
// relative change e of N.H into 200 e; normals of a 1e-5-sized sphere
// are computed from positions that differ by ~1e-5. Measured
// 2026-12-13 (llvmpipe LLVM 15, Embree 3): max 1.1e-5 (raytrace) and
// 1.9e-5 (raster), depth 2.4e-7 relative, normals 3.3e-6. The bounds
// are raster_test.cpp's raster-vs-raytrace bounds: a scaled scene is
// as close to the unit scene as the two renderers are to each other.
void expectUnitScaleImage(const char* renderer, double s, Shading mode, const Agreement& a,
                          const Frame& unit) {
    SCOPED_TRACE(renderer);
    std::printf(
        "scale %g %-7s %-8s: %zu interior, coverage %zu, max %.3g, p99.9 %.3g, depth %.3g rel, "
        "normal %.3g\n",
        s, toString(mode), renderer, a.compared, a.coverageMismatch, a.maxDiff, a.p999,
        a.maxDepthRel, a.maxNormal);
    EXPECT_GT(a.compared, unit.pixelCount() / 4);
    EXPECT_EQ(a.coverageMismatch, 0u);
    EXPECT_LE(a.maxDiff, 1e-4);
    EXPECT_LE(a.p999, 3e-5);
    EXPECT_LE(a.maxDepthRel, 5e-6);
    EXPECT_LE(a.maxNormal, 5e-5);
}

class SceneScale : public testing::TestWithParam<double> {};

TEST_P(SceneScale, BothRenderersGiveTheUnitScaleImage) {
    const double s = GetParam();
    Scene unit = loadSceneFromText("scale-1.json", scaledScene(1));
    Scene scaled = loadSceneFromText("scale-" + num(s) + ".json", scaledScene(s));
    ASSERT_EQ(scaled.triangleCount(), unit.triangleCount());
    for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Exact}) {
        SCOPED_TRACE(toString(mode));
        Frame rtUnit = raytraced(unit, mode), rtScaled = raytraced(scaled, mode);
        expectFinite(rtScaled, "raytrace");
        expectUnitScaleImage("raytrace", s, mode, agree(rtScaled, rtUnit, false, s), rtUnit);
        if (mode == Shading::Exact) continue;  // the rasterizer draws exact as phong
        RASTER_OR_SKIP(rUnit, unit, rasterOptions(unit, mode));
        RASTER_OR_SKIP(rScaled, scaled, rasterOptions(scaled, mode));
        expectFinite(rScaled, "raster");
        expectUnitScaleImage("raster", s, mode, agree(rScaled, rUnit, false, s), rUnit);
        // And the scaled scene's two renderers agree with each other as well.
        Agreement both = agree(rScaled, rtScaled);
        EXPECT_EQ(both.coverageMismatch, 0u);
        EXPECT_LE(both.maxDiff, 1e-4);
    }
}

INSTANTIATE_TEST_SUITE_P(Extremes, SceneScale, testing::Values(1e-4, 1e4, 1e-13, 1e13),
                         [](const testing::TestParamInfo<double>& info) {
                             char name[32];
                             std::snprintf(name, sizeof name, "%s_%.0e",
                                           info.param < 1 ? "Tiny" : "Huge", info.param);
                             std::string n = name;
                             for (char& c : n)
                                 if (c == '-')
                                     c = 'm';
                                 else if (c == '+')
                                     c = 'p';
                             return n;
                         });

// ---- near/far ratio -----------------------------------------------------------

// A big quad (object 0, drawn first) at eye-space depth 500 and a smaller quad
// (object 1) `gap` in front of it, both facing the camera, with the given near
// plane and far = 1000.
Scene parallelQuads(double near, double gap) {
    return loadSceneFromText("near-far.json", R"({
  "image": {"width": 128, "height": 128},
  "camera": {"position": [0, 0, 0], "target": [0, 0, -1], "fov_y_deg": 30,
             "near": )" + num(near) + R"(, "far": 1000},
  "lights": [{"type": "directional", "direction": [0, 0, -1]}],
  "materials": {"back": {"kd": [0.2, 0.2, 0.8]}, "front": {"kd": [0.8, 0.2, 0.2]}},
  "objects": [
    {"type": "plane", "size": [400, 400], "material": "back",
     "transform": {"translate": [0, 0, -500], "rotate_deg": [90, 0, 0]}},
    {"type": "plane", "size": [100, 100], "material": "front",
     "transform": {"translate": [0, 0, )" + num(-500 + gap) +
                                                  R"(], "rotate_deg": [90, 0, 0]}}
  ]
})");
}

TEST(Extremes, NearFarRatioOf1e6CostsTheRasterizerItsDepthOrder) {
    // The rasterizer's depth buffer is GL_DEPTH_COMPONENT32F (raster/rasterizer.cpp)
    // with GL's default [-1, 1] clip range (no glClipControl): window depth
    // z_w = f/(f-n) (1 - n/z) for eye depth z, so at z = 500 with n = 1e-3,
    // z_w = 1 - 2e-6, where a float's step is 2^-24 = 6e-8, and dz_w/dz =
    // n/z^2 = 4e-9 per unit: one float step is ~15 units of eye depth. The ray
    // tracer orders hits by ray distance in float (step ~3e-5 at 500), so it
    // sees the front quad at any gap here. Coverage differences (compare's
    // Region::Coverage) are the pixels where the GL's depth test picked the
    // back quad: with near = 1 (ratio 1e3) a step is 0.015 units.
    struct Case {
        double near, gap;
        std::uint64_t coverage = 0, front = 0;  // mismatches; front-quad pixels (ray tracer)
    };
    std::vector<Case> cases;
    for (double near : {1e-3, 1.0})
        for (double gap : {0.5, 4.0, 8.0, 16.0, 64.0}) cases.push_back({near, gap});
    for (Case& c : cases) {
        Scene scene = parallelQuads(c.near, c.gap);
        Frame rt = raytraced(scene, Shading::Phong);
        RASTER_OR_SKIP(r, scene, rasterOptions(scene, Shading::Phong));
        expectFinite(r, "raster");
        compare::CompareOptions co;
        co.threads = 1;
        compare::CompareResult res = compare::compareFrames(rt, r, co);
        c.coverage = res.regions[int(compare::Region::Coverage)].pixels;
        c.front = std::uint64_t(std::count(rt.objectId.begin(), rt.objectId.end(), 1u));
        // (128x128; the front quad covers 14-18% of the image.)
        EXPECT_GT(c.front, 2000u) << "the ray tracer sees the front quad at every gap";
        std::printf(
            "near %g far 1000 (ratio %.0e), gap %g at depth 500: %llu coverage "
            "mismatches of %llu front-quad pixels (%.1f%%)\n",
            c.near, 1000 / c.near, c.gap, (unsigned long long)c.coverage,
            (unsigned long long)c.front, 100.0 * double(c.coverage) / double(c.front));
    }
    auto find = [&](double near, double gap) {
        for (const Case& c : cases)
            if (c.near == near && c.gap == gap) return c;
        return Case{};
    };
    // Measured 2026-12-13, llvmpipe (LLVM 15): at ratio 1e6 gaps of 0.5 and 4
    // (under a third of a step) lose the whole front quad, 2304 of 2304
    // pixels: both quads round to the same depth and GL_LESS keeps the first
    // drawn, the back quad. Gaps of 16 and 64 (one and four steps) are
    // resolved: 0 mismatches; 8, half a step, depends on where the rounding
    // falls (measured: lost, 2304 of 2304), so it is printed, not pinned. At ratio
    // 1e3 every gap is resolved. All or nothing, since both quads are
    // parallel to the image plane (one depth each).
    for (double gap : {0.5, 4.0}) EXPECT_EQ(find(1e-3, gap).coverage, find(1e-3, gap).front);
    EXPECT_EQ(find(1e-3, 64.0).coverage, 0u);
    for (double gap : {0.5, 4.0, 8.0, 16.0, 64.0}) EXPECT_EQ(find(1.0, gap).coverage, 0u) << gap;
}

// ---- degenerate and sliver triangles ----------------------------------------

// A 2 x 2 quad in the XZ plane whose upper half is split at a vertex 1e-6 off
// the diagonal: two ordinary triangles, two halves and a sliver along the
// diagonal (aspect 2.8e6), then, 0.1 above it, three zero-area triangles
// (a repeated index, two vertices at one position, three collinear vertices)
// and one free-standing sliver of aspect 1e6.
const char* kDegenerateObj = R"(# degenerate and sliver triangles
v -1 0 -1
v 1 0 -1
v 1 0 1
v -1 0 1
v -0.0000007071 0 0.0000007071
f 1 3 2
f 1 4 5
f 5 4 3
f 1 5 3
v 0.2 0.1 0.2
v 0.2 0.1 0.2
v 0.5 0.1 0.5
v -0.5 0.1 0.3
v 0 0.1 0.3
v 0.5 0.1 0.3
v -0.8 0.2 -0.5
v 0.8 0.2 -0.5
v 0 0.2 -0.4999984
f 1 1 2
f 6 8 7
f 9 10 11
f 12 14 13
)";

TEST(Extremes, DegenerateAndSliverTrianglesInAnObj) {
    const fs::path dir =
        fs::temp_directory_path() / ("shadediff_degen_" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "degenerate.obj") << kDegenerateObj;
    const std::string sceneText = R"({
  "image": {"width": 128, "height": 128},
  "camera": {"position": [0.3, 2.5, 1.5], "target": [0, 0, 0]},
  "lights": [{"type": "point", "position": [0.2, 1, 0.3], "intensity": 1.5}],
  "materials": {"m": {"kd": [0.6, 0.6, 0.6], "ks": [0.5, 0.5, 0.5], "ns": 30}},
  "objects": [{"type": "mesh", "file": "degenerate.obj", "material": "m"}]
})";
    std::ofstream(dir / "degenerate.json") << sceneText;
    Scene scene = loadScene((dir / "degenerate.json").string());
    fs::remove_all(dir);
    std::string warnings;
    for (const std::string& w : scene.warnings) warnings += w + "\n";
    EXPECT_NE(warnings.find("3 degenerate (zero-area) triangles ignored for normals"),
              std::string::npos)
        << warnings;
    ASSERT_EQ(scene.objects.size(), 1u);
    EXPECT_EQ(scene.objects[0].mesh.triangles.size(), 8u);  // zero-area ones are kept
    for (const glm::vec3& n : scene.objects[0].mesh.normals)
        EXPECT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));

    for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        SCOPED_TRACE(toString(mode));
        Frame rt = raytraced(scene, mode);
        expectFinite(rt, "raytrace");
        RASTER_OR_SKIP(r, scene, rasterOptions(scene, mode));
        expectFinite(r, "raster");
        Agreement a = agree(r, rt);
        std::printf("degenerate OBJ %-7s: %zu interior, coverage %zu, max %.3g, p99.9 %.3g\n",
                    toString(mode), a.compared, a.coverageMismatch, a.maxDiff, a.p999);
        // raster_test.cpp's bounds (float noise between the two renderers).
        EXPECT_GT(a.compared, r.pixelCount() / 4);
        EXPECT_EQ(a.coverageMismatch, 0u);
        EXPECT_LE(a.maxDiff, 1e-4);
        EXPECT_LE(a.p999, 3e-5);
    }
}

TEST(Extremes, AMeshOfSliversOfAspect1e6) {
    // A 2 x 2 square in the XZ plane as a fan of 2^20 triangles from its near
    // edge's middle to 2^20 + 1 points along its far edge: each is 2 long and
    // 2^-19 wide at its base (aspect ~1e6). Every pixel sees another sliver,
    // so interior means "3x3 neighbourhood of one object" here; the shading
    // is continuous across slivers (one normal, planar positions).
    Scene scene = loadSceneFromText("slivers.json", R"({
  "image": {"width": 96, "height": 96},
  "camera": {"position": [0, 2.2, 2.2], "target": [0, 0, 0]},
  "lights": [{"type": "point", "position": [0.3, 1, 0.2], "intensity": 1.5}],
  "materials": {"m": {"kd": [0.6, 0.6, 0.6], "ks": [0.5, 0.5, 0.5], "ns": 30}},
  "objects": [{"type": "plane", "size": [2, 2], "material": "m"}]
})");
    const Scene quad = scene;  // the same square as two triangles
    const std::uint32_t k = 1u << 20;
    Mesh& m = scene.objects[0].mesh;
    m = Mesh{};
    m.positions.push_back({0, 0, 1});
    for (std::uint32_t i = 0; i <= k; ++i)
        m.positions.push_back({-1.0f + 2.0f * float(i) / float(k), 0, -1});
    m.normals.assign(m.positions.size(), glm::vec3(0, 1, 0));
    for (std::uint32_t i = 0; i < k; ++i) m.triangles.push_back({0, i + 2, i + 1});
    m.materials.assign(k, 1);
    for (Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        SCOPED_TRACE(toString(mode));
        Frame rt = raytraced(scene, mode), rtQuad = raytraced(quad, mode);
        expectFinite(rt, "raytrace");
        RASTER_OR_SKIP(r, scene, rasterOptions(scene, mode));
        RASTER_OR_SKIP(rQuad, quad, rasterOptions(quad, mode));
        expectFinite(r, "raster");
        Agreement a = agree(r, rt, /*objectLevel=*/true);
        Agreement rtq = agree(rt, rtQuad, true), rq = agree(r, rQuad, true);
        std::printf(
            "2^20 slivers %-7s: raster vs raytrace %zu interior, coverage %zu, max %.3g, "
            "p99.9 %.3g; vs the 2-triangle quad: raytrace max %.3g p99.9 %.3g, raster "
            "max %.3g p99.9 %.3g\n",
            toString(mode), a.compared, a.coverageMismatch, a.maxDiff, a.p999, rtq.maxDiff,
            rtq.p999, rq.maxDiff, rq.p999);
        EXPECT_GT(a.compared, r.pixelCount() / 8);
        EXPECT_EQ(a.coverageMismatch, 0u);
        // raster_test.cpp's bounds. Measured 2026-12-13: gouraud and phong
        // 2.4e-6; flat 3.6e-5 (max and p99.9 alike: the two renderers see
        // different, adjacent slivers at a pixel, each with its own centroid
        // colour), so flat gets the max bound for its p99.9 too.
        EXPECT_LE(a.maxDiff, 1e-4);
        EXPECT_LE(a.p999, mode == Shading::Flat ? 1e-4 : 3e-5);
        if (mode == Shading::Phong) {
            // Phong shading of a plane does not depend on its tessellation.
            // Until the ray tracer recomputed Embree's barycentrics in double
            // (raytrace/raytracer.cpp, shadeTriangle), the slivers put its
            // hit points up to 4e-2 of a colour off (measured: max 0.040,
            // p99.9 0.036), while the rasterizer's stayed at 2.7e-6.
            EXPECT_LE(rtq.maxDiff, 1e-5);
            EXPECT_LE(rq.maxDiff, 1e-4);
        }
    }
}

}  // namespace
}  // namespace shadediff
