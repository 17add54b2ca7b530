// Scenes with many lights (issue 36): past raster::kInlineLights the
// generated programs read the lights from a storage buffer, so that 10,000
// lights compile and render (as compile-time constants they took llvmpipe
// over 60 s and 11.5 GB), and the raster image agrees with its ray-traced
// twin as it does with one light.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "raster/program.h"
#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "src/load/scene_loader.h"
#include "src/shading/model.h"
#include "src/util/error.h"
#include "tests/agreement.h"
#include "tests/raster_or_skip.h"

namespace shadediff {
namespace {

// A sphere on a floor under `count` lights of every type on a spiral above
// it, their intensities summing to what one light of sphere-point gives.
std::string sceneText(int count, int size) {
    std::ostringstream s;
    s << R"({"version": 1, "name": "many-lights", "image": {"width": )" << size << R"(, "height": )"
      << size << R"(},
  "camera": {"position": [0, 1.2, 4.5], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 40, "near": 0.1, "far": 50},
  "ambient": [0.05, 0.05, 0.05],
  "lights": [)";
    for (int i = 0; i < count; ++i) {
        const double a = 2.399963 * i, r = 1.5 + 2.0 * (i % 97) / 97.0;  // golden angle
        const double x = r * std::cos(a), z = r * std::sin(a), y = 2.0 + (i % 13) * 0.1;
        if (i) s << ",\n";
        const int type = i % 3;  // point, spot, directional
        std::ostringstream position, direction;
        position << R"(, "position": [)" << x << ", " << y << ", " << z << "]";
        direction << R"(, "direction": [)" << -x << ", " << -y << ", " << -z << "]";
        s << R"({"type": ")"
          << (type == 0   ? "point"
              : type == 1 ? "spot"
                          : "directional")
          << R"(", "color": [1, 0.9, 0.8], "intensity": )" << (type == 2 ? 1.0 : 18.0) / count
          << (type != 2 ? position.str() : "") << (type != 0 ? direction.str() : "")
          << (type == 1 ? R"(, "cutoff_deg": 40)" : "") << "}";
    }
    s << R"(],
  "materials": {"red": {"kd": [0.7, 0.15, 0.12], "ks": [0.6, 0.6, 0.6], "ns": 48}},
  "objects": [{"type": "sphere", "name": "ball", "center": [0, 0, 0], "radius": 1,
               "segments": 16, "rings": 8, "material": "red"},
              {"type": "plane", "name": "floor", "size": [8, 8], "material": "red",
               "transform": {"translate": [0, -1, 0]}}],
  "render": {"reflection": "blinn-phong", "shading": "phong"}})";
    return s.str();
}

// Raster against its twin in `mode`, interior pixels (tests/agreement.h).
testing_support::Agreement twins(const Scene& scene, Shading mode) {
    raster::Options ro;
    ro.render = scene.render;
    ro.render.shading = mode;
    ro.programCache = "none";
    Frame raster;
    raster = raster::render(scene, ro);
    raytrace::Options to;
    to.render = scene.render;
    to.render.shading = mode;
    return testing_support::agree(raster, raytrace::render(scene, to));
}

TEST(ManyLights, PastTheInlineCountLightsComeFromABuffer) {
    const Scene few = loadSceneFromText("few.json", sceneText(int(raster::kInlineLights), 8));
    const Scene many = loadSceneFromText("many.json", sceneText(int(raster::kInlineLights) + 1, 8));
    EXPECT_FALSE(raster::lightsInBuffer(few));
    EXPECT_TRUE(raster::lightsInBuffer(many));
    // The program's text does not grow with the count: it names no light.
    const std::string text = raster::generateProgram(many, many.render).fragment;
    EXPECT_NE(text.find("sd_lightData"), std::string::npos);
    const Scene more = loadSceneFromText("more.json", sceneText(1000, 8));
    EXPECT_EQ(raster::generateProgram(more, more.render).fragment.size() - text.size(),
              std::string("1000").size() - std::to_string(raster::kInlineLights + 1).size());
    EXPECT_EQ(raster::lightRecords(more).size(), 1000u * std::size_t(shading::packedLightFloats()));
}

// Every mode agrees with its twin on either side of kInlineLights and at
// 10,000 lights, as closely as the one-light scenes do (raster_test.cpp's
// bounds: float noise).
TEST(ManyLights, RasterAgreesWithItsTwinAtAnyCount) {
    for (const int count : {int(raster::kInlineLights), int(raster::kInlineLights) + 1, 10000}) {
        const Scene scene = loadSceneFromText("lights.json", sceneText(count, 32));
        ASSERT_EQ(scene.lights.size(), std::size_t(count));
        for (const Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
            testing_support::Agreement a;
            try {
                a = twins(scene, mode);
            } catch (const Error& e) {
                if (std::string(e.what()).find("cannot create") != std::string::npos)
                    GTEST_SKIP() << "no GL context on this machine: " << e.what();
                throw;
            }
            std::printf("%d lights, %s: %zu interior pixels, max %.3g\n", count, toString(mode),
                        a.compared, a.maxDiff);
            EXPECT_GT(a.compared, 32u * 32u / 4) << count << " " << toString(mode);
            EXPECT_EQ(a.coverageMismatch, 0u);
            EXPECT_LT(a.maxDiff, 1e-4) << count << " lights, " << toString(mode);
        }
    }
}

// Live values (explore): lights and materials from their buffers whatever the
// count, so that a scene differing only in a light's position or a
// material's ns has the same program text (no compile); the image is the
// literal program's to float rounding, in every mode.
TEST(ManyLights, LiveValuesKeepTheProgramAndTheImage) {
    Scene scene = loadSceneFromText("live.json", sceneText(3, 32));
    const std::string text = raster::generateProgram(scene, scene.render, {}, true).fragment;
    EXPECT_NE(text.find("sd_lightData"), std::string::npos);
    EXPECT_EQ(raster::generateProgram(scene, scene.render, {}, false).fragment.find("sd_lightData"),
              std::string::npos);
    Scene moved = scene;
    moved.lights[0].position += glm::vec3(0.5f, 0.0f, 0.0f);
    moved.materials[0].ns *= 2.0f;
    EXPECT_EQ(raster::generateProgram(moved, moved.render, {}, true).fragment, text);
    EXPECT_NE(raster::generateProgram(moved, moved.render, {}, false).fragment,
              raster::generateProgram(scene, scene.render, {}, false).fragment);
    for (const Shading mode : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        raster::Options ro;
        ro.render = moved.render;
        ro.render.shading = mode;
        ro.programCache = "none";
        Frame literal, live;
        try {
            literal = raster::render(moved, ro);
        } catch (const Error& e) {
            if (std::string(e.what()).find("cannot create") != std::string::npos)
                GTEST_SKIP() << "no GL context on this machine: " << e.what();
            throw;
        }
        ro.liveValues = true;
        live = raster::render(moved, ro);
        const testing_support::Agreement a = testing_support::agree(live, literal);
        EXPECT_GT(a.compared, 32u * 32u / 4) << toString(mode);
        EXPECT_EQ(a.coverageMismatch, 0u) << toString(mode);
        EXPECT_LT(a.maxDiff, 1e-5) << toString(mode);
    }
}

}  // namespace
}  // namespace shadediff
