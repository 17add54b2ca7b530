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
    c.light.type = SD_LIGHT_DIRECTIONAL;
    const double r = deg * M_PI / 180.0;
    c.light.direction = -glm::dvec3(std::sin(r), 0.0, std::cos(r));
    return c;
}

// The unit vector whose cosine with N = +Z is exactly `cosine`, at azimuth
// `azimuthDeg` about N (0: towards +X).
glm::dvec3 fromCosine(double cosine, double azimuthDeg) {
    const double s = std::sqrt(std::max(0.0, 1.0 - cosine * cosine));
    const double a = azimuthDeg * M_PI / 180.0;
    return {s * std::cos(a), s * std::sin(a), cosine};
}

// A case of reflection model `reflection` with a directional light from L
// (unit, towards the light) and the viewer along V, no ambient light.
ModelCase reflectionCase(int reflection, glm::dvec3 L, glm::dvec3 V) {
    ModelCase c;
    c.reflection = reflection;
    c.light.type = SD_LIGHT_DIRECTIONAL;
    c.light.direction = -L;
    c.V = V;
    c.ambient = glm::dvec3(0.0);
    return c;
}

// Cook-Torrance and Oren-Nayar at their extremes (docs/design.md, "The shading
// model"): roughness at both ends, N.V -> 0, VH -> 0, grazing L and V, theta
// = 90 deg, L = V, L = N. `add` is extremeCases()'s. N is +Z throughout, so
// every N.X is the rounded input's own z: the cosines 1e-8 below are exact
// to float's relative precision. (For an N off the axes a dot product of
// unit vectors carries an absolute error of ~6e-8, and a cosine of 1e-8 has
// no precision-independent value.)
//
// The float-vs-double bounds: each result is a chain of a few dozen float
// operations on values near 1 (~6e-8 each) with no cancellation that the
// model does not avoid by construction (sines from cross products, NL tan b
// as sin b (NL / cos b), G / (4 NV) with NV cancelling): measured 2e-8 ..
// 6e-7 on every case below; the bound 1e-5 leaves 20x, as the cases above.
// The one case with an amplified error says why.
template <typename Add>
void addReflectionCases(Add&& add) {
    const int ct = SD_REFLECTION_COOK_TORRANCE, on = SD_REFLECTION_OREN_NAYAR;
    const glm::dvec3 N(0, 0, 1);
    const double deg = M_PI / 180.0;
    // Cook-Torrance's specular alone (kd 0): ks 0.4, Is 1.
    auto specular = [&](glm::dvec3 L, glm::dvec3 V, double roughness) {
        ModelCase c = reflectionCase(ct, L, V);
        c.material.kd = glm::dvec3(0.0);
        c.material.roughness = roughness;
        return c;
    };
    // Oren-Nayar's diffuse alone (ks 0): kd 0.6, Id 1.
    auto diffuse = [&](glm::dvec3 L, glm::dvec3 V, double roughness) {
        ModelCase c = reflectionCase(on, L, V);
        c.material.ks = glm::dvec3(0.0);
        c.material.roughness = roughness;
        return c;
    };
    // Roughness near 0, shaded as SD_MIN_ROUGHNESS = 1e-3. Head-on (N = L =
    // V): D = 1 / (pi r^2), F = ks, G = 1: 0.4 / (4 pi 1e-6) = 3.2e4.
    add(specular(N, N, 1e-6), "cook-torrance r = 1e-6, head-on",
        "r below 1e-3 shaded as 1e-3: the spike's peak D = 1/(pi r^2) = 3.2e5, finite", E::Positive,
        1e-5);
    // One degree off the spike (H 1 deg from N): tan^2 / r^2 = 305 > 80.
    add(specular(N, fromCosine(std::cos(2.0 * deg), 0.0), 1e-6),
        "cook-torrance r = 1e-6, 1 deg off", "D = exp(-305) / ...: below exp(-80), taken as 0",
        E::Zero, 1e-6);
    {
        // Half the narrowest lobe's peak: exp(-tan^2 t / r^2) = 1/2 at tan t =
        // r sqrt(ln 2) = 8.3e-4, t the angle of H from N; L and V symmetric
        // about H, 30 deg apart. Float places H to ~6e-8 (a rounded unit
        // vector), so sin t = |N x H| is good to 6e-8 / 8.3e-4 = 7e-5 and D,
        // exp(-sin^2 / (r^2 NH^2)), to |x| 2 (7e-5) = 1e-4 (x = -ln 2).
        // Measured 2.3e-7 (H in the XZ plane rounds kindly); bound 2e-4.
        const double r = 1e-3, t = std::atan(r * std::sqrt(std::log(2.0)));
        const double l = t + 15.0 * deg, v = t - 15.0 * deg;
        add(specular(glm::dvec3(std::sin(l), 0, std::cos(l)),
                     glm::dvec3(std::sin(v), 0, std::cos(v)), r),
            "cook-torrance r = 1e-3, half peak",
            "the narrowest lobe, resolved: D = 1/(2 pi r^2 NH^4)", E::Positive, 2e-4);
    }
    add(specular(fromCosine(std::cos(40.0 * deg), 0.0), N, 1.0), "cook-torrance r = 1",
        "the broadest lobe: finite, smooth", E::Positive, 1e-5);
    // N.V -> 0 with L at 45 deg: G = 2 NH NV / VH cancels the 1/(4 NV).
    for (auto [nv, name, expect] : {std::tuple(1e-8, "cook-torrance N.V = 1e-8", E::Positive),
                                    std::tuple(0.0, "cook-torrance N.V = 0", E::Zero),
                                    std::tuple(-1e-8, "cook-torrance N.V = -1e-8", E::Zero)}) {
        add(specular(fromCosine(std::sqrt(0.5), 180.0), fromCosine(nv, 0.0), 0.3), name,
            expect == E::Zero ? "no specular where N.V <= 0"
                              : "G / (4 NV) tends to NH / (2 VH): finite as NV -> 0",
            expect, 1e-5);
    }
    // VH -> 0: L and V both 1e-8 above the horizon, mirrored: H = N, VH =
    // 1e-8, G = 1, D = 1 / (pi r^2): D F / (4 NV) = 8.8e7.
    add(specular(fromCosine(1e-8, 180.0), fromCosine(1e-8, 0.0), 0.3), "cook-torrance VH = 1e-8",
        "G = 1, F -> 1, 1/(4 NV): the grazing mirror peak (8.8e7), large and finite", E::Positive,
        1e-5);
    // Grazing L (N.L = 1e-8), viewer along N: kd Id NL = 6e-9 and G = 2 NH NL
    // / VH ~ 3e-8 (below relativeError's 1e-6 floor: compared absolutely).
    add(reflectionCase(ct, fromCosine(1e-8, 0.0), N), "cook-torrance N.L = 1e-8",
        "diffuse and specular vanish with N.L", E::Positive, 1e-5);
    // Grazing L and V at the same azimuth: L = V = H, NH = 1e-8.
    add(specular(fromCosine(1e-8, 0.0), fromCosine(1e-8, 0.0), 0.3), "cook-torrance L = V grazing",
        "NH = 1e-8: D below exp(-80), taken as 0", E::Zero, 1e-6);
    add(specular(fromCosine(std::cos(20.0 * deg), 0.0), fromCosine(std::cos(20.0 * deg), 0.0), 0.3),
        "cook-torrance L = V (20 deg)", "H = L = V: VH = 1, F = ks, G = 1", E::Positive, 1e-5);
    add(specular(N, fromCosine(0.5, 0.0), 0.3), "cook-torrance L = N (V 60 deg)",
        "NL = 1: H 30 deg off N, G = min(1, 2 NH NV / VH)", E::Positive, 1e-5);

    // Oren-Nayar. theta = 90 deg: L and V at the same azimuth, both 1e-8
    // above the horizon: cos dphi = 1, sin a = sin b = 1, NL tan b -> 1, so
    // the term tends to kd Id B (B = 0.225 at sigma = 0.3: 0.135), not to 0.
    add(diffuse(fromCosine(1e-8, 0.0), fromCosine(1e-8, 0.0), 0.3), "oren-nayar theta = 90 deg",
        "NL tan b -> sin b: the retro-reflective rim tends to kd Id B, finite", E::Positive, 1e-5);
    add(diffuse(fromCosine(1e-8, 0.0), N, 0.3), "oren-nayar N.L = 1e-8",
        "V along N: b = 0, A times Lambert, vanishing", E::Positive, 1e-5);
    add(diffuse(fromCosine(0.0, 0.0), N, 0.3), "oren-nayar N.L = 0", "no light where N.L <= 0",
        E::Zero, 1e-6);
    add(diffuse(fromCosine(std::sqrt(0.5), 0.0), fromCosine(1e-8, 180.0), 0.3),
        "oren-nayar V grazing, opposite", "cos dphi < 0: A times Lambert", E::Positive, 1e-5);
    add(diffuse(fromCosine(std::sqrt(0.5), 0.0), fromCosine(-1e-8, 0.0), 0.3),
        "oren-nayar N.V = -1e-8", "thr just past 90 deg: finite", E::Positive, 1e-5);
    add(diffuse(fromCosine(std::sqrt(0.5), 30.0), fromCosine(std::sqrt(0.5), 30.0), 1.0),
        "oren-nayar L = V (45 deg), r = 1", "cos dphi = 1, a = b: NL (A + B sin a tan a)",
        E::Positive, 1e-5);
    add(diffuse(N, fromCosine(0.5, 0.0), 1.0), "oren-nayar L = N, r = 1",
        "thi = 0: b = 0, A times Lambert", E::Positive, 1e-5);
    add(diffuse(fromCosine(0.5, 0.0), fromCosine(0.5, 0.0), 1e-6), "oren-nayar r = 1e-6",
        "sigma -> 0: Lambert (A = 1, B = 0)", E::Positive, 1e-5);
}

}  // namespace

f64::ShadingMaterial ModelCase::defaultCaseMaterial() {
    f64::ShadingMaterial m;
    m.ka = glm::dvec3(0.2);
    m.kd = glm::dvec3(0.6);
    m.ks = glm::dvec3(0.4);
    m.ns = 32.0;
    m.illum = 2;
    m.roughness = 0.3;
    return m;
}

f64::ShadingLight ModelCase::defaultCaseLight() {
    f64::ShadingLight l;
    l.type = SD_LIGHT_POINT;
    l.position = glm::dvec3(0, 0, 1);
    l.direction = glm::dvec3(0, 0, -1);
    l.diffuse = l.specular = glm::dvec3(1.0);
    l.attenuation = glm::dvec3(0, 0, 1);
    l.falloff = SD_SPOT_HARD;
    l.cosCutoff = 0.5;
    l.cosInner = 1.0;
    l.exponent = 0.0;
    return l;
}

glm::dvec3 evaluateDouble(const ModelCase& c) {
    const f64::ShadingLights lights{c.ambient, c.reflection, 1, &c.light};
    const glm::dvec3 N = f64::safeNormalize(c.N, glm::dvec3(0, 0, 1));
    return f64::shadeSurface(c.P, N, c.V, c.material, lights);
}

glm::vec3 evaluateFloat(const ModelCase& c) {
    const f32::ShadingLight light = toFloat(c.light);
    const f32::ShadingLights lights{glm::vec3(c.ambient), c.reflection, 1, &light};
    const glm::vec3 N = f32::safeNormalize(glm::vec3(c.N), glm::vec3(0, 0, 1));
    return f32::shadeSurface(glm::vec3(c.P), N, glm::vec3(c.V), toFloat(c.material), lights);
}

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
    {
        // (This case once kept the default ns = 32 under its name "ns = 0".)
        ModelCase c = directionalAt(40);
        c.material.ns = 0.0;
        add(c, "ns = 0", "S = 1 wherever N.L > 0 (0^0 taken as 1)", E::Positive, 1e-6);
    }
    for (double ns : {1e-6, 1.0, 128.0, 1e4, 1e6, 1e30}) {
        ModelCase c;
        c.material.ns = ns;
        c.material.kd = glm::dvec3(0.0);
        c.ambient = glm::dvec3(0.0);
        // (Clamped to 1.2 rad so that L stays above the horizon: for ns below
        // about 0.68 a lobe of 0.5 needs L beyond it; there S stays above 0.5.)
        const double lobeAngle = std::acos(std::pow(0.5, 1.0 / ns));
        const double halfAngle = std::min(lobeAngle, 1.2);
        // L and V symmetric about the half vector, which is tilted by halfAngle.
        const double lAngle = halfAngle + 0.3, vAngle = halfAngle - 0.3;
        c.light.type = SD_LIGHT_DIRECTIONAL;
        c.light.direction = -glm::dvec3(std::sin(lAngle), 0.0, std::cos(lAngle));
        c.V = glm::dvec3(std::sin(vAngle), 0.0, std::cos(vAngle));
        char name[32];
        std::snprintf(name, sizeof name, "ns = %g", ns);
        // S = x^ns with x = N.H rounded to float (absolute error ~6e-8 near 1):
        // dS/S = ns dx / x, so float's relative error grows as ns * 6e-8
        // (bound: 8x that). Past ns ~ 1e16 even double rounds 0.5^(1/ns) to 1:
        // the lobe is narrower than any precision resolves, H = N here, S = 1.
        const double bound = std::max(1e-5, ns < 1e16 ? ns * 6e-8 * 8.0 : 0.0);
        const char* behaviour =
            ns >= 1e16        ? "a lobe narrower than double resolves: S = 1 exactly on the mirror "
                                "direction, finite"
            : lobeAngle > 1.2 ? "a lobe this wide never falls to 0.5 above the horizon: S > 0.5"
            : ns > 1e3        ? "Blinn lobe 0.5 by construction; float's error grows as ns x 6e-8"
                              : "Blinn lobe 0.5 by construction";
        add(c, name, behaviour, E::Positive, bound);
    }
    // N.L at and around 0 (ambient 0, so the light term alone is seen).
    for (auto [cosine, name, expect] :
         {std::tuple(0.0, "N.L = 0", E::Zero), std::tuple(1e-8, "N.L = +1e-8", E::Positive),
          std::tuple(-1e-8, "N.L = -1e-8", E::Zero), std::tuple(1.0, "N.L = +1", E::Positive),
          std::tuple(-1.0, "N.L = -1", E::Zero)}) {
        // L from its cosine directly, so that N.L is exactly `cosine`.
        ModelCase c;
        c.light.type = SD_LIGHT_DIRECTIONAL;
        c.light.direction = -glm::dvec3(std::sqrt(1.0 - cosine * cosine), 0.0, cosine);
        c.ambient = glm::dvec3(0.0);
        add(c, name,
            expect == E::Zero ? "no light and no highlight where N.L <= 0"
                              : "diffuse kd Id N.L; specular only with N.L > 0",
            expect, cosine == 1e-8 ? 1e-4 : 1e-5);
    }
    {
        ModelCase c = directionalAt(30);  // L at 30 deg, V = -L: Blinn's H is undefined
        c.V = -(-c.light.direction);
        c.material.kd = glm::dvec3(0.0);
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
        c.light.type = SD_LIGHT_POINT;
        c.light.position = glm::dvec3(0.0, 0.0, d);
        c.ambient = glm::dvec3(0.0);
        add(c, name, behaviour, d > 1.0 ? E::Finite : E::Positive, 1e-5);
    }
    {
        ModelCase c;
        c.light.type = SD_LIGHT_POINT;
        c.light.diffuse = c.light.specular = glm::dvec3(1e30);
        add(c, "intensity 1e30", "large but representable in float", E::Positive, 1e-5);
        c.light.position = glm::dvec3(0.0, 0.0, 1e-20);
        add(c, "intensity 1e30 at d = 1e-20", "1e42 overflows float: finish() clamps both to 3e38",
            E::Positive, 1e-5);
        c.light.position = glm::dvec3(0.0, 0.0, 1.0);
        c.light.diffuse = c.light.specular = glm::dvec3(1.0);
        c.light.attenuation = glm::dvec3(0.0, 0.0, 1e-30);
        add(c, "attenuation (0, 0, 1e-30)", "a = 1e30: finite", E::Positive, 1e-5);
    }
    // Spot cones: the shaded point at angle `a` off the axis of a spot 1 unit above.
    auto spotAt = [](double cutoffDeg, double pointDeg) {
        ModelCase c;
        c.light.type = SD_LIGHT_SPOT;
        c.light.position = glm::dvec3(0.0, 0.0, 1.0);
        c.light.direction = glm::dvec3(0.0, 0.0, -1.0);
        c.light.cosCutoff = std::cos(cutoffDeg * M_PI / 180.0);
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
        c.light.falloff = SD_SPOT_SMOOTHSTEP;
        c.light.cosInner = c.light.cosCutoff;
        add(c, "spot inner = outer", "smoothstep undefined: a hard edge instead", E::Positive,
            1e-5);
    }
    // Denormals and unnormalised normals.
    {
        ModelCase c = directionalAt(20);
        c.material.kd = c.material.ks = glm::dvec3(1e-40);
        c.material.ka = glm::dvec3(1e-40);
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
    addReflectionCases(add);
    return out;
}

std::vector<ModelCase> sceneCases(const Scene& scene) {
    std::vector<ModelCase> out;
    for (const Material& material : scene.materials) {
        for (std::size_t li = 0; li < scene.lights.size(); ++li) {
            ModelCase base;
            base.light = toShadingLight<f64::ShadingLight>(scene.lights[li]);
            base.material = toShadingMaterial<f64::ShadingMaterial>(material);
            base.reflection = reflectionId(scene.render.reflection);
            base.ambient = glm::dvec3(scene.ambient);
            const std::string who = material.name + " / light " + std::to_string(li);
            // Shaded point straight under (or facing) the light at distance 1.
            glm::dvec3 toLight = base.light.type == SD_LIGHT_DIRECTIONAL
                                     ? -base.light.direction
                                     : glm::dvec3(0.0, 0.0, 1.0);
            if (base.light.type != SD_LIGHT_DIRECTIONAL) {
                base.P = base.light.position - toLight;
                if (base.light.type == SD_LIGHT_SPOT)
                    base.P = base.light.position + base.light.direction;
                toLight = glm::normalize(base.light.position - base.P);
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
            if (base.light.type != SD_LIGHT_DIRECTIONAL) {
                c = base;
                c.P = base.light.position - 1e-20 * toLight;
                c.name = who + ": light at d = 1e-20";
                c.behaviour = "attenuation clamped: finite";
                out.push_back(c);
            }
        }
    }
    return out;
}

}  // namespace shadediff::shading
