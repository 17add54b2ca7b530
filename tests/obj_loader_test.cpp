#include "src/mesh/obj_loader.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "src/util/error.h"
#include "tests/temp_dir.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;

struct TempDir : testing::TempDir {
    TempDir() : testing::TempDir("obj-test") {}
};

// The Error loadObj(path) throws; a test failure if it throws none.
Error loadError(const std::string& path) {
    try {
        loadObj(path);
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "loadObj(" << path << ") did not throw";
    return Error(ExitCode::Success, "(no error)");
}

void expectNear(const glm::vec3& actual, const glm::vec3& expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance) << "x";
    EXPECT_NEAR(actual.y, expected.y, tolerance) << "y";
    EXPECT_NEAR(actual.z, expected.z, tolerance) << "z";
}

// The output vertices at exactly position p.
std::vector<std::size_t> verticesAt(const Mesh& mesh, const glm::vec3& p) {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (mesh.positions[i] == p) out.push_back(i);
    return out;
}

// The normal of the single output vertex at position p.
glm::vec3 normalAt(const Mesh& mesh, const glm::vec3& p) {
    std::vector<std::size_t> v = verticesAt(mesh, p);
    EXPECT_EQ(v.size(), 1u) << "vertices at (" << p.x << ", " << p.y << ", " << p.z << ")";
    return v.empty() ? glm::vec3(NAN) : mesh.normals[v[0]];
}

// Array lengths agree, indices are in range, normals are finite and unit.
void expectWellFormed(const Mesh& mesh) {
    ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
    if (!mesh.texcoords.empty()) {
        ASSERT_EQ(mesh.texcoords.size(), mesh.positions.size());
    }
    ASSERT_EQ(mesh.materials.size(), mesh.triangles.size());
    for (const glm::uvec3& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) ASSERT_LT(t[k], mesh.positions.size());
    std::size_t bad = 0;
    for (const glm::vec3& n : mesh.normals)
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z) ||
            std::fabs(glm::length(n) - 1.0f) > 1e-4f)
            ++bad;
    EXPECT_EQ(bad, 0u) << "normals that are not finite and unit";
}

glm::vec3 geometricNormal(const Mesh& mesh, std::size_t t) {
    const glm::uvec3& i = mesh.triangles[t];
    return glm::cross(mesh.positions[i[1]] - mesh.positions[i[0]],
                      mesh.positions[i[2]] - mesh.positions[i[0]]);
}

bool hasWarning(const ObjMesh& obj, const std::string& text) {
    for (const std::string& w : obj.warnings)
        if (w.find(text) != std::string::npos) return true;
    return false;
}

std::string allWarnings(const ObjMesh& obj) {
    std::string out;
    for (const std::string& w : obj.warnings) out += "\n  " + w;
    return out.empty() ? " (none)" : out;
}

// Two triangles folded along the x axis: ABC in the z = 0 plane (|cross| = 2,
// normal +z) and ADB in the y = 0 plane (|cross| = 1, normal -y).
std::string foldObj(const std::string& beforeFirst, const std::string& beforeSecond) {
    return "v 0 0 0\nv 1 0 0\nv 0 2 0\nv 0 0 -1\n" + beforeFirst + "f 1 2 3\n" + beforeSecond +
           "f 1 4 2\n";
}
const glm::vec3 kA{0, 0, 0}, kB{1, 0, 0}, kC{0, 2, 0}, kD{0, 0, -1};

TEST(ObjLoader, FoldNormalsAreAreaWeightedAverages) {
    TempDir dir;
    ObjMesh obj = loadObj(dir.write("fold.obj", foldObj("", "")));
    const Mesh& m = obj.mesh;
    expectWellFormed(m);
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.positions.size(), 4u);  // no `s` at all: one smooth group, shared vertices
    EXPECT_TRUE(m.texcoords.empty());
    EXPECT_EQ(obj.degenerateTriangles, 0u);
    EXPECT_TRUE(obj.warnings.empty()) << allWarnings(obj);
    // Shared corners: (0, 0, 2) + (0, -1, 0), normalised. Unweighted it would be
    // (0, -1, 1) / sqrt 2.
    glm::vec3 shared = glm::normalize(glm::vec3(0, -1, 2));
    expectNear(normalAt(m, kA), shared);
    expectNear(normalAt(m, kB), shared);
    expectNear(normalAt(m, kC), {0, 0, 1});
    expectNear(normalAt(m, kD), {0, -1, 0});
    // Winding kept: the first triangle is A B C.
    EXPECT_EQ(m.positions[m.triangles[0][0]], kA);
    EXPECT_EQ(m.positions[m.triangles[0][1]], kB);
    EXPECT_EQ(m.positions[m.triangles[0][2]], kC);
    EXPECT_EQ(m.materials, std::vector<std::uint32_t>({kNoMaterial, kNoMaterial}));
}

TEST(ObjLoader, TetrahedronNormals) {
    // Corner tetrahedron, outward faces: three of |cross| 1 on the axis planes
    // and the slanted one with cross (1, 1, 1).
    TempDir dir;
    ObjMesh obj = loadObj(dir.write("tet.obj",
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                    "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"));
    const Mesh& m = obj.mesh;
    expectWellFormed(m);
    ASSERT_EQ(m.triangles.size(), 4u);
    EXPECT_EQ(m.positions.size(), 4u);
    expectNear(normalAt(m, {0, 0, 0}), glm::normalize(glm::vec3(-1, -1, -1)));
    // At X: (0, 0, -1) + (0, -1, 0) + (1, 1, 1) = (1, 0, 0).
    expectNear(normalAt(m, {1, 0, 0}), {1, 0, 0});
    expectNear(normalAt(m, {0, 1, 0}), {0, 1, 0});
    expectNear(normalAt(m, {0, 0, 1}), {0, 0, 1});
}

TEST(ObjLoader, DifferentSmoothingGroupsDoNotShareNormals) {
    TempDir dir;
    ObjMesh obj = loadObj(dir.write("groups.obj", foldObj("s 1\n", "s 2\n")));
    const Mesh& m = obj.mesh;
    expectWellFormed(m);
    ASSERT_EQ(m.triangles.size(), 2u);
    EXPECT_EQ(m.positions.size(), 6u);
    EXPECT_EQ(verticesAt(m, kA).size(), 2u);
    EXPECT_EQ(verticesAt(m, kB).size(), 2u);
    for (int k = 0; k < 3; ++k) expectNear(m.normals[m.triangles[0][k]], {0, 0, 1});
    for (int k = 0; k < 3; ++k) expectNear(m.normals[m.triangles[1][k]], {0, -1, 0});
}

TEST(ObjLoader, SameSmoothingGroupSharesNormals) {
    TempDir dir;
    ObjMesh obj = loadObj(dir.write("same.obj", foldObj("s 3\n", "s 3\n")));
    expectWellFormed(obj.mesh);
    EXPECT_EQ(obj.mesh.positions.size(), 4u);
    expectNear(normalAt(obj.mesh, kA), glm::normalize(glm::vec3(0, -1, 2)));
}

TEST(ObjLoader, SmoothingOffIsFaceted) {
    TempDir dir;
    for (const char* off : {"s off\n", "s 0\n"}) {
        SCOPED_TRACE(off);
        ObjMesh obj = loadObj(dir.write("off.obj", foldObj(off, "")));
        const Mesh& m = obj.mesh;
        expectWellFormed(m);
        EXPECT_EQ(m.positions.size(), 6u);
        for (int k = 0; k < 3; ++k) expectNear(m.normals[m.triangles[0][k]], {0, 0, 1});
        for (int k = 0; k < 3; ++k) expectNear(m.normals[m.triangles[1][k]], {0, -1, 0});
    }
    // In a file with `s` statements, faces before the first are in group 0.
    ObjMesh late = loadObj(dir.write("late.obj", foldObj("", "s 1\n")));
    EXPECT_EQ(late.mesh.positions.size(), 6u);
    for (int k = 0; k < 3; ++k) expectNear(late.mesh.normals[late.mesh.triangles[0][k]], {0, 0, 1});
    // Faceted means own vertices even where the faces are coplanar.
    ObjMesh quad = loadObj(dir.write("quad.obj",
                                     "s off\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                     "f 1 2 3 4\n"));
    EXPECT_EQ(quad.mesh.triangles.size(), 2u);
    EXPECT_EQ(quad.mesh.positions.size(), 6u);
}

TEST(ObjLoader, FileNormalsAreKeptAndNormalised) {
    TempDir dir;
    ObjMesh obj = loadObj(dir.write("normals.obj",
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                    "vn 0 0 2\nvn 3 0 0\nvn 0 0 0\n"
                                    "f 1//1 2//2 3//3\n"
                                    "f 2//1 4//1 3//1\n"));
    const Mesh& m = obj.mesh;
    expectWellFormed(m);
    ASSERT_EQ(m.triangles.size(), 2u);
    // (1,0,0) kept with vn 2 and vn 1; (0,1,0) with vn 3 (zero: computed) and vn 1.
    EXPECT_EQ(m.positions.size(), 6u);
    EXPECT_EQ(m.normals[m.triangles[0][0]], glm::vec3(0, 0, 1));
    expectNear(m.normals[m.triangles[0][1]], {1, 0, 0});  // kept, though not the face's
    expectNear(m.normals[m.triangles[0][2]], {0, 0, 1});  // zero-length: computed
    for (int k = 0; k < 3; ++k) expectNear(m.normals[m.triangles[1][k]], {0, 0, 1});
    EXPECT_NE(m.triangles[0][1], m.triangles[1][0]);  // same position, different normal
    EXPECT_TRUE(hasWarning(obj, "1 face corners have zero-length file normals"))
        << allWarnings(obj);
}

TEST(ObjLoader, DegenerateTrianglesAreKeptCountedAndHarmless) {
    TempDir dir;
    std::string path = dir.write("degenerate.obj",
                                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                                 "v 5 5 5\nv 6 6 6\nv 7 7 7\n"
                                 "f 1 2 3\n"    // good, +z
                                 "f 1 2 4\n"    // collinear, shares 1 and 2
                                 "f 1 1 3\n"    // repeated corner
                                 "f 5 6 7\n");  // collinear, alone
    ObjMesh obj = loadObj(path);
    const Mesh& m = obj.mesh;
    expectWellFormed(m);
    EXPECT_EQ(m.triangles.size(), 4u);
    EXPECT_EQ(obj.degenerateTriangles, 3u);
    EXPECT_TRUE(hasWarning(obj, path + ": 3 degenerate (zero-area) triangles ignored for normals"))
        << allWarnings(obj);
    // The degenerate faces do not pull the good face's normals.
    expectNear(normalAt(m, {0, 0, 0}), {0, 0, 1});
    expectNear(normalAt(m, {1, 0, 0}), {0, 0, 1});
    expectNear(normalAt(m, {0, 1, 0}), {0, 0, 1});
    // Touching only degenerate faces: the documented (0, 1, 0).
    expectNear(normalAt(m, {2, 0, 0}), {0, 1, 0});
    expectNear(normalAt(m, {6, 6, 6}), {0, 1, 0});
    EXPECT_TRUE(hasWarning(obj, "4 vertices touch only degenerate triangles")) << allWarnings(obj);

    // Faceted: a degenerate face takes a nondegenerate neighbour's normal.
    ObjMesh faceted = loadObj(dir.write("faceted.obj",
                                        "s off\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\n"
                                        "f 1 2 3\nf 1 2 4\n"));
    expectWellFormed(faceted.mesh);
    EXPECT_EQ(faceted.degenerateTriangles, 1u);
    const Mesh& f = faceted.mesh;
    expectNear(f.normals[f.triangles[1][0]], {0, 0, 1});
    expectNear(f.normals[f.triangles[1][2]], {0, 1, 0});
}

TEST(ObjLoader, NonFinitePositionIsAnErrorAtItsLine) {
    TempDir dir;
    for (const char* bad : {"nan", "NaN", "-nan", "inf", "-inf", "infinity", "1e999", "1e39"}) {
        SCOPED_TRACE(bad);
        std::string path =
            dir.write("nan.obj", std::string("# test\nv 0 0 0\nv 1 ") + bad + " 0\nf 1 1 1\n");
        Error e = loadError(path);
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_EQ(e.where().file, path);
        EXPECT_EQ(e.where().line, 3);
        EXPECT_EQ(e.where().column, 5);
        EXPECT_EQ(e.message(), std::string("vertex position is not finite: \"") + bad + "\"");
        EXPECT_EQ(std::string(e.what()).rfind(path + ":3:5: ", 0), 0u) << e.what();
    }
    // The largest float, as usually printed, is finite.
    ObjMesh big = loadObj(dir.write("big.obj", "v 3.4028235e38 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n"));
    EXPECT_EQ(big.mesh.positions.size(), 3u);
    // Normals and texture coordinates are checked too.
    Error vn = loadError(dir.write("vn.obj", "v 0 0 0\nvn 0 inf 0\n"));
    EXPECT_EQ(vn.where().line, 2);
    EXPECT_EQ(vn.message(), "vertex normal is not finite: \"inf\"");
    Error vt = loadError(dir.write("vt.obj", "vt 0 0\nvt nan 0\n"));
    EXPECT_EQ(vt.where().line, 2);
    EXPECT_EQ(vt.message(), "texture coordinate is not finite: \"nan\"");
}

TEST(ObjLoader, OutOfRangeIndexIsAnErrorAtItsLine) {
    TempDir dir;
    const std::string five =
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 2 0\nvt 0 0\nvt 1 0\nvn 0 0 1\n";
    struct Case {
        const char* face;
        const char* message;
        int column;
    };
    const Case cases[] = {
        {"f 1 2 7", "face index 7 out of range (5 vertices defined)", 7},
        {"f 1 2 -6", "face index -6 out of range (5 vertices defined)", 7},
        {"f 1 2 0", "face index 0 is invalid (OBJ indices start at 1)", 7},
        {"f 1 2 99999999999999999999999", "face index 99999999999999999999999 out of range", 7},
        {"f 1/1 2/3 3/1",
         "face texture coordinate index 3 out of range (2 texture coordinates "
         "defined)",
         9},
        {"f 1//1 2//1 3//-2", "face normal index -2 out of range (1 normals defined)", 16},
        {"f 1/0 2/1 3/1", "face texture coordinate index 0 is invalid", 5},
        {"l 1 9", "line index 9 out of range (5 vertices defined)", 5},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.face);
        std::string path = dir.write("index.obj", five + "f 1 2 3\n" + c.face + "\n");
        Error e = loadError(path);
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_EQ(e.where().file, path);
        EXPECT_EQ(e.where().line, 10);
        EXPECT_EQ(e.where().column, c.column);
        EXPECT_NE(e.message().find(c.message), std::string::npos) << e.message();
    }
    // "Defined so far": a face cannot use a vertex defined after it.
    Error later =
        loadError(dir.write("later.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\nv 1 1 0\n"));
    EXPECT_EQ(later.where().line, 4);
    EXPECT_EQ(later.message(), "face index 4 out of range (3 vertices defined)");
    // Valid negative (relative) indices.
    ObjMesh rel = loadObj(dir.write("rel.obj", "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n"));
    ASSERT_EQ(rel.mesh.triangles.size(), 1u);
    EXPECT_EQ(rel.mesh.positions[rel.mesh.triangles[0][0]], glm::vec3(0, 0, 0));
    EXPECT_EQ(rel.mesh.positions[rel.mesh.triangles[0][2]], glm::vec3(0, 1, 0));
}

TEST(ObjLoader, MalformedLinesAreErrorsAtTheirLine) {
    TempDir dir;
    struct Case {
        const char* line;
        const char* message;
    };
    const Case cases[] = {
        {"v 1 abc 3", "malformed number \"abc\""},
        {"v 0x10 0 0", "malformed number \"0x10\""},
        {"v 1.5e 0 0", "malformed number \"1.5e\""},
        {"v 1 2", "vertex position needs 3 values, got 2"},
        {"v 1 2 3 4 5 6 7 8", "too many values for vertex position"},
        {"vn 0 0", "vertex normal needs 3 values, got 2"},
        {"vt 0.5 0.5 0.5 0.5", "too many values for texture coordinate"},
        {"f 1 2 x", "malformed face index \"x\""},
        {"f 1/ 2 3", "malformed face vertex \"1/\""},
        {"f 1/1/1/1 2 3", "malformed face vertex \"1/1/1/1\""},
        {"f 1 2", "face needs at least 3 vertices, got 2"},
        {"s maybe", "malformed smoothing group \"maybe\""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.line);
        std::string path = dir.write(
            "bad.obj", std::string("v 0 0 0\nv 1 0 0\n\nv 0 1 0\n") + c.line + "\nf 1 2 3\n");
        Error e = loadError(path);
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_EQ(e.where().file, path);
        EXPECT_EQ(e.where().line, 5);
        EXPECT_NE(e.message().find(c.message), std::string::npos) << e.message();
    }
}

TEST(ObjLoader, LineNumbersCountCrLfAndCrLineEnds) {
    TempDir dir;
    Error crlf = loadError(dir.write("crlf.obj", "v 0 0 0\r\nv 1 0 0\r\n\r\nv nan 1 0\r\n"));
    EXPECT_EQ(crlf.where().line, 4);
    EXPECT_EQ(crlf.message(), "vertex position is not finite: \"nan\"");
    Error cr = loadError(dir.write("cr.obj", "v 0 0 0\rv 1 0 0\rf 1 2 3\r"));
    EXPECT_EQ(cr.where().line, 3);
    ObjMesh ok = loadObj(dir.write("ok.obj", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n"));
    EXPECT_EQ(ok.mesh.triangles.size(), 1u);
}

TEST(ObjLoader, UnreadableObjIsAnError) {
    TempDir dir;
    Error missing = loadError(dir.path("absent.obj"));
    EXPECT_EQ(missing.code(), ExitCode::BadInput);
    EXPECT_NE(missing.message().find("cannot read"), std::string::npos) << missing.message();
    Error builtin = loadError("builtin:no-such-mesh.obj");
    EXPECT_EQ(builtin.code(), ExitCode::BadInput);
}

TEST(ObjLoader, MissingMtlIsAWarningAndFacesGetNoMaterial) {
    TempDir dir;
    std::string path = dir.write("nomtl.obj",
                                 "# uses a missing library\nmtllib missing.mtl\n"
                                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n");
    ObjMesh obj = loadObj(path);
    EXPECT_TRUE(hasWarning(
        obj, path + ":2: cannot read material library " + dir.path("missing.mtl") + ": "))
        << allWarnings(obj);
    EXPECT_TRUE(obj.materials.empty());
    EXPECT_EQ(obj.mesh.materials, std::vector<std::uint32_t>({kNoMaterial}));
}

TEST(ObjLoader, UnknownUsemtlIsAWarningAndFacesGetNoMaterial) {
    TempDir dir;
    dir.write("m.mtl", "newmtl red\nKd 1 0 0\n");
    std::string path = dir.write("unknown.obj",
                                 "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                 "usemtl red\nf 1 2 3\n"
                                 "usemtl blue\nf 1 2 3\n"
                                 "usemtl red\nf 1 2 3\n"
                                 "usemtl blue\nf 1 2 3\n");
    ObjMesh obj = loadObj(path);
    ASSERT_EQ(obj.materials.size(), 1u);
    EXPECT_EQ(obj.mesh.materials, std::vector<std::uint32_t>({0, kNoMaterial, 0, kNoMaterial}));
    EXPECT_TRUE(hasWarning(obj, path + ":7: unknown material \"blue\"")) << allWarnings(obj);
    EXPECT_EQ(obj.warnings.size(), 1u) << "one warning per unknown name" << allWarnings(obj);
}

TEST(ObjLoader, MtlFieldsAreParsed) {
    TempDir dir;
    dir.write("mats/tex/wood.png", "(the texture's presence is what counts here)");
    std::string mtl = dir.write("mats/m.mtl",
                                "# materials\n"
                                "newmtl wood\n"
                                "Ka 0.1 0.2 0.3\n"
                                "Kd 0.4 0.5 0.6\n"
                                "Ks 0.7 0.8 0.9\n"
                                "Ns 12.5\n"
                                "d 0.5\n"
                                "illum 1\n"
                                "map_Kd tex/wood.png\n"
                                "\n"
                                "newmtl glass\n"
                                "Kd 0.25\n"
                                "Tr 0.25\n"
                                "newmtl unused\n");
    std::string path = dir.write("scene.obj",
                                 "mtllib mats/m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                 "usemtl glass\nf 1 2 3\nusemtl wood\nf 2 4 3\n");
    ObjMesh obj = loadObj(path);
    EXPECT_TRUE(obj.warnings.empty()) << allWarnings(obj);
    ASSERT_EQ(obj.materials.size(), 3u);  // file order, the unused one kept

    const Material& wood = obj.materials[0];
    EXPECT_EQ(wood.name, "wood");
    expectNear(wood.ka, {0.1f, 0.2f, 0.3f});
    expectNear(wood.kd, {0.4f, 0.5f, 0.6f});
    expectNear(wood.ks, {0.7f, 0.8f, 0.9f});
    EXPECT_FLOAT_EQ(wood.ns, 12.5f);
    EXPECT_FLOAT_EQ(wood.d, 0.5f);
    EXPECT_EQ(wood.illum, 1);
    EXPECT_EQ(wood.mapKd, dir.path("mats/tex/wood.png"));  // relative to the MTL file
    EXPECT_EQ(wood.where.file, mtl);
    EXPECT_EQ(wood.where.line, 2);

    const Material& glass = obj.materials[1];
    EXPECT_EQ(glass.name, "glass");
    expectNear(glass.kd, {0.25f, 0.25f, 0.25f});  // one value: r = g = b
    expectNear(glass.ka, glass.kd);               // absent Ka: = Kd
    EXPECT_FLOAT_EQ(glass.d, 0.75f);              // 1 - Tr
    expectNear(glass.ks, Material{}.ks);          // absent: scene.h defaults
    EXPECT_FLOAT_EQ(glass.ns, Material{}.ns);
    EXPECT_EQ(glass.illum, Material{}.illum);
    EXPECT_TRUE(glass.mapKd.empty());
    EXPECT_EQ(glass.where.line, 11);

    EXPECT_EQ(obj.materials[2].name, "unused");
    EXPECT_EQ(obj.materials[2].where.line, 14);
    EXPECT_EQ(obj.mesh.materials, std::vector<std::uint32_t>({1, 0}));
}

TEST(ObjLoader, MtlPrIsTheRoughness) {
    // Pr (the PBR roughness, as tinyobjloader reads it) is the material's
    // roughness: Cook-Torrance's r, Oren-Nayar's sigma. Outside (0, 1] it
    // is clamped with a warning at its line.
    TempDir dir;
    std::string mtl = dir.write("r.mtl",
                                "newmtl satin\nKd 0.5\nPr 0.45\n"
                                "newmtl plain\nKd 0.5\n"
                                "newmtl mirror\nPr 0\n"
                                "newmtl chalk\nPr 2.5\n");
    std::string path = dir.write("r.obj", "mtllib r.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    ObjMesh obj = loadObj(path);
    ASSERT_EQ(obj.materials.size(), 4u);
    EXPECT_FLOAT_EQ(obj.materials[0].roughness, 0.45f);
    EXPECT_FLOAT_EQ(obj.materials[1].roughness, Material{}.roughness);  // absent: 0.3
    EXPECT_FLOAT_EQ(obj.materials[2].roughness, 0.001f);
    EXPECT_FLOAT_EQ(obj.materials[3].roughness, 1.0f);
    ASSERT_EQ(obj.warnings.size(), 2u) << allWarnings(obj);
    EXPECT_EQ(obj.warnings[0], mtl + ":7: Pr 0 is outside (0, 1]; 0.001 is used");
    EXPECT_EQ(obj.warnings[1], mtl + ":9: Pr 2.5 is outside (0, 1]; 1 is used");

    dir.write("bad.mtl", "newmtl x\nPr rough\n");
    Error e = loadError(dir.write("bad.obj", "mtllib bad.mtl\nv 0 0 0\n"));
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_EQ(e.where().line, 2);
    EXPECT_EQ(e.message(), "malformed number \"rough\"");
}

TEST(ObjLoader, MissingTextureIsAWarningAndTheMaterialStays) {
    TempDir dir;
    dir.write("m.mtl", "newmtl wood\nKd 0.4 0.5 0.6\nmap_Kd no-such.png\n");
    std::string path =
        dir.write("a.obj", "mtllib m.mtl\nusemtl wood\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    ObjMesh obj = loadObj(path);
    ASSERT_EQ(obj.materials.size(), 1u);
    EXPECT_EQ(obj.materials[0].mapKd, "");
    expectNear(obj.materials[0].kd, {0.4f, 0.5f, 0.6f});
    ASSERT_EQ(obj.warnings.size(), 1u) << allWarnings(obj);
    EXPECT_NE(obj.warnings[0].find("m.mtl:1: cannot read texture " + dir.path("no-such.png")),
              std::string::npos)
        << obj.warnings[0];
}

TEST(ObjLoader, BinaryDataIsNotAnObj) {
    TempDir dir;
    std::string path = dir.write("b.obj", std::string("v 0 0 0\nv 1 \x01 0\n"));
    try {
        loadObj(path);
        FAIL() << "binary data loaded as an OBJ";
    } catch (const Error& e) {
        EXPECT_EQ(e.where().line, 2);
        EXPECT_NE(std::string(e.what()).find("not a text OBJ file: control byte 0x01"),
                  std::string::npos)
            << e.what();
    }
}

TEST(ObjLoader, EveryMtllibFileIsLoadedOnce) {
    TempDir dir;
    dir.write("a.mtl", "newmtl a\nKd 1 0 0\n");
    std::string b = dir.write("b.mtl", "newmtl b\nKd 0 1 0\nnewmtl a\nKd 0 0 1\n");
    ObjMesh obj = loadObj(dir.write("two.obj",
                                    "mtllib a.mtl b.mtl\nmtllib a.mtl\n"
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                    "usemtl b\nf 1 2 3\nusemtl a\nf 1 2 3\n"));
    // tinyobjloader alone would load a.mtl only; both files, each once.
    ASSERT_EQ(obj.materials.size(), 3u);
    EXPECT_EQ(obj.materials[0].name, "a");
    EXPECT_EQ(obj.materials[1].name, "b");
    EXPECT_EQ(obj.materials[2].name, "a");  // kept, but usemtl a means the first
    EXPECT_EQ(obj.mesh.materials, std::vector<std::uint32_t>({1, 0}));
    EXPECT_TRUE(hasWarning(obj, b + ":3: material \"a\" defined again")) << allWarnings(obj);
}

TEST(ObjLoader, MalformedMtlIsAnErrorAtItsLine) {
    TempDir dir;
    std::string mtl = dir.write("bad.mtl", "newmtl x\nKs 1 1 1\nKd 0.5 nan 0.5\n");
    Error e = loadError(dir.write("badmtl.obj", "mtllib bad.mtl\nv 0 0 0\n"));
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_EQ(e.where().file, mtl);
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.message(), "Kd is not finite: \"nan\"");
}

// Sum of the triangle areas; every triangle must face +z.
float areaFacingZ(const Mesh& m) {
    float area = 0.0f;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        glm::vec3 n = geometricNormal(m, t);
        EXPECT_GT(n.z, 0.0f) << "triangle " << t << " flipped or degenerate";
        area += 0.5f * glm::length(n);
    }
    return area;
}

TEST(ObjLoader, PolygonsAreTriangulated) {
    TempDir dir;
    ObjMesh quad =
        loadObj(dir.write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
    expectWellFormed(quad.mesh);
    EXPECT_EQ(quad.mesh.triangles.size(), 2u);
    EXPECT_EQ(quad.mesh.positions.size(), 4u);
    EXPECT_NEAR(areaFacingZ(quad.mesh), 1.0f, 1e-6f);
    for (const glm::vec3& n : quad.mesh.normals) expectNear(n, {0, 0, 1});

    ObjMesh pentagon = loadObj(
        dir.write("pentagon.obj", "v 0 0 0\nv 2 0 0\nv 3 1 0\nv 1 2 0\nv -1 1 0\nf 1 2 3 4 5\n"));
    EXPECT_EQ(pentagon.mesh.triangles.size(), 3u);
    EXPECT_NEAR(areaFacingZ(pentagon.mesh), 5.0f, 1e-5f);

    // Concave L shape, area 3.
    ObjMesh ell = loadObj(dir.write(
        "ell.obj", "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n"));
    EXPECT_EQ(ell.mesh.triangles.size(), 4u);
    EXPECT_NEAR(areaFacingZ(ell.mesh), 3.0f, 1e-5f);
    EXPECT_TRUE(ell.warnings.empty()) << allWarnings(ell);
}

TEST(ObjLoader, TexcoordsMakeDistinctVerticesAndDefaultToZero) {
    TempDir dir;
    ObjMesh obj = loadObj(dir.write("uv.obj",
                                    "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                    "vt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n"
                                    "f 1/1 2/2 3/3\n"
                                    "f 2/4 4/2 3/3\n"
                                    "f 1 2 4\n"));
    const Mesh& m = obj.mesh;
    expectWellFormed(m);
    ASSERT_EQ(m.texcoords.size(), m.positions.size());
    EXPECT_EQ(m.positions.size(), 8u);  // (1,1) (2,2) (3,3) (2,4) (4,2) and 1, 2, 4 without vt
    EXPECT_EQ(m.texcoords[m.triangles[0][1]], glm::vec2(1, 0));
    EXPECT_EQ(m.texcoords[m.triangles[1][0]], glm::vec2(0.5f, 0.5f));
    EXPECT_NE(m.triangles[0][1], m.triangles[1][0]);  // same position, other texcoord
    EXPECT_EQ(m.triangles[0][2], m.triangles[1][2]);  // same position and texcoord: shared
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.texcoords[m.triangles[2][k]], glm::vec2(0, 0));
}

// Real files that tinyobjloader and Blender load name normal indices with no
// `vn` in the file (OpenSubdiv's catmark_torus_creases0.obj writes
// "f 1//1 2//2 ..." without normals; tinyobjloader's own
// smoothing-group-two-squares.obj has its vn lines commented out). Written
// here in their style: the index is dropped with one warning at the first
// such line, and normals are computed as for a file without any.
TEST(ObjLoader, NormalIndicesWithoutNormalsAreDroppedWithOneWarning) {
    TempDir dir;
    // Two unit squares meeting at a right angle along x = 1, one smoothing
    // group: the shared edge gets the average of +z and +x.
    const std::string text =
        "# normals were not exported\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 -1\nv 1 1 -1\n"
        "#vn 0 0 1\n"
        "g squares\ns 1\n"
        "f 1//1 2//2 3//3 4//4\n"
        "f 2//2 5//5 6//6 3//3\n";
    const std::string path = dir.write("two-squares.obj", text);
    const ObjMesh obj = loadObj(path);
    const Mesh& m = obj.mesh;
    expectWellFormed(m);
    ASSERT_EQ(m.triangles.size(), 4u);
    EXPECT_EQ(m.positions.size(), 6u) << "one smooth vertex per position";
    expectNear(normalAt(m, {0, 0, 0}), {0, 0, 1});
    expectNear(normalAt(m, {1, 0, -1}), {1, 0, 0});
    // On the shared edge: the area-weighted sum of the faces around it (the
    // triangulation decides the weights), so strictly between +z and +x.
    for (const glm::vec3 p : {glm::vec3(1, 0, 0), glm::vec3(1, 1, 0)}) {
        glm::vec3 sum(0.0f);
        for (std::size_t t = 0; t < m.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k)
                if (m.positions[m.triangles[t][k]] == p) sum += geometricNormal(m, t);
        const glm::vec3 n = normalAt(m, p);
        expectNear(n, glm::normalize(sum));
        EXPECT_GT(n.x, 0.1f);
        EXPECT_GT(n.z, 0.1f);
        EXPECT_EQ(n.y, 0.0f);
    }
    // Exactly one warning about it, at the first face's line and column.
    std::size_t about = 0;
    for (const std::string& w : obj.warnings)
        if (w.find("normals but the file defines none") != std::string::npos) {
            ++about;
            EXPECT_EQ(w, path +
                             ":11:6: 8 face vertices name normals but the file defines none "
                             "before them; those indices are ignored and normals computed");
        }
    EXPECT_EQ(about, 1u) << allWarnings(obj);
    EXPECT_EQ(obj.warnings.size(), 1u) << allWarnings(obj);

    // Faceted when the file says so: the drop does not make it smooth.
    const ObjMesh faceted =
        loadObj(dir.write("faceted.obj",
                          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 -1\nv 1 1 -1\ns off\n"
                          "f 1//1 2//2 3//3 4//4\nf 2//2 5//5 6//6 3//3\n"));
    EXPECT_EQ(faceted.mesh.positions.size(), 12u);  // own vertices per triangle
    for (int k = 0; k < 3; ++k)
        expectNear(faceted.mesh.normals[faceted.mesh.triangles[3][k]], {1, 0, 0});
}

// The same for texture coordinates, also with relative indices (which
// tinyobjloader refuses outright when there is nothing to be relative to),
// and both at once.
TEST(ObjLoader, TexcoordIndicesWithoutTexcoordsAreDroppedWithOneWarning) {
    TempDir dir;
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    struct Case {
        const char* faces;
        std::size_t warnings;
    };
    for (const Case& c : {Case{"f 1/1 2/2 3/3\n", 1}, Case{"f -3/-1 -2/-1 -1/-1\n", 1},
                          Case{"f 1/1/1 2/2/2 3/3/3\n", 2}, Case{"f 1//-1 2//-1 3//-1\n", 1}}) {
        SCOPED_TRACE(c.faces);
        const ObjMesh obj = loadObj(dir.write("t.obj", tri + c.faces));
        expectWellFormed(obj.mesh);
        ASSERT_EQ(obj.mesh.triangles.size(), 1u);
        EXPECT_TRUE(obj.mesh.texcoords.empty());
        expectNear(obj.mesh.normals[0], {0, 0, 1});
        EXPECT_EQ(obj.warnings.size(), c.warnings) << allWarnings(obj);
    }
    const ObjMesh both = loadObj(dir.write("both.obj", tri + "f 1/1/1 2/2/2 3/3/3\n"));
    EXPECT_TRUE(hasWarning(both,
                           ":4:5: 3 face vertices name texture coordinates but the file "
                           "defines none before them; those indices are ignored"))
        << allWarnings(both);
    EXPECT_TRUE(hasWarning(both, ":4:7: 3 face vertices name normals")) << allWarnings(both);
    // Where the file does have texture coordinates they are kept.
    const ObjMesh kept = loadObj(dir.write("kept.obj", tri + "vt 0.5 0.25\nf 1/1/1 2/1/1 3/1/1\n"));
    ASSERT_EQ(kept.mesh.texcoords.size(), 3u);
    EXPECT_EQ(kept.mesh.texcoords[0], glm::vec2(0.5f, 0.25f));
}

// Where the file defines normals, an index past them is still an error.
TEST(ObjLoader, NormalIndexPastExistingNormalsIsStillAnError) {
    TempDir dir;
    const Error e =
        loadError(dir.write("past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n"));
    EXPECT_EQ(e.code(), ExitCode::BadInput);
    EXPECT_EQ(e.where().line, 5);
    EXPECT_EQ(e.where().column, 16);
    EXPECT_EQ(e.message(), "face normal index 2 out of range (1 normals defined)");
}

TEST(ObjLoader, RealModelsLoad) {
    const fs::path models = SHADEDIFF_MODELS_DIR;
    ASSERT_TRUE(fs::is_directory(models)) << "the test models folder " << models << " is missing";
    struct Model {
        const char* file;
        std::size_t triangles;
        bool texcoords;
    };
    for (const Model& model :
         {Model{"stanford-bunny.obj", 69451, false}, Model{"teapot.obj", 6320, false},
          Model{"spot.obj", 5856, true}, Model{"suzanne.obj", 968, false}}) {
        SCOPED_TRACE(model.file);
        ObjMesh obj = loadObj((models / model.file).string());
        EXPECT_EQ(obj.mesh.triangles.size(), model.triangles);
        EXPECT_EQ(!obj.mesh.texcoords.empty(), model.texcoords);
        EXPECT_GT(obj.mesh.positions.size(), 0u);
        expectWellFormed(obj.mesh);
    }
}

}  // namespace
}  // namespace shadediff
