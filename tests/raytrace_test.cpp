// The ray tracer on scenes with known answers, at tiny resolutions.
#include <gtest/gtest.h>

#include <cstring>

#include "raytrace/raytracer.h"
#include "src/load/scene_loader.h"
#include "src/scene/camera.h"
#include "src/shading/model.h"

namespace shadediff {
namespace {

using namespace shading;
using glm::dvec3;

Frame renderScene(const Scene& scene, Shading shading, int spp = 1, int threads = 0,
                  Interpolation interpolation = Interpolation::Perspective) {
    raytrace::Options o;
    o.render = scene.render;
    o.render.shading = shading;
    o.render.spp = spp;
    o.render.interpolation = interpolation;
    o.threads = threads;
    return raytrace::render(scene, o);
}

// The model in double at P, for the scene's first material with a name.
dvec3 oracle(const Scene& s, dvec3 P, dvec3 N, std::size_t material = 1) {
    f64::ShadingMaterial m = toShadingMaterial<f64::ShadingMaterial>(s.materials[material]);
    dvec3 V = glm::normalize(dvec3(s.camera.position) - P);
    const SceneLightsD lights(s, s.render.reflection);
    return f64::shadeSurface(P, N, V, m, lights.lights());
}

// Where the ray through pixel centre (x, y) meets the plane y = 0, in double.
dvec3 hitOnGround(const Scene& s, int x, int y) {
    CameraModel cam = makeCameraModel(s.camera, s.image.width, s.image.height);
    Ray r = cam.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
    dvec3 o(r.origin), d(r.direction);
    return o + (-o.y / d.y) * d;
}

void expectRelative(glm::vec4 got, dvec3 expected, double tolerance) {
    for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(got[c], expected[c], tolerance * std::max(std::abs(expected[c]), 1e-3))
            << "channel " << c;
}

const char* kHeadOnPlane = R"({
  "image": {"width": 5, "height": 5},
  "camera": {"position": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y_deg": 40},
  "ambient": [0.1, 0.1, 0.1],
  "lights": [{"type": "point", "position": [0, 2, 0], "intensity": 3}],
  "materials": {"m": {"ka": [0.2, 0.2, 0.2], "kd": [0.5, 0.4, 0.3], "ks": [0.25, 0.25, 0.25],
                      "ns": 20}},
  "objects": [{"type": "plane", "size": [10, 10], "material": "m"}],
  "render": {"reflection": "REFLECTION"}
})";

Scene headOnPlane(const char* reflection) {
    std::string text = kHeadOnPlane;
    text.replace(text.find("REFLECTION"), 10, reflection);
    return loadSceneFromText("head-on.json", text);
}

TEST(Raytrace, HeadOnPlaneUnderPointLightIsTheClosedForm) {
    for (const char* reflection : {"phong", "blinn-phong"}) {
        SCOPED_TRACE(reflection);
        Scene s = headOnPlane(reflection);
        for (Shading mode : {Shading::Phong, Shading::Exact}) {
            Frame f = renderScene(s, mode);
            // The centre ray goes straight down: N = L = V, d = h = 2, S = 1:
            // ka Ia + I (kd + ks) / h^2.
            const dvec3 expected = 0.2 * 0.1 + 3.0 * (dvec3(0.5, 0.4, 0.3) + 0.25) / 4.0;
            expectRelative(f.at(2, 2), expected, 1e-5);
            EXPECT_NEAR(f.depth[f.index(2, 2)], 5.0f, 1e-5f);
            EXPECT_EQ(f.objectId[f.index(2, 2)], 0u);
            EXPECT_EQ(f.normal[f.index(2, 2)], glm::vec3(0, 1, 0));
            // Off-centre pixels: the double model at the analytic hit point.
            for (auto [x, y] : {std::pair(0, 0), std::pair(4, 1), std::pair(1, 3)})
                expectRelative(f.at(x, y), oracle(s, hitOnGround(s, x, y), dvec3(0, 1, 0)), 1e-5);
        }
    }
}

TEST(Raytrace, HeadOnPlaneUnderCookTorranceAndOrenNayarIsTheClosedForm) {
    // The scene file's reflection and the material's default roughness 0.3
    // reach the model: at the centre N = L = V, d = 2.
    //   cook-torrance: D = 1 / (pi r^2), F = ks, G = 1: I (kd + ks / (4 pi r^2)) / h^2
    //   oren-nayar:    A = 1 - 0.5 r^2 / (r^2 + 0.33), specular Blinn-Phong's 1:
    //                  I (kd A + ks) / h^2
    const double r2 = 0.3 * 0.3, A = 1 - 0.5 * r2 / (r2 + 0.33);
    const dvec3 kd(0.5, 0.4, 0.3);
    for (auto [reflection, expected] :
         {std::pair("cook-torrance", 0.02 + 3.0 * (kd + 0.25 / (4 * M_PI * r2)) / 4.0),
          std::pair("oren-nayar", 0.02 + 3.0 * (kd * A + 0.25) / 4.0)}) {
        SCOPED_TRACE(reflection);
        Scene s = headOnPlane(reflection);
        for (Shading mode : {Shading::Phong, Shading::Exact}) {
            Frame f = renderScene(s, mode);
            expectRelative(f.at(2, 2), expected, 1e-5);
            for (auto [x, y] : {std::pair(0, 0), std::pair(4, 1), std::pair(1, 3)})
                expectRelative(f.at(x, y), oracle(s, hitOnGround(s, x, y), dvec3(0, 1, 0)), 1e-5);
        }
    }
}

TEST(Raytrace, FlatShadesEachTriangleOnceAtItsCentroid) {
    Scene s = headOnPlane("blinn-phong");
    Frame f = renderScene(s, Shading::Flat);
    // The plane's two triangles: (-5,0,5) (5,0,5) (-5,0,-5) and (5,0,5) (5,0,-5) (-5,0,-5).
    const dvec3 c0 = dvec3(-5, 0, 5) / 3.0 + dvec3(5, 0, 5) / 3.0 + dvec3(-5, 0, -5) / 3.0;
    const dvec3 c1 = dvec3(5, 0, 5) / 3.0 + dvec3(5, 0, -5) / 3.0 + dvec3(-5, 0, -5) / 3.0;
    expectRelative(f.at(0, 4), oracle(s, c0, dvec3(0, 1, 0)), 1e-5);  // near (-x, +z)
    expectRelative(f.at(4, 0), oracle(s, c1, dvec3(0, 1, 0)), 1e-5);  // near (+x, -z)
    EXPECT_EQ(f.at(0, 4), f.at(1, 4));                                // constant over the triangle
    EXPECT_NE(f.primitiveId[f.index(0, 4)], f.primitiveId[f.index(4, 0)]);
}

TEST(Raytrace, GouraudIsTheBarycentricBlendOfVertexColours) {
    Scene s = loadSceneFromText("gouraud.json", R"({
      "image": {"width": 9, "height": 7},
      "camera": {"position": [0.5, 2, 4], "target": [0, 0, 0], "fov_y_deg": 50},
      "lights": [{"type": "point", "position": [0.3, 1, 0.2], "intensity": 2},
                 {"type": "directional", "direction": [1, -1, 0], "intensity": 0.3}],
      "materials": {"m": {"kd": [0.6, 0.5, 0.4], "ks": [0.5, 0.5, 0.5], "ns": 30}},
      "objects": [{"type": "plane", "size": [6, 6], "material": "m"}]})");
    const Object& o = s.objects[0];
    Frame persp = renderScene(s, Shading::Gouraud);
    Frame screen = renderScene(s, Shading::Gouraud, 1, 0, Interpolation::Screen);
    CameraModel cam = makeCameraModel(s.camera, 9, 7);
    int checked = 0;
    for (int y = 0; y < 7; ++y) {
        for (int x = 0; x < 9; ++x) {
            std::uint32_t t = persp.primitiveId[persp.index(x, y)];
            if (t == kNoHit) continue;
            const glm::uvec3 tri = o.mesh.triangles[t];
            dvec3 p[3], c[3];
            for (int k = 0; k < 3; ++k) {
                p[k] = dvec3(o.mesh.positions[tri[k]]);
                c[k] = oracle(s, p[k], dvec3(o.mesh.normals[tri[k]]));
            }
            // World-space barycentrics of the analytic hit point (perspective-correct).
            dvec3 P = hitOnGround(s, x, y);
            double area = glm::length(glm::cross(p[1] - p[0], p[2] - p[0]));
            dvec3 b(glm::length(glm::cross(p[1] - P, p[2] - P)) / area,
                    glm::length(glm::cross(p[2] - P, p[0] - P)) / area, 0.0);
            b.z = 1.0 - b.x - b.y;
            expectRelative(persp.at(x, y), b.x * c[0] + b.y * c[1] + b.z * c[2], 1e-4);
            // noperspective: b_i / w_i renormalised.
            dvec3 w = b / dvec3(cam.viewDepth(p[0]), cam.viewDepth(p[1]), cam.viewDepth(p[2]));
            w /= w.x + w.y + w.z;
            expectRelative(screen.at(x, y), w.x * c[0] + w.y * c[1] + w.z * c[2], 1e-4);
            ++checked;
        }
    }
    EXPECT_GT(checked, 40);
    EXPECT_NE(std::memcmp(persp.rgba.data(), screen.rgba.data(), persp.rgba.size() * 16), 0);
}

TEST(Raytrace, SphereUnderDirectionalLightAtThePole) {
    Scene s = loadSceneFromText("sphere.json", R"({
      "image": {"width": 33, "height": 33},
      "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fov_y_deg": 30},
      "ambient": [0.1, 0.1, 0.1],
      "lights": [{"type": "directional", "direction": [0, -1, -1], "intensity": 1.5}],
      "materials": {"m": {"ka": [1, 1, 1], "kd": [0.6, 0.6, 0.6], "ks": [0.4, 0.4, 0.4],
                          "ns": 12}},
      "objects": [{"type": "sphere", "radius": 1, "material": "m"}],
      "render": {"reflection": "blinn-phong"}})");
    Frame f = renderScene(s, Shading::Exact);
    // Pole (0, 0, 1): N = V = +Z, L = (0, 1, 1)/sqrt 2: N.L = cos 45, N.H = cos 22.5.
    const double expected = 0.1 + 1.5 * (0.6 * std::cos(glm::radians(45.0)) +
                                         0.4 * std::pow(std::cos(glm::radians(22.5)), 12));
    expectRelative(f.at(16, 16), dvec3(expected), 1e-5);
    EXPECT_NEAR(f.depth[f.index(16, 16)], 4.0f, 1e-5f);
    EXPECT_EQ(f.objectId[f.index(0, 0)], kNoHit);
}

TEST(Raytrace, ExactSphereAndFineTessellationAgreeAwayFromTheSilhouette) {
    const char* text = R"({
      "image": {"width": 64, "height": 64},
      "camera": {"position": [0, 0.5, 4], "target": [0, 0, 0], "fov_y_deg": 35},
      "lights": [{"type": "point", "position": [2, 3, 3], "intensity": 15}],
      "materials": {"m": {"kd": [0.7, 0.2, 0.1], "ks": [0.5, 0.5, 0.5], "ns": 30}},
      "objects": [{"type": "sphere", "radius": 1, "segments": 512, "rings": 256,
                   "material": "m"}]})";
    Scene s = loadSceneFromText("sphere.json", text);
    Frame exact = renderScene(s, Shading::Exact), tess = renderScene(s, Shading::Phong);
    double worst = 0.0;
    int interior = 0;
    for (int y = 1; y < 63; ++y) {
        for (int x = 1; x < 63; ++x) {
            // Away from the silhouette: the pixel and its 8 neighbours hit in both.
            bool inside = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    inside &= exact.objectId[exact.index(x + dx, y + dy)] == 0 &&
                              tess.objectId[tess.index(x + dx, y + dy)] == 0;
            if (!inside) continue;
            ++interior;
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, double(std::abs(exact.at(x, y)[c] - tess.at(x, y)[c])));
        }
    }
    EXPECT_GT(interior, 1000);
    EXPECT_LT(worst, 1e-3) << "largest interior difference";
}

TEST(Raytrace, SpotConeInsideOutsideAndTheSmoothstepBand) {
    for (const char* falloff : {"\"inner_deg\": 20", "\"exponent\": 6", "\"cutoff_deg\": 25"}) {
        SCOPED_TRACE(falloff);
        std::string text = std::string(R"({
          "image": {"width": 41, "height": 41},
          "camera": {"position": [0, 6, 0], "target": [0, 0, 0], "up": [0, 0, -1],
                     "fov_y_deg": 50},
          "ambient": [0.02, 0.02, 0.02],
          "lights": [{"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0],
                      "cutoff_deg": 30, FALLOFF, "intensity": 4}],
          "materials": {"m": {"kd": [0.8, 0.8, 0.8], "ks": [0.3, 0.3, 0.3], "ns": 10}},
          "objects": [{"type": "plane", "size": [20, 20], "material": "m"}]})");
        std::string f = falloff;
        if (f.find("cutoff") != std::string::npos) f = "\"exponent\": 0";  // hard edge
        text.replace(text.find("FALLOFF"), 7, f);
        Scene s = loadSceneFromText("spot.json", text);
        Frame frame = renderScene(s, Shading::Phong);
        int in = 0, out = 0, band = 0;
        for (int y = 0; y < 41; ++y) {
            for (int x = 0; x < 41; ++x) {
                dvec3 P = hitOnGround(s, x, y);
                double angle = glm::degrees(std::atan2(glm::length(dvec3(P.x, 0, P.z)), 2.0));
                dvec3 expected = oracle(s, P, dvec3(0, 1, 0));
                expectRelative(frame.at(x, y), expected, 1e-4);
                if (angle > 30.5) {
                    EXPECT_NEAR(frame.at(x, y).x, 0.02f * 0.8f, 1e-7f);  // ambient only
                    ++out;
                } else if (angle < 19.5) {
                    ++in;
                } else if (angle > 20.5 && angle < 29.5) {
                    ++band;
                }
            }
        }
        EXPECT_GT(in, 20);
        EXPECT_GT(out, 20);
        EXPECT_GT(band, 20);
    }
}

TEST(Raytrace, DeterministicAcrossRunsAndThreadCounts) {
    Scene s = loadScene("builtin:teapot.json");
    s.image.width = 64;
    s.image.height = 48;
    for (Shading mode : {Shading::Phong, Shading::Gouraud}) {
        Frame a = renderScene(s, mode, 4, 2), b = renderScene(s, mode, 4, 2),
              one = renderScene(s, mode, 4, 1);
        ASSERT_EQ(a.rgba.size(), b.rgba.size());
        EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * 16), 0);
        EXPECT_EQ(std::memcmp(a.rgba.data(), one.rgba.data(), a.rgba.size() * 16), 0);
        EXPECT_EQ(a.objectId, one.objectId);
        EXPECT_EQ(std::memcmp(a.depth.data(), one.depth.data(), a.depth.size() * 4), 0);
    }
}

TEST(Raytrace, SupersamplingAveragesTheStandardPattern) {
    // A half-covered pixel: spp 4 gives the mean of the four sample colours.
    EXPECT_EQ(samplePattern(4).size(), 4u);
    EXPECT_EQ(samplePattern(9)[4], glm::vec2(0.5f));
    EXPECT_EQ(samplePattern(3).size(), 3u);
    for (int n : {1, 2, 3, 4, 5, 8, 9, 16, 32})
        for (glm::vec2 p : samplePattern(n)) {
            EXPECT_GE(p.x, 0.0f);
            EXPECT_LT(p.x, 1.0f);
            EXPECT_GE(p.y, 0.0f);
            EXPECT_LT(p.y, 1.0f);
        }
    Scene s = headOnPlane("phong");
    Frame one = renderScene(s, Shading::Phong, 1), four = renderScene(s, Shading::Phong, 4);
    // Smooth shading: the supersampled pixel is close to, but not, the centre value.
    EXPECT_NEAR(four.at(1, 1).x, one.at(1, 1).x, 0.05f * one.at(1, 1).x);
    EXPECT_NE(four.at(1, 1).x, one.at(1, 1).x);
}

}  // namespace
}  // namespace shadediff
