// The rasterizer against the ray tracer, mode for mode, on every built-in
// scene: same pixels, same AOVs, to float noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <thread>

#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "src/load/scene_loader.h"
#include "src/shading/model.h"
#include "src/util/files.h"
#include "tests/agreement.h"
#include "tests/raster_or_skip.h"

namespace shadediff {
namespace {

raster::Options rasterOptions(const Scene& s, Shading mode, int size = 0) {
    raster::Options o;
    o.render = s.render;
    o.render.shading = mode;
    o.width = size ? size : 0;
    o.height = size ? size : 0;
    o.programCache = "none";
    return o;
}

Frame raytraced(const Scene& s, Shading mode, int size = 0) {
    raytrace::Options o;
    o.render = s.render;
    o.render.shading = mode;
    o.width = size;
    o.height = size;
    return raytrace::render(s, o);
}

using testing_support::agree;
using testing_support::Agreement;

class RasterMatchesRaytrace : public testing::TestWithParam<std::tuple<std::string, Shading>> {};

// Raster MODE against its ray-traced twin under `reflection`, within the
// bounds below (shared by every scene and reflection model).
void expectTwinsAgree(const std::string& name, Shading mode, Reflection reflection) {
    Scene scene = loadScene("builtin:" + name + ".json");
    scene.render.reflection = reflection;
    RASTER_OR_SKIP(raster, scene, rasterOptions(scene, mode));
    Frame ref = raytraced(scene, mode);
    Agreement a = agree(raster, ref);
    testing::Test::RecordProperty("max_diff", std::to_string(a.maxDiff));
    testing::Test::RecordProperty("p999_diff", std::to_string(a.p999));
    std::printf(
        "%s %s %s: %zu interior pixels, max %.3g, p99.9 %.3g, depth %.3g rel, normal %.3g\n",
        name.c_str(), toString(mode), toString(reflection), a.compared, a.maxDiff, a.p999,
        a.maxDepthRel, a.maxNormal);
    EXPECT_GT(a.compared, std::size_t(raster.pixelCount() / 10));
    EXPECT_EQ(a.coverageMismatch, 0u);
    // Bounds: measured on llvmpipe (LLVM 15, 256-bit), 2026-12-13, the worst
    // case over these 15 renders was max 1.8e-5, p99.9 7.4e-6 (phong; flat and
    // gouraud below 1.1e-5), depth 5.6e-7 relative, normal 5.2e-6. Both
    // renderers evaluate the same float code; the rest is the order of float
    // operations in interpolation (barycentrics from Embree vs the GL's plane
    // equations) and llvmpipe's pow/exp2 approximations, a few ulps of values
    // near 1. The bounds leave ~5x room for other CPUs' vector widths.
    // A textured scene adds the texture's gradient times the difference in
    // interpolated (u, v) (~1e-6, see tests/materials_test.cpp): earth, flat,
    // at 384x288 measured max 6.8e-4 on one globe pixel under phong,
    // blinn-phong (its own) and cook-torrance, 7.7e-4 under oren-nayar;
    // p99.9 5.1e-6.
    EXPECT_LE(a.p999, 3e-5);
    EXPECT_LE(a.maxDiff, scene.textures.empty() ? 1e-4 : 1e-3);
    EXPECT_LE(a.maxDepthRel, 5e-6);
    EXPECT_LE(a.maxNormal, 5e-5);
}

TEST_P(RasterMatchesRaytrace, InteriorPixelsAgreeToFloatNoise) {
    const auto& [name, mode] = GetParam();
    expectTwinsAgree(name, mode, loadScene("builtin:" + name + ".json").render.reflection);
}

INSTANTIATE_TEST_SUITE_P(BuiltinScenes, RasterMatchesRaytrace,
                         testing::Combine(testing::Values("sphere-point", "gouraud-highlight",
                                                          "spot-plane", "teapot", "cornell-box"),
                                          testing::Values(Shading::Flat, Shading::Gouraud,
                                                          Shading::Phong)),
                         [](const testing::TestParamInfo<std::tuple<std::string, Shading>>& info) {
                             std::string n =
                                 std::get<0>(info.param) + "_" + toString(std::get<1>(info.param));
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

// Cook-Torrance and Oren-Nayar on every built-in scene, each raster mode
// against its twin, within the same bounds as the scenes' own models above.
// Measured on llvmpipe (Mesa 22.3, LLVM 15) at the scenes' own sizes, worst
// over the 84 untextured renders: max 1.5e-5 (cornell-box, phong,
// cook-torrance), p99.9 6.2e-6, depth 7.9e-7 relative, normal 6.0e-6;
// earth (textured): see the bound above.
class NewReflectionModelsMatchTheirTwins
    : public testing::TestWithParam<std::tuple<std::string, Reflection, Shading>> {};

TEST_P(NewReflectionModelsMatchTheirTwins, InteriorPixelsAgreeToFloatNoise) {
    const auto& [name, reflection, mode] = GetParam();
    expectTwinsAgree(name, mode, reflection);
}

std::vector<std::string> builtinSceneNames() {
    std::vector<std::string> names;
    for (const BuiltinScene& s : builtinScenes()) names.push_back(s.name);
    return names;
}

INSTANTIATE_TEST_SUITE_P(
    BuiltinScenes, NewReflectionModelsMatchTheirTwins,
    testing::Combine(testing::ValuesIn(builtinSceneNames()),
                     testing::Values(Reflection::CookTorrance, Reflection::OrenNayar),
                     testing::Values(Shading::Flat, Shading::Gouraud, Shading::Phong)),
    [](const testing::TestParamInfo<std::tuple<std::string, Reflection, Shading>>& info) {
        std::string n = std::get<0>(info.param) + "_" + toString(std::get<1>(info.param)) + "_" +
                        toString(std::get<2>(info.param));
        std::replace(n.begin(), n.end(), '-', '_');
        return n;
    });

// MSAA against its ray-traced twin at the GL's own sample positions
// (docs/msaa.md). Two rules, each asserted:
// - interior pixels (the agree() neighbourhood test) match to float noise,
//   as without MSAA: every sample is shaded at its own position. Before the
//   per-sample fix in raster/program.cpp (v_one), llvmpipe's perspective
//   division at the pixel centre put the teapot's table off by up to 0.08
//   and the Cornell ceiling by 1.2%; measured after it, 2026-12-15: at most
//   9.7e-6 (Cornell, phong), 5.1e-6 (teapot).
// - every other pixel that differs does so because a sample near an edge
//   went to the other side: the GL snaps vertices to 1/2^GL_SUBPIXEL_BITS
//   of a pixel (1/256 on llvmpipe) and applies its fill rule, the ray tracer
//   does neither. The allowance of a pixel is the mean over its samples of
//   the largest change in the ray tracer's colour when that sample moves by
//   kSnap (two subpixel steps) along x or y. Measured: all 378 differing
//   Cornell pixels and 9 of 11 teapot ones are within it; the others (2
//   here, 3 on sphere-point) are silhouette samples the snap does not
//   reach, at most kUnexplained per 10,000 pixels.
class MsaaMatchesItsTwin : public testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(MsaaMatchesItsTwin, InteriorToFloatNoiseEdgesWithinOneSnap) {
    const auto& [name, msaa] = GetParam();
    constexpr float kSnap = 2.0f / 256.0f;
    constexpr double kUnexplained = 1e-4;
    Scene scene = loadScene("builtin:" + name + ".json");
    raster::Options ro = rasterOptions(scene, Shading::Phong);
    ro.render.msaa = msaa;
    std::vector<glm::vec2> positions;
    Frame raster;
    int samples = 0;
    try {
        raster::Rasterizer r(scene, ro);
        positions = r.samplePositions();
        raster = r.draw();
        samples = r.timings().samples;
    } catch (const Error& e) {
        if (std::string(e.what()).find("cannot create") != std::string::npos)
            GTEST_SKIP() << e.what();
        throw;
    }
    // The GL may round the request up (llvmpipe gives 4 for 2); the twin
    // uses what it reports, whatever the count.
    EXPECT_GE(samples, msaa);
    ASSERT_EQ(positions.size(), std::size_t(samples));
    raytrace::Options to;
    to.render = ro.render;
    to.samplePositions = positions;
    Frame ref = raytrace::render(scene, to);
    Agreement interior = agree(raster, ref);
    EXPECT_GT(interior.compared, raster.pixelCount() / 4);
    EXPECT_LE(interior.maxDiff, 1e-4);
    EXPECT_LE(interior.p999, 3e-5);
    EXPECT_EQ(interior.coverageMismatch, 0u);  // AOVs: both from the pixel centre

    std::vector<double> allowance(ref.pixelCount(), 0.0);
    for (glm::vec2 p : positions) {
        raytrace::Options one = to;
        one.samplePositions = {p};
        const Frame at = raytrace::render(scene, one);
        std::vector<double> change(ref.pixelCount(), 0.0);
        for (glm::vec2 d : {glm::vec2(kSnap, 0), glm::vec2(-kSnap, 0), glm::vec2(0, kSnap),
                            glm::vec2(0, -kSnap)}) {
            one.samplePositions = {p + d};
            const Frame moved = raytrace::render(scene, one);
            for (std::size_t i = 0; i < ref.pixelCount(); ++i)
                for (int c = 0; c < 3; ++c)
                    change[i] =
                        std::max(change[i], double(std::abs(moved.rgba[i][c] - at.rgba[i][c])));
        }
        for (std::size_t i = 0; i < ref.pixelCount(); ++i)
            allowance[i] += change[i] / double(positions.size());
    }
    std::size_t differing = 0, unexplained = 0;
    double worst = 0;
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
        double d = 0, scale = 1;
        for (int c = 0; c < 3; ++c) {
            d = std::max(d, double(std::abs(raster.rgba[i][c] - ref.rgba[i][c])));
            scale = std::max(scale, double(std::abs(ref.rgba[i][c])));
        }
        worst = std::max(worst, d / scale);
        if (d <= 1e-4 * scale) continue;
        ++differing;
        if (d > allowance[i] + 1e-4 * scale) ++unexplained;
    }
    std::printf(
        "%s msaa %d (%d samples): interior max %.3g; %zu pixels differ (max %.3g), %zu "
        "beyond one snap\n",
        name.c_str(), msaa, samples, interior.maxDiff, differing, worst, unexplained);
    EXPECT_LE(double(unexplained), kUnexplained * double(ref.pixelCount()));
}

// A sanitizer build checks MSAA 4 only: llvmpipe draws MSAA 2 with 4 samples,
// so the second would repeat the first's work at ASan's cost (CI's time).
#ifdef SHADEDIFF_SANITIZED
#define SHADEDIFF_MSAA_COUNTS 4
#else
#define SHADEDIFF_MSAA_COUNTS 2, 4
#endif
INSTANTIATE_TEST_SUITE_P(BuiltinScenes, MsaaMatchesItsTwin,
                         testing::Combine(testing::Values("teapot", "cornell-box", "sphere-point"),
                                          testing::Values(SHADEDIFF_MSAA_COUNTS)),
                         [](const testing::TestParamInfo<std::tuple<std::string, int>>& info) {
                             std::string n = std::get<0>(info.param) + "_msaa" +
                                             std::to_string(std::get<1>(info.param));
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

TEST(Raster, OnePixelAndTheLargestDefaultImageAgreeWithTheRayTracer) {
    // Image size extremes (issue 7): a 1x1 image, and 4096x4096 (256 MiB of
    // float RGBA per renderer), both renderers, the same interior agreement.
    Scene scene = loadScene("builtin:sphere-point.json");
    for (int size : {1, 4096}) {
        SCOPED_TRACE(size);
        RASTER_OR_SKIP(raster, scene, rasterOptions(scene, Shading::Phong, size));
        Frame ref = raytraced(scene, Shading::Phong, size);
        ASSERT_EQ(raster.width, size);
        ASSERT_EQ(ref.height, size);
        if (size == 1) {
            // The single pixel centre looks at the sphere's middle: both hit it.
            EXPECT_EQ(raster.objectId[0], ref.objectId[0]);
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(raster.rgba[0][c], ref.rgba[0][c], 1e-5f);
            continue;
        }
        Agreement a = agree(raster, ref);
        EXPECT_GT(a.compared, raster.pixelCount() / 2);
        EXPECT_EQ(a.coverageMismatch, 0u);
        EXPECT_LE(a.maxDiff, 1e-4);
        EXPECT_LE(a.p999, 3e-5);
    }
}

TEST(Raster, BackendsProduceTheSameImage) {
    Scene scene = loadScene("builtin:teapot.json");
    raster::Options o = rasterOptions(scene, Shading::Phong, 64);
    RASTER_OR_SKIP(osmesa, scene, o);
    o.backend = raster::Backend::Egl;
    RASTER_OR_SKIP(egl, scene, o);
    // Both are Mesa's llvmpipe here: the same code on the same inputs.
    EXPECT_EQ(std::memcmp(osmesa.rgba.data(), egl.rgba.data(), osmesa.rgba.size() * 16), 0);
    EXPECT_EQ(osmesa.objectId, egl.objectId);
    EXPECT_EQ(osmesa.primitiveId, egl.primitiveId);
}

TEST(Raster, BackgroundAndAovConventions) {
    Scene scene = loadScene("builtin:gouraud-highlight.json");
    RASTER_OR_SKIP(f, scene, rasterOptions(scene, Shading::Phong, 32));
    // Row 0 is the top: the quad is seen from above and in front, so the top
    // rows are background and the bottom rows are quad.
    EXPECT_EQ(f.objectId[f.index(16, 0)], kNoHit);
    EXPECT_EQ(f.primitiveId[f.index(16, 0)], kNoHit);
    EXPECT_TRUE(std::isinf(f.depth[f.index(16, 0)]));
    EXPECT_EQ(f.at(16, 0), glm::vec4(scene.image.background, 1.0f));
    EXPECT_EQ(f.objectId[f.index(16, 31)], 0u);
    EXPECT_LT(f.primitiveId[f.index(16, 31)], 2u);
    EXPECT_EQ(f.normal[f.index(16, 31)], glm::vec3(0, 1, 0));
}

// The AOV pass's layouts (raster/program.h): ids in the colour's alpha (one
// sample, opaque, under 2^24 triangles) or a target of their own (MSAA), the
// depth in the normal's w or (Options::normals = false) a target of its own.
// Every layout must give the same planes; falloff has twelve objects, so the
// scene-wide ids are split back into object and primitive.
TEST(Raster, EveryAovLayoutGivesTheSameAovs) {
    Scene scene = loadScene("builtin:falloff.json");
    raster::Options o = rasterOptions(scene, Shading::Phong, 64);
    RASTER_OR_SKIP(all, scene, o);
    ASSERT_TRUE(all.hasIds() && all.hasDepth() && all.hasNormal());
    std::uint32_t objects = 0;
    for (std::uint32_t id : all.objectId)
        if (id != kNoHit) objects = std::max(objects, id + 1);
    EXPECT_GT(objects, 2u);
    for (const glm::vec4& c : all.rgba) ASSERT_EQ(c.w, 1.0f);  // the ids left the alpha
    o.normals = false;
    const Frame noNormal = raster::render(scene, o);
    EXPECT_FALSE(noNormal.hasNormal());
    EXPECT_EQ(noNormal.objectId, all.objectId);
    EXPECT_EQ(noNormal.primitiveId, all.primitiveId);
    EXPECT_EQ(noNormal.depth, all.depth);
    EXPECT_EQ(std::memcmp(noNormal.rgba.data(), all.rgba.data(), all.rgba.size() * 16), 0);
    // MSAA: ids from an R32UI target, the single-sample pass's; the same
    // pixel centres, so the same ids, and depth and normal to float noise
    // (the MSAA program divides its inputs by v_one, docs/msaa.md).
    o.normals = true;
    o.render.msaa = 4;
    const Frame msaa = raster::render(scene, o);
    EXPECT_EQ(msaa.objectId, all.objectId);
    EXPECT_EQ(msaa.primitiveId, all.primitiveId);
    for (std::size_t i = 0; i < all.pixelCount(); ++i) {
        if (all.objectId[i] == kNoHit) {
            ASSERT_TRUE(std::isinf(msaa.depth[i]) && msaa.normal[i] == glm::vec3(0.0f)) << i;
            continue;
        }
        ASSERT_LE(std::abs(msaa.depth[i] - all.depth[i]), 1e-5f * all.depth[i]) << i;
        ASSERT_LE(glm::length(msaa.normal[i] - all.normal[i]), 1e-5f) << i;
    }
    // Colour only: no AOV planes at all, the same colour without MSAA.
    o.render.msaa = 1;
    o.aovs = false;
    const Frame colour = raster::render(scene, o);
    EXPECT_FALSE(colour.hasIds() || colour.hasDepth() || colour.hasNormal());
    EXPECT_EQ(std::memcmp(colour.rgba.data(), all.rgba.data(), all.rgba.size() * 16), 0);
}

// The AOV pass clears only the ids (with the id in the alpha, only the
// depth buffer): where nothing is drawn, the readback writes the background,
// depth +inf and normal 0 over whatever the other targets hold. A second
// Rasterizer on the thread takes the first one's framebuffers, holding a
// frame that covers the pixels this one leaves empty; it must give what a
// fresh context (a thread of its own) gives, to the bit, in every layout.
TEST(Raster, BackgroundIsWrittenOverAnEarlierFrameInEveryLayout) {
    Scene near = loadScene("builtin:teapot.json");
    Scene far = near;
    far.camera.position = near.camera.target + 3.0f * (near.camera.position - near.camera.target);
    struct Layout {
        int msaa;
        bool normals;
    };
    for (const Layout layout : {Layout{1, true}, Layout{1, false}, Layout{4, true}}) {
        SCOPED_TRACE("msaa " + std::to_string(layout.msaa) +
                     (layout.normals ? ", normals" : ", no normals"));
        raster::Options o = rasterOptions(far, Shading::Phong, 48);
        o.render.msaa = layout.msaa;
        o.normals = layout.normals;
        Frame fresh;
        std::thread([&] {
            try {
                fresh = raster::render(far, o);
            } catch (const Error&) {  // no GL here: the skip below says so
            }
        }).join();
        RASTER_OR_SKIP(cover, near, o);  // fills most of the pixels far leaves empty
        const Frame after = raster::render(far, o);
        ASSERT_EQ(fresh.pixelCount(), after.pixelCount());
        std::size_t background = 0;
        for (std::size_t i = 0; i < after.pixelCount(); ++i) {
            const bool hit = after.objectId[i] != kNoHit;
            background += !hit && cover.objectId[i] != kNoHit;
            if (hit) continue;
            if (layout.msaa == 1)  // with MSAA an edge's samples may hit where its centre misses
                ASSERT_EQ(after.rgba[i], glm::vec4(far.image.background, 1.0f)) << i;
            ASSERT_EQ(after.primitiveId[i], kNoHit) << i;
            ASSERT_TRUE(std::isinf(after.depth[i])) << i;
            if (layout.normals) ASSERT_EQ(after.normal[i], glm::vec3(0.0f)) << i;
        }
        EXPECT_GT(background, after.pixelCount() / 8);  // the earlier frame was there
        EXPECT_EQ(std::memcmp(fresh.rgba.data(), after.rgba.data(), after.rgba.size() * 16), 0);
        EXPECT_EQ(fresh.objectId, after.objectId);
        EXPECT_EQ(fresh.primitiveId, after.primitiveId);
        EXPECT_EQ(std::memcmp(fresh.depth.data(), after.depth.data(), after.depth.size() * 4), 0);
        EXPECT_EQ(fresh.normal, after.normal);
    }
}

// A scene whose one material is folded into the program as literals (no
// material buffer reads) draws what the same scene with two materials does.
TEST(Raster, OneMaterialFoldedIntoTheProgramDrawsTheSame) {
    Scene scene = loadScene("builtin:teapot.json");
    for (Object& o : scene.objects) std::fill(o.mesh.materials.begin(), o.mesh.materials.end(), 0u);
    raster::Options o = rasterOptions(scene, Shading::Phong, 48);
    RASTER_OR_SKIP(folded, scene, o);
    Scene two = scene;
    two.materials.push_back(two.materials[0]);
    two.materials.back().kd = glm::vec3(0.123f);
    Object extra = two.objects[0];
    std::fill(extra.mesh.materials.begin(), extra.mesh.materials.end(), 1u);
    extra.mesh.positions.assign(extra.mesh.positions.size(), glm::vec3(1e6f));  // out of view
    two.objects.push_back(extra);
    raster::Rasterizer r(two, o);
    const Frame lookedUp = r.draw();
    EXPECT_NE(r.sources()[2].find("sd_materialData[b"), std::string::npos);
    raster::Rasterizer f(scene, o);
    EXPECT_EQ(f.sources()[2].find("sd_materialData[b"), std::string::npos);
    EXPECT_EQ(std::memcmp(folded.rgba.data(), lookedUp.rgba.data(), folded.rgba.size() * 16), 0);
    EXPECT_EQ(folded.objectId, lookedUp.objectId);
}

TEST(Raster, GeneratedProgramHoldsOnlyWhatTheSceneNeeds) {
    Scene scene = loadScene("builtin:spot-plane.json");  // one spot light
    raster::Options o = rasterOptions(scene, Shading::Phong, 16);
    try {
        raster::Rasterizer r(scene, o);
        const std::string& fragment = r.sources()[2];
        // The one light as compile-time constants, field by field (named, so
        // no two fields can be swapped), its type a literal that folds the
        // model's branch on light type; shading through shadeSurface only.
        EXPECT_NE(fragment.find("    if (i == 0) {\n        l.type = 2;\n"
                                "        l.position = vec3(0.300000012, 3.0, 0.200000003);\n"),
                  std::string::npos)
            << fragment;
        EXPECT_NE(fragment.find("    s.count = 1;\n"), std::string::npos);
        EXPECT_EQ(fragment.find("if (i == 1)"), std::string::npos);  // no second light
        EXPECT_NE(fragment.find("return shadeSurface(P, N, viewVector(u_eye, P, N), m, "
                                "sdSceneLights());"),
                  std::string::npos);
        // Nobody re-sums the lights: the one sum is shadeSurface's, in the model's text.
        const std::size_t sum = fragment.find("c += shade");
        ASSERT_NE(sum, std::string::npos);
        EXPECT_EQ(fragment.find("c += shade", sum + 1), std::string::npos);
        EXPECT_NE(shading::modelSource().find(fragment.substr(sum, 60)), std::string::npos);
        EXPECT_EQ(fragment.find("uniform ShadingLight"), std::string::npos);
        EXPECT_TRUE(r.sources()[1].empty());  // no geometry shader outside flat
    } catch (const Error& e) {
        if (std::string(e.what()).find("cannot create") != std::string::npos)
            GTEST_SKIP() << e.what();
        throw;
    }
}

}  // namespace
}  // namespace shadediff

#include <filesystem>

#include "raster/gl_context.h"
#include "raster/program.h"

namespace shadediff {
namespace {

std::unique_ptr<raster::GlContext> contextOrNull() {
    try {
        return raster::createContext(raster::Backend::OSMesa);
    } catch (const Error&) {
        return nullptr;
    }
}

TEST(RasterProgram, CompileErrorsQuoteTheLogAndTheGeneratedLine) {
    auto context = contextOrNull();
    if (!context) GTEST_SKIP() << "no GL context on this machine";
    raster::ProgramSource bad;
    bad.vertex = "void main() { gl_Position = vec4(0.0); }\n";
    bad.fragment = "out vec4 c;\nvoid main() {\n    c = undefinedThing(1.0);\n}\n";
    bad.key = "bad";
    try {
        raster::buildProgram(bad, "");
        FAIL() << "a broken shader compiled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::RenderFailure);
        const std::string m = e.what();
        EXPECT_NE(m.find("raster: fragment shader failed to compile:"), std::string::npos) << m;
        EXPECT_NE(m.find("undefinedThing"), std::string::npos) << m;
        // "#version" is line 1, so the call sits on generated line 4.
        EXPECT_NE(m.find("generated line 4:     c = undefinedThing(1.0);"), std::string::npos) << m;
    }
}

TEST(RasterProgram, LinkedBinariesAreCachedAndReused) {
    auto context = contextOrNull();
    if (!context) GTEST_SKIP() << "no GL context on this machine";
    namespace fs = std::filesystem;
    const fs::path dir =
        fs::temp_directory_path() / ("shadediff_cache_" + std::to_string(getpid()));
    fs::remove_all(dir);
    Scene scene = loadScene("builtin:teapot.json");
    raster::ProgramSource src = raster::generateProgram(scene, scene.render);
    raster::LinkedProgram first = raster::buildProgram(src, dir.string());
    EXPECT_FALSE(first.fromCache);
    ASSERT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    raster::LinkedProgram second = raster::buildProgram(src, dir.string());
    EXPECT_TRUE(second.fromCache);
    // Another configuration is another entry.
    RenderSettings flat = scene.render;
    flat.shading = Shading::Flat;
    raster::LinkedProgram third =
        raster::buildProgram(raster::generateProgram(scene, flat), dir.string());
    EXPECT_FALSE(third.fromCache);
    // A corrupt entry is recompiled, never trusted.
    for (const auto& e : fs::directory_iterator(dir)) std::ofstream(e.path()) << "garbage";
    raster::LinkedProgram fourth = raster::buildProgram(src, dir.string());
    EXPECT_FALSE(fourth.fromCache);
    fs::remove_all(dir);
}

}  // namespace
}  // namespace shadediff
