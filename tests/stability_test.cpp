// The shading model at its extremes (shadediff stability's cases): never NaN
// or Inf, float within each case's stated bound of double, the documented
// behaviour holds in every precision, GLSL included.
#include <gtest/gtest.h>

#include <cmath>

#include "raster/model_eval.h"
#include "src/load/scene_loader.h"
#include "src/shading/stability.h"
#include "src/util/files.h"

namespace shadediff::shading {
namespace {

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void expectBehaviour(const ModelCase& c, glm::dvec3 v, const char* precision) {
    SCOPED_TRACE(std::string(precision) + ": " + c.name);
    EXPECT_TRUE(finite(v)) << v.x << " " << v.y << " " << v.z;
    for (int i = 0; i < 3; ++i) {
        EXPECT_GE(v[i], 0.0);
        if (c.expect == ModelCase::Expect::Zero) {
            EXPECT_EQ(v[i], 0.0);
        }
        if (c.expect == ModelCase::Expect::Positive) {
            EXPECT_GT(v[i], 0.0);
        }
    }
}

TEST(Stability, EveryCaseIsFiniteAndBehavesAsDocumented) {
    const std::vector<ModelCase> cases = extremeCases();
    ASSERT_GE(cases.size(), 25u);
    for (const ModelCase& c : cases) {
        const glm::dvec3 d = evaluateDouble(c);
        const glm::dvec3 f(evaluateFloat(c));
        expectBehaviour(c, d, "double");
        expectBehaviour(c, f, "float");
        EXPECT_LE(relativeError(f, d), c.floatBound) << c.name;
    }
}

// Each specular-exponent row's words describe that row: where the lobe is
// 0.5 by construction the double result is ks Is 0.5 (ks 0.4, Is 1,
// directional light, no diffuse, no ambient); where the lobe is too wide to
// fall to 0.5 above the horizon it stays above it.
TEST(Stability, SpecularExponentRowsSayWhatTheyShow) {
    int rows = 0;
    for (const ModelCase& c : extremeCases()) {
        if (c.name.rfind("ns = ", 0) != 0) continue;
        if (c.material.ns == 0) {
            // S = 1: ka Ia (0.2 x 0.05) + kd Id N.L (0.6 cos 40 deg) + ks Is (0.4).
            const double expected = 0.2 * 0.05 + 0.6 * std::cos(40 * M_PI / 180) + 0.4;
            EXPECT_NEAR(evaluateDouble(c).x, expected, 1e-12) << c.behaviour;
            continue;
        }
        if (c.material.ns >= 1e16) continue;
        ++rows;
        const double v = evaluateDouble(c).x;
        if (c.behaviour.find("0.5 by construction") != std::string::npos)
            EXPECT_NEAR(v, 0.4 * 0.5, 1e-9) << c.name;
        else if (c.behaviour.find("never falls to 0.5") != std::string::npos)
            EXPECT_GT(v, 0.4 * 0.5) << c.name;
        else
            ADD_FAILURE() << c.name << ": " << c.behaviour;
        EXPECT_EQ(c.behaviour.find("ns < 0.3"), std::string::npos) << c.name;
    }
    EXPECT_EQ(rows, 5);  // 1e-6, 1, 128, 1e4, 1e6
}

TEST(Stability, GlslAgreesInBehaviourAndStaysFinite) {
    const std::vector<ModelCase> cases = extremeCases();
    std::vector<glm::vec3> glsl;
    try {
        glsl = raster::evaluateCasesGlsl(cases, raster::Backend::OSMesa);
    } catch (const Error& e) {
        GTEST_SKIP() << "no GL context: " << e.what();
    }
    ASSERT_EQ(glsl.size(), cases.size());
    double worst = 0;
    for (std::size_t i = 0; i < cases.size(); ++i) {
        expectBehaviour(cases[i], glm::dvec3(glsl[i]), "glsl");
        const double e = relativeError(glm::dvec3(glsl[i]), evaluateDouble(cases[i]));
        worst = std::max(worst, e / std::max(cases[i].floatBound, 1e-5));
        // llvmpipe's pow is exp2(ns log2 x) in float: measured 2026-12-13 within
        // 3x of C++ float's error on every case; allow 10x before calling it a bug.
        EXPECT_LE(e, 10.0 * std::max(cases[i].floatBound, 1e-5)) << cases[i].name;
    }
    RecordProperty("worst_glsl_over_bound", std::to_string(worst));
}

TEST(Stability, EveryBuiltinScenesMaterialsAndLightsAtTheirExtremes) {
    for (const BuiltinScene& b : builtinScenes()) {
        Scene s = loadScene(b.path);
        const std::vector<ModelCase> cases = sceneCases(s);
        EXPECT_EQ(cases.size() % s.materials.size(), 0u);
        EXPECT_GE(cases.size(), 2 * s.materials.size() * s.lights.size());
        for (const ModelCase& c : cases) {
            SCOPED_TRACE(b.name + ": " + c.name);
            EXPECT_TRUE(finite(evaluateDouble(c)));
            EXPECT_TRUE(finite(glm::dvec3(evaluateFloat(c))));
            EXPECT_LE(relativeError(glm::dvec3(evaluateFloat(c)), evaluateDouble(c)), c.floatBound);
        }
    }
}

}  // namespace
}  // namespace shadediff::shading
