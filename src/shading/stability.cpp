#include "src/shading/stability.h"

#include <cmath>
#include <cstdio>
#include <tuple>

#include "src/shading/model.h"

namespace shadediff::shading {
namespace {

using E = ModelCase::Expect;

// A directional light arriving at angle `deg` from N = +Z (in the XZ plane).
ModelCase directionalAt(double deg) {
    ModelCase c;
    c.lightType = SD_LIGHT_DIRECTIONAL;
    const double r = deg * M_PI / 180.0;
    c.lightDirection = -glm::dvec3(std::sin(r), 0.0, std::cos(r));
    return c;
}

// The same evaluation in each precision: NS is f32 or f64 (a namespace, so
// a macro rather than a template).
#define SD_EVALUATE(NS, Vec3, Real)                                                     \
    [](const ModelCase& c) {                                                            \
        NS::ShadingMaterial m;                                                          \
        m.ka = Vec3(c.ka);                                                              \
        m.kd = Vec3(c.kd);                                                              \
        m.ks = Vec3(c.ks);                                                              \
        m.ns = Real(c.ns);                                                              \
        m.illum = c.illum;                                                              \
        NS::ShadingLight l;                                                             \
        l.type = c.lightType;                                                           \
        l.position = Vec3(c.lightPosition);                                             \
        l.direction = Vec3(c.lightDirection);                                           \
        l.diffuse = Vec3(c.diffuse);                                                    \
        l.specular = Vec3(c.specular);                                                  \
        l.attenuation = Vec3(c.attenuation);                                            \
        l.falloff = c.falloff;                                                          \
        l.cosCutoff = Real(c.cosCutoff);                                                \
        l.cosInner = Real(c.cosInner);                                                  \
        l.exponent = Real(c.exponent);                                                  \
        const Vec3 N = NS::safeNormalize(Vec3(c.N), Vec3(Real(0), Real(0), Real(1)));   \
        return NS::finish(NS::ambientTerm(m, Vec3(c.ambient)) +                         \
                          NS::shadeLight(Vec3(c.P), N, Vec3(c.V), m, l, c.reflection)); \
    }

}  // namespace

glm::dvec3 evaluateDouble(const ModelCase& c) { return SD_EVALUATE(f64, glm::dvec3, double)(c); }
glm::vec3 evaluateFloat(const ModelCase& c) { return SD_EVALUATE(f32, glm::vec3, float)(c); }
#undef SD_EVALUATE

double relativeError(glm::dvec3 a, glm::dvec3 b) {
    double worst = 0.0;
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(a[i])) return INFINITY;
        worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(std::abs(b[i]), 1e-6));
    }
    return worst;
}

std::vector<ModelCase> extremeCases() {
    std::vector<ModelCase> out;
    auto add = [&](ModelCase c, std::string name, std::string behaviour, E expect, double bound) {
        c.name = std::move(name);
        c.behaviour = std::move(behaviour);
        c.expect = expect;
        c.floatBound = bound;
        out.push_back(std::move(c));
    };
    // The specular exponent. Light 40 deg off N, viewer placed so that the
    // Blinn lobe N.H^ns is 0.5 in double: theta_h = acos(0.5^(1/ns)).
    add(directionalAt(40), "ns = 0", "S = 1 wherever N.L > 0 (0^0 taken as 1)", E::Positive, 1e-6);
    for (double ns : {1e-6, 1.0, 128.0, 1e4, 1e6, 1e30}) {
        ModelCase c;
        c.ns = ns;
        c.kd = glm::dvec3(0.0);
        c.ambient = glm::dvec3(0.0);
        // (Clamped to 1.2 rad so that L stays above the horizon: for ns < ~0.3
        // a lobe of 0.5 needs more than a right angle; there S is close to 1.)
        const double halfAngle = std::min(std::acos(std::pow(0.5, 1.0 / ns)), 1.2);
        // L and V symmetric about the half vector, which is tilted by halfAngle.
        const double lAngle = halfAngle + 0.3, vAngle = halfAngle - 0.3;
        c.lightType = SD_LIGHT_DIRECTIONAL;
        c.lightDirection = -glm::dvec3(std::sin(lAngle), 0.0, std::cos(lAngle));
        c.V = glm::dvec3(std::sin(vAngle), 0.0, std::cos(vAngle));
        char name[32];
        std::snprintf(name, sizeof name, "ns = %g", ns);
        // S = x^ns with x = N.H rounded to float (absolute error ~6e-8 near 1):
        // dS/S = ns dx / x, so float's relative error grows as ns * 6e-8
        // (bound: 8x that). Past ns ~ 1e16 even double rounds 0.5^(1/ns) to 1:
        // the lobe is narrower than any precision resolves, H = N here, S = 1.
        const double bound = std::max(1e-5, ns < 1e16 ? ns * 6e-8 * 8.0 : 0.0);
        add(c, name,
            ns >= 1e16
                ? "a lobe narrower than double resolves: S = 1 exactly on the mirror "
                  "direction, finite"
                : "Blinn lobe 0.5 by construction (ns < 0.3: as near as the geometry allows)",
            E::Positive, bound);
    }
    // N.L at and around 0 (ambient 0, so the light term alone is seen).
    for (auto [cosine, name, expect] :
         {std::tuple(0.0, "N.L = 0", E::Zero), std::tuple(1e-8, "N.L = +1e-8", E::Positive),
          std::tuple(-1e-8, "N.L = -1e-8", E::Zero), std::tuple(1.0, "N.L = +1", E::Positive),
          std::tuple(-1.0, "N.L = -1", E::Zero)}) {
        // L from its cosine directly, so that N.L is exactly `cosine`.
        ModelCase c;
        c.lightType = SD_LIGHT_DIRECTIONAL;
        c.lightDirection = -glm::dvec3(std::sqrt(1.0 - cosine * cosine), 0.0, cosine);
        c.ambient = glm::dvec3(0.0);
        add(c, name,
            expect == E::Zero ? "no light and no highlight where N.L <= 0"
                              : "diffuse kd Id N.L; specular only with N.L > 0",
            expect, cosine == 1e-8 ? 1e-4 : 1e-5);
    }
    {
        ModelCase c = directionalAt(30);  // L at 30 deg, V = -L: Blinn's H is undefined
        c.V = -(-c.lightDirection);
        c.kd = glm::dvec3(0.0);
        c.ambient = glm::dvec3(0.0);
        add(c, "L = -V (Blinn)", "half vector undefined: no highlight", E::Zero, 1e-6);
    }
    // The light's distance.
    for (auto [d, name, behaviour] :
         {std::tuple(0.0, "light at the point (d = 0)",
                     "L taken as N; a = 1 / max(kc + kl d + kq d^2, 1e-12): finite"),
          std::tuple(1e-20, "d = 1e-20", "attenuation clamped at 1e12: finite"),
          std::tuple(1e20, "d = 1e20", "a = 1e-40: underflows to 0 in float, not NaN")}) {
        ModelCase c;
        c.lightType = SD_LIGHT_POINT;
        c.lightPosition = glm::dvec3(0.0, 0.0, d);
        c.ambient = glm::dvec3(0.0);
        add(c, name, behaviour, d > 1.0 ? E::Finite : E::Positive, 1e-5);
    }
    {
        ModelCase c;
        c.lightType = SD_LIGHT_POINT;
        c.diffuse = c.specular = glm::dvec3(1e30);
        add(c, "intensity 1e30", "large but representable in float", E::Positive, 1e-5);
        c.lightPosition = glm::dvec3(0.0, 0.0, 1e-20);
        add(c, "intensity 1e30 at d = 1e-20", "1e42 overflows float: finish() clamps both to 3e38",
            E::Positive, 1e-5);
        c.lightPosition = glm::dvec3(0.0, 0.0, 1.0);
        c.diffuse = c.specular = glm::dvec3(1.0);
        c.attenuation = glm::dvec3(0.0, 0.0, 1e-30);
        add(c, "attenuation (0, 0, 1e-30)", "a = 1e30: finite", E::Positive, 1e-5);
    }
    // Spot cones: the shaded point at angle `a` off the axis of a spot 1 unit above.
    auto spotAt = [](double cutoffDeg, double pointDeg) {
        ModelCase c;
        c.lightType = SD_LIGHT_SPOT;
        c.lightPosition = glm::dvec3(0.0, 0.0, 1.0);
        c.lightDirection = glm::dvec3(0.0, 0.0, -1.0);
        c.cosCutoff = std::cos(cutoffDeg * M_PI / 180.0);
        c.P = glm::dvec3(std::tan(pointDeg * M_PI / 180.0), 0.0, 0.0);
        c.ambient = glm::dvec3(0.0);
        return c;
    };
    add(spotAt(0, 0), "spot cutoff 0, on the axis", "only the axis itself is lit", E::Positive,
        1e-5);
    add(spotAt(0, 1), "spot cutoff 0, 1 deg off", "outside the cone: dark", E::Zero, 1e-6);
    add(spotAt(90, 89), "spot cutoff 90, 89 deg off", "a hemisphere: lit", E::Positive, 1e-4);
    {
        ModelCase c = spotAt(20, 10);
        c.falloff = SD_SPOT_SMOOTHSTEP;
        c.cosInner = c.cosCutoff;
        add(c, "spot inner = outer", "smoothstep undefined: a hard edge instead", E::Positive,
            1e-5);
    }
    // Denormals and unnormalised normals.
    {
        ModelCase c = directionalAt(20);
        c.kd = c.ks = glm::dvec3(1e-40);
        c.ka = glm::dvec3(1e-40);
        add(c, "denormal kd, ks, ka", "tiny values, flushed or kept: finite, never NaN", E::Finite,
            1e-5);
        ModelCase n = directionalAt(20);
        n.N = glm::dvec3(0.0, 0.0, 10.0);
        add(n, "unnormalised N (length 10)", "normalised before shading", E::Positive, 1e-5);
        n.N = glm::dvec3(0.0);
        add(n, "zero-length N", "no direction: +Z is used", E::Positive, 1e-5);
        n.N = glm::dvec3(0.0, 0.0, 1e-39);
        add(n, "denormal-length N", "below 1e-20: treated as zero-length", E::Positive, 1e-5);
    }
    return out;
}

std::vector<ModelCase> sceneCases(const Scene& scene) {
    std::vector<ModelCase> out;
    for (const Material& material : scene.materials) {
        for (std::size_t li = 0; li < scene.lights.size(); ++li) {
            const auto l = toShadingLight<f64::ShadingLight>(scene.lights[li]);
            ModelCase base;
            base.lightType = l.type;
            base.lightPosition = l.position;
            base.lightDirection = l.direction;
            base.diffuse = l.diffuse;
            base.specular = l.specular;
            base.attenuation = l.attenuation;
            base.falloff = l.falloff;
            base.cosCutoff = l.cosCutoff;
            base.cosInner = l.cosInner;
            base.exponent = l.exponent;
            base.reflection = reflectionId(scene.render.reflection);
            base.ambient = glm::dvec3(scene.ambient);
            base.ka = glm::dvec3(material.ka);
            base.kd = glm::dvec3(material.kd);
            base.ks = glm::dvec3(material.ks);
            base.ns = material.ns;
            base.illum = material.illum;
            const std::string who = material.name + " / light " + std::to_string(li);
            // Shaded point straight under (or facing) the light at distance 1.
            glm::dvec3 toLight = base.lightType == SD_LIGHT_DIRECTIONAL ? -base.lightDirection
                                                                        : glm::dvec3(0.0, 0.0, 1.0);
            if (base.lightType != SD_LIGHT_DIRECTIONAL) {
                base.P = base.lightPosition - toLight;
                if (base.lightType == SD_LIGHT_SPOT)
                    base.P = base.lightPosition + base.lightDirection;
                toLight = glm::normalize(base.lightPosition - base.P);
            }
            base.N = toLight;
            base.V = toLight;
            ModelCase c = base;
            c.name = who + ": facing, d = 1";
            c.behaviour = "nominal";
            out.push_back(c);
            // Grazing: N turned until N.L = 1e-8.
            c = base;
            const glm::dvec3 side = glm::normalize(glm::cross(
                toLight, std::abs(toLight.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
            c.N = glm::normalize(side + 1e-8 * toLight);
            c.name = who + ": grazing, N.L = 1e-8";
            c.behaviour = "a vanishing diffuse term, no highlight blow-up";
            c.floatBound = 1e-3;
            out.push_back(c);
            if (base.lightType != SD_LIGHT_DIRECTIONAL) {
                c = base;
                c.P = base.lightPosition - 1e-20 * toLight;
                c.name = who + ": light at d = 1e-20";
                c.behaviour = "attenuation clamped: finite";
                out.push_back(c);
            }
        }
    }
    return out;
}

}  // namespace shadediff::shading
