// shadediff validate --bindings (pipeline/bindings.h, raster/bound_program.h):
// complete programs as students write them. The shipped lab programs
// (scenes/lab/: a LearnOpenGL-style pair lit per fragment, and a Gouraud
// pair lit per vertex) pass unchanged; each space mistake, made with one
// edit of them, is named with exactly its id, in both; a malformed bindings
// file, an unknown quantity, a binding to a name the program lacks, a
// declared uniform left unbound and a type mismatch are exit 4 at
// FILE:LINE:COL with both names.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "pipeline/bindings.h"
#include "pipeline/validate.h"
#include "shell.h"
#include "src/load/scene_loader.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "temp_dir.h"

namespace shadediff {
namespace {

using pipeline::Finding;
using testing_support::shell;

const std::string kLab = std::string(SHADEDIFF_SOURCE_DIR) + "/scenes/lab/";

bool noGl(const Error& e) {
    return std::string(e.what()).find("cannot create") != std::string::npos;
}

// Validates `program` with `bindings` on the built-in sphere-point scene;
// false (the test skips) without GL.
bool validateBound(const pipeline::Bindings& b, const raster::BoundProgram& program,
                   pipeline::ValidateResult& out) {
    pipeline::ValidateOptions o;
    o.bound = program;
    o.boundShading = b.shading;
    o.supports = b.supports;
    o.reflection = b.reflection.value_or(Reflection::BlinnPhong);
    try {
        out = pipeline::validate(loadScene("builtin:sphere-point.json"), o);
    } catch (const Error& e) {
        if (noGl(e)) return false;
        throw;
    }
    return true;
}

std::set<Finding> named(const pipeline::ValidateResult& r) {
    std::set<Finding> s;
    for (const pipeline::FindingEvidence& f : r.findings) s.insert(f.finding);
    return s;
}

std::string describe(const pipeline::ValidateResult& r) {
    std::string s;
    for (const pipeline::ProbeResult& p : r.probes) {
        s += p.name + (p.notRun.empty() ? (p.pass ? " pass" : " FAIL") : " not-run") + " " +
             std::to_string(p.error.relative);
        for (Finding f : p.explanation.findings) s += std::string(" ") + toString(f);
        s += "\n";
    }
    return s;
}

TEST(Bindings, LabProgramPassesEveryProbe) {
    const pipeline::Bindings b = pipeline::loadBindings(kLab + "lab.json");
    EXPECT_EQ(b.shading, Shading::Phong);
    pipeline::ValidateResult r;
    if (!validateBound(b, pipeline::loadProgram(b), r)) GTEST_SKIP() << "no GL context";
    EXPECT_TRUE(r.pass) << describe(r);
    EXPECT_EQ(r.mode, Shading::Phong);
    ASSERT_EQ(r.probes.size(), pipeline::probeNames().size());
    for (const pipeline::ProbeResult& p : r.probes) {
        EXPECT_TRUE(p.notRun.empty()) << p.name;
        EXPECT_GT(p.error.covered, 0u) << p.name;
        EXPECT_LE(p.error.relative, pipeline::kFailRelative) << p.name;
    }
    EXPECT_TRUE(r.findings.empty());
}

TEST(Bindings, GouraudLabPairPassesAndSkipsTheSpotProbes) {
    const pipeline::Bindings b = pipeline::loadBindings(kLab + "gouraud.json");
    EXPECT_EQ(b.shading, Shading::Gouraud);
    pipeline::ValidateResult r;
    if (!validateBound(b, pipeline::loadProgram(b), r)) GTEST_SKIP() << "no GL context";
    EXPECT_TRUE(r.pass) << describe(r);
    EXPECT_EQ(r.mode, Shading::Gouraud);
    int notRun = 0;
    for (const pipeline::ProbeResult& p : r.probes) {
        if (p.name.rfind("spot", 0) == 0) {
            EXPECT_EQ(p.notRun, "your program handles point and directional lights only");
            ++notRun;
        } else {
            EXPECT_TRUE(p.notRun.empty()) << p.name;
            EXPECT_TRUE(p.pass) << p.name << " " << p.error.relative;
        }
    }
    EXPECT_EQ(notRun, 3);
}

// One student's mistake: edits of a shipped lab program.
struct Edit {
    const char* from;
    const char* to;
};
struct LabBug {
    const char* name;
    const char* bindings;  // lab.json or gouraud.json
    const char* stage;     // the file edited
    std::vector<Edit> edits;
    Finding expected;
};

void PrintTo(const LabBug& c, std::ostream* os) { *os << c.name; }

const LabBug kLabBugs[] = {
    {"NormalMatrix",
     "lab.json",
     "shader.vert",
     {{"Normal = normalMatrix * aNormal;", "Normal = mat3(model) * aNormal;"}},
     Finding::NormalMatrix},
    {"NormalNotTransformed",
     "lab.json",
     "shader.vert",
     {{"Normal = normalMatrix * aNormal;", "Normal = aNormal;"}},
     Finding::NormalNotTransformed},
    // Lighting in view space with the world-space lights and viewPos.
    {"SpaceMismatch",
     "lab.json",
     "shader.vert",
     {{"FragPos = vec3(model * vec4(aPos, 1.0));",
       "FragPos = vec3(view * model * vec4(aPos, 1.0));"},
      {"Normal = normalMatrix * aNormal;",
       "Normal = mat3(transpose(inverse(view * model))) * aNormal;"},
      {"projection * view * vec4(FragPos, 1.0)", "projection * vec4(FragPos, 1.0)"}},
     Finding::SpaceMismatch},
    {"ViewVector",
     "lab.json",
     "shader.frag",
     {{"normalize(viewPos - FragPos)", "normalize(-FragPos)"}},
     Finding::ViewVector},
    {"GouraudNormalMatrix",
     "gouraud.json",
     "gouraud.vert",
     {{"normalize(normalMatrix * aNormal)", "normalize(mat3(model) * aNormal)"}},
     Finding::NormalMatrix},
    {"GouraudNormalNotTransformed",
     "gouraud.json",
     "gouraud.vert",
     {{"normalize(normalMatrix * aNormal)", "normalize(aNormal)"}},
     Finding::NormalNotTransformed},
    {"GouraudSpaceMismatch",
     "gouraud.json",
     "gouraud.vert",
     {{"vec3 P = vec3(model * vec4(aPos, 1.0));", "vec3 P = vec3(view * model * vec4(aPos, 1.0));"},
      {"normalize(normalMatrix * aNormal)",
       "normalize(mat3(transpose(inverse(view * model))) * aNormal)"},
      {"projection * view * vec4(P, 1.0)", "projection * vec4(P, 1.0)"}},
     Finding::SpaceMismatch},
    {"GouraudViewVector",
     "gouraud.json",
     "gouraud.vert",
     {{"normalize(viewPos - P)", "normalize(-P)"}},
     Finding::ViewVector},
};

class LabBugTest : public ::testing::TestWithParam<LabBug> {};

TEST_P(LabBugTest, IsNamedWithExactlyItsId) {
    const LabBug& c = GetParam();
    const pipeline::Bindings b = pipeline::loadBindings(kLab + c.bindings);
    raster::BoundProgram p = pipeline::loadProgram(b);
    std::string& text =
        std::string(c.stage).find(".vert") != std::string::npos ? p.vertex : p.fragment;
    for (const Edit& e : c.edits) {
        const std::size_t at = text.find(e.from);
        ASSERT_NE(at, std::string::npos) << e.from;
        text.replace(at, std::string(e.from).size(), e.to);
    }
    pipeline::ValidateResult r;
    if (!validateBound(b, p, r)) GTEST_SKIP() << "no GL context";
    EXPECT_FALSE(r.pass);
    EXPECT_EQ(named(r), std::set<Finding>{c.expected}) << describe(r);
    EXPECT_EQ(r.nonFinitePixels, 0u);
}

INSTANTIATE_TEST_SUITE_P(Lab, LabBugTest, ::testing::ValuesIn(kLabBugs),
                         [](const ::testing::TestParamInfo<LabBug>& i) { return i.param.name; });

// ---- the bindings file and the program's names -----------------------------------

std::string labText() { return readTextFile(kLab + "lab.json"); }

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

// The message of the Error that parsing (and, with GL, drawing) throws.
std::string bindingError(const std::string& text, bool draw, bool& skipped) {
    skipped = false;
    testing::TempDir dir("bindings");
    const std::string path = dir.write("lab.json", text);
    dir.write("shader.vert", readTextFile(kLab + "shader.vert"));
    dir.write("shader.frag", readTextFile(kLab + "shader.frag"));
    try {
        const pipeline::Bindings b = pipeline::loadBindings(path);
        if (!draw) return "";
        const raster::BoundProgram p = pipeline::loadProgram(b);
        raster::renderBoundProgram(loadScene("builtin:sphere-point.json"), p, 16, 16);
    } catch (const Error& e) {
        if (noGl(e)) skipped = true;
        EXPECT_EQ(e.code(), ExitCode::BadInput) << e.what();
        std::string s = e.what();
        const std::string prefix = (std::filesystem::path(path).parent_path() / "").string();
        for (std::size_t at; (at = s.find(prefix)) != std::string::npos;)
            s.erase(at, prefix.size());
        return s;
    }
    return "";
}

TEST(Bindings, FileErrorsAtLineAndColumn) {
    bool skipped = false;
    EXPECT_EQ(bindingError(replaced(labText(), "\"version\": 1,", "\"version\": 1"), false, skipped)
                  .substr(0, 14),
              "lab.json:3:15:");
    EXPECT_EQ(bindingError(replaced(labText(), "\"version\": 1", "\"version\": 2"), false, skipped),
              "lab.json:2:14: unsupported bindings version 2 (this shadediff reads "
              "shadediff-bindings/1: \"version\": 1)");
    const std::string unknown =
        bindingError(replaced(labText(), "\"viewPos\": \"eye\"", "\"viewPos\": \"eye_position\""),
                     false, skipped);
    EXPECT_EQ(unknown.substr(0, 67),
              "lab.json:15:16: uniform 'viewPos': unknown quantity 'eye_position' ");
    EXPECT_NE(bindingError(replaced(labText(), "\"aPos\": \"position\"", "\"aPos\": \"pos\""),
                           false, skipped)
                  .find("lab.json:8:26: "),
              std::string::npos);
    EXPECT_EQ(
        bindingError(replaced(labText(), "\"pointLights[].position\"", "\"pointLights.position\""),
                     false, skipped),
        "lab.json:27:29: uniform 'pointLights.position' is bound to "
        "'point_lights[].position', which expands over the lights, but the name has no [] to "
        "expand (write 'pointLights.position[]...' or give the light's index in the "
        "quantity)");
}

TEST(Bindings, ProgramNameErrorsNameBoth) {
    bool skipped = false;
    // A name the program does not declare: at the binding.
    const std::string extra =
        bindingError(replaced(labText(), "\"viewPos\": \"eye\",",
                              "\"viewPos\": \"eye\",\n    \"eyePosition\": \"eye\","),
                     true, skipped);
    if (skipped) GTEST_SKIP() << "no GL context";
    EXPECT_EQ(extra,
              "lab.json:16:20: 'eyePosition' (bound to 'eye') is not a uniform that shader.vert "
              "or shader.frag declares");
    // A declared uniform left unbound: at its declaration.
    const std::string unbound =
        bindingError(replaced(labText(), "\"viewPos\": \"eye\",\n", ""), true, skipped);
    EXPECT_NE(unbound.find("shader.frag:"), std::string::npos) << unbound;
    EXPECT_NE(unbound.find("uniform 'viewPos' is declared but"), std::string::npos) << unbound;
    EXPECT_NE(unbound.find("lab.json binds no quantity to it"), std::string::npos) << unbound;
    // The wrong type: at the binding, both types named.
    EXPECT_EQ(bindingError(replaced(labText(), "\"viewPos\": \"eye\"", "\"viewPos\": \"model\""),
                           true, skipped),
              "lab.json:15:16: 'viewPos' is bound to 'model', a mat4, but the program declares "
              "'viewPos' as vec3");
    // An attribute the program lacks.
    EXPECT_EQ(bindingError(replaced(labText(), "\"aPos\": \"position\"",
                                    "\"aPos\": \"position\", \"aColour\": \"uv\""),
                           true, skipped),
              "lab.json:8:38: attribute 'aColour' (bound to 'uv') is not an input that "
              "shader.vert declares");
}

TEST(Bindings, CompileErrorIsTheStudentsFileLineAndColumn) {
    testing::TempDir dir("bindings");
    const std::string path = dir.write("lab.json", labText());
    dir.write("shader.vert", readTextFile(kLab + "shader.vert"));
    dir.write("shader.frag",
              replaced(readTextFile(kLab + "shader.frag"), "vec3 N = normalize(Normal);",
                       "vec3 N = normalise(Normal);"));
    const pipeline::Bindings b = pipeline::loadBindings(path);
    try {
        raster::renderBoundProgram(loadScene("builtin:sphere-point.json"), pipeline::loadProgram(b),
                                   16, 16);
        ADD_FAILURE() << "compiled";
    } catch (const raster::ProgramError& e) {
        EXPECT_EQ(e.fault(), raster::ProgramFault::Compile);
        EXPECT_EQ(e.where().file, dir.file("shader.frag"));
        EXPECT_EQ(e.where().line, 89);
        EXPECT_NE(e.message().find("fragment shader does not compile"), std::string::npos);
    } catch (const Error& e) {
        if (noGl(e)) GTEST_SKIP() << "no GL context";
        throw;
    }
}

TEST(Bindings, CommandLine) {
    const std::string cli = SHADEDIFF_CLI;
    testing::TempDir dir("bindings-cli");
    auto pass = shell(cli + " validate sphere-point --bindings " + kLab + "lab.json --json " +
                      dir.file("v.json"));
    if (pass.out.find("cannot create") != std::string::npos) GTEST_SKIP() << pass.out;
    EXPECT_EQ(pass.code, 0) << pass.out;
    EXPECT_NE(readTextFile(dir.file("v.json")).find("\"verdict\": \"pass\""), std::string::npos);
    // --fragment in place of the bindings' own.
    const std::string bug =
        dir.write("bug.frag", replaced(readTextFile(kLab + "shader.frag"),
                                       "normalize(viewPos - FragPos)", "normalize(-FragPos)"));
    auto fail =
        shell(cli + " validate sphere-point --bindings " + kLab + "lab.json --fragment " + bug);
    EXPECT_EQ(fail.code, 2) << fail.out;
    EXPECT_NE(fail.out.find("view-vector"), std::string::npos) << fail.out;
    auto bad = shell(cli + " validate sphere-point --bindings " +
                     dir.write("bad.json", replaced(labText(), "\"eye\"", "\"eyes\"")));
    EXPECT_EQ(bad.code, 4) << bad.out;
    EXPECT_NE(bad.out.find("bad.json:15:16: uniform 'viewPos': unknown quantity 'eyes'"),
              std::string::npos)
        << bad.out;
    EXPECT_EQ(shell(cli + " validate sphere-point").code, 64);
}

}  // namespace
}  // namespace shadediff
