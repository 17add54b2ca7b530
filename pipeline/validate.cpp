#include "pipeline/validate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "compare/flip.h"
#include "pipeline/bindings.h"
#include "src/load/scene_loader.h"
#include "src/util/embedded.h"
#include "src/util/error.h"

namespace shadediff {
namespace validate_files {
extern const EmbeddedFile kFiles[];
extern const std::size_t kFileCount;
}  // namespace validate_files

namespace pipeline {
namespace {

std::string embedded(std::string_view path) {
    return embeddedText({validate_files::kFiles, validate_files::kFileCount}, path, "validate");
}

// The diagnosis shader's switches (diagnosis.glsl: bit `bit` of sdx_bugs),
// each with the catalogue id it stands for and what it does, in words.
struct Variant {
    int bit;
    Finding finding;
    const char* what;
};
constexpr Variant kVariants[] = {
    {0, Finding::UnnormalisedNormal, "N = sd_normal, not normalised"},
    {1, Finding::UnclampedDiffuse, "diffuse kd Id (N.L) without max(N.L, 0)"},
    {2, Finding::SpecularNotGated, "specular added where N.L <= 0"},
    {3, Finding::BlinnPhongSwapped, "the other specular lobe (Phong <-> Blinn-Phong)"},
    {4, Finding::BlinnPhongSwapped, "the other lobe, with the exponent converted (4n)"},
    {5, Finding::BlinnPhongSwapped, "the other lobe, with the exponent converted the wrong way"},
    {6, Finding::BlinnPhongSwapped, "the right lobe with exponent 4n"},
    {7, Finding::BlinnPhongSwapped, "the right lobe with exponent n/4"},
    {8, Finding::ReflectSign, "R = reflect(L, N) instead of reflect(-L, N)"},
    {9, Finding::ViewVector, "V = normalize(-P) in world space: the eye taken at the origin"},
    {10, Finding::ViewVector, "V = eye - P, not normalised"},
    {11, Finding::ViewVector, "V = normalize(P - eye): pointing away from the eye"},
    {12, Finding::NoAttenuation, "a = 1: no distance attenuation"},
    {13, Finding::AttenuationForm, "kq d instead of kq d^2"},
    {14, Finding::AttenuationForm, "kc and kq swapped: kq + kl d + kc d^2"},
    {15, Finding::AttenuationForm, "d taken as the squared distance"},
    {16, Finding::SpotCutoffUnits, "the cone test inverted (lit outside, dark inside)"},
    {17, Finding::SpotCutoffUnits, "the angle in radians compared with cos_cutoff"},
    {18, Finding::SpotCutoffUnits, "the angle in degrees compared with cos_cutoff"},
    {19, Finding::DirectionalSign, "L = direction instead of -direction"},
    {20, Finding::AmbientMissing, "no ka Ia term"},
    {21, Finding::DoubleGamma, "sd_colour = pow(c, 1/2.2)"},
    {22, Finding::DoubleGamma, "sd_colour sRGB-encoded"},
    {23, Finding::TextureNotApplied, "kd not multiplied by the texel"},
    {24, Finding::NormalMatrix,
     "N = mat3(model) * normal (or mat3(model_view)): not the inverse transpose"},
    {25, Finding::NormalNotTransformed, "the object-space normal lit as a world-space one"},
    {26, Finding::NormalNotTransformed, "the object-space normal lit as a view-space one"},
    {27, Finding::SpaceMismatch,
     "lights in view space (view * position), the point and normal in world space"},
    {28, Finding::SpaceMismatch,
     "the point and normal in view space, the lights and the eye in world coordinates"},
    {29, Finding::SpaceMismatch,
     "the point and normal in view space (eye at the origin), the lights in world coordinates"},
    {30, Finding::SpaceMismatch,
     "the point, normal and lights in view space, the eye (viewPos) in world coordinates"},
};

const Variant& variantOf(std::uint32_t bit) {
    for (const Variant& v : kVariants)
        if (bit == (1u << v.bit)) return v;
    return kVariants[0];
}

// The probe scenes: one part of the model each, 64 x 64 by default, one
// camera, no ambient light unless the probe is about it.
struct ProbeSpec {
    const char* name;
    const char* description;
    const char* json;  // ambient, lights, materials, objects (the scene file's keys)
    // The scene file's "camera"; nullptr: at (0, 0, 4) looking at the origin.
    const char* camera = nullptr;
};

#define SD_SPHERE(material) \
    R"({"type": "sphere", "radius": 1, "segments": 12, "rings": 6, "material": ")" material R"("})"
#define SD_WALL(material, rotate)                                                        \
    R"({"type": "plane", "size": [3.2, 3.2], "subdivisions": 8, "material": ")" material \
    R"(", "transform": {"rotate_deg": [)" rotate R"(, 0, 0]}})"

constexpr ProbeSpec kProbes[] = {
    {"ambient", "ambient light only: ka Ia",
     R"("ambient": [0.4, 0.4, 0.4], "lights": [],
        "materials": {"m": {"ka": [0.9, 0.6, 0.3], "kd": [0.5, 0.5, 0.5], "ks": [0.5, 0.5, 0.5]}},
        "objects": [)" SD_SPHERE("m") "]"},
    {"diffuse", "one point light, diffuse only (ks = 0): Lambert's N.L, attenuation 1/d^2",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [2, 2, 3], "intensity": 14}],
        "materials": {"m": {"kd": [0.8, 0.7, 0.6], "ks": [0, 0, 0]}},
        "objects": [)" SD_SPHERE("m") "]"},
    {"specular", "one point light, specular only (kd = 0), ns 32, the model --reflection names",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [1.5, 1.5, 3], "intensity": 14}],
        "materials": {"m": {"kd": [0, 0, 0], "ks": [0.9, 0.9, 0.9], "ns": 32}},
        "objects": [)" SD_SPHERE("m") "]"},
    {"specular-high-ns", "specular only with a tight lobe, ns 200",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [1.5, 1.5, 3], "intensity": 14}],
        "materials": {"m": {"kd": [0, 0, 0], "ks": [0.9, 0.9, 0.9], "ns": 200}},
        "objects": [)" SD_SPHERE("m") "]"},
    {"specular-low-ns", "diffuse and a broad specular lobe, ns 2",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [1.5, 1.5, 3], "intensity": 14}],
        "materials": {"m": {"kd": [0.3, 0.3, 0.3], "ks": [0.6, 0.6, 0.6], "ns": 2}},
        "objects": [)" SD_SPHERE("m") "]"},
    {"attenuation",
     "three spheres, centres 1.8, 3.0 and 4.5 units from a point light, (kc, kl, kq) = (0.2, 0.3, "
     "0.15)",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [-2.2, 0.8, 1.8], "intensity": 5,
                    "attenuation": [0.2, 0.3, 0.15]}],
        "materials": {"m": {"kd": [0.8, 0.8, 0.8], "ks": [0.3, 0.3, 0.3], "ns": 16}},
        "objects": [
          {"type": "sphere", "center": [-1, 0, 0.8], "radius": 0.4, "segments": 12, "rings": 6, "material": "m"},
          {"type": "sphere", "center": [0, 0, 0], "radius": 0.4, "segments": 12, "rings": 6, "material": "m"},
          {"type": "sphere", "center": [1, 0, -1.2], "radius": 0.4, "segments": 12, "rings": 6, "material": "m"}])"},
    {"spot-hard", "a spot light on a wall, hard cone edge at 20 degrees",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "spot", "position": [0.2, 0.1, 3], "direction": [0, 0, -1],
                    "cutoff_deg": 20, "intensity": 9}],
        "materials": {"m": {"kd": [0.8, 0.8, 0.8], "ks": [0.2, 0.2, 0.2], "ns": 16}},
        "objects": [)" SD_WALL("m", "90") "]"},
    {"spot-smooth", "a spot light on a wall, smoothstep edge from 14 to 24 degrees",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "spot", "position": [0.2, 0.1, 3], "direction": [0, 0, -1],
                    "cutoff_deg": 24, "inner_deg": 14, "intensity": 9}],
        "materials": {"m": {"kd": [0.8, 0.8, 0.8], "ks": [0.2, 0.2, 0.2], "ns": 16}},
        "objects": [)" SD_WALL("m", "90") "]"},
    {"spot-exponent", "a spot light on a wall, (cos theta)^20 inside a 26 degree cone",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "spot", "position": [0.2, 0.1, 3], "direction": [0, 0, -1],
                    "cutoff_deg": 26, "exponent": 20, "intensity": 9}],
        "materials": {"m": {"kd": [0.8, 0.8, 0.8], "ks": [0.2, 0.2, 0.2], "ns": 16}},
        "objects": [)" SD_WALL("m", "90") "]"},
    {"directional", "one directional light from the upper left, behind the viewer",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "directional", "direction": [0.6, -0.5, -0.62], "intensity": 1}],
        "materials": {"m": {"kd": [0.7, 0.7, 0.7], "ks": [0.4, 0.4, 0.4], "ns": 24}},
        "objects": [)" SD_SPHERE("m") "]"},
    {"back-faces", "a wall seen from behind, lit from the viewer's side: two-sided lighting",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [0.8, 0.6, 2.5], "intensity": 7}],
        "materials": {"m": {"kd": [0.8, 0.6, 0.4], "ks": [0.4, 0.4, 0.4], "ns": 16}},
        "objects": [)" SD_WALL("m", "-90") "]"},
    {"grazing", "a sphere lit from behind and to the side: the terminator, N.L < 0 beyond it",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [3, 0.5, -1.5], "intensity": 14}],
        "materials": {"m": {"kd": [0.7, 0.7, 0.7], "ks": [0.6, 0.6, 0.6], "ns": 6}},
        "objects": [)" SD_SPHERE("m") "]"},
    {"textured", "kd times a checker texture (map_kd), ka = ks = 0",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "point", "position": [1, 1.5, 3], "intensity": 14}],
        "materials": {"m": {"ka": [0, 0, 0], "kd": [1, 1, 1], "ks": [0, 0, 0],
                            "map_kd": "models/checker.png"}},
        "objects": [)" SD_WALL("m", "90") "]"},
    // Object space and matrices: what the sd_* interface cannot get wrong
    // (it is given world-space positions and normals) and a lab program can.
    {"transformed",
     "an ellipsoid (sphere scaled 1.5, 0.6, 1, rotated, moved), a turned camera away from the "
     "origin, one point light: normal matrix and spaces",
     R"("ambient": [0.1, 0.1, 0.1],
        "lights": [{"type": "point", "position": [2.5, 3, 1.5], "intensity": 22}],
        "materials": {"m": {"ka": [0.5, 0.5, 0.5], "kd": [0.7, 0.6, 0.5], "ks": [0.5, 0.5, 0.5], "ns": 24}},
        "objects": [{"type": "sphere", "radius": 1, "segments": 16, "rings": 8, "material": "m",
                     "transform": {"translate": [0.6, -0.4, 0.3], "rotate_deg": [35, 50, 20],
                                   "scale": [1.5, 0.6, 1]}}])",
     R"({"position": [3.5, 2.8, 4.5], "target": [0.6, -0.4, 0.3], "up": [0.2, 1, 0],
         "fov_y_deg": 40, "near": 0.1, "far": 50})"},
    {"transformed-directional",
     "an ellipsoid (scaled 0.7, 1.4, 1.1, rotated, moved) under a directional light, a turned "
     "camera: the light's direction and the normal matrix",
     R"("ambient": [0, 0, 0],
        "lights": [{"type": "directional", "direction": [-0.5, -0.6, -0.62], "intensity": 1}],
        "materials": {"m": {"kd": [0.7, 0.7, 0.7], "ks": [0.5, 0.5, 0.5], "ns": 16}},
        "objects": [{"type": "sphere", "radius": 1, "segments": 16, "rings": 8, "material": "m",
                     "transform": {"translate": [-0.5, 0.3, -0.4], "rotate_deg": [-20, 30, 60],
                                   "scale": [0.7, 1.4, 1.1]}}])",
     R"({"position": [-3, 2, 4.5], "target": [-0.5, 0.3, -0.4], "up": [0, 1, 0.3],
         "fov_y_deg": 45, "near": 0.1, "far": 50})"},
};
#undef SD_SPHERE
#undef SD_WALL

Scene probeScene(const ProbeSpec& p) {
    const std::string text =
        std::string(R"({"version": 1, "name": "probe-)") + p.name + R"(",
  "image": {"width": 64, "height": 64},
  "camera": )" +
        (p.camera ? std::string(p.camera)
                  : std::string(R"({"position": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0],
             "fov_y_deg": 40, "near": 0.1, "far": 50})")) +
        ",\n  " + p.json + "}";
    return loadSceneFromText(std::string("builtin:probe-") + p.name + ".json", text);
}

// Sums over the covered pixels of `ref`: the relative distance of a to b,
// normalised by the reference's RMS (so that distances of different images
// to the user's share one scale).
struct Coverage {
    std::vector<std::size_t> pixels;  // covered, finite in the test
    double referenceRms = 0;
};

Coverage coverage(const Frame& ref, const Frame& test) {
    Coverage c;
    double sum = 0;
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
        if (ref.objectId[i] == kNoHit) continue;
        const glm::vec4& t = test.rgba[i];
        if (!std::isfinite(t.r) || !std::isfinite(t.g) || !std::isfinite(t.b)) continue;
        c.pixels.push_back(i);
        for (int k = 0; k < 3; ++k) sum += double(ref.rgba[i][k]) * ref.rgba[i][k];
    }
    c.referenceRms = c.pixels.empty() ? 0 : std::sqrt(sum / (3.0 * c.pixels.size()));
    return c;
}

double distance(const Coverage& c, const Frame& a, const Frame& b) {
    if (c.pixels.empty()) return 0;
    double sum = 0;
    for (std::size_t i : c.pixels)
        for (int k = 0; k < 3; ++k) {
            const double d = double(a.rgba[i][k]) - b.rgba[i][k];
            sum += d * d;
        }
    return std::sqrt(sum / (3.0 * c.pixels.size())) / std::max(c.referenceRms, 1e-6);
}

// The RMS of `a` over the covered pixels (RGB), linear units.
double rms(const Coverage& c, const Frame& a) {
    if (c.pixels.empty()) return 0;
    double sum = 0;
    for (std::size_t i : c.pixels)
        for (int k = 0; k < 3; ++k) sum += double(a.rgba[i][k]) * a.rgba[i][k];
    return std::sqrt(sum / (3.0 * c.pixels.size()));
}

ProbeError measure(const Frame& ref, const Frame& test, const Coverage& c) {
    ProbeError e;
    for (std::size_t i = 0; i < ref.pixelCount(); ++i) {
        const glm::vec4& t = test.rgba[i];
        if (!std::isfinite(t.r) || !std::isfinite(t.g) || !std::isfinite(t.b)) ++e.nonFinite;
        if (ref.objectId[i] != kNoHit) ++e.covered;
    }
    for (std::size_t i : c.pixels)
        for (int k = 0; k < 3; ++k) e.peak = std::max(e.peak, double(ref.rgba[i][k]));
    std::uint64_t bad = 0;
    for (std::size_t i : c.pixels) {
        double worst = 0;
        for (int k = 0; k < 3; ++k)
            worst = std::max(worst, std::abs(double(test.rgba[i][k]) - ref.rgba[i][k]));
        e.maxAbsolute = std::max(e.maxAbsolute, worst);
        if (worst > kBadPixel * std::max(e.peak, 1e-6)) ++bad;
    }
    e.badFraction = e.covered ? double(bad) / double(e.covered) : 0;
    e.relative = distance(c, test, ref);
    if (e.covered > 0 && e.nonFinite == 0) {
        std::vector<std::uint8_t> mask(ref.pixelCount(), 0);
        for (std::size_t i = 0; i < ref.pixelCount(); ++i) mask[i] = ref.objectId[i] != kNoHit;
        compare::FlipOptions f;
        f.mask = mask;
        e.flipMean = compare::flipFrames(ref, test, f).stats.mean;
    }
    return e;
}

// The shading of the finite pixels is off (NaN and Inf aside).
bool shadingFails(const ProbeError& e) {
    return !(e.relative <= kFailRelative && e.badFraction <= kFailBadFraction);
}

raster::Options rasterOptions(const RenderSettings& settings, int width, int height,
                              raster::Backend backend) {
    raster::Options o;
    o.render = settings;
    o.render.msaa = 1;
    o.width = width;
    o.height = height;
    o.backend = backend;
    return o;
}

// The diagnosis shader as a user program for `mode`.
raster::UserProgram diagnosisProgram(Shading mode) {
    raster::UserProgram p;
    p.fragment = diagnosisShader();
    p.fragmentFile = "pipeline/diagnosis.glsl";
    if (mode == Shading::Gouraud) {
        p.vertex = diagnosisShader();
        p.vertexFile = p.fragmentFile;
        p.defines = "#define SDX_GOURAUD 1\n";
    }
    return p;
}

// Names the nearest variant (or pair) of the diagnosis shader for a failing
// probe; `explained` receives its image.
// The object-space mistakes: a program in the sd_* interface is given
// world-space positions, normals and lights, so it cannot make them.
bool objectSpaceFinding(Finding f) {
    return f == Finding::NormalMatrix || f == Finding::NormalNotTransformed ||
           f == Finding::SpaceMismatch;
}

Explanation diagnose(const Scene& scene, const RenderSettings& settings, int width, int height,
                     raster::Backend backend, const Frame& test, const Coverage& c, double before,
                     bool objectSpace, Frame& explained) {
    raster::Options o = rasterOptions(settings, width, height, backend);
    o.user = diagnosisProgram(settings.shading);
    o.aovs = false;  // colour only: coverage is the reference's
    raster::Rasterizer r(scene, o);
    struct Scored {
        std::uint32_t bugs;
        double after;
        Frame frame;
    };
    std::vector<Scored> singles;
    for (const Variant& v : kVariants) {
        if (!objectSpace && objectSpaceFinding(v.finding)) continue;
        r.setUniform("sdx_bugs", 1u << v.bit);
        Frame f = r.draw();
        singles.push_back({1u << v.bit, distance(c, f, test), std::move(f)});
    }
    // Ties (a variant that does not touch this probe equals the reference)
    // keep catalogue order.
    std::stable_sort(singles.begin(), singles.end(),
                     [](const Scored& a, const Scored& b) { return a.after < b.after; });
    Scored best = std::move(singles.front());
    if (best.after > kFailRelative) {
        // Two bugs at once: each of the four nearest variants with every
        // variant of another finding (a bug that alone is far, such as no
        // attenuation under a gamma-encoded output, is near in the pair).
        const std::size_t n = std::min<std::size_t>(4, singles.size());
        const double single = best.after;
        std::uint32_t tried = 0;  // the earlier first members: their pairs are done
        for (std::size_t i = 0; i < n; ++i) {
            const Variant& a = variantOf(singles[i].bugs);
            for (const Variant& b : kVariants) {
                if (b.finding == a.finding || (tried & (1u << b.bit))) continue;
                if (!objectSpace && objectSpaceFinding(b.finding)) continue;
                const std::uint32_t bugs = singles[i].bugs | (1u << b.bit);
                r.setUniform("sdx_bugs", bugs);
                Frame f = r.draw();
                const double after = distance(c, f, test);
                if (after < 0.5 * single && after < best.after) best = {bugs, after, std::move(f)};
            }
            tried |= singles[i].bugs;
        }
    }
    // Explained: most of the error is gone, and what is left is small beside
    // the images themselves (a variant that darkens the probe to almost
    // nothing is not near a black image in this sense).
    const double scale =
        std::max(rms(c, test), rms(c, best.frame)) / std::max(c.referenceRms, 1e-6);
    const bool near = scale < 1e-9 || best.after <= kExplainedFraction * scale;
    Explanation e;
    if (!(best.after <= kExplainedFraction * before) || !near) {
        e.findings = {Finding::Other};
        e.residual = before;
        return e;
    }
    for (const Variant& v : kVariants)
        if (best.bugs & (1u << v.bit)) {
            if (std::find(e.findings.begin(), e.findings.end(), v.finding) == e.findings.end())
                e.findings.push_back(v.finding);
            e.variants.push_back(std::string(toString(v.finding)) + ": " + v.what);
        }
    e.residual = best.after;
    if (e.findings.size() == 1)
        for (const Scored& s : singles) {
            const Variant& v = variantOf(s.bugs);
            if (s.bugs != best.bugs && s.after <= best.after + 1e-7 && v.finding != e.findings[0])
                e.ties.push_back({v.finding, std::string(toString(v.finding)) + ": " + v.what});
        }
    explained = std::move(best.frame);
    return e;
}

ProbeResult runProbe(const std::string& name, const std::string& description, const Scene& scene,
                     const RenderSettings& settings, int width, int height,
                     const ValidateOptions& options) {
    ProbeResult p;
    p.name = name;
    p.description = description;
    p.mode = settings.shading;
    const auto cached = options.references.find(name);
    if (cached != options.references.end() && cached->second.width == width &&
        cached->second.height == height && cached->second.hasIds())
        p.reference = cached->second;
    else
        p.reference =
            raster::render(scene, rasterOptions(settings, width, height, options.backend));
    if (options.bound) {
        p.test = raster::renderBoundProgram(scene, *options.bound, width, height, options.backend);
    } else {
        raster::Options user = rasterOptions(settings, width, height, options.backend);
        user.user = options.shader;
        p.test = raster::render(scene, user);
    }
    const Coverage c = coverage(p.reference, p.test);
    p.error = measure(p.reference, p.test, c);
    p.pass = p.error.nonFinite == 0 && !shadingFails(p.error);
    if (p.pass) return p;
    p.explanation.residual = p.error.relative;
    if (shadingFails(p.error)) {
        if (options.diagnose && !c.pixels.empty())
            p.explanation = diagnose(scene, settings, width, height, options.backend, p.test, c,
                                     p.error.relative, options.bound.has_value(), p.explained);
        else
            p.explanation.findings = {Finding::Other};
    }
    if (p.error.nonFinite > 0) p.explanation.findings.push_back(Finding::NonFinite);
    return p;
}

}  // namespace

const char* toString(Finding f) {
    switch (f) {
        case Finding::UnnormalisedNormal:
            return "unnormalised-normal";
        case Finding::UnclampedDiffuse:
            return "unclamped-diffuse";
        case Finding::SpecularNotGated:
            return "specular-not-gated";
        case Finding::BlinnPhongSwapped:
            return "blinn-phong-swapped";
        case Finding::ReflectSign:
            return "reflect-sign";
        case Finding::ViewVector:
            return "view-vector";
        case Finding::NoAttenuation:
            return "no-attenuation";
        case Finding::AttenuationForm:
            return "attenuation-form";
        case Finding::SpotCutoffUnits:
            return "spot-cutoff-units";
        case Finding::DirectionalSign:
            return "directional-sign";
        case Finding::AmbientMissing:
            return "ambient-missing";
        case Finding::DoubleGamma:
            return "double-gamma";
        case Finding::TextureNotApplied:
            return "texture-not-applied";
        case Finding::NormalMatrix:
            return "normal-matrix";
        case Finding::NormalNotTransformed:
            return "normal-not-transformed";
        case Finding::SpaceMismatch:
            return "space-mismatch";
        case Finding::NonFinite:
            return "non-finite";
        case Finding::Other:
            return "other";
    }
    return "other";
}

const char* findingAdvice(Finding f) {
    switch (f) {
        case Finding::UnnormalisedNormal:
            return "The interpolated normal is shorter than 1 between vertices: "
                   "normalize(sd_normal) before any dot product.";
        case Finding::UnclampedDiffuse:
            return "N.L is negative on the side away from the light: use max(dot(N, L), 0.0), "
                   "or skip the light when N.L <= 0.";
        case Finding::SpecularNotGated:
            return "A highlight appears where the light is behind the surface: add the specular "
                   "term only where N.L > 0.";
        case Finding::BlinnPhongSwapped:
            return "The specular lobe is the other model's, or its exponent is scaled: Phong is "
                   "max(R.V, 0)^ns with R = reflect(-L, N), Blinn-Phong max(N.H, 0)^ns with "
                   "H = normalize(L + V), both with the material's ns.";
        case Finding::ReflectSign:
            return "reflect(I, N) reflects an incident vector pointing at the surface: the "
                   "mirror direction of the light is reflect(-L, N).";
        case Finding::ViewVector:
            return "V must be the unit vector from the shaded point to the eye: "
                   "normalize(sd_eye - sd_position) (viewPos - FragPos) in world space; "
                   "normalize(-P) is right only in view space, where the eye is the origin.";
        case Finding::NoAttenuation:
            return "Point and spot lights fall off with distance: multiply by "
                   "1 / (kc + kl d + kq d^2) from sd_lights[i].attenuation.";
        case Finding::AttenuationForm:
            return "The attenuation is 1 / (kc + kl d + kq d^2) with attenuation = (kc, kl, kq) "
                   "and d = length(position - P), the distance itself.";
        case Finding::SpotCutoffUnits:
            return "cos_cutoff is already a cosine: compare it with cos(theta) = dot(-L, "
                   "direction); the point is inside the cone when cos(theta) >= cos_cutoff.";
        case Finding::DirectionalSign:
            return "A directional light's direction is where the light travels: the vector "
                   "towards the light is L = -direction.";
        case Finding::AmbientMissing:
            return "Add the ambient term ka * Ia (sd_material.ka * sd_ambient) once, outside "
                   "the loop over the lights.";
        case Finding::DoubleGamma:
            return "sd_colour is linear: shadediff encodes to sRGB for display; remove the "
                   "pow(c, 1/2.2) or sRGB encoding from the shader.";
        case Finding::TextureNotApplied:
            return "Multiply kd by texture(sd_texture, sd_uv).rgb where sd_has_texture is true.";
        case Finding::NormalMatrix:
            return "Normals do not transform like positions under a non-uniform scale: use the "
                   "normal matrix, transpose(inverse(mat3(model))) (or of model_view in view "
                   "space), not mat3(model).";
        case Finding::NormalNotTransformed:
            return "The vertex normal is in object space: transform it by the normal matrix "
                   "before lighting, into the space the lights and the eye are in.";
        case Finding::SpaceMismatch:
            return "Every vector of the lighting must be in one space: the point, the normal, "
                   "the light and the eye all in world space (model, viewPos) or all in view "
                   "space (view * model, view * lightPos, the eye at the origin).";
        case Finding::NonFinite:
            return "sd_colour is NaN or infinite at some pixels (cyan in the heatmap): look for "
                   "pow of a negative base (pow(dot(R, V), ns) without max), a division by "
                   "zero, normalize of a zero vector, sqrt or log of a negative number.";
        case Finding::Other:
            return "No catalogued mistake explains this probe: compare the images and the "
                   "probe's description with your code.";
    }
    return "";
}

std::vector<std::string> probeNames() {
    std::vector<std::string> names = {"scene"};
    for (const ProbeSpec& p : kProbes) names.push_back(p.name);
    return names;
}

const std::string& shaderTemplate(bool gouraud, bool vertex) {
    static const std::string fragment = embedded("shaders/template.frag");
    static const std::string gouraudVertex = embedded("shaders/template_gouraud.vert");
    static const std::string gouraudFragment = embedded("shaders/template_gouraud.frag");
    if (!gouraud) return fragment;
    return vertex ? gouraudVertex : gouraudFragment;
}

const std::string& diagnosisShader() {
    static const std::string text = embedded("diagnosis.glsl");
    return text;
}

Frame renderUserProgram(const Scene& scene, const raster::UserProgram& program,
                        const RenderSettings& settings, int width, int height,
                        raster::Backend backend, std::uint32_t bugs) {
    raster::Options o = rasterOptions(settings, width, height, backend);
    o.user = program;
    raster::Rasterizer r(scene, o);
    r.setUniform("sdx_bugs", bugs);
    return r.draw();
}

namespace {

Shading modeOf(const ValidateOptions& options) {
    if (options.bound) return options.boundShading;
    return options.shader.vertex.empty() ? Shading::Phong : Shading::Gouraud;
}

RenderSettings settingsOf(const ValidateOptions& options) {
    RenderSettings settings;
    settings.reflection = options.reflection;
    settings.shading = modeOf(options);
    settings.twoSided = options.twoSided;
    return settings;
}

// Calls `run(name, description, scene, width, height, notRun)` for the
// user's scene, then every probe, in validate's order; notRun: why the
// program cannot be validated on it (lights it does not handle), else empty.
template <typename Run>
void forEachProbe(const Scene& scene, const ValidateOptions& options, Run run) {
    // The user's scene, every material shaded with illum 2 (the interface
    // has no illum), its longer side at most sceneSize pixels.
    Scene user = scene;
    for (Material& m : user.materials) m.illum = 2;
    const int longer = std::max(scene.image.width, scene.image.height);
    const double scale = std::min(1.0, double(options.sceneSize) / longer);
    const int w = std::max(1, int(std::lround(scene.image.width * scale)));
    const int h = std::max(1, int(std::lround(scene.image.height * scale)));
    auto unsupported = [&](const Scene& s) {
        return options.supports.empty() ? std::string()
                                        : unsupportedLights(options.supports, s.lights);
    };
    run(std::string("scene"), "your scene: " + scene.name, user, w, h, unsupported(user));
    for (const ProbeSpec& spec : kProbes) {
        const Scene probe = probeScene(spec);
        run(std::string(spec.name), std::string(spec.description), probe, options.probeSize,
            options.probeSize, unsupported(probe));
    }
}

}  // namespace

std::map<std::string, Frame> renderReferences(const Scene& scene, const ValidateOptions& options) {
    const RenderSettings settings = settingsOf(options);
    std::map<std::string, Frame> out;
    forEachProbe(scene, options,
                 [&](const std::string& name, const std::string&, const Scene& s, int width,
                     int height, const std::string& notRun) {
                     if (notRun.empty())
                         out[name] = raster::render(
                             s, rasterOptions(settings, width, height, options.backend));
                 });
    return out;
}

ValidateResult validate(const Scene& scene, const ValidateOptions& options) {
    if (options.reflection != Reflection::Phong && options.reflection != Reflection::BlinnPhong)
        throw Error(ExitCode::Usage, std::string("validate: --reflection ") +
                                         toString(options.reflection) +
                                         ": the shader interface has phong and blinn-phong");
    ValidateResult out;
    out.sceneName = scene.name;
    out.sceneFile = scene.file;
    out.fragmentFile = options.bound ? options.bound->fragmentFile : options.shader.fragmentFile;
    out.vertexFile = options.bound ? options.bound->vertexFile : options.shader.vertexFile;
    out.reflection = options.reflection;
    out.mode = modeOf(options);
    out.reference = std::string("shadediff's own model in the rasterizer, ") + toString(out.mode) +
                    " shading, the same mesh and pixel centres (only the shading differs)";
    const RenderSettings settings = settingsOf(options);
    const double steps = 1.0 + double(std::size(kProbes));
    // A probe whose lights the program does not handle is listed, not run.
    forEachProbe(scene, options,
                 [&](const std::string& name, const std::string& description, const Scene& s,
                     int width, int height, const std::string& notRun) {
                     if (notRun.empty()) {
                         out.probes.push_back(
                             runProbe(name, description, s, settings, width, height, options));
                     } else {
                         ProbeResult p;
                         p.name = name;
                         p.description = description;
                         p.mode = settings.shading;
                         p.notRun = notRun;
                         out.probes.push_back(std::move(p));
                     }
                     if (options.progress) options.progress(double(out.probes.size()) / steps);
                 });
    for (const ProbeResult& p : out.probes) {
        out.pass = out.pass && p.pass;
        out.nonFinitePixels += p.error.nonFinite;
    }
    // Ties: a probe that several single mistakes reproduce alike names the
    // one the most other probes name.
    auto namedBy = [&](Finding f) {
        int n = 0;
        for (const ProbeResult& p : out.probes)
            n += std::count(p.explanation.findings.begin(), p.explanation.findings.end(), f);
        return n;
    };
    for (ProbeResult& p : out.probes) {
        Explanation& e = p.explanation;
        if (e.findings.size() != 1 || e.ties.empty()) continue;
        int best = namedBy(e.findings[0]);
        for (const Explanation::Tie& t : e.ties)
            if (namedBy(t.finding) > best) {
                best = namedBy(t.finding);
                e.findings = {t.finding};
                e.variants = {t.variant};
            }
    }
    for (Finding f : kFindings) {
        FindingEvidence evidence;
        evidence.finding = f;
        for (const ProbeResult& p : out.probes) {
            const std::vector<Finding>& fs = p.explanation.findings;
            if (std::find(fs.begin(), fs.end(), f) == fs.end()) continue;
            std::string variant;
            for (const std::string& v : p.explanation.variants)
                if (v.rfind(std::string(toString(f)) + ":", 0) == 0) variant = v;
            evidence.probes.push_back({p.name, p.error.relative, p.explanation.residual, variant});
        }
        if (!evidence.probes.empty()) out.findings.push_back(std::move(evidence));
    }
    return out;
}

}  // namespace pipeline
}  // namespace shadediff
