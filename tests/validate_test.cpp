// shadediff validate (pipeline/validate.h): the shaders of tests/shaders/
// against the model. The correct ones pass every probe; each catalogued bug,
// written as a student writes it, is named with exactly its id; two bugs at
// once are both named; a shader that does not compile is exit 4 at its
// file and line; one that writes NaN is caught and named. Also the report
// in headless Chromium, shader-template and camera.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include <nlohmann/json.hpp>

#include "compare/flip.h"
#include "pipeline/validate.h"
#include "shell.h"
#include "src/load/scene_loader.h"
#include "src/scene/camera.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff {
namespace {

namespace fs = std::filesystem;
using pipeline::Finding;
using testing_support::shell;

const std::string kShaders = std::string(SHADEDIFF_SOURCE_DIR) + "/tests/shaders/";

pipeline::ValidateOptions shaderOptions(const std::string& fragment, Reflection reflection,
                                        const std::string& vertex = "") {
    pipeline::ValidateOptions o;
    o.shader.fragmentFile = kShaders + fragment;
    o.shader.fragment = readFile(o.shader.fragmentFile);
    if (!vertex.empty()) {
        o.shader.vertexFile = kShaders + vertex;
        o.shader.vertex = readFile(o.shader.vertexFile);
    }
    o.reflection = reflection;
    return o;
}

// Validates on the built-in sphere-point scene, or skips without GL.
#define VALIDATE_OR_SKIP(result, options)                                             \
    pipeline::ValidateResult result;                                                  \
    try {                                                                             \
        result = pipeline::validate(loadScene("builtin:sphere-point.json"), options); \
    } catch (const Error& e) {                                                        \
        if (std::string(e.what()).find("cannot create") != std::string::npos)         \
            GTEST_SKIP() << "no GL context on this machine: " << e.what();            \
        throw;                                                                        \
    }

std::set<Finding> named(const pipeline::ValidateResult& r) {
    std::set<Finding> s;
    for (const pipeline::FindingEvidence& f : r.findings) s.insert(f.finding);
    return s;
}

// The largest FLIP mean a correct shader's probe may have (LDR-FLIP at 67
// ppd over the covered pixels; measured at most 1.8e-5 on llvmpipe).
constexpr double kCorrectFlipMean = 1e-4;

void expectEveryProbePasses(const pipeline::ValidateResult& r) {
    EXPECT_TRUE(r.pass);
    ASSERT_EQ(r.probes.size(), pipeline::probeNames().size());
    for (const pipeline::ProbeResult& p : r.probes) {
        EXPECT_TRUE(p.pass) << p.name << ": relative error " << p.error.relative;
        EXPECT_GT(p.error.covered, 0u) << p.name;  // the probe sees its object
        EXPECT_LE(p.error.relative, pipeline::kFailRelative) << p.name;
        // Perceptually the same image: FLIP sees (next to) nothing.
        ASSERT_TRUE(p.error.flipMean) << p.name;
        EXPECT_LE(*p.error.flipMean, kCorrectFlipMean) << p.name;
    }
    EXPECT_TRUE(r.findings.empty());
}

TEST(Validate, CorrectPhongPassesEveryProbe) {
    VALIDATE_OR_SKIP(r, shaderOptions("phong.frag", Reflection::Phong));
    expectEveryProbePasses(r);
    EXPECT_EQ(r.mode, Shading::Phong);
}

TEST(Validate, CorrectBlinnPhongPassesEveryProbe) {
    VALIDATE_OR_SKIP(r, shaderOptions("blinn_phong.frag", Reflection::BlinnPhong));
    expectEveryProbePasses(r);
}

TEST(Validate, CorrectGouraudPairPassesEveryProbeInGouraudMode) {
    VALIDATE_OR_SKIP(r, shaderOptions("gouraud.frag", Reflection::Phong, "gouraud.vert"));
    EXPECT_EQ(r.mode, Shading::Gouraud);
    expectEveryProbePasses(r);
}

TEST(Validate, ShaderTemplatesPassBothModels) {
    for (Reflection reflection : {Reflection::Phong, Reflection::BlinnPhong}) {
        pipeline::ValidateOptions o;
        o.shader.fragment = pipeline::shaderTemplate(false, false);
        o.shader.fragmentFile = "template.frag";
        o.reflection = reflection;
        VALIDATE_OR_SKIP(r, o);
        expectEveryProbePasses(r);
        o.shader.fragment = pipeline::shaderTemplate(true, false);
        o.shader.vertex = pipeline::shaderTemplate(true, true);
        o.shader.vertexFile = "template.vert";
        VALIDATE_OR_SKIP(g, o);
        EXPECT_EQ(g.mode, Shading::Gouraud);
        expectEveryProbePasses(g);
    }
}

// The diagnosis shader with every switch off is the model: otherwise a
// variant's image would differ from the reference by more than its bug.
TEST(Validate, DiagnosisShaderWithoutSwitchesIsTheModel) {
    for (bool gouraud : {false, true}) {
        pipeline::ValidateOptions o;
        o.shader.fragment = pipeline::diagnosisShader();
        o.shader.fragmentFile = "diagnosis.glsl";
        if (gouraud) {
            o.shader.vertex = o.shader.fragment;
            o.shader.vertexFile = o.shader.fragmentFile;
            o.shader.defines = "#define SDX_GOURAUD 1\n";
        }
        o.reflection = Reflection::Phong;
        VALIDATE_OR_SKIP(r, o);
        expectEveryProbePasses(r);
    }
}

struct BugCase {
    const char* file;
    Reflection reflection;
    Finding expected;
};

void PrintTo(const BugCase& c, std::ostream* os) { *os << c.file; }

// One shader per catalogue entry, the bug alone; three styles (everything
// in main, helper functions with a switch, and edits of either).
const BugCase kBugs[] = {
    {"unnormalised_normal.frag", Reflection::Phong, Finding::UnnormalisedNormal},
    {"unclamped_diffuse.frag", Reflection::BlinnPhong, Finding::UnclampedDiffuse},
    {"specular_not_gated.frag", Reflection::Phong, Finding::SpecularNotGated},
    {"blinn_phong_swapped.frag", Reflection::Phong, Finding::BlinnPhongSwapped},
    {"reflect_sign.frag", Reflection::Phong, Finding::ReflectSign},
    {"view_vector.frag", Reflection::BlinnPhong, Finding::ViewVector},
    {"no_attenuation.frag", Reflection::Phong, Finding::NoAttenuation},
    {"attenuation_form.frag", Reflection::BlinnPhong, Finding::AttenuationForm},
    {"spot_cutoff_units.frag", Reflection::Phong, Finding::SpotCutoffUnits},
    {"directional_sign.frag", Reflection::BlinnPhong, Finding::DirectionalSign},
    {"ambient_missing.frag", Reflection::Phong, Finding::AmbientMissing},
    {"double_gamma.frag", Reflection::BlinnPhong, Finding::DoubleGamma},
    {"texture_not_applied.frag", Reflection::Phong, Finding::TextureNotApplied},
};

class ValidateBug : public testing::TestWithParam<BugCase> {};

TEST_P(ValidateBug, IsNamedWithExactlyItsId) {
    const BugCase& c = GetParam();
    VALIDATE_OR_SKIP(r, shaderOptions(c.file, c.reflection));
    EXPECT_FALSE(r.pass);
    EXPECT_EQ(named(r), std::set<Finding>{c.expected});
    int failing = 0;
    for (const pipeline::ProbeResult& p : r.probes) {
        if (p.pass) continue;
        ++failing;
        // The explanation accounts for the probe: most of the error is gone.
        EXPECT_LE(p.explanation.residual, pipeline::kExplainedFraction * p.error.relative)
            << p.name;
        EXPECT_FALSE(p.explanation.variants.empty()) << p.name;
        EXPECT_FALSE(p.explained.rgba.empty()) << p.name;
    }
    EXPECT_GE(failing, 1);
    EXPECT_EQ(r.nonFinitePixels, 0u);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, ValidateBug, testing::ValuesIn(kBugs),
                         [](const testing::TestParamInfo<BugCase>& i) {
                             std::string n = i.param.file;
                             n = n.substr(0, n.find('.'));
                             n.erase(std::remove(n.begin(), n.end(), '_'), n.end());
                             return n;
                         });

// Every catalogue id but `other` (and non-finite, its own test) has its shader
// above; the object-space ones, which the interface's world-space inputs
// cannot produce, have lab programs in tests/bindings_test.cpp.
TEST(Validate, EveryCatalogueEntryHasItsTestShader) {
    std::set<Finding> covered;
    for (const BugCase& c : kBugs) {
        covered.insert(c.expected);
        EXPECT_TRUE(fs::exists(kShaders + c.file)) << c.file;
    }
    for (Finding f : pipeline::kFindings)
        if (f != Finding::Other && f != Finding::NonFinite && f != Finding::NormalMatrix &&
            f != Finding::NormalNotTransformed && f != Finding::SpaceMismatch) {
            EXPECT_TRUE(covered.count(f)) << toString(f);
        }
}

TEST(Validate, TwoBugsAtOnceAreBothNamed) {
    VALIDATE_OR_SKIP(r, shaderOptions("two_bugs.frag", Reflection::BlinnPhong));
    EXPECT_EQ(named(r), (std::set<Finding>{Finding::NoAttenuation, Finding::DoubleGamma}));
    // On the probes lit by a point light only the pair explains the image.
    bool pair = false;
    for (const pipeline::ProbeResult& p : r.probes)
        if (p.name == "diffuse") {
            pair = p.explanation.findings.size() == 2;
            EXPECT_LE(p.explanation.residual, pipeline::kFailRelative);
        }
    EXPECT_TRUE(pair);
}

// A bug the catalogue does not have (no two-sided lighting) is `other`, on
// the probe that shows it.
TEST(Validate, AnUncataloguedBugIsOther) {
    VALIDATE_OR_SKIP(r, shaderOptions("one_sided.frag", Reflection::Phong));
    EXPECT_EQ(named(r), std::set<Finding>{Finding::Other});
    for (const pipeline::ProbeResult& p : r.probes)
        if (p.name == "back-faces") {
            EXPECT_FALSE(p.pass);
        }
}

TEST(Validate, NanIsCaughtAndNamed) {
    VALIDATE_OR_SKIP(r, shaderOptions("nan.frag", Reflection::Phong));
    EXPECT_FALSE(r.pass);
    EXPECT_GT(r.nonFinitePixels, 0u);
    EXPECT_EQ(named(r), std::set<Finding>{Finding::NonFinite});
    // FLIP's filters would spread a NaN: no figure rather than a wrong one.
    for (const pipeline::ProbeResult& p : r.probes)
        if (p.error.nonFinite > 0) {
            EXPECT_FALSE(p.error.flipMean) << p.name;
        }
}

// Each probe's FLIP is compare's FLIP (LDR, 67 ppd) of the user's image
// against the reference, counted over the pixels the reference covers; a
// wrong attenuation is plainly visible where the light's distance matters.
TEST(Validate, FlipOfEachProbeIsComparesFlipOverTheObject) {
    VALIDATE_OR_SKIP(r, shaderOptions("attenuation_form.frag", Reflection::BlinnPhong));
    int failing = 0;
    for (const pipeline::ProbeResult& p : r.probes) {
        if (!p.notRun.empty()) continue;
        ASSERT_TRUE(p.error.flipMean) << p.name;
        std::vector<std::uint8_t> mask(p.reference.pixelCount());
        for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = p.reference.objectId[i] != kNoHit;
        compare::FlipOptions f;
        f.mask = mask;
        const compare::FlipResult flip = compare::flipFrames(p.reference, p.test, f);
        EXPECT_EQ(flip.stats.pixels, p.error.covered) << p.name;
        EXPECT_DOUBLE_EQ(*p.error.flipMean, flip.stats.mean) << p.name;
        if (p.pass) continue;
        ++failing;
        EXPECT_GT(*p.error.flipMean, 10 * kCorrectFlipMean) << p.name;
    }
    EXPECT_GE(failing, 3);
}

TEST(Validate, CompileErrorNamesTheUsersFileAndLine) {
    pipeline::ValidateOptions o = shaderOptions("does_not_compile.frag", Reflection::Phong);
    try {
        pipeline::validate(loadScene("builtin:sphere-point.json"), o);
        FAIL() << "compiled";
    } catch (const Error& e) {
        if (std::string(e.what()).find("cannot create") != std::string::npos)
            GTEST_SKIP() << "no GL context on this machine: " << e.what();
        EXPECT_EQ(e.code(), ExitCode::BadInput);
        EXPECT_EQ(e.where().file, o.shader.fragmentFile);
        EXPECT_EQ(e.where().line, 9);  // the line that names eyePosition
        EXPECT_NE(std::string(e.what()).find("eyePosition"), std::string::npos);
    }
}

class ValidateCli : public testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("shadediff-validate-" + std::to_string(::getpid()) + "-" +
                testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string cli() const { return std::string(SHADEDIFF_CLI); }
    fs::path dir_;
};

TEST_F(ValidateCli, ExitCodesAndJson) {
    auto pass = shell(cli() + " validate sphere-point --fragment " + kShaders +
                      "phong.frag --reflection phong --json " + (dir_ / "p.json").string());
    if (pass.out.find("cannot create") != std::string::npos) GTEST_SKIP() << pass.out;
    EXPECT_EQ(pass.code, 0) << pass.out;
    auto fail =
        shell(cli() + " validate sphere-point --fragment " + kShaders +
              "ambient_missing.frag --reflection phong --json " + (dir_ / "f.json").string());
    EXPECT_EQ(fail.code, 2) << fail.out;
    EXPECT_NE(fail.out.find("ambient-missing"), std::string::npos) << fail.out;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ / "f.json"));
    EXPECT_EQ(j["schema"], "shadediff-validate/1");
    EXPECT_EQ(j["verdict"], "fail");
    ASSERT_EQ(j["findings"].size(), 1u);
    EXPECT_EQ(j["findings"][0]["id"], "ambient-missing");
    EXPECT_EQ(j["probes"].size(), pipeline::probeNames().size());
    const nlohmann::json p = nlohmann::json::parse(std::ifstream(dir_ / "p.json"));
    EXPECT_EQ(p["verdict"], "pass");
    for (const nlohmann::json& probe : p["probes"])
        EXPECT_TRUE(probe["error"]["flip_mean"].is_number()) << probe["name"];
    EXPECT_NE(pass.out.find("FLIP mean"), std::string::npos) << pass.out;
    auto nan = shell(cli() + " validate sphere-point --fragment " + kShaders +
                     "nan.frag --reflection phong");
    EXPECT_EQ(nan.code, 2) << nan.out;
    EXPECT_NE(nan.out.find("NaN"), std::string::npos) << nan.out;
    auto bad =
        shell(cli() + " validate sphere-point --fragment " + kShaders + "does_not_compile.frag");
    EXPECT_EQ(bad.code, 4) << bad.out;
    EXPECT_NE(bad.out.find("shadediff: " + kShaders + "does_not_compile.frag:9:"),
              std::string::npos)
        << bad.out;
}

TEST_F(ValidateCli, ReportOpensInHeadlessChromium) {
    auto run = shell(cli() + " validate sphere-point --fragment " + kShaders +
                     "two_bugs.frag --reflection blinn-phong -o " + dir_.string());
    if (run.out.find("cannot create") != std::string::npos) GTEST_SKIP() << run.out;
    ASSERT_EQ(run.code, 2) << run.out;
    std::ifstream in(dir_ / "report.html");
    const std::string html((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(html.find("finding-no-attenuation"), std::string::npos);
    EXPECT_NE(html.find("finding-double-gamma"), std::string::npos);
    EXPECT_EQ(html.find("{{"), std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir_ / "validate.json"));
    for (const auto& p : j["probes"])
        for (const auto& [kind, file] : p["images"].items())
            EXPECT_TRUE(fs::exists(dir_ / file.get<std::string>())) << file;
    if (shell("command -v chromium").code != 0) GTEST_SKIP() << "chromium is not installed";
    const std::string flags =
        "--headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
        "--disable-component-update --disable-sync --disable-quic --user-data-dir=" +
        (dir_ / "chromium-profile").string() +
        " --enable-logging=stderr --v=0 --virtual-time-budget=10000 ";
    const std::string url = "file://" + (dir_ / "report.html").string();
    auto dom = shell("timeout 120 chromium " + flags + "--dump-dom '" + url + "#selftest'");
    ASSERT_EQ(dom.code, 0) << dom.out.substr(0, 2000);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(
        dom.out, m, std::regex(R"(SELFTEST images=(\d+) unloaded=(\d+) findings=(\d+))")))
        << dom.out.substr(0, 3000);
    // 3 images per probe, and the explained one on every failing probe.
    EXPECT_GE(std::stoi(m[1]), 3 * int(pipeline::probeNames().size()));
    EXPECT_EQ(m[2], "0") << dom.out.substr(0, 3000);
    EXPECT_EQ(m[3], "2");
    EXPECT_EQ(dom.out.find("Uncaught"), std::string::npos);
}

TEST_F(ValidateCli, ShaderTemplatePrintsTheTemplates) {
    auto frag = shell(cli() + " shader-template");
    EXPECT_EQ(frag.code, 0);
    EXPECT_EQ(frag.out, pipeline::shaderTemplate(false, false));
    auto vert = shell(cli() + " shader-template --gouraud --stage vertex");
    EXPECT_EQ(vert.out, pipeline::shaderTemplate(true, true));
    EXPECT_NE(vert.out.find("void main()"), std::string::npos);
}

TEST_F(ValidateCli, CameraPrintsTheMatricesTheRenderersUse) {
    auto out = shell(cli() + " camera sphere-point --size 200x100", false);
    ASSERT_EQ(out.code, 0) << out.out;
    const nlohmann::json j = nlohmann::json::parse(out.out);
    EXPECT_EQ(j["image"]["width"], 200);
    EXPECT_EQ(j["image"]["height"], 100);
    const Scene scene = loadScene("builtin:sphere-point.json");
    const CameraModel c = makeCameraModel(scene.camera, 200, 100);
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) {
            EXPECT_FLOAT_EQ(j["clip_from_world"][r][k].get<float>(), c.clipFromWorld[k][r]);
            EXPECT_FLOAT_EQ(j["view_from_world"][r][k].get<float>(), c.viewFromWorld[k][r]);
        }
    // The target projects to the image centre: NDC (0, 0).
    glm::vec4 t(scene.camera.target, 1.0f);
    glm::vec4 clip(0.0f);
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) clip[r] += j["clip_from_world"][r][k].get<float>() * t[k];
    EXPECT_NEAR(clip.x / clip.w, 0.0, 1e-6);
    EXPECT_NEAR(clip.y / clip.w, 0.0, 1e-6);
}

}  // namespace
}  // namespace shadediff

namespace shadediff {
namespace {

// compare --aovs: two PNGs (no ids) get a shadediff EXR's masks; without
// it every differing pixel is "other".
TEST_F(ValidateCli, CompareAovsLendsAShadediffRendersMasks) {
    const std::string d = dir_.string();
    auto exr =
        shell(cli() + " render sphere-point --renderer raster --size 48x48 -o " + d + "/ids.exr");
    if (exr.out.find("cannot create") != std::string::npos) GTEST_SKIP() << exr.out;
    ASSERT_EQ(exr.code, 0) << exr.out;
    ASSERT_EQ(
        shell(cli() + " render sphere-point --renderer raytrace --size 48x48 -o " + d + "/ref.png")
            .code,
        0);
    ASSERT_EQ(shell(cli() +
                    " render sphere-point --renderer raster --shading gouraud --size "
                    "48x48 -o " +
                    d + "/test.png")
                  .code,
              0);
    shell(cli() + " compare " + d + "/ref.png " + d + "/test.png --json " + d + "/plain.json");
    shell(cli() + " compare " + d + "/ref.png " + d + "/test.png --aovs " + d + "/ids.exr --json " +
          d + "/aovs.json");
    const nlohmann::json plain = nlohmann::json::parse(std::ifstream(dir_ / "plain.json"));
    const nlohmann::json aovs = nlohmann::json::parse(std::ifstream(dir_ / "aovs.json"));
    EXPECT_GT(plain["attribution"]["other"].get<int>(), 0);
    EXPECT_EQ(aovs["attribution"]["other"].get<int>(), 0);
    EXPECT_GT(aovs["attribution"]["interpolation"].get<int>(), 0);  // Gouraud on the interior
    EXPECT_EQ(
        aovs["attribution"]["interpolation"].get<int>() +
            aovs["attribution"]["geometry"].get<int>() +
            aovs["attribution"]["quantization"].get<int>(),
        plain["attribution"]["other"].get<int>() + plain["attribution"]["quantization"].get<int>());
    // Not a shadediff EXR, or another size: refused.
    EXPECT_EQ(
        shell(cli() + " compare " + d + "/ref.png " + d + "/test.png --aovs " + d + "/ref.png")
            .code,
        4);
}

}  // namespace
}  // namespace shadediff
