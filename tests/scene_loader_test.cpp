// Scene files: every default, every class of error (message text and line),
// and the built-in scenes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "src/load/scene_loader.h"
#include "src/scene/primitives.h"
#include "src/util/files.h"

namespace shadediff {
namespace {

Scene load(const std::string& text) { return loadSceneFromText("test.json", text); }

TEST(SceneLoader, EveryDefault) {
    Scene s = load(R"({"objects": [{"type": "sphere"}]})");
    EXPECT_EQ(s.version, 1);
    EXPECT_EQ(s.name, "test");
    EXPECT_EQ(s.description, "");
    EXPECT_EQ(s.image.width, 512);
    EXPECT_EQ(s.image.height, 512);
    EXPECT_EQ(s.image.background, glm::vec3(0.0f));
    EXPECT_EQ(s.camera.position, glm::vec3(0, 0, 5));
    EXPECT_EQ(s.camera.target, glm::vec3(0, 0, 0));
    EXPECT_EQ(s.camera.up, glm::vec3(0, 1, 0));
    EXPECT_FLOAT_EQ(s.camera.fovYDeg, 45.0f);
    EXPECT_FLOAT_EQ(s.camera.near, 0.1f);
    EXPECT_FLOAT_EQ(s.camera.far, 100.0f);
    EXPECT_EQ(s.ambient, glm::vec3(0.05f));
    EXPECT_TRUE(s.lights.empty());
    EXPECT_EQ(s.render.reflection, Reflection::BlinnPhong);
    EXPECT_EQ(s.render.shading, Shading::Phong);
    EXPECT_EQ(s.render.interpolation, Interpolation::Perspective);
    EXPECT_EQ(s.render.spp, 1);
    EXPECT_EQ(s.render.msaa, 1);
    EXPECT_TRUE(s.render.twoSided);
    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    EXPECT_EQ(m.name, "default");
    EXPECT_EQ(m.kd, glm::vec3(0.8f));
    EXPECT_EQ(m.ka, glm::vec3(0.8f));
    EXPECT_EQ(m.ks, glm::vec3(0.5f));
    EXPECT_FLOAT_EQ(m.ns, 32.0f);
    EXPECT_FLOAT_EQ(m.d, 1.0f);
    EXPECT_EQ(m.illum, 2);
    EXPECT_FLOAT_EQ(m.roughness, 0.3f);
    ASSERT_EQ(s.objects.size(), 1u);
    const Object& o = s.objects[0];
    EXPECT_EQ(o.name, "sphere#0");
    EXPECT_EQ(o.mesh.triangles.size(), sphereTriangles(32, 16));
    ASSERT_TRUE(o.exact.has_value());
    EXPECT_EQ(o.exact->kind, ExactKind::Sphere);
    EXPECT_EQ(o.exact->center, glm::dvec3(0.0));
    EXPECT_EQ(o.exact->radius, 1.0);
    EXPECT_STREQ(exactReferenceName(o), "analytic sphere");
    EXPECT_EQ(o.mesh.materials, std::vector<std::uint32_t>(o.mesh.triangles.size(), 0u));
}

TEST(SceneLoader, PrimitiveDefaults) {
    Scene s = load(R"({"objects": [{"type": "plane"}, {"type": "cube"}, {"type": "cylinder"},
                                   {"type": "torus"}, {"type": "teapot"}]})");
    ASSERT_EQ(s.objects.size(), 5u);
    EXPECT_EQ(s.objects[0].mesh.triangles.size(), planeTriangles(1));
    EXPECT_EQ(s.objects[1].mesh.triangles.size(), kCubeTriangles);
    EXPECT_EQ(s.objects[2].mesh.triangles.size(), cylinderTriangles(32, true));
    EXPECT_EQ(s.objects[3].mesh.triangles.size(), torusTriangles(48, 24));
    EXPECT_EQ(s.objects[4].mesh.triangles.size(), teapotTriangles(8));
    Bounds plane = bounds(s.objects[0].mesh);
    EXPECT_EQ(plane.min, glm::vec3(-0.5f, 0.0f, -0.5f));
    EXPECT_EQ(plane.max, glm::vec3(0.5f, 0.0f, 0.5f));
    Bounds cyl = bounds(s.objects[2].mesh);
    EXPECT_NEAR(cyl.max.y - cyl.min.y, 1.0f, 1e-6f);
    EXPECT_NEAR(cyl.max.x, 0.5f, 1e-6f);
}

TEST(SceneLoader, TessellationKnobScalesEveryPrimitive) {
    const std::string text = R"({"objects": [
        {"type": "plane", "subdivisions": 3}, {"type": "cube"},
        {"type": "sphere", "segments": 32, "rings": 16}, {"type": "cylinder", "segments": 10},
        {"type": "torus", "segments": 8, "rings": 6}, {"type": "teapot", "tessellation": 4}]})";
    LoadOptions twice;
    twice.tessellation = 2.0;
    Scene s = loadSceneFromText("test.json", text, twice);
    ASSERT_EQ(s.objects.size(), 6u);
    EXPECT_EQ(s.objects[0].mesh.triangles.size(), planeTriangles(6));
    EXPECT_EQ(s.objects[1].mesh.triangles.size(), kCubeTriangles);
    EXPECT_EQ(s.objects[2].mesh.triangles.size(), sphereTriangles(64, 32));
    EXPECT_EQ(s.objects[3].mesh.triangles.size(), cylinderTriangles(20, true));
    EXPECT_EQ(s.objects[4].mesh.triangles.size(), torusTriangles(16, 12));
    EXPECT_EQ(s.objects[5].mesh.triangles.size(), teapotTriangles(8));
    // Far down, every count stops at its primitive's minimum.
    LoadOptions tiny;
    tiny.tessellation = 1e-3;
    s = loadSceneFromText("test.json", text, tiny);
    EXPECT_EQ(s.objects[0].mesh.triangles.size(), planeTriangles(1));
    EXPECT_EQ(s.objects[2].mesh.triangles.size(), sphereTriangles(3, 2));
    EXPECT_EQ(s.objects[3].mesh.triangles.size(), cylinderTriangles(3, true));
    EXPECT_EQ(s.objects[4].mesh.triangles.size(), torusTriangles(3, 3));
    EXPECT_EQ(s.objects[5].mesh.triangles.size(), teapotTriangles(1));
    EXPECT_EQ(scaledTessellation(32, 0.3, 3), 10);  // rounds to nearest
    // Up, the triangle budget still answers with the object's location.
    LoadOptions huge;
    huge.tessellation = 1e6;
    try {
        loadSceneFromText("test.json", text, huge);
        FAIL() << "expected the triangle budget error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_NE(std::string(e.what()).find("test.json:2:"), std::string::npos) << e.what();
    }
    LoadOptions bad;
    bad.tessellation = 0.0;
    EXPECT_THROW(loadSceneFromText("test.json", text, bad), Error);
}

TEST(SceneLoader, LightsAndMaterials) {
    Scene s = load(R"({
      "lights": [
        {"type": "point", "position": [1, 2, 3], "color": [1, 0.5, 0], "intensity": 2},
        {"type": "directional", "direction": [0, 0, -2], "diffuse": [0.1, 0.2, 0.3]},
        {"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "cutoff_deg": 20,
         "inner_deg": 10, "attenuation": [1, 0, 0]},
        {"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "exponent": 4}
      ],
      "materials": {"m": {"kd": [0.1, 0.2, 0.3], "ns": 7, "d": 0.5, "illum": 1}},
      "objects": [{"type": "cube", "material": "m"}]})");
    ASSERT_EQ(s.lights.size(), 4u);
    EXPECT_EQ(s.lights[0].type, LightType::Point);
    EXPECT_EQ(s.lights[0].diffuse, glm::vec3(2, 1, 0));
    EXPECT_EQ(s.lights[0].specular, glm::vec3(2, 1, 0));
    EXPECT_EQ(s.lights[0].attenuation, glm::vec3(0, 0, 1));
    EXPECT_EQ(s.lights[0].where.line, 3);
    EXPECT_EQ(s.lights[1].direction, glm::vec3(0, 0, -1));  // normalised
    EXPECT_EQ(s.lights[1].diffuse, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(s.lights[1].specular, glm::vec3(1.0f));  // colour default
    EXPECT_EQ(s.lights[2].falloff, SpotFalloff::Smoothstep);
    EXPECT_FLOAT_EQ(s.lights[2].cutoffDeg, 20.0f);
    EXPECT_FLOAT_EQ(s.lights[2].innerDeg, 10.0f);
    EXPECT_EQ(s.lights[2].attenuation, glm::vec3(1, 0, 0));
    EXPECT_EQ(s.lights[3].falloff, SpotFalloff::Exponent);
    EXPECT_FLOAT_EQ(s.lights[3].cutoffDeg, 30.0f);
    EXPECT_FLOAT_EQ(s.lights[3].exponent, 4.0f);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[1].name, "m");
    EXPECT_EQ(s.materials[1].ka, s.materials[1].kd);  // ka defaults to kd
    EXPECT_EQ(s.materials[1].illum, 1);
    EXPECT_EQ(s.objects[0].mesh.materials[0], 1u);
}

TEST(SceneLoader, ReflectionModelsAndRoughness) {
    for (Reflection r : kReflections) {
        const std::string name = toString(r);
        Scene s =
            load(R"({"render": {"reflection": ")" + name +
                 R"("}, "materials": {"rough": {"roughness": 1}, "smooth": {"roughness": 0.01}},
                          "objects": [{"type": "cube", "material": "rough"}]})");
        EXPECT_EQ(s.render.reflection, r) << name;
        EXPECT_EQ(parseEnum(name, kReflections), r);
        ASSERT_EQ(s.materials.size(), 3u);
        EXPECT_FLOAT_EQ(s.materials[1].roughness, 1.0f);
        EXPECT_FLOAT_EQ(s.materials[2].roughness, 0.01f);
    }
    EXPECT_EQ(parseEnum("cook_torrance", kReflections), std::nullopt);
    EXPECT_EQ(enumNames(kReflections), "phong, blinn-phong, cook-torrance, oren-nayar");
    // Roughness decides the image: it enters the scene's fingerprint.
    Scene a = load(R"({"materials": {"m": {"roughness": 0.2}}, "objects": [{"type": "cube"}]})");
    Scene b = load(R"({"materials": {"m": {"roughness": 0.4}}, "objects": [{"type": "cube"}]})");
    EXPECT_NE(fingerprint(a), fingerprint(b));
}

TEST(SceneLoader, TransformsApplyScaleRotateTranslate) {
    Scene s = load(R"({"objects": [{"type": "sphere", "radius": 1, "center": [1, 0, 0],
        "transform": {"translate": [0, 0, 5], "rotate_deg": [0, 90, 0], "scale": 2}}]})");
    const Object& o = s.objects[0];
    ASSERT_TRUE(o.exact.has_value());
    // centre (1,0,0) scaled to (2,0,0), rotated 90 deg about Y to (0,0,-2), moved to (0,0,3).
    const glm::dvec3 centre = o.exact->worldFromObject * glm::dvec4(o.exact->center, 1.0);
    EXPECT_NEAR(centre.x, 0.0, 1e-12);
    EXPECT_NEAR(centre.y, 0.0, 1e-12);
    EXPECT_NEAR(centre.z, 3.0, 1e-12);
    EXPECT_EQ(o.exact->radius, 1.0);  // object space: the scale is in the transform
    for (std::size_t i = 0; i < o.mesh.positions.size(); ++i) {
        EXPECT_NEAR(glm::length(glm::dvec3(o.mesh.positions[i]) - centre), 2.0, 1e-5);
        EXPECT_NEAR(glm::length(o.mesh.normals[i]), 1.0f, 1e-5f);
    }
    // A non-uniform scale keeps the exact surface: an ellipsoid, the sphere in
    // object space. Every vertex of its tessellation lies on it.
    Scene e = load(R"({"objects": [{"type": "sphere", "center": [0.5, 0, 0],
        "transform": {"scale": [1, 2, 3], "rotate_deg": [10, 20, 30]}}]})");
    ASSERT_TRUE(e.objects[0].exact.has_value());
    EXPECT_TRUE(e.warnings.empty());
    const ExactSurface& x = *e.objects[0].exact;
    EXPECT_STREQ(exactReferenceName(e.objects[0]), "analytic ellipsoid");
    const glm::dmat4 identity = x.worldFromObject * x.objectFromWorld;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_NEAR(identity[c][r], c == r ? 1.0 : 0.0, 1e-15);
    for (const glm::vec3& p : e.objects[0].mesh.positions) {
        const glm::dvec3 q = x.objectFromWorld * glm::dvec4(glm::dvec3(p), 1.0);
        EXPECT_NEAR(glm::length(q - x.center), 1.0, 1e-6);
    }
}

TEST(SceneLoader, EveryPrimitiveNamesItsExactSurface) {
    const std::string mesh = std::string(SHADEDIFF_SOURCE_DIR) + "/scenes/models/cornell-box.obj";
    Scene s = load(R"({"objects": [
        {"type": "plane"}, {"type": "cube"}, {"type": "sphere"},
        {"type": "cylinder", "radius": 0.75, "height": 3},
        {"type": "cylinder", "caps": false}, {"type": "torus", "major_radius": 2,
         "minor_radius": 0.5}, {"type": "teapot"}, {"type": "mesh", "file": ")" +
                   mesh + R"("}]})");
    ASSERT_EQ(s.objects.size(), 8u);
    const char* names[] = {"its flat faces",
                           "its flat faces",
                           "analytic sphere",
                           "quadric cylinder with flat caps",
                           "open quadric cylinder",
                           "quartic torus",
                           "Newell's 32 Bezier patches",
                           "the mesh itself"};
    for (std::size_t i = 0; i < s.objects.size(); ++i)
        EXPECT_STREQ(exactReferenceName(s.objects[i]), names[i]) << i;
    EXPECT_EQ(s.objects[0].exact->kind, ExactKind::Faces);
    EXPECT_EQ(s.objects[3].exact->kind, ExactKind::Cylinder);
    EXPECT_EQ(s.objects[3].exact->radius, 0.75);
    EXPECT_EQ(s.objects[3].exact->height, 3.0);
    EXPECT_TRUE(s.objects[3].exact->caps);
    EXPECT_FALSE(s.objects[4].exact->caps);
    EXPECT_EQ(s.objects[5].exact->majorRadius, 2.0);
    EXPECT_EQ(s.objects[5].exact->minorRadius, 0.5);
    ASSERT_EQ(s.objects[6].exact->patches.size(), 32u);
    EXPECT_FALSE(s.objects[7].exact.has_value());
    // Every corner of every teapot patch is a vertex of its tessellation
    // (tessellation 8: patch k's vertex (i, j) at u = i/8, v = j/8).
    const Mesh& m = s.objects[6].mesh;
    for (std::size_t k = 0; k < 32; ++k) {
        const BezierPatch& p = s.objects[6].exact->patches[k];
        const std::size_t base = k * 81;
        EXPECT_NEAR(glm::length(glm::dvec3(m.positions[base]) - p[0]), 0.0, 1e-6) << k;
        EXPECT_NEAR(glm::length(glm::dvec3(m.positions[base + 80]) - p[15]), 0.0, 1e-6) << k;
    }
    // The fingerprint covers the exact surface: the same mesh, another surface.
    Scene t = s;
    t.objects[5].exact->minorRadius = 0.5000001;
    EXPECT_NE(fingerprint(s), fingerprint(t));
    t = s;
    t.objects[6].exact->patches[3][5].x += 1e-9;
    EXPECT_NE(fingerprint(s), fingerprint(t));
    t = s;
    t.objects[2].exact->objectFromWorld[3][0] = 1e-9;
    EXPECT_NE(fingerprint(s), fingerprint(t));
}

TEST(SceneLoader, BuiltinScenesAllValid) {
    std::vector<BuiltinScene> scenes = builtinScenes();
    ASSERT_GE(scenes.size(), 5u);
    for (const BuiltinScene& b : scenes) {
        SCOPED_TRACE(b.name);
        Scene s = loadScene(b.path);
        EXPECT_EQ(s.name, b.name);
        EXPECT_FALSE(s.description.empty());
        EXPECT_GT(s.triangleCount(), 0u);
        EXPECT_FALSE(s.lights.empty());
        EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
    }
    for (const char* name :
         {"sphere-point", "gouraud-highlight", "spot-plane", "teapot", "cornell-box"})
        EXPECT_TRUE(resolveSceneArgument(name).has_value()) << name;
}

TEST(SceneLoader, BuiltinSceneMatchesItsFile) {
    // The embedded copy is the committed file: same parse, same triangles.
    std::string file = std::string(SHADEDIFF_SOURCE_DIR) + "/scenes/cornell-box.json";
    Scene disk = loadScene(file), builtin = loadScene("builtin:cornell-box.json");
    EXPECT_EQ(disk.triangleCount(), builtin.triangleCount());
    EXPECT_EQ(disk.materials.size(), builtin.materials.size());
    EXPECT_EQ(disk.triangleCount(), 32u);  // 6 walls + lamp + 2 blocks x 5 faces, 2 each
}

TEST(SceneLoader, MeshPathsAreRelativeToTheSceneFile) {
    namespace fs = std::filesystem;
    fs::path dir = fs::temp_directory_path() / ("shadediff_scene_" + std::to_string(::getpid()));
    fs::create_directories(dir / "sub");
    std::ofstream(dir / "sub" / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::ofstream(dir / "s.json") << R"({"objects": [{"type": "mesh", "file": "sub/tri.obj"}]})";
    Scene s = loadScene((dir / "s.json").string());
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].mesh.triangles.size(), 1u);
    EXPECT_EQ(s.objects[0].file, (dir / "sub" / "tri.obj").string());
    fs::remove_all(dir);
}

// One bad input per class of message: the text, the line it points at.
struct BadScene {
    const char* name;
    const char* text;
    int line;
    const char* message;  // the whole message after "test.json:LINE:COL: "
};

void PrintTo(const BadScene& c, std::ostream* os) { *os << c.name; }

class SceneErrors : public testing::TestWithParam<BadScene> {};

TEST_P(SceneErrors, NamesFileLineAndPath) {
    const BadScene& c = GetParam();
    try {
        load(c.text);
        FAIL() << "no error for " << c.name;
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_EQ(e.where().file, "test.json");
        EXPECT_EQ(e.where().line, c.line) << e.what();
        EXPECT_EQ(e.message(), c.message);
        EXPECT_EQ(std::string(e.what()).rfind("test.json:" + std::to_string(c.line) + ":", 0), 0u);
    }
}

const BadScene kBadScenes[] = {
    {"InvalidJson", "{\"objects\": [\n  {\"type\": \"cube\",}\n]}", 2,
     "invalid JSON: syntax error while parsing object key - unexpected '}'; expected string "
     "literal"},
    {"EmptyFile", "", 1,
     "invalid JSON: syntax error while parsing value - unexpected end of input; expected '[', '{', "
     "or a literal"},
    {"NotAnObject", "[1, 2]", 1, "a scene file must be a JSON object"},
    {"DuplicateKey", "{\"objects\": [],\n \"objects\": []}", 2, "duplicate key \"objects\""},
    {"UnsupportedVersion", "{\"version\": 2, \"objects\": []}", 1,
     "unsupported scene version 2 (this shadediff reads version 1)"},
    {"MissingObjects", "{\"lights\": []}", 1, "the top level: missing required key \"objects\""},
    {"UnknownTopLevelKey", "{\"objects\": [],\n\"camrea\": {}}", 2,
     "unknown key \"camrea\" in the top level"},
    {"UnknownObjectKey", "{\"objects\": [\n{\"type\": \"sphere\",\n \"radiuss\": 2}]}", 3,
     "unknown key \"radiuss\" in /objects/0"},
    {"KeyOfAnotherLightType",
     "{\"lights\": [{\"type\": \"point\", \"position\": [0, 0, 0],\n"
     "\"cutoff_deg\": 3}], \"objects\": []}",
     2, "unknown key \"cutoff_deg\" in /lights/0"},
    {"NegativeRadius", "{\"objects\": [{\"type\": \"sphere\",\n \"radius\": -1}]}", 2,
     "/objects/0/radius: must be > 0, got -1"},
    {"NegativeSize", "{\"objects\": [{\"type\": \"plane\",\n \"size\": [1, -2]}]}", 2,
     "/objects/0/size/1: must be > 0, got -2"},
    {"FovTooLarge", "{\"camera\": {\"fov_y_deg\": 180}, \"objects\": []}", 1,
     "/camera/fov_y_deg: must be < 180, got 180"},
    {"FovZero", "{\"camera\": {\"fov_y_deg\": 0}, \"objects\": []}", 1,
     "/camera/fov_y_deg: must be > 0, got 0"},
    {"NearNotBeforeFar", "{\"camera\": {\"near\": 5,\n \"far\": 1}, \"objects\": []}", 2,
     "/camera/far: near (5.0) must be less than far (1.0)"},
    {"TargetAtEye",
     "{\"camera\": {\"position\": [1, 1, 1],\n \"target\": [1, 1, 1]}, "
     "\"objects\": []}",
     2, "/camera/target: target equals the camera position"},
    {"UpParallelToView",
     "{\"camera\": {\"position\": [0, 5, 0], \"target\": [0, 0, 0],\n"
     "\"up\": [0, 2, 0]}, \"objects\": []}",
     2, "/camera/up: up [0.0,2.0,0.0] is parallel to the view direction (target - position)"},
    {"ZeroLightDirection",
     "{\"lights\": [{\"type\": \"directional\",\n \"direction\": [0, 0, 0]}], "
     "\"objects\": []}",
     2, "/lights/0/direction: direction is zero"},
    {"MissingLightDirection", "{\"lights\": [\n{\"type\": \"directional\"}], \"objects\": []}", 2,
     "/lights/0: missing required key \"direction\""},
    {"AttenuationAllZero",
     "{\"lights\": [{\"type\": \"point\", \"position\": [0, 1, 0],\n"
     "\"attenuation\": [0, 0, 0]}], \"objects\": []}",
     2, "/lights/0/attenuation: attenuation (kc, kl, kq) is all zero: the light would be infinite"},
    {"NegativeAttenuation",
     "{\"lights\": [{\"type\": \"point\", \"position\": [0, 1, 0],\n"
     "\"attenuation\": [0, -1, 0]}], \"objects\": []}",
     2, "/lights/0/attenuation/1: must be >= 0, got -1"},
    {"InnerBeyondCutoff",
     "{\"lights\": [{\"type\": \"spot\", \"position\": [0, 1, 0], "
     "\"direction\": [0, -1, 0],\n\"cutoff_deg\": 10, \"inner_deg\": 20}], \"objects\": []}",
     2, "/lights/0/inner_deg: inner_deg (20.0) must not exceed cutoff_deg (10.0)"},
    {"InnerAndExponent",
     "{\"lights\": [{\"type\": \"spot\", \"position\": [0, 1, 0], "
     "\"direction\": [0, -1, 0],\n\"inner_deg\": 5, \"exponent\": 2}], \"objects\": []}",
     2, "/lights/0/exponent: a spot light takes inner_deg or exponent, not both"},
    {"CutoffBeyond90",
     "{\"lights\": [{\"type\": \"spot\", \"position\": [0, 1, 0], "
     "\"direction\": [0, -1, 0],\n\"cutoff_deg\": 120}], \"objects\": []}",
     2, "/lights/0/cutoff_deg: must be <= 90, got 120"},
    {"NegativeIntensity",
     "{\"lights\": [{\"type\": \"point\", \"position\": [0, 1, 0],\n"
     "\"intensity\": -3}], \"objects\": []}",
     2, "/lights/0/intensity: must be >= 0, got -3"},
    {"UnknownLightType", "{\"lights\": [{\n\"type\": \"area\"}], \"objects\": []}", 2,
     "/lights/0/type: \"area\" is not one of \"point\", \"directional\", \"spot\""},
    {"NegativeNs", "{\"materials\": {\"m\": {\n\"ns\": -1}}, \"objects\": []}", 2,
     "/materials/m/ns: must be >= 0, got -1"},
    {"ZeroRoughness", "{\"materials\": {\"m\": {\n\"roughness\": 0}}, \"objects\": []}", 2,
     "/materials/m/roughness: must be > 0, got 0"},
    {"RoughnessAboveOne", "{\"materials\": {\"m\": {\n\"roughness\": 1.5}}, \"objects\": []}", 2,
     "/materials/m/roughness: must be <= 1, got 1.5"},
    {"RoughnessNotANumber",
     "{\"materials\": {\"m\": {\n\"roughness\": \"high\"}}, \"objects\": []}", 2,
     "/materials/m/roughness: has the wrong type: a string \"high\""},
    {"BadReflection", "{\"render\": {\n\"reflection\": \"ward\"}, \"objects\": []}", 2,
     "/render/reflection: \"ward\" is not one of \"phong\", \"blinn-phong\", \"cook-torrance\", "
     "\"oren-nayar\""},
    {"OpacityAboveOne", "{\"materials\": {\"m\": {\n\"d\": 1.5}}, \"objects\": []}", 2,
     "/materials/m/d: must be <= 1, got 1.5"},
    {"NegativeReflectance", "{\"materials\": {\"m\": {\n\"kd\": [0.5, -0.1, 0]}}, \"objects\": []}",
     2, "/materials/m/kd/1: must be >= 0, got -0.1"},
    {"MissingTexture", "{\"materials\": {\"m\": {\n\"map_kd\": \"no-such.bmp\"}}, \"objects\": []}",
     2, "/materials/m/map_kd: cannot read texture no-such.bmp"},
    {"UnknownMaterial",
     "{\"materials\": {\"white\": {}},\n\"objects\": [{\"type\": \"cube\", "
     "\"material\": \"whit\"}]}",
     2, "/objects/0/material: unknown material \"whit\" (known: \"default\", \"white\")"},
    {"UnknownObjectType", "{\"objects\": [{\n\"type\": \"cone\"}]}", 2,
     "/objects/0/type: \"cone\" is not one of \"plane\", \"cube\", \"sphere\", \"cylinder\", "
     "\"torus\", \"teapot\", \"mesh\""},
    {"TooFewSegments", "{\"objects\": [{\"type\": \"sphere\",\n\"segments\": 2}]}", 2,
     "/objects/0/segments: must be >= 3, got 2"},
    {"TooFewRings", "{\"objects\": [{\"type\": \"torus\",\n\"rings\": 1}]}", 2,
     "/objects/0/rings: must be >= 3, got 1"},
    {"ZeroSubdivisions", "{\"objects\": [{\"type\": \"plane\",\n\"subdivisions\": 0}]}", 2,
     "/objects/0/subdivisions: must be >= 1, got 0"},
    {"FractionalSegments", "{\"objects\": [{\"type\": \"cylinder\",\n\"segments\": 3.5}]}", 2,
     "/objects/0/segments: has the wrong type: a number 3.5"},
    {"WrongType", "{\"objects\": [{\"type\": \"sphere\",\n\"radius\": \"big\"}]}", 2,
     "/objects/0/radius: has the wrong type: a string \"big\""},
    {"ShortVector", "{\"camera\": {\n\"position\": [0, 1]}, \"objects\": []}", 2,
     "/camera/position: expected at least 3 elements, got 2"},
    {"OutOfFloatRange", "{\"objects\": [{\"type\": \"sphere\",\n\"radius\": 1e300}]}", 2,
     "/objects/0/radius: out of float range: 1e+300"},
    {"ZeroScale", "{\"objects\": [{\"type\": \"cube\", \"transform\": {\n\"scale\": 0}}]}", 2,
     "/objects/0/transform/scale: scale must not be zero on any axis: 0"},
    {"TorusSelfIntersecting",
     "{\"objects\": [{\"type\": \"torus\", \"major_radius\": 1,\n"
     "\"minor_radius\": 2}]}",
     2,
     "/objects/0/minor_radius: minor_radius (2.0) must not exceed major_radius (1.0): the torus "
     "would intersect itself"},
    {"TooManyTriangles",
     "{\"objects\": [\n{\"type\": \"sphere\", \"segments\": 65536, "
     "\"rings\": 65536}]}",
     2, "/objects/0: object would have 8589803520 triangles (limit 67108864)"},
    {"MissingMeshFile", "{\"objects\": [{\"type\": \"mesh\",\n\"file\": \"nope.obj\"}]}", 2,
     "/objects/0/file: cannot read mesh nope.obj"},
    {"MeshWithoutFile", "{\"objects\": [\n{\"type\": \"mesh\"}]}", 2,
     "/objects/0: missing required key \"file\""},
    {"BadMsaa", "{\"render\": {\n\"msaa\": 3}, \"objects\": []}", 2,
     "/render/msaa: 3 is not one of 1, 2, 4, 8, 16"},
    {"BadShading", "{\"render\": {\n\"shading\": \"smooth\"}, \"objects\": []}", 2,
     "/render/shading: \"smooth\" is not one of \"flat\", \"gouraud\", \"phong\", \"exact\""},
    {"ZeroWidth", "{\"image\": {\n\"width\": 0}, \"objects\": []}", 2,
     "/image/width: must be >= 1, got 0"},
};

INSTANTIATE_TEST_SUITE_P(Corpus, SceneErrors, testing::ValuesIn(kBadScenes),
                         [](const testing::TestParamInfo<BadScene>& info) {
                             return std::string(info.param.name);
                         });

}  // namespace
}  // namespace shadediff
