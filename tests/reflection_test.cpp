// Cook-Torrance and Oren-Nayar (docs/design.md, "The shading model") in the one
// model file: closed forms (head-on, sigma = 0), the guarded code against
// docs/design.md's formulas written out naively here, in double and in float, and
// the GLSL text that a raster program compiles: only the model in use.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "raster/program.h"
#include "src/load/scene_loader.h"
#include "src/shading/model.h"

namespace shadediff::shading {
namespace {

using D = glm::dvec3;
const D kN(0, 0, 1);

f64::ShadingMaterial material(D kd, D ks, double roughness, double ns = 32) {
    f64::ShadingMaterial m;
    m.ka = D(0.0);
    m.kd = kd;
    m.ks = ks;
    m.ns = ns;
    m.illum = 2;
    m.roughness = roughness;
    return m;
}

// A directional light from L (unit, towards the light), Id and Is.
f64::ShadingLight lightFrom(D L, D Id = D(1.0), D Is = D(1.0)) {
    f64::ShadingLight l;
    l.type = SD_LIGHT_DIRECTIONAL;
    l.position = D(0.0);
    l.direction = -L;
    l.diffuse = Id;
    l.specular = Is;
    l.attenuation = D(0, 0, 1);
    l.falloff = SD_SPOT_HARD;
    l.cosCutoff = 0.5;
    l.cosInner = 1.0;
    l.exponent = 0.0;
    return l;
}

// The unit vector at `thetaDeg` from N = +Z and azimuth `phiDeg`.
D direction(double thetaDeg, double phiDeg) {
    const double t = glm::radians(thetaDeg), p = glm::radians(phiDeg);
    return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

D shade(int reflection, D N, D L, D V, const f64::ShadingMaterial& m, D Id = D(1.0),
        D Is = D(1.0)) {
    return f64::shadeLight(D(0.0), N, V, m, lightFrom(L, Id, Is), reflection);
}
glm::vec3 shadeFloat(int reflection, D N, D L, D V, const f64::ShadingMaterial& m, D Id = D(1.0),
                     D Is = D(1.0)) {
    return f32::shadeLight(glm::vec3(0.0f), glm::vec3(N), glm::vec3(V), toFloat(m),
                           toFloat(lightFrom(L, Id, Is)), reflection);
}

// ---- docs/design.md's formulas, word for word, in double (no guards: only
// called where every quotient is defined).

D naiveCookTorrance(D N, D L, D V, const f64::ShadingMaterial& m, D Id, D Is) {
    const double nl = glm::dot(N, L), nv = glm::dot(N, V);
    if (nl <= 0) return D(0.0);
    D c = m.kd * Id * nl;
    if (nv <= 0) return c;
    const D H = glm::normalize(L + V);
    const double nh = glm::dot(N, H), vh = glm::dot(V, H), r = m.roughness;
    const double Dterm =
        std::exp((nh * nh - 1) / (r * r * nh * nh)) / (M_PI * r * r * std::pow(nh, 4));
    const D F = m.ks + (D(1.0) - m.ks) * std::pow(1 - vh, 5);
    const double G = std::min({1.0, 2 * nh * nv / vh, 2 * nh * nl / vh});
    return c + Is * Dterm * F * G / (4 * nv);
}

D naiveOrenNayar(D N, D L, D V, const f64::ShadingMaterial& m, D Id, D Is) {
    const double nl = glm::dot(N, L), nv = glm::dot(N, V);
    if (nl <= 0) return D(0.0);
    const double s2 = m.roughness * m.roughness;
    const double A = 1 - 0.5 * s2 / (s2 + 0.33), B = 0.45 * s2 / (s2 + 0.09);
    const double ti = std::acos(nl), tr = std::acos(nv);
    const double alpha = std::max(ti, tr), beta = std::min(ti, tr);
    const D lt = L - N * nl, vt = V - N * nv;
    const double cosPhi = glm::length(lt) == 0 || glm::length(vt) == 0
                              ? 0.0
                              : glm::dot(glm::normalize(lt), glm::normalize(vt));
    const double factor = A + B * std::max(0.0, cosPhi) * std::sin(alpha) * std::tan(beta);
    const D H = glm::normalize(L + V);
    const double S = std::pow(std::max(glm::dot(N, H), 0.0), m.ns);  // Blinn-Phong
    return m.kd * Id * nl * factor + m.ks * Is * S;
}

double relative(D a, D b) {
    double worst = 0;
    for (int i = 0; i < 3; ++i)
        worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(std::abs(b[i]), 1e-300));
    return worst;
}

// ---- Closed forms.

TEST(CookTorrance, HeadOnIsKsOverFourPiRSquared) {
    // N = L = V: H = N, NH = VH = 1, so D = 1 / (pi r^2), F = ks (Schlick at
    // VH = 1), G = 1, and the specular term is Is ks / (4 pi r^2); with the
    // Lambert diffuse kd Id N.L = kd Id beside it.
    const D ks(0.04, 0.5, 0.9), kd(0.2, 0.3, 0.4), Id(1.0, 2.0, 0.5), Is(3.0, 1.0, 0.25);
    for (double r : {0.05, 0.1, 0.3, 0.7, 1.0}) {
        SCOPED_TRACE("r = " + std::to_string(r));
        const D expected = kd * Id + Is * ks / (4 * M_PI * r * r);
        const D d = shade(SD_REFLECTION_COOK_TORRANCE, kN, kN, kN, material(kd, ks, r), Id, Is);
        EXPECT_LE(relative(d, expected), 1e-15);
        // The float build of the same text: to float rounding.
        EXPECT_LE(relative(D(shadeFloat(SD_REFLECTION_COOK_TORRANCE, kN, kN, kN,
                                        material(kd, ks, r), Id, Is)),
                           expected),
                  1e-6);
        // The specular factor alone, per channel.
        const D spec = f64::cookTorranceSpecular(kN, kN, kN, ks, r);
        for (int i = 0; i < 3; ++i)
            EXPECT_NEAR(spec[i], ks[i] / (4 * M_PI * r * r), 1e-15 * spec[i]);
    }
    // Off any axis: the same closed form for any N = L = V.
    const D n = glm::normalize(D(1, -2, 3));
    const D d = shade(SD_REFLECTION_COOK_TORRANCE, n, n, n, material(kd, ks, 0.3), Id, Is);
    EXPECT_LE(relative(d, kd * Id + Is * ks / (4 * M_PI * 0.09)), 1e-12);
}

TEST(CookTorrance, RoughnessBelowTheFloorIsShadedAtTheFloor) {
    // DESIGN: r in (0, 1]; the model shades r < 1e-3 as 1e-3 (the spike
    // stays finite: D <= 1 / (pi 1e-6)).
    const f64::ShadingMaterial tiny = material(D(0.0), D(0.4), 1e-9);
    const f64::ShadingMaterial floor = material(D(0.0), D(0.4), 1e-3);
    EXPECT_EQ(shade(SD_REFLECTION_COOK_TORRANCE, kN, kN, kN, tiny),
              shade(SD_REFLECTION_COOK_TORRANCE, kN, kN, kN, floor));
    EXPECT_NEAR(shade(SD_REFLECTION_COOK_TORRANCE, kN, kN, kN, floor).x, 0.4 / (4 * M_PI * 1e-6),
                1e-9);
    const glm::vec3 f = shadeFloat(SD_REFLECTION_COOK_TORRANCE, kN, kN, kN, tiny);
    EXPECT_TRUE(std::isfinite(f.x));
    EXPECT_NEAR(f.x, 0.4 / (4 * M_PI * 1e-6), 1e-6 * f.x);
}

TEST(CookTorrance, FresnelRisesToOneAtGrazingAndTheLobeFollowsTheFormula) {
    // The guarded code equals docs/design.md's formula written out naively, over
    // a grid of light and view directions and roughnesses: in double to
    // rounding (relative to max(|value|, 1e-3): the naive 1 - NH^2 and the
    // model's |N x H|^2 round differently), in float to 1e-4. Float's worst
    // is 1.5e-5, at r = 0.05 with L and V nearly opposite (80 and 89 deg):
    // |L + V| = 0.19 there, so H's direction carries 5x float's rounding,
    // and the sharp lobe multiplies an error in tan^2 by |x| = 2.5.
    const D kd(0.3, 0.5, 0.1), ks(0.04, 0.3, 0.8);
    int compared = 0;
    for (double r : {0.05, 0.2, 0.5, 1.0})
        for (double tl : {0.0, 10.0, 35.0, 60.0, 80.0, 89.0})
            for (double tv : {0.0, 20.0, 45.0, 70.0, 89.0})
                for (double phi : {0.0, 60.0, 150.0, 180.0}) {
                    const D L = direction(tl, 0.0), V = direction(tv, phi);
                    const f64::ShadingMaterial m = material(kd, ks, r);
                    const D expected = naiveCookTorrance(kN, L, V, m, D(1.0), D(1.0));
                    const D d = shade(SD_REFLECTION_COOK_TORRANCE, kN, L, V, m);
                    const D f(shadeFloat(SD_REFLECTION_COOK_TORRANCE, kN, L, V, m));
                    for (int i = 0; i < 3; ++i) {
                        EXPECT_NEAR(d[i], expected[i], 1e-12 * std::max(expected[i], 1e-3))
                            << r << " " << tl << " " << tv << " " << phi;
                        EXPECT_NEAR(f[i], expected[i], 1e-4 * std::max(expected[i], 1e-3))
                            << r << " " << tl << " " << tv << " " << phi;
                    }
                    ++compared;
                }
    EXPECT_EQ(compared, 480);
    // Schlick: at VH -> 0 the reflectance F -> 1 whatever ks is (the
    // brightening at grazing angles); at VH = 1 it is ks.
    const D L = direction(89.9, 180.0), V = direction(89.9, 0.0);  // mirror pair, VH = cos 89.9
    const D dark = f64::cookTorranceSpecular(kN, L, V, D(0.0), 0.3);
    const D bright = f64::cookTorranceSpecular(kN, L, V, D(1.0), 0.3);
    const double t = 1 - std::cos(glm::radians(89.9));
    EXPECT_NEAR(dark.x / bright.x, std::pow(t, 5), 1e-12);
    EXPECT_GT(dark.x / bright.x, 0.99);
}

TEST(OrenNayar, SigmaZeroIsLambertExactly) {
    // sigma = 0: A = 1, B = 0, so the diffuse term is kd Id N.L bit for bit
    // and the whole light term equals Blinn-Phong's (the same specular), in
    // both precisions.
    const D kd(0.7, 0.2, 0.5), ks(0.3);
    int compared = 0;
    for (double tl : {0.0, 15.0, 45.0, 75.0, 89.999})
        for (double tv : {0.0, 30.0, 60.0, 89.999})
            for (double phi : {0.0, 90.0, 180.0, 250.0}) {
                const D N = glm::normalize(D(0.3, -0.2, 1.0));
                const glm::dmat3 frame =
                    glm::dmat3(glm::normalize(glm::cross(N, D(1, 0, 0))),
                               glm::cross(N, glm::normalize(glm::cross(N, D(1, 0, 0)))), N);
                const D L = frame * direction(tl, 0.0), V = frame * direction(tv, phi);
                const f64::ShadingMaterial m = material(kd, ks, 0.0);
                EXPECT_EQ(f64::orenNayarDiffuse(N, L, V, 0.0), glm::dot(N, L));
                EXPECT_EQ(shade(SD_REFLECTION_OREN_NAYAR, N, L, V, m),
                          shade(SD_REFLECTION_BLINN, N, L, V, m));
                EXPECT_EQ(shadeFloat(SD_REFLECTION_OREN_NAYAR, N, L, V, m),
                          shadeFloat(SD_REFLECTION_BLINN, N, L, V, m));
                ++compared;
            }
    EXPECT_EQ(compared, 80);
}

TEST(OrenNayar, HeadOnIsATimesLambert) {
    // N = L = V: thi = thr = 0, sin a = 0: the factor is A alone, A = 1 -
    // 0.5 s^2 / (s^2 + 0.33); the specular Blinn-Phong's ks Is (N.H = 1).
    for (double s : {0.1, 0.3, 0.6, 1.0}) {
        const double A = 1 - 0.5 * s * s / (s * s + 0.33);
        const D kd(0.8, 0.4, 0.2), ks(0.25);
        const D expected = kd * A + ks;
        const f64::ShadingMaterial m = material(kd, ks, s);
        EXPECT_LE(relative(shade(SD_REFLECTION_OREN_NAYAR, kN, kN, kN, m), expected), 1e-15) << s;
        EXPECT_LE(relative(D(shadeFloat(SD_REFLECTION_OREN_NAYAR, kN, kN, kN, m)), expected), 1e-6)
            << s;
        // Light head-on, viewer anywhere: b = 0 still, so A times Lambert too.
        EXPECT_NEAR(f64::orenNayarDiffuse(kN, kN, direction(70, 30), s), A, 1e-15);
    }
}

TEST(OrenNayar, FollowsTheFormulaAndIsFlatterAndRetroReflective) {
    // The guarded code (sines from cross products, NL tan b as sin b NL /
    // cos b) equals the acos/tan form of docs/design.md on a grid.
    const D kd(0.6), ks(0.2);
    for (double s : {0.1, 0.5, 1.0})
        for (double tl : {5.0, 30.0, 60.0, 85.0})
            for (double tv : {0.0, 25.0, 50.0, 80.0})
                for (double phi : {0.0, 45.0, 120.0, 180.0}) {
                    const D L = direction(tl, 0.0), V = direction(tv, phi);
                    const f64::ShadingMaterial m = material(kd, ks, s, 16);
                    const D expected = naiveOrenNayar(kN, L, V, m, D(1.0), D(1.0));
                    EXPECT_LE(relative(shade(SD_REFLECTION_OREN_NAYAR, kN, L, V, m), expected),
                              1e-12)
                        << s << " " << tl << " " << tv << " " << phi;
                    EXPECT_LE(
                        relative(D(shadeFloat(SD_REFLECTION_OREN_NAYAR, kN, L, V, m)), expected),
                        1e-5)
                        << s << " " << tl << " " << tv << " " << phi;
                }
    // Retro-reflection: light at 60 deg, viewer along the light, against the
    // viewer at the mirror direction; Lambert would be equal.
    const double retro = f64::orenNayarDiffuse(kN, direction(60, 0), direction(60, 0), 1.0);
    const double mirror = f64::orenNayarDiffuse(kN, direction(60, 0), direction(60, 180), 1.0);
    EXPECT_GT(retro, 1.5 * mirror);
    EXPECT_NEAR(mirror, (1 - 0.5 / 1.33) * 0.5, 1e-15);  // cos dphi < 0: A alone
}

TEST(ReflectionModels, NoNanOrInfNearEveryHorizon) {
    // Directions within 1e-12 .. 1e-3 rad of the horizon (above and below),
    // every roughness end: finite in both precisions, never negative.
    for (int model : {SD_REFLECTION_COOK_TORRANCE, SD_REFLECTION_OREN_NAYAR})
        for (double r : {1e-9, 1e-3, 0.3, 1.0})
            for (double el : {-1e-3, -1e-12, 0.0, 1e-12, 1e-6, 1e-3})
                for (double ev : {-1e-3, 0.0, 1e-12, 1e-6, 1e-3})
                    for (double phi : {0.0, 90.0, 179.999, 180.0}) {
                        const D L = direction(90 - glm::degrees(el), 0.0);
                        const D V = direction(90 - glm::degrees(ev), phi);
                        const f64::ShadingMaterial m = material(D(0.5), D(0.5), r);
                        const D d = shade(model, kN, L, V, m);
                        const glm::vec3 f = shadeFloat(model, kN, L, V, m);
                        for (int i = 0; i < 3; ++i) {
                            EXPECT_TRUE(std::isfinite(d[i]) && d[i] >= 0) << d[i];
                            EXPECT_TRUE(std::isfinite(f[i]) && f[i] >= 0) << f[i];
                        }
                    }
}

// ---- The GLSL text.

std::string run(const std::string& cmd, int* status) {
    FILE* p = popen(cmd.c_str(), "r");
    std::string out;
    if (!p) return out;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    *status = pclose(p);
    return out;
}

// The fragment shader of a scene's raster program after the GLSL
// preprocessor (glslangValidator -E): the text the GL compiles.
std::string preprocessedFragment(Reflection reflection, Shading shading) {
    Scene scene = loadScene("builtin:sphere-point.json");
    RenderSettings settings = scene.render;
    settings.reflection = reflection;
    settings.shading = shading;
    const raster::ProgramSource p = raster::generateProgram(scene, settings);
    namespace fs = std::filesystem;
    const fs::path file = fs::temp_directory_path() /
                          ("shadediff_reflection_" + std::to_string(::getpid()) + ".frag");
    std::ofstream(file) << "#version 450 core\n" << p.fragment;
    int status = -1;
    const std::string out = run("glslangValidator -E " + file.string() + " 2>&1", &status);
    fs::remove(file);
    EXPECT_EQ(status, 0) << out;
    return out;
}

TEST(ReflectionModels, ARasterProgramCarriesOnlyTheModelInUse) {
    if (std::system("command -v glslangValidator >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "glslangValidator is not installed";
    // Each model's own function, and what it is called by.
    struct Model {
        Reflection reflection;
        const char* code;
    };
    const Model models[] = {{Reflection::Phong, "phongLobe("},
                            {Reflection::BlinnPhong, "blinnLobe("},
                            {Reflection::CookTorrance, "cookTorranceSpecular("},
                            {Reflection::OrenNayar, "orenNayarDiffuse("}};
    for (Shading shading : {Shading::Phong, Shading::Gouraud}) {
        for (const Model& used : models) {
            SCOPED_TRACE(std::string(toString(used.reflection)) + ", " + toString(shading));
            const std::string text = preprocessedFragment(used.reflection, shading);
            ASSERT_NE(text.find("shadeSurface("), std::string::npos) << text;
            for (const Model& other : models) {
                // Oren-Nayar's specular is Blinn-Phong's lobe: it comes along.
                const bool expected = other.reflection == used.reflection ||
                                      (used.reflection == Reflection::OrenNayar &&
                                       other.reflection == Reflection::BlinnPhong);
                EXPECT_EQ(text.find(other.code) != std::string::npos, expected)
                    << other.code << " in the " << toString(used.reflection) << " program";
            }
            // No Beckmann without Cook-Torrance, no Oren-Nayar sigma terms
            // without Oren-Nayar.
            EXPECT_EQ(text.find("beckmann(") != std::string::npos,
                      used.reflection == Reflection::CookTorrance);
        }
    }
    // The raw source holds every model (the #if does the choosing), and the
    // C++ builds compile all four: these symbols exist in both precisions.
    EXPECT_NE(modelSource().find("orenNayarDiffuse("), std::string::npos);
    (void)&f32::cookTorranceSpecular;
    (void)&f64::orenNayarDiffuse;
    (void)&f32::phongLobe;
    (void)&f64::blinnLobe;
}

TEST(ReflectionModels, EveryModelsGlslFormCompilesAlone) {
    if (std::system("command -v glslangValidator >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "glslangValidator is not installed";
    for (Reflection r : kReflections) {
        SCOPED_TRACE(toString(r));
        Scene scene = loadScene("builtin:teapot.json");  // point, directional and spot lights
        RenderSettings settings = scene.render;
        settings.reflection = r;
        for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
            settings.shading = shading;
            const raster::ProgramSource p = raster::generateProgram(scene, settings);
            namespace fs = std::filesystem;
            const std::string stem =
                (fs::temp_directory_path() / ("shadediff_models_" + std::to_string(::getpid())))
                    .string();
            std::string files;
            for (auto [text, ext] : {std::pair(p.vertex, ".vert"), std::pair(p.geometry, ".geom"),
                                     std::pair(p.fragment, ".frag")}) {
                if (text.empty()) continue;
                std::ofstream(stem + ext) << "#version 450 core\n" << text;
                files += " " + stem + ext;
            }
            int status = -1;
            const std::string out = run("glslangValidator" + files + " 2>&1", &status);
            for (const char* ext : {".vert", ".geom", ".frag"}) fs::remove(stem + ext);
            EXPECT_EQ(status, 0) << toString(shading) << "\n" << out;
            EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
        }
    }
}

}  // namespace
}  // namespace shadediff::shading
