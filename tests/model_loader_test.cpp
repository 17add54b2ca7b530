// Model files (issue 21): every format to known triangle counts and bounds,
// the same rules as OBJ (errors naming file and element, degenerate faces,
// computed normals), glTF materials and nodes, model files as scenes and in
// scene files, and the command line on a broken file of each format.
#include "src/mesh/model_loader.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "src/image/frame.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "tests/model_fixtures.h"
#include "tests/shell.h"

namespace shadediff {
namespace {

using fixtures::Box;
using fixtures::GltfOptions;
using fixtures::TempDir;
namespace fs = std::filesystem;

struct Fixture {
    const char* name;  // test name and file name
    std::string bytes;
    bool fileNormals;  // the file gives normals (the rest are computed)
};

std::vector<Fixture> everyFormat() {
    const Box box;
    GltfOptions withNormals;
    withNormals.normals = true;
    return {{"box_ascii.ply", fixtures::plyAscii(box), false},
            {"box_little.ply", fixtures::plyBinary(box, false), false},
            {"box_big.ply", fixtures::plyBinary(box, true), false},
            {"box_ascii.stl", fixtures::stlAscii(box), false},
            {"box_binary.stl", fixtures::stlBinary(box), false},
            {"box_embedded.gltf", fixtures::gltfEmbedded(box), false},
            {"box_normals.gltf", fixtures::gltfEmbedded(box, withNormals), true},
            {"box.glb", fixtures::glb(box), false}};
}

// Indices in range, one material per triangle, unit normals.
void expectWellFormed(const Mesh& m) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.materials.size(), m.triangles.size());
    for (const glm::uvec3& t : m.triangles)
        for (int k = 0; k < 3; ++k) ASSERT_LT(t[k], m.positions.size());
    for (const glm::vec3& n : m.normals) EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

// Every triangle counter-clockwise seen from outside a convex mesh, and every
// normal pointing away from `center`.
void expectOutward(const Mesh& m, glm::vec3 center) {
    for (const glm::uvec3& t : m.triangles) {
        const glm::vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
        const glm::vec3 n = glm::cross(b - a, c - a);
        if (n == glm::vec3(0.0f)) continue;  // degenerate: no facing
        EXPECT_GT(glm::dot(n, (a + b + c) / 3.0f - center), 0.0f);
    }
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_GT(glm::dot(m.normals[i], m.positions[i] - center), 0.0f) << "vertex " << i;
}

class EveryFormat : public ::testing::TestWithParam<Fixture> {};

TEST_P(EveryFormat, LoadsTheBoxWithItsTrianglesAndBounds) {
    const Fixture& f = GetParam();
    TempDir dir;
    const std::string path = dir.write(f.name, f.bytes);
    const Model model = loadModel(path);
    const Box box;
    EXPECT_EQ(model.mesh.triangles.size(), 12u);
    const Bounds b = bounds(model.mesh);
    EXPECT_EQ(b.min, box.lo);
    EXPECT_EQ(b.max, box.hi);
    expectWellFormed(model.mesh);
    expectOutward(model.mesh, 0.5f * (box.lo + box.hi));
    // Computed normals: one smooth group over equal positions, so the 8
    // corners stay 8 vertices (STL's 36 facet corners are welded); a file's
    // normals are used as given, here one per corner.
    EXPECT_EQ(model.mesh.positions.size(), 8u);
    EXPECT_EQ(model.degenerateTriangles, 0u);
    if (f.fileNormals) {
        for (std::size_t i = 0; i < 8; ++i)
            EXPECT_NEAR(glm::dot(model.mesh.normals[i], glm::normalize(model.mesh.positions[i] -
                                                                       0.5f * (box.lo + box.hi))),
                        1.0f, 1e-6f);
    }
    EXPECT_TRUE(model.warnings.empty()) << model.warnings.front();
}

std::string fixtureName(const ::testing::TestParamInfo<Fixture>& info) {
    std::string s = info.param.name;
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return s;
}

INSTANTIATE_TEST_SUITE_P(Models, EveryFormat, ::testing::ValuesIn(everyFormat()), fixtureName);

TEST(ModelLoader, FormatFromTheExtensionInAnyCase) {
    EXPECT_EQ(modelFormatOf("a/b.OBJ"), ModelFormat::Obj);
    EXPECT_EQ(modelFormatOf("b.Ply"), ModelFormat::Ply);
    EXPECT_EQ(modelFormatOf("b.stl"), ModelFormat::Stl);
    EXPECT_EQ(modelFormatOf("b.gltf"), ModelFormat::Gltf);
    EXPECT_EQ(modelFormatOf("b.GLB"), ModelFormat::Gltf);
    EXPECT_EQ(modelFormatOf("scene.json"), std::nullopt);
    EXPECT_EQ(modelFormatOf("box"), std::nullopt);
}

TEST(ModelLoader, ObjGoesThroughTheObjLoader) {
    TempDir dir;
    const std::string path = dir.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const Model model = loadModel(path);
    EXPECT_EQ(model.format, ModelFormat::Obj);
    EXPECT_EQ(model.mesh.triangles.size(), 1u);
}

// glTF metallic-roughness, as model_loader.h documents the mapping.
TEST(ModelLoader, GltfMaterialMapping) {
    const Material metal = gltfMaterial("gold", {1.0f, 0.8f, 0.3f, 1.0f}, 1.0f, 0.5f, false);
    EXPECT_EQ(metal.kd, glm::vec3(0.0f));  // a metal has no diffuse
    EXPECT_EQ(metal.ka, metal.kd);
    EXPECT_EQ(metal.ks, glm::vec3(1.0f, 0.8f, 0.3f));  // F0 = the base colour
    EXPECT_FLOAT_EQ(metal.ns, 30.0f);                  // alpha = 0.25: 2 / 0.0625 - 2
    EXPECT_FLOAT_EQ(metal.roughness, 0.25f);           // Beckmann slope alpha = r^2
    const Material plastic = gltfMaterial("p", {0.5f, 0.25f, 1.0f, 0.4f}, 0.0f, 1.0f, true);
    EXPECT_EQ(plastic.kd, glm::vec3(0.5f, 0.25f, 1.0f));
    EXPECT_EQ(plastic.ks, glm::vec3(0.04f));  // a dielectric's F0
    EXPECT_FLOAT_EQ(plastic.ns, 1.0f);        // alpha = 1: 0, clamped to 1
    EXPECT_FLOAT_EQ(plastic.roughness, 1.0f);
    EXPECT_FLOAT_EQ(plastic.d, 0.4f);  // alphaMode BLEND
    const Material mirror = gltfMaterial("m", {1, 1, 1, 1}, 1.0f, 0.0f, false);
    EXPECT_FLOAT_EQ(mirror.ns, 4096.0f);        // the clamp
    EXPECT_FLOAT_EQ(mirror.roughness, 0.001f);  // (0, 1], as MTL Pr is clamped
    EXPECT_FLOAT_EQ(mirror.d, 1.0f);
}

TEST(ModelLoader, GltfMaterialsComeWithTheFile) {
    TempDir dir;
    const Model model = loadModel(dir.write("box.gltf", fixtures::gltfEmbedded()));
    ASSERT_EQ(model.materials.size(), 1u);
    EXPECT_EQ(model.materials[0].name, "gold");
    EXPECT_EQ(model.materials[0].ks, glm::vec3(1.0f, 0.8f, 0.3f));
    for (std::uint32_t m : model.mesh.materials) EXPECT_EQ(m, 0u);

    GltfOptions none;
    none.material.clear();
    const Model plain = loadModel(dir.write("plain.gltf", fixtures::gltfEmbedded(Box{}, none)));
    EXPECT_TRUE(plain.materials.empty());  // not assimp's stand-in
    for (std::uint32_t m : plain.mesh.materials) EXPECT_EQ(m, kNoMaterial);
    // PLY and STL bring none.
    EXPECT_TRUE(loadModel(dir.write("b.stl", fixtures::stlBinary())).materials.empty());
}

// A base colour texture in a file beside the model becomes map_kd; one
// that is missing is a warning, and the material is used without it.
TEST(ModelLoader, GltfTexturesFromFilesBesideTheModel) {
    TempDir dir;
    const std::uint8_t texel[4] = {255, 0, 0, 255};
    writeImage8(dir.path("red.png"), 1, 1, 4, texel);
    GltfOptions o;
    o.material = R"({"name": "red", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},)"
                 R"( "metallicFactor": 0}})";
    o.extra = R"("images": [{"uri": "red.png"}], "textures": [{"source": 0}], )";
    const std::string path = dir.write("textured.gltf", fixtures::gltfEmbedded(Box{}, o));
    const Model model = loadModel(path);
    ASSERT_EQ(model.materials.size(), 1u);
    EXPECT_EQ(model.materials[0].mapKd, dir.path("red.png"));
    const Scene scene = loadScene(path);
    ASSERT_EQ(scene.textures.size(), 1u);
    EXPECT_EQ(scene.materials[1].texture, 0);

    o.extra = R"("images": [{"uri": "gone.png"}], "textures": [{"source": 0}], )";
    const Model missing = loadModel(dir.write("missing.gltf", fixtures::gltfEmbedded(Box{}, o)));
    EXPECT_TRUE(missing.materials[0].mapKd.empty());
    ASSERT_EQ(missing.warnings.size(), 1u);
    EXPECT_NE(missing.warnings[0].find("cannot read texture " + dir.path("gone.png")),
              std::string::npos)
        << missing.warnings[0];
}

TEST(ModelLoader, GltfNodesPlaceAndInstanceTheMesh) {
    TempDir dir;
    const Box box;
    GltfOptions o;
    o.nodes = R"([{"children": [1, 2]}, {"mesh": 0, "translation": [10, 0, 0]},)"
              R"( {"mesh": 0, "scale": [1, 2, 1]}])";
    const Model model = loadModel(dir.write("two.gltf", fixtures::gltfEmbedded(box, o)));
    EXPECT_EQ(model.mesh.triangles.size(), 24u);  // two instances
    const Bounds b = bounds(model.mesh);
    EXPECT_EQ(b.min, box.lo);  // the translated instance's y; the scaled one starts at 1
    EXPECT_EQ(b.max, glm::vec3(box.hi.x + 10.0f, 2.0f * box.hi.y, box.hi.z));
    expectWellFormed(model.mesh);
}

// A mirroring node (negative determinant) keeps front faces counter-clockwise
// and normals outward, computed or from the file.
TEST(ModelLoader, GltfMirroredNodeKeepsFacesOutward) {
    TempDir dir;
    const Box box;
    for (bool normals : {false, true}) {
        SCOPED_TRACE(normals ? "file normals" : "computed normals");
        GltfOptions o;
        o.normals = normals;
        o.nodes = R"([{"mesh": 0, "scale": [-1, 1, 1]}])";
        const Model model = loadModel(dir.write("mirror.gltf", fixtures::gltfEmbedded(box, o)));
        const Bounds b = bounds(model.mesh);
        EXPECT_EQ(b.min.x, -box.hi.x);
        EXPECT_EQ(b.max.x, -box.lo.x);
        expectOutward(model.mesh, 0.5f * (b.min + b.max));
    }
}

TEST(ModelLoader, DegenerateFacesAreCountedAndWarned) {
    TempDir dir;
    std::string ply = fixtures::plyAscii();
    ply.replace(ply.find("element face 6"), 14, "element face 7");
    ply += "3 0 1 1\n";  // zero area
    const Model model = loadModel(dir.write("degenerate.ply", ply));
    EXPECT_EQ(model.mesh.triangles.size(), 13u);
    EXPECT_EQ(model.degenerateTriangles, 1u);
    ASSERT_EQ(model.warnings.size(), 1u);
    EXPECT_NE(model.warnings[0].find("1 degenerate (zero-area) triangles"), std::string::npos);
    expectOutward(model.mesh, glm::vec3(1.0f, 1.25f, -0.5f));  // normals ignore it
}

TEST(ModelLoader, PolygonsAndLinesInPly) {
    TempDir dir;
    std::string ply = fixtures::plyAscii();
    ply.replace(ply.find("element face 6"), 14, "element face 7");
    ply += "2 0 7\n";  // a line: not rendered
    const Model model = loadModel(dir.write("line.ply", ply));
    EXPECT_EQ(model.mesh.triangles.size(), 12u);
    // One warning for one problem (the mesh builder sees the line as well).
    ASSERT_EQ(model.warnings.size(), 1u);
    EXPECT_NE(model.warnings[0].find("1 faces with fewer than 3 vertices ignored"),
              std::string::npos);
}

// ---- bad files: Error(BadInput) naming the file (and element, and line) ----

struct BadFile {
    const char* name;
    std::string bytes;
    std::string expected;  // what() starts with the path, then this
};

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const std::size_t at = s.find(from);
    if (at == std::string::npos) ADD_FAILURE() << "fixture has no \"" << from << "\"";
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

std::vector<BadFile> badFiles() {
    const Box box;
    std::vector<BadFile> out;
    // PLY: the header has 10 lines, the vertices lines 11-18, the faces 19-24.
    out.push_back({"index.ply", replaced(fixtures::plyAscii(), "4 0 4 6 2", "4 0 4 6 9"),
                   ":19: face 0: vertex index 9 out of range (8 vertices)"});
    {
        std::string ply = fixtures::plyAscii();
        std::size_t line = 0;
        for (int i = 0; i < 12; ++i) line = ply.find('\n', line) + 1;  // line 13: vertex 2
        ply.replace(line, ply.find(' ', line) - line, "nan");
        out.push_back({"nan.ply", ply, ":13: vertex 2: position (nan, 2, -2) is not finite"});
    }
    {
        std::string ply = fixtures::plyBinary();
        ply.resize(ply.size() - 10);
        out.push_back({"short.ply", ply,
                       ": face 5 of 6 face elements ends past the end of the file (truncated?)"});
    }
    out.push_back({"count.ply",
                   replaced(fixtures::plyBinary(), "element face 6", "element face 60000000"),
                   ": face 6 of 60000000 face elements ends past the end of the file"});
    // Past kMaxModelElements: refused from the header, at its line.
    out.push_back({"huge-count.ply",
                   replaced(fixtures::plyBinary(), "element face 6", "element face 1000000000"),
                   ":7: element face 1000000000: more than the 67108864 faces a model may have"});
    out.push_back({"negative.ply", replaced(fixtures::plyAscii(), "4 0 4 6 2", "4 0 4 6 -1"),
                   ":19: face 0: vertex index -1 out of range"});
    out.push_back({"notply.ply", "solid box\n", ":1: not a PLY file"});
    out.push_back({"noend.ply", "ply\nformat ascii 1.0\nelement vertex 0\n",
                   ":3: the PLY header has no end_header line"});
    // STL ASCII: "solid", then 7 lines a facet; facet 0's vertices are lines 4-6.
    out.push_back({"nan.stl",
                   replaced(fixtures::stlAscii(), "vertex -1 0.5 -2", "vertex -1 nan -2"),
                   ":4: facet 0: vertex position (-1, nan, -2) is not finite"});
    out.push_back({"four.stl",
                   replaced(fixtures::stlAscii(), "    endloop\n", "vertex 0 0 0\n    endloop\n"),
                   ":9: facet 0 has 4 vertices (STL facets are triangles)"});
    out.push_back({"cut.stl", fixtures::stlAscii().substr(0, fixtures::stlAscii().find("endloop")),
                   ":2: the file ends inside facet 0 (truncated?)"});
    {
        std::string stl = fixtures::stlBinary();
        const float inf = INFINITY;
        std::memcpy(stl.data() + 84 + 50 * 3 + 12 + 12 + 4, &inf, 4);  // facet 3, vertex 1, y
        out.push_back({"inf.stl", stl, ": facet 3: vertex 1 position ("});
        stl = fixtures::stlBinary();
        stl.resize(stl.size() - 10);
        out.push_back({"short.stl", stl,
                       ": not an STL file: it does not start with \"solid\", and as binary STL its "
                       "12 facets need 84 + 50 x 12 = 684 bytes, the file has 674 (truncated?)"});
    }
    out.push_back({"tiny.stl", "abc", ": not an STL file: 3 bytes"});
    // glTF: errors name the JSON pointer (and, in .gltf text, the line).
    {
        GltfOptions o;
        o.indices = {0, 1, 2, 0, 2, 9};
        out.push_back({"index.gltf", fixtures::gltfEmbedded(box, o),
                       ":1:"});  // line 1, then the pointer: checked by the next test
        o.indices.clear();
        o.poison = NAN;
        out.push_back({"nan.gltf", fixtures::gltfEmbedded(box, o), ":1:"});
        out.push_back({"nan.glb", fixtures::glb(box, o),
                       ": /meshes/0/primitives/0/attributes/POSITION: vertex 3 position (nan, "});
    }
    out.push_back({"json.gltf", fixtures::gltfEmbedded().substr(0, 100), ":1:101: invalid JSON"});
    out.push_back({"view.gltf",
                   replaced(fixtures::gltfEmbedded(), R"("count": 8,)", R"("count": 9,)"), ":1:"});
    out.push_back(
        {"base64.gltf", replaced(fixtures::gltfEmbedded(), ";base64,", ";base64,!"), ":1:"});
    {
        GltfOptions o;
        o.nodes = R"([{"mesh": 0, "children": [1]}, {"children": [0]}])";
        out.push_back({"cycle.gltf", fixtures::gltfEmbedded(box, o), ":1:"});
    }
    out.push_back(
        {"version.gltf", replaced(fixtures::gltfEmbedded(), R"("2.0")", R"("1.0")"), ":1:"});
    {
        std::string g = fixtures::glb();
        g.resize(g.size() - 4);
        out.push_back({"short.glb", g,
                       ": GLB header says " + std::to_string(g.size() + 4) +
                           " bytes, the file has " + std::to_string(g.size()) + " (truncated?)"});
    }
    out.push_back({"box.fbx", "x", ": not a model file: the extension \".fbx\" is none of"});
    return out;
}

TEST(ModelLoader, BadFilesAreErrorsNamingFileAndElement) {
    TempDir dir;
    for (const BadFile& bad : badFiles()) {
        SCOPED_TRACE(bad.name);
        const std::string path = dir.write(bad.name, bad.bytes);
        try {
            loadModel(path);
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ExitCode::BadInput);
            EXPECT_EQ(std::string(e.what()).rfind(path + bad.expected, 0), 0u) << e.what();
        }
    }
}

// The glTF messages in full: the JSON pointer of the element and the problem.
TEST(ModelLoader, GltfErrorsNameTheElement) {
    TempDir dir;
    const Box box;
    auto message = [&](const std::string& name, const std::string& bytes) {
        try {
            loadModel(dir.write(name, bytes));
        } catch (const Error& e) {
            return e.message();
        }
        return std::string("no error");
    };
    GltfOptions o;
    o.indices = {0, 1, 2, 0, 2, 9};
    EXPECT_EQ(message("i.gltf", fixtures::gltfEmbedded(box, o)),
              "/meshes/0/primitives/0/indices: index 9 (element 5 of accessor 0) is out of "
              "range: the primitive has 8 vertices");
    o.indices.clear();
    o.poison = NAN;
    EXPECT_EQ(message("n.gltf", fixtures::gltfEmbedded(box, o)),
              "/meshes/0/primitives/0/attributes/POSITION: vertex 3 position (nan, 2, -2) is "
              "not finite");
    EXPECT_EQ(
        message("v.gltf", replaced(fixtures::gltfEmbedded(), R"("count": 8,)", R"("count": 9,)")),
        "/accessors/1: 9 elements of 12 bytes (stride 12) from byte 0 run past the end of "
        "buffer view 1 (96 bytes)");
    EXPECT_EQ(message("b.gltf", replaced(fixtures::gltfEmbedded(), ";base64,", ";base64,!")),
              "/buffers/0/uri: invalid base64 in the data: URI");
    GltfOptions cycle;
    cycle.nodes = R"([{"mesh": 0, "children": [1]}, {"children": [0]}])";
    EXPECT_EQ(message("c.gltf", fixtures::gltfEmbedded(box, cycle)),
              "/nodes/0: the node hierarchy has a cycle");
    EXPECT_EQ(message("1.gltf", replaced(fixtures::gltfEmbedded(), R"("2.0")", R"("1.0")")),
              "/asset/version: glTF version \"1.0\" is not supported (2.0 is)");
    GltfOptions nan;
    nan.nodes = R"([{"mesh": 0, "translation": [1, 2]}])";
    EXPECT_EQ(message("t.gltf", fixtures::gltfEmbedded(box, nan)),
              "/nodes/0/translation: must be an array of 3 numbers");
}

TEST(ModelLoader, TheSizeCheckSeesTheCountBeforeTheMeshIsBuilt) {
    TempDir dir;
    for (const Fixture& f : everyFormat()) {
        SCOPED_TRACE(f.name);
        std::size_t seen = 0;
        loadModel(dir.write(f.name, f.bytes), [&](std::size_t n) { seen = n; });
        // Triangles, or vertices where assimp allocates more (STL: 36 corners).
        EXPECT_EQ(seen, std::string(f.name).find(".stl") != std::string::npos ? 36u : 12u);
    }
}

// ---- model files as scenes --------------------------------------------------

TEST(ModelScene, AModelFileLoadsAsAFramedLitScene) {
    TempDir dir;
    const std::string path = dir.write("box.gltf", fixtures::gltfEmbedded());
    const Scene scene = loadScene(path);
    EXPECT_EQ(scene.file, path);
    EXPECT_EQ(scene.name, "box");
    ASSERT_EQ(scene.objects.size(), 1u);
    EXPECT_EQ(scene.objects[0].name, "box");
    EXPECT_EQ(scene.objects[0].file, path);
    EXPECT_EQ(scene.triangleCount(), 12u);
    const Box box;
    EXPECT_EQ(scene.camera.target, 0.5f * (box.lo + box.hi));
    ASSERT_EQ(scene.lights.size(), 3u);
    EXPECT_EQ(scene.lights[0].type, LightType::Point);
    EXPECT_EQ(scene.lights[1].type, LightType::Directional);
    EXPECT_EQ(scene.lights[2].type, LightType::Spot);
    // The file's material, named FILE:NAME as MTL materials are.
    ASSERT_EQ(scene.materials.size(), 2u);
    EXPECT_EQ(scene.materials[1].name, "box.gltf:gold");
    for (std::uint32_t m : scene.objects[0].mesh.materials) EXPECT_EQ(m, 1u);
    // PLY: no materials of its own, the default.
    const Scene ply = loadScene(dir.write("box.ply", fixtures::plyAscii()));
    EXPECT_EQ(ply.materials.size(), 1u);
    for (std::uint32_t m : ply.objects[0].mesh.materials) EXPECT_EQ(m, 0u);
}

// `scene from`'s text, with numbers or with frame/rig, loads back as the same
// scene (equal fingerprints: image, camera, lights, materials, meshes, render).
TEST(ModelScene, WrittenOutItLoadsBackEqual) {
    TempDir dir, elsewhere;
    for (const Fixture& f : everyFormat()) {
        SCOPED_TRACE(f.name);
        const std::string path = dir.write(f.name, f.bytes);
        const Scene scene = loadScene(path);
        for (bool resolved : {true, false}) {
            const std::string text = modelSceneText(path, path, resolved ? &scene : nullptr);
            const Scene back = loadScene(elsewhere.write("scene.json", text));
            EXPECT_EQ(fingerprint(back), fingerprint(scene)) << text;
            EXPECT_EQ(back.objects[0].name, scene.objects[0].name);
            EXPECT_EQ(back.lights.size(), 3u);
        }
    }
}

TEST(ModelScene, ModelsInSceneFilesWithFrameAndRig) {
    TempDir dir;
    dir.write("models/box.stl", fixtures::stlBinary());
    const std::string scenePath = dir.write("scene.json", R"({
      "camera": {"frame": ["box"], "fov_y_deg": 30},
      "lights": "rig",
      "materials": {"red": {"kd": [0.8, 0.1, 0.1]}},
      "objects": [
        {"type": "plane", "size": [100, 100]},
        {"type": "mesh", "name": "box", "file": "models/box.stl", "material": "red"}
      ]})");
    const Scene scene = loadScene(scenePath);
    const Box box;
    EXPECT_EQ(scene.camera.target, 0.5f * (box.lo + box.hi));  // the box, not the plane
    EXPECT_EQ(scene.camera.fovYDeg, 30.0f);
    EXPECT_EQ(scene.lights.size(), 3u);
    EXPECT_EQ(scene.objects[1].mesh.triangles.size(), 12u);
    for (std::uint32_t m : scene.objects[1].mesh.materials)
        EXPECT_EQ(scene.materials[m].name, "red");
}

TEST(ModelScene, ErrorsNameTheModelFile) {
    TempDir dir;
    const std::string bad =
        dir.write("bad.ply", replaced(fixtures::plyAscii(), "4 0 4 6 2", "4 0 4 6 9"));
    const std::string scenePath =
        dir.write("scene.json", R"({"objects": [{"type": "mesh", "file": "bad.ply"}]})");
    for (const std::string& p : {bad, scenePath}) {
        try {
            loadScene(p);
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(bad + ":19: face 0", 0), 0u) << e.what();
        }
    }
    // The memory guard: a bare model names the model, without a JSON path.
    LoadOptions tiny;
    tiny.maxMemoryBytes = 1000;
    try {
        loadScene(dir.write("box.stl", fixtures::stlBinary()), tiny);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(dir.path("box.stl") + ": a 512 x 512 image needs about", 0), 0u)
            << what;
    }
}

TEST(ModelScene, UnknownObjectInFrameIsAnError) {
    TempDir dir;
    dir.write("box.ply", fixtures::plyAscii());
    const std::string p = dir.write(
        "s.json",
        R"({"camera": {"frame": ["bx"]}, "objects": [{"type": "mesh", "name": "box", "file": "box.ply"}]})");
    try {
        loadScene(p);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.message(), "/camera/frame/0: unknown object \"bx\" (objects: \"box\")");
        EXPECT_EQ(e.where().line, 1);
    }
}

// ---- the command line -----------------------------------------------------

testing_support::Process cli(const std::string& args) {
    return testing_support::shell(std::string(SHADEDIFF_CLI) + " " + args, true);
}

TEST(ModelCli, ABrokenFileOfEachFormatExits4NamingIt) {
    TempDir dir;
    const std::vector<std::pair<std::string, std::string>> broken = {
        {"bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n"},
        {"bad.ply", replaced(fixtures::plyAscii(), "4 0 4 6 2", "4 0 4 6 9")},
        {"bad.stl", fixtures::stlBinary().substr(0, 100)},
        {"bad.gltf", fixtures::gltfEmbedded().substr(0, 50)},
        {"bad.glb", fixtures::glb().substr(0, 60)}};
    for (const auto& [name, bytes] : broken) {
        SCOPED_TRACE(name);
        const std::string path = dir.write(name, bytes);
        for (const char* command : {"check", "render"}) {
            const auto p = cli(std::string(command) + " '" + path + "'" +
                               (command[0] == 'r' ? " -o '" + dir.path("out.png") + "'" : ""));
            EXPECT_EQ(p.code, 4) << p.out;
            EXPECT_EQ(p.out.rfind("shadediff: " + path, 0), 0u) << p.out;
        }
        EXPECT_FALSE(fs::exists(dir.path("out.png")));
    }
    const auto missing = cli("check '" + dir.path("none.ply") + "'");
    EXPECT_EQ(missing.code, 4);
    EXPECT_NE(missing.out.find("cannot read model"), std::string::npos) << missing.out;
}

TEST(ModelCli, CheckAndSceneFrom) {
    TempDir dir;
    const std::string path = dir.write("box.glb", fixtures::glb());
    const auto check = testing_support::shell(std::string(SHADEDIFF_CLI) + " check '" + path + "'");
    EXPECT_EQ(check.code, 0) << check.out;
    EXPECT_NE(check.out.find("objects 1, triangles 12"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("lights 3"), std::string::npos) << check.out;
    // scene from: JSON on stdout that loads back as the scene the model gets.
    const auto from = testing_support::shell(std::string(SHADEDIFF_CLI) + " scene from '" + path +
                                             "' > '" + dir.path("scene.json") + "'");
    EXPECT_EQ(from.code, 0) << from.out;
    EXPECT_EQ(fingerprint(loadScene(dir.path("scene.json"))), fingerprint(loadScene(path)));
    const auto recipe =
        testing_support::shell(std::string(SHADEDIFF_CLI) + " scene from '" + path + "' --recipe");
    EXPECT_NE(recipe.out.find(R"("lights": "rig")"), std::string::npos) << recipe.out;
    const auto notModel = cli("scene from '" + dir.write("x.json", "{}") + "'");
    EXPECT_EQ(notModel.code, 4);
    EXPECT_NE(notModel.out.find("is not a model file"), std::string::npos) << notModel.out;
}

}  // namespace
}  // namespace shadediff
