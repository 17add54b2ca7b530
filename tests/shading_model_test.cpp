// The shared shading model with hand-computed numbers: each term, each light
// type, each reflection model, and the guards. Computed in double (the
// oracle) and checked again in float (what the ray tracer renders with).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "src/shading/model.h"

namespace shadediff::shading {
namespace {

using D = f64::Vec3;

f64::ShadingMaterial material(double kd, double ks, double ns, int illum = 2) {
    f64::ShadingMaterial m;
    m.ka = D(0.3);
    m.kd = D(kd);
    m.ks = D(ks);
    m.ns = ns;
    m.illum = illum;
    return m;
}

f64::ShadingLight light(int type) {
    f64::ShadingLight l;
    l.type = type;
    l.position = D(0.0);
    l.direction = D(0, -1, 0);
    l.diffuse = D(1.0);
    l.specular = D(1.0);
    l.attenuation = D(0, 0, 1);
    l.falloff = SD_SPOT_HARD;
    l.cosCutoff = std::cos(glm::radians(30.0));
    l.cosInner = 1.0;
    l.exponent = 0.0;
    return l;
}

const D kUp(0, 1, 0);

// The float build of the same source, for the same inputs.
// shadeLight in double, checked against the float build to 1e-5 relative.
double shadeBoth(D P, D N, D V, const f64::ShadingMaterial& m, const f64::ShadingLight& l,
                 int reflection) {
    D d = f64::shadeLight(P, N, V, m, l, reflection);
    glm::vec3 f = f32::shadeLight(glm::vec3(P), glm::vec3(N), glm::vec3(V), toFloat(m), toFloat(l),
                                  reflection);
    EXPECT_NEAR(f.x, d.x, 1e-5 * std::max(1.0, std::abs(d.x)));
    EXPECT_EQ(d.x, d.y);  // grey inputs stay grey
    return d.x;
}

TEST(ShadingModel, PointLightOverheadInverseSquare) {
    f64::ShadingLight l = light(SD_LIGHT_POINT);
    l.position = D(0, 2, 0);  // d = 2: a = 1/4; L = V = N: N.L = 1, R.V = N.H = 1
    for (int r : {SD_REFLECTION_PHONG, SD_REFLECTION_BLINN})
        EXPECT_DOUBLE_EQ(shadeBoth(D(0), kUp, kUp, material(0.5, 0.25, 10), l, r),
                         0.25 * (0.5 + 0.25));
}

TEST(ShadingModel, AttenuationConstantLinearQuadratic) {
    f64::ShadingLight l = light(SD_LIGHT_POINT);
    l.position = D(0, 2, 0);
    l.attenuation = D(1, 0.5, 0.25);  // 1 / (1 + 0.5*2 + 0.25*4) = 1/3
    EXPECT_NEAR(shadeBoth(D(0), kUp, kUp, material(0.6, 0.0, 1), l, SD_REFLECTION_BLINN), 0.6 / 3.0,
                1e-15);
    EXPECT_DOUBLE_EQ(f64::attenuationFactor(D(0, 0, 1), 4.0), 1.0 / 16.0);
}

TEST(ShadingModel, PhongAndBlinnAtSixtyDegrees) {
    // Directional light at 60 deg from N, viewer along N. N.L = 0.5.
    // Phong: R.V = 0.5 -> S = 0.5^4. Blinn: N.H = cos 30 -> S = 0.75^2.
    f64::ShadingLight l = light(SD_LIGHT_DIRECTIONAL);
    const double s60 = std::sqrt(3.0) / 2.0;
    l.direction = -D(s60, 0.5, 0);
    f64::ShadingMaterial m = material(0.5, 0.25, 4);
    EXPECT_NEAR(shadeBoth(D(0), kUp, kUp, m, l, SD_REFLECTION_PHONG), 0.25 + 0.25 * 0.0625, 1e-15);
    EXPECT_NEAR(shadeBoth(D(0), kUp, kUp, m, l, SD_REFLECTION_BLINN), 0.25 + 0.25 * 0.5625, 1e-15);
}

TEST(ShadingModel, NoLightFromBehindAndNoHighlightWhereNDotLIsNotPositive) {
    f64::ShadingLight l = light(SD_LIGHT_DIRECTIONAL);
    l.direction = D(0, 1, 0);  // travels up: L = -N
    // The viewer sits at the mirror direction of L: a naive R.V would be 1.
    for (int r : {SD_REFLECTION_PHONG, SD_REFLECTION_BLINN})
        EXPECT_EQ(shadeBoth(D(0), kUp, -kUp, material(0.5, 1.0, 1), l, r), 0.0);
    l.direction = D(-1, 0, 0);  // grazing: N.L = 0 exactly
    for (int r : {SD_REFLECTION_PHONG, SD_REFLECTION_BLINN})
        EXPECT_EQ(shadeBoth(D(0), kUp, D(-1, 0, 0), material(0.5, 1.0, 1), l, r), 0.0);
}

TEST(ShadingModel, BlinnHalfVectorUndefinedWhenLEqualsMinusV) {
    // N.L > 0 but V = -L: H = 0. Blinn: no highlight; Phong: R.V = 0.
    const D N = glm::normalize(D(1, -1, 0));
    f64::ShadingLight l = light(SD_LIGHT_DIRECTIONAL);
    l.direction = D(0, 1, 0);  // L = (0, -1, 0), N.L = 1/sqrt 2
    const D V(0, 1, 0);
    f64::ShadingMaterial m = material(0.5, 1.0, 8);
    EXPECT_NEAR(shadeBoth(D(0), N, V, m, l, SD_REFLECTION_BLINN), 0.5 / std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(shadeBoth(D(0), N, V, m, l, SD_REFLECTION_PHONG), 0.5 / std::sqrt(2.0), 1e-15);
    EXPECT_EQ(f64::blinnLobe(N, -V, V, 8.0), 0.0);
}

TEST(ShadingModel, LightOnTheShadedPoint) {
    f64::ShadingLight l = light(SD_LIGHT_POINT);
    l.position = D(1, 2, 3);
    l.attenuation = D(1, 0, 0);  // a = 1 at d = 0: L is taken as N, so N.L = 1
    EXPECT_DOUBLE_EQ(
        shadeBoth(D(1, 2, 3), kUp, kUp, material(0.5, 0.25, 16), l, SD_REFLECTION_BLINN), 0.75);
    l.attenuation = D(0, 0, 1);  // pure inverse square: clamped, large but finite
    D c = f64::finish(
        f64::shadeLight(D(1, 2, 3), kUp, kUp, material(0.5, 0.25, 16), l, SD_REFLECTION_BLINN));
    EXPECT_TRUE(std::isfinite(c.x));
    EXPECT_DOUBLE_EQ(c.x, 0.75 / 1e-12);
}

TEST(ShadingModel, ExponentZeroIsAConstantLobe) {
    // ns = 0: S = 1 wherever N.L > 0, also where R.V = 0 (0^0 is taken as 1).
    f64::ShadingLight l = light(SD_LIGHT_DIRECTIONAL);
    l.direction = -kUp;
    EXPECT_DOUBLE_EQ(
        shadeBoth(D(0), kUp, D(1, 0, 0), material(0.5, 0.25, 0), l, SD_REFLECTION_PHONG), 0.75);
    EXPECT_EQ(f64::safePow(0.0, 0.0), 1.0);
    EXPECT_EQ(f64::safePow(0.0, 3.0), 0.0);
}

TEST(ShadingModel, HugeExponentStaysFinite) {
    f64::ShadingLight l = light(SD_LIGHT_DIRECTIONAL);
    l.direction = -kUp;
    f64::ShadingMaterial m = material(0.0, 1.0, 1e6);
    // On the mirror direction S = 1; a degree off, S = cos(1 deg)^1e6 ~ 7e-67
    // (in double; it underflows to 0 in float).
    EXPECT_DOUBLE_EQ(shadeBoth(D(0), kUp, kUp, m, l, SD_REFLECTION_PHONG), 1.0);
    const D off(std::sin(glm::radians(1.0)), std::cos(glm::radians(1.0)), 0);
    const double expected = std::pow(std::cos(glm::radians(1.0)), 1e6);
    EXPECT_NEAR(shadeBoth(D(0), kUp, off, m, l, SD_REFLECTION_PHONG), expected, 1e-12 * expected);
    EXPECT_GT(expected, 1e-67);
}

TEST(ShadingModel, SpotConeHardSmoothstepAndExponent) {
    // Spot at (0, 1, 0) pointing down; the shaded point at angle theta off the
    // axis lies at (tan theta, 0, 0); N = up. a = cos^2 theta (d = 1/cos theta).
    auto at = [](double deg) { return D(std::tan(glm::radians(deg)), 0, 0); };
    f64::ShadingLight l = light(SD_LIGHT_SPOT);
    l.position = D(0, 1, 0);
    l.cosCutoff = std::cos(glm::radians(30.0));
    f64::ShadingMaterial m = material(1.0, 0.0, 1);
    auto diffuseAt = [&](double deg) {
        double c = std::cos(glm::radians(deg));
        return c * c * c;  // a * N.L = cos^2 * cos
    };
    EXPECT_NEAR(shadeBoth(at(20), kUp, kUp, m, l, SD_REFLECTION_BLINN), diffuseAt(20), 1e-14);
    EXPECT_EQ(shadeBoth(at(31), kUp, kUp, m, l, SD_REFLECTION_BLINN), 0.0);

    l.falloff = SD_SPOT_SMOOTHSTEP;
    l.cosInner = std::cos(glm::radians(20.0));
    EXPECT_NEAR(shadeBoth(at(10), kUp, kUp, m, l, SD_REFLECTION_BLINN), diffuseAt(10), 1e-14);
    const double e0 = std::cos(glm::radians(30.0)), e1 = std::cos(glm::radians(20.0));
    const double t = (std::cos(glm::radians(25.0)) - e0) / (e1 - e0);
    EXPECT_NEAR(shadeBoth(at(25), kUp, kUp, m, l, SD_REFLECTION_BLINN),
                t * t * (3 - 2 * t) * diffuseAt(25), 1e-14);
    EXPECT_EQ(shadeBoth(at(31), kUp, kUp, m, l, SD_REFLECTION_BLINN), 0.0);
    l.cosInner = l.cosCutoff;  // inner = cutoff: a hard edge, not 0/0
    EXPECT_NEAR(shadeBoth(at(29), kUp, kUp, m, l, SD_REFLECTION_BLINN), diffuseAt(29), 1e-14);

    l.falloff = SD_SPOT_EXPONENT;
    l.exponent = 8;
    EXPECT_NEAR(shadeBoth(at(20), kUp, kUp, m, l, SD_REFLECTION_BLINN),
                std::pow(std::cos(glm::radians(20.0)), 8) * diffuseAt(20), 1e-14);
    EXPECT_EQ(shadeBoth(at(31), kUp, kUp, m, l, SD_REFLECTION_BLINN), 0.0);
}

TEST(ShadingModel, AmbientAndIllumModes) {
    f64::ShadingLight l = light(SD_LIGHT_POINT);
    l.position = D(0, 1, 0);
    EXPECT_EQ(f64::ambientTerm(material(0.5, 0.25, 1, 2), D(0.1)), D(0.3 * 0.1));
    EXPECT_EQ(f64::ambientTerm(material(0.5, 0.25, 1, 0), D(0.1)), D(0.5));  // kd, unlit
    EXPECT_EQ(shadeBoth(D(0), kUp, kUp, material(0.5, 0.25, 1, 0), l, SD_REFLECTION_BLINN), 0.0);
    EXPECT_DOUBLE_EQ(shadeBoth(D(0), kUp, kUp, material(0.5, 0.25, 1, 1), l, SD_REFLECTION_BLINN),
                     0.5);  // no specular
    EXPECT_DOUBLE_EQ(shadeBoth(D(0), kUp, kUp, material(0.5, 0.25, 1, 2), l, SD_REFLECTION_BLINN),
                     0.75);
}

TEST(ShadingModel, TwoSidedAndGuards) {
    EXPECT_EQ(f64::facingNormal(kUp, true, true), -kUp);
    EXPECT_EQ(f64::facingNormal(kUp, true, false), kUp);
    EXPECT_EQ(f64::facingNormal(kUp, false, true), kUp);
    EXPECT_EQ(f64::safeNormalize(D(0), kUp), kUp);
    EXPECT_EQ(f64::safeNormalize(D(0, 0, 3), kUp), D(0, 0, 1));
    const glm::vec3 big = f32::finish(glm::vec3(1e30f) * glm::vec3(1e30f));  // +inf in float
    EXPECT_TRUE(std::isfinite(big.x));
    EXPECT_EQ(f32::finish(glm::vec3(-1.0f)), glm::vec3(0.0f));
}

TEST(ShadingModel, GlslFormCompilesWithGlslang) {
    // The very text the C++ above was compiled from, as a GLSL 4.50 fragment
    // shader calling every entry point.
    namespace fs = std::filesystem;
    const fs::path file =
        fs::temp_directory_path() / ("shadediff_model_" + std::to_string(::getpid()) + ".frag");
    std::ofstream(file) << "#version 450\n"
                        << glslPrelude() << modelSource() << R"(
uniform sampler2D u_texture;
#define SD_TEXTURE int
#define SD_TEXEL(t, i, j) texelFetch(u_texture, ivec2(i, j), 0)
#define SD_TEXTURE_SIZE(t) textureSize(u_texture, 0)
)" << textureSource() << R"(
layout(location = 0) out vec4 colour;
uniform ShadingLight u_light;
uniform ShadingMaterial u_material;
ShadingLight sdLight(int i) { return u_light; }
void main() {
    vec3 P = vec3(gl_FragCoord.xy, 0.0);
    vec3 N = facingNormal(safeNormalize(P, vec3(0.0, 1.0, 0.0)), !gl_FrontFacing, true);
    vec3 V = viewVector(vec3(0.0, 0.0, 5.0), P, N);
    ShadingLights lights;
    lights.ambient = vec3(0.05);
    lights.reflection = SD_REFLECTION_PHONG;
    lights.count = 1;
    vec3 c = shadeSurface(P, N, V, u_material, lights);
    c += shadePoint(P, N, V, u_material, u_light, SD_REFLECTION_PHONG);
    c += shadeDirectional(N, V, u_material, u_light, SD_REFLECTION_BLINN);
    c += shadeSpot(P, N, V, u_material, u_light, SD_REFLECTION_BLINN);
    vec3 texel = sampleTexture(0, P.xy).rgb;
    colour = vec4(texturedColour(vec3(0.1), c, texel), 1.0);
}
)";
    const std::string cmd = "glslangValidator " + file.string() + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    const int status = pclose(p);
    fs::remove(file);
    EXPECT_EQ(status, 0) << out;
    EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
}

}  // namespace
}  // namespace shadediff::shading
