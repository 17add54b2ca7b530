// The MTL material model in both renderers: map_Kd textures (bilinear,
// repeat, the texel-centre convention of src/scene/texture.h), opacity d < 1
// (sorted blending against front-to-back compositing), illum 0/1/2 and the
// warning for the others; the lecture's EarthMaterial with a BMP texture.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "compare/compare.h"
#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "src/load/scene_loader.h"
#include "src/scene/texture.h"
#include "src/shading/model.h"
#include "src/util/files.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test program run, removed at exit.
struct TempDir {
    fs::path path = fs::temp_directory_path() / ("shadediff_materials_" + std::to_string(getpid()));
    TempDir() { fs::create_directories(path); }
    ~TempDir() { fs::remove_all(path); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(path / name) << text;
        return (path / name).string();
    }
};
const TempDir& temp() {
    static TempDir t;
    return t;
}

Frame rasterOrSkip(const Scene& s, Shading mode, bool& skipped) {
    raster::Options o;
    o.render = s.render;
    o.render.shading = mode;
    o.programCache = "none";
    try {
        skipped = false;
        return raster::render(s, o);
    } catch (const Error& e) {
        if (std::string(e.what()).find("cannot create") == std::string::npos) throw;
        skipped = true;
        return Frame();
    }
}

Frame raytraced(const Scene& s, Shading mode) {
    raytrace::Options o;
    o.render = s.render;
    o.render.shading = mode;
    return raytrace::render(s, o);
}

#define RASTER(frame, scene, mode)                                 \
    bool frame##Skipped = false;                                   \
    const Frame frame = rasterOrSkip(scene, mode, frame##Skipped); \
    if (frame##Skipped) GTEST_SKIP() << "no GL context on this machine";

// Largest RGB difference over pixels whose 3x3 neighbourhood has one
// (object, primitive) in both frames (away from edges, where the two
// rasterization rules may pick different triangles).
double interiorMax(const Frame& a, const Frame& b, std::size_t* compared = nullptr) {
    double m = 0;
    std::size_t n = 0;
    for (int y = 1; y + 1 < a.height; ++y)
        for (int x = 1; x + 1 < a.width; ++x) {
            const std::size_t i = a.index(x, y);
            bool same = a.objectId[i] != kNoHit;
            for (int dy = -1; dy <= 1 && same; ++dy)
                for (int dx = -1; dx <= 1 && same; ++dx) {
                    const std::size_t j = a.index(x + dx, y + dy);
                    same = a.objectId[j] == a.objectId[i] && b.objectId[j] == a.objectId[i] &&
                           a.primitiveId[j] == a.primitiveId[i] &&
                           b.primitiveId[j] == a.primitiveId[i];
                }
            if (!same) continue;
            ++n;
            for (int c = 0; c < 3; ++c)
                m = std::max(m, double(std::abs(a.rgba[i][c] - b.rgba[i][c])));
        }
    if (compared) *compared = n;
    return m;
}

TEST(Texture, BilinearRepeatAndTexelCentres) {
    Texture t;
    t.width = 2;
    t.height = 2;
    // Row 0 is the top (v near 1).
    t.texels = {glm::vec4(1, 0, 0, 1), glm::vec4(0, 1, 0, 1), glm::vec4(0, 0, 1, 1),
                glm::vec4(1, 1, 1, 1)};
    // At texel centres: the texel itself.
    EXPECT_EQ(sampleBilinear(t, {0.25f, 0.75f}), t.texels[0]);
    EXPECT_EQ(sampleBilinear(t, {0.75f, 0.75f}), t.texels[1]);
    EXPECT_EQ(sampleBilinear(t, {0.25f, 0.25f}), t.texels[2]);
    // Half-way between the two top texels, and the image's centre: means.
    EXPECT_EQ(sampleBilinear(t, {0.5f, 0.75f}), glm::vec4(0.5f, 0.5f, 0, 1));
    EXPECT_EQ(sampleBilinear(t, {0.5f, 0.5f}), glm::vec4(0.5f, 0.5f, 0.5f, 1));
    // Repeat: u = 0 is half-way between the last and the first column; u + 1 is u.
    EXPECT_EQ(sampleBilinear(t, {0.0f, 0.75f}), glm::vec4(0.5f, 0.5f, 0, 1));
    EXPECT_EQ(sampleBilinear(t, {1.25f, -0.25f}), t.texels[0]);
    EXPECT_EQ(sampleBilinear(t, {-0.75f, 2.75f}), t.texels[0]);
}

TEST(Texture, TheBuiltinColorMapIsTheProceduralEarth) {
    // scenes/models/ColorMap.bmp is `shadediff texture earth --size 512x256`:
    // made by the project, not by hand, and kept in step with the generator.
    const std::string fresh = (temp().path / "ColorMap.bmp").string();
    writeTexture(proceduralTexture("earth", 512, 256), fresh);
    const Texture a = loadTexture("builtin:models/ColorMap.bmp"), b = loadTexture(fresh);
    ASSERT_EQ(a.width, 512);
    ASSERT_EQ(a.height, 256);
    EXPECT_TRUE(a.texels == b.texels);
    EXPECT_THROW(proceduralTexture("marble", 4, 4), Error);
}

// A quad in front of the camera, texture coordinates 0..2 (so the texture
// repeats twice), one point light.
std::string texturedQuad(const std::string& texture, const std::string& extra = "") {
    return R"({"image": {"width": 96, "height": 96},
      "camera": {"position": [0, 0, 2.2], "target": [0, 0, 0], "fov_y_deg": 50},
      "lights": [{"type": "point", "position": [0.5, 0.8, 1.5], "intensity": 3}],
      "materials": {"t": {"kd": [0.9, 0.9, 0.9], "ks": [0.3, 0.3, 0.3], "ns": 20,
                          "map_kd": ")" +
           texture + R"("}},
      "objects": [{"type": "plane", "size": [2, 2], "subdivisions": 3, "material": "t",
                   "transform": {"rotate_deg": [70, 20, 0]}})" +
           extra + R"(]})";
}

TEST(Texture, RasterAndRaytraceSampleTheSameTexels) {
    const std::string png = (temp().path / "grid.png").string();
    writeTexture(proceduralTexture("uv-grid", 37, 23), png);  // odd sizes: no symmetry to hide in
    const Scene s =
        loadSceneFromText(temp().write("quad.json", texturedQuad(png)), texturedQuad(png));
    ASSERT_EQ(s.textures.size(), 1u);
    for (Shading mode : {Shading::Phong, Shading::Gouraud, Shading::Flat}) {
        RASTER(r, s, mode);
        const Frame t = raytraced(s, mode);
        std::size_t n = 0;
        const double m = interiorMax(r, t, &n);
        std::printf("%s: interior max %.3g over %zu pixels\n", toString(mode), m, n);
        EXPECT_GT(n, 2000u) << toString(mode);
        // Float noise, as for untextured scenes (tests/raster_test.cpp): the
        // texel lookup is the same arithmetic in both; what differs is the
        // interpolated (u, v) (rasterizer vs Embree barycentrics, ~1e-6) times
        // the texture's gradient (up to 37 texels per unit of u).
        EXPECT_LT(m, 2e-4) << toString(mode);
        // And the texture is really there: the textured image differs from
        // the untextured one by a lot.
        Scene plain = s;
        plain.materials[1].texture = -1;
        const Frame u = raytraced(plain, mode);
        EXPECT_GT(interiorMax(t, u), 0.3) << toString(mode);
    }
}

TEST(Texture, TheLecturesEarthMaterialLoadsFromMtlWithABmp) {
    // The material block of the lecture, verbatim, with a BMP the project writes.
    writeTexture(proceduralTexture("earth", 64, 32), (temp().path / "ColorMap.bmp").string());
    temp().write("earth.mtl",
                 "newmtl EarthMaterial\nKa 0.64 0.64 0.64\nKd 0.64 0.64 0.64\nKs 0.05 0.05 0.05\n"
                 "Ns 30\nd 0.5\nillum 2\nmap_Kd ColorMap.bmp\n");
    const std::string text = R"({"mtllib": "earth.mtl",
      "camera": {"position": [0, 0, 3]}, "image": {"width": 64, "height": 64},
      "lights": [{"type": "point", "position": [2, 2, 3], "intensity": 10}],
      "objects": [{"type": "sphere", "material": "earth.mtl:EarthMaterial"}]})";
    const Scene s = loadSceneFromText(temp().write("earth.json", text), text);
    ASSERT_EQ(s.materials.size(), 2u);
    const Material& m = s.materials[1];
    EXPECT_EQ(m.name, "earth.mtl:EarthMaterial");
    EXPECT_EQ(m.ka, glm::vec3(0.64f));
    EXPECT_EQ(m.ks, glm::vec3(0.05f));
    EXPECT_EQ(m.ns, 30.0f);
    EXPECT_EQ(m.d, 0.5f);
    EXPECT_EQ(m.illum, 2);
    ASSERT_EQ(m.texture, 0);
    EXPECT_EQ(s.textures[0].width, 64);
    EXPECT_EQ(s.textures[0].height, 32);
    // Exact (the analytic sphere, its texture coordinates from the hit's
    // direction) against phong on the tessellation: same texture, same place.
    const Frame exact = raytraced(s, Shading::Exact), phong = raytraced(s, Shading::Phong);
    for (const glm::vec4& p : exact.rgba) ASSERT_TRUE(std::isfinite(p.r + p.g + p.b));
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < exact.rgba.size(); ++i)
        if (exact.objectId[i] == 0 && phong.objectId[i] == 0) {
            sum += std::abs(exact.rgba[i].g - phong.rgba[i].g);
            ++n;
        }
    EXPECT_GT(n, 1000u);
    std::printf("exact vs phong on the tessellation: mean |G| difference %.3g\n", sum / n);
    EXPECT_LT(sum / n, 0.01);  // tessellation error only (32 x 16 default sphere)
}

// Three quads facing the camera at z = 0.2, 0, -0.2, each its own colour
// under illum 0 (colour = kd, no lighting), so the composite is known.
std::string layers(float dFront, float dMiddle, bool intersecting = false) {
    auto quad = [](const char* name, float z, float rotY) {
        return std::string(R"({"type": "plane", "name": ")") + name +
               R"(", "size": [1.2, 1.2], "material": ")" + name +
               R"(", "transform": {"translate": [0, 0, )" + std::to_string(z) +
               R"(], "rotate_deg": [90, )" + std::to_string(rotY) + ", 0]}}";
    };
    return R"({"image": {"width": 64, "height": 64, "background": [0, 0, 0]},
      "camera": {"position": [0, 0, 3], "fov_y_deg": 30},
      "materials": {
        "front": {"kd": [0.8, 0.1, 0.1], "d": )" +
           std::to_string(dFront) + R"(, "illum": 0},
        "middle": {"kd": [0.1, 0.8, 0.1], "d": )" +
           std::to_string(dMiddle) + R"(, "illum": 0},
        "back": {"kd": [0.1, 0.1, 0.8], "illum": 0}},
      "objects": [)" +
           quad("back", -0.2f, 0) + ", " + quad("middle", 0.0f, intersecting ? 4 : 0) + ", " +
           quad("front", intersecting ? 0.0f : 0.2f, intersecting ? -4 : 0) + "]}";
}

TEST(Transparency, BothRenderersCompositeSeparateLayersExactly) {
    const std::string text = layers(0.5f, 0.25f);
    const Scene s = loadSceneFromText("layers.json", text);
    // Scene order is back, middle, front: the rasterizer must sort them.
    const glm::vec3 front(0.8f, 0.1f, 0.1f), middle(0.1f, 0.8f, 0.1f), back(0.1f, 0.1f, 0.8f);
    const glm::vec3 expected = 0.5f * front + 0.5f * (0.25f * middle + 0.75f * back);
    for (Shading mode : {Shading::Phong, Shading::Flat}) {
        RASTER(r, s, mode);
        const Frame t = raytraced(s, mode);
        const std::size_t centre = t.index(32, 32);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(t.rgba[centre][c], expected[c], 1e-6) << toString(mode);
            EXPECT_NEAR(r.rgba[centre][c], expected[c], 1e-6) << toString(mode);
        }
        EXPECT_EQ(t.rgba[centre].a, 1.0f);
        EXPECT_EQ(r.rgba[centre].a, 1.0f);
        // The AOVs are the nearest surface's in both.
        EXPECT_EQ(t.objectId[centre], 2u);
        EXPECT_EQ(r.objectId[centre], 2u);
    }
}

TEST(Transparency, IntersectingLayersShowTheSortingArtifact) {
    // Middle and front cross each other (rotated +-4 degrees about Y through
    // the same centre): on one side of the crossing line the object sorted
    // first is in front. The ray tracer composites in true depth order on
    // both sides; the rasterizer, one order per object, is right on one side
    // only. This pins that behaviour (docs: what sorted blending gets wrong).
    const Scene s = loadSceneFromText("crossing.json", layers(0.5f, 0.5f, true));
    RASTER(r, s, Shading::Phong);
    const Frame t = raytraced(s, Shading::Phong);
    const glm::vec3 front(0.8f, 0.1f, 0.1f), middle(0.1f, 0.8f, 0.1f), back(0.1f, 0.1f, 0.8f);
    auto composite = [&](glm::vec3 a, glm::vec3 b) { return 0.5f * a + 0.25f * b + 0.25f * back; };
    const std::size_t left = t.index(20, 32), right = t.index(44, 32);
    // Rotation about Y by -4 degrees brings the front quad's left half
    // (x < 0) nearer, +4 the middle quad's right half... ray tracer: true order.
    const glm::vec3 tl(t.rgba[left]), tr(t.rgba[right]);
    const bool frontNearerLeft = glm::length(tl - composite(front, middle)) < 1e-5f;
    EXPECT_TRUE(frontNearerLeft || glm::length(tl - composite(middle, front)) < 1e-5f);
    EXPECT_LT(
        glm::length(tr - (frontNearerLeft ? composite(middle, front) : composite(front, middle))),
        1e-5f);
    // The rasterizer agrees on one side and not on the other.
    std::printf(
        "crossing: raytrace left %.3f %.3f %.3f right %.3f %.3f %.3f; raster left %.3f "
        "%.3f %.3f right %.3f %.3f %.3f\n",
        tl.r, tl.g, tl.b, tr.r, tr.g, tr.b, r.rgba[left].r, r.rgba[left].g, r.rgba[left].b,
        r.rgba[right].r, r.rgba[right].g, r.rgba[right].b);
    const bool leftRight = glm::length(glm::vec3(r.rgba[left]) - tl) < 1e-5f;
    const bool rightRight = glm::length(glm::vec3(r.rgba[right]) - tr) < 1e-5f;
    EXPECT_NE(leftRight, rightRight);
    // compare attributes the wrong side to transparency when told which
    // objects are transparent (shadediff run tells it), else to interpolation.
    compare::CompareOptions o;
    o.warnThreshold = o.failThreshold = 1e-3;
    o.channels = 3;
    compare::CompareResult plain = compare::compareFrames(t, r, o);
    o.transparentObjects = {false, true, true};
    compare::CompareResult named = compare::compareFrames(t, r, o);
    const int kTransparency = int(compare::Cause::Transparency);
    EXPECT_EQ(plain.causes[kTransparency], 0u);
    EXPECT_GT(named.causes[kTransparency], 500u);
    // Without the names, the wrong side is a coverage difference (the
    // rasterizer's ids are the last surface it blended): geometry.
    EXPECT_GT(plain.causes[int(compare::Cause::Geometry)], 500u);
    EXPECT_EQ(named.causes[int(compare::Cause::Interpolation)], 0u);
    EXPECT_EQ(named.causes[kTransparency] + named.causes[int(compare::Cause::Geometry)],
              plain.causes[int(compare::Cause::Interpolation)] +
                  plain.causes[int(compare::Cause::Geometry)]);
    EXPECT_EQ(compare::attributePixels(t, r, o)[std::size_t(left)] == compare::Cause::Transparency,
              !leftRight);
}

TEST(Illum, ZeroOneTwoInBothRenderers) {
    const std::string text = R"({"image": {"width": 48, "height": 48},
      "camera": {"position": [0, 0, 3]},
      "lights": [{"type": "point", "position": [1, 1, 3], "intensity": 8}],
      "materials": {"m": {"kd": [0.3, 0.5, 0.7], "ks": [0.9, 0.9, 0.9], "ns": 10, "illum": ILLUM}},
      "objects": [{"type": "sphere", "material": "m"}]})";
    auto sceneWith = [&](int illum, float ks) {
        std::string t = text;
        t.replace(t.find("ILLUM"), 5, std::to_string(illum));
        Scene s = loadSceneFromText("illum.json", t);
        s.materials[1].ks = glm::vec3(ks);
        return s;
    };
    const std::size_t centre = 24 * 48 + 24;
    for (Shading mode : {Shading::Phong, Shading::Gouraud}) {
        // illum 0: kd, unlit.
        const Scene zero = sceneWith(0, 0.9f);
        RASTER(r0, zero, mode);
        const Frame t0 = raytraced(zero, mode);
        for (int c = 0; c < 3; ++c) {
            EXPECT_FLOAT_EQ(t0.rgba[centre][c], zero.materials[1].kd[c]);
            EXPECT_FLOAT_EQ(r0.rgba[centre][c], zero.materials[1].kd[c]);
        }
        // illum 1: no specular: the same image as illum 2 with ks = 0.
        const Frame t1 = raytraced(sceneWith(1, 0.9f), mode);
        const Frame t2 = raytraced(sceneWith(2, 0.0f), mode);
        const Frame t2s = raytraced(sceneWith(2, 0.9f), mode);
        RASTER(r1, sceneWith(1, 0.9f), mode);
        EXPECT_EQ(interiorMax(t1, t2), 0.0);
        EXPECT_LT(interiorMax(r1, t2), 1e-5);
        EXPECT_GT(interiorMax(t2s, t2), 0.1);  // and illum 2 has its highlight
    }
}

TEST(Illum, OtherValuesWarnWithFileAndLineAndActAsTwo) {
    temp().write("glass.mtl", "newmtl glass\nKd 0.5 0.5 0.5\nillum 7\n");
    temp().write("glass.obj",
                 "mtllib glass.mtl\nusemtl glass\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string text = R"({"objects": [{"type": "mesh", "file": "glass.obj"}]})";
    const Scene s = loadSceneFromText(temp().write("glass.json", text), text);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[1].illum, 2);
    bool warned = false;
    for (const std::string& w : s.warnings)
        warned |= w.find("glass.mtl:3: illum 7 of \"glass\" is not modelled") != std::string::npos;
    EXPECT_TRUE(warned) << (s.warnings.empty() ? "" : s.warnings[0]);
}

TEST(Texture, AnUndecodableTextureIsAnErrorAtItsMaterial) {
    const std::string bad = temp().write("bad.png", "not a png at all");
    const std::string text = texturedQuad(bad);
    try {
        loadSceneFromText(temp().write("badtex.json", text), text);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_NE(std::string(e.what()).find("cannot read " + bad), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("map_Kd of material \"t\""), std::string::npos);
    }
}

}  // namespace
}  // namespace shadediff
