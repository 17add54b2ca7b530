// shadediff::pipeline — `shadediff validate`: a user's shader (the sd_*
// interface, docs/shader-interface.md) against shadediff's own model, on the
// user's scene and a battery of probe scenes that each isolate one part of
// the model; each failing probe diagnosed from a fixed catalogue of
// students' bugs. Plain data in and out; nothing printed.
//
// The reference of every probe is shadediff's model in the rasterizer, in
// the same mode (phong: --fragment alone; gouraud: with --vertex), on the
// same mesh at the same sample positions (pixel centres): coverage,
// interpolation and sampling are identical, so only the user's shading
// differs. (The rasterizer's model agrees with its ray-traced twin to 1e-3,
// the gate of `shadediff run`.)
//
// Diagnosis: the diagnosis shader (pipeline/diagnosis.glsl) is the model
// written in the interface with every catalogued bug behind a switch; a
// failing probe is rendered with each variant, and the catalogue id of the
// variant nearest to the user's image is named when it explains the probe
// (its residual is at most kExplainedFraction of the error before), else a
// pair of variants, else `other`.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "raster/bound_program.h"
#include "raster/rasterizer.h"
#include "src/image/frame.h"
#include "src/scene/scene.h"

namespace shadediff::pipeline {

// The catalogue; the ids (toString) are stable in validate.json.
enum class Finding {
    UnnormalisedNormal,    // "unnormalised-normal": sd_normal used without normalize
    UnclampedDiffuse,      // "unclamped-diffuse": N.L not clamped at 0
    SpecularNotGated,      // "specular-not-gated": specular where N.L <= 0
    BlinnPhongSwapped,     // "blinn-phong-swapped": the other lobe, or the 4n relation misused
    ReflectSign,           // "reflect-sign": reflect(L, N) instead of reflect(-L, N)
    ViewVector,            // "view-vector": V not from the point to the eye, or not unit
    NoAttenuation,         // "no-attenuation": a = 1 for point and spot lights
    AttenuationForm,       // "attenuation-form": kc, kl, kq used wrongly
    SpotCutoffUnits,       // "spot-cutoff-units": an angle compared with a cosine, or inverted
    DirectionalSign,       // "directional-sign": L = direction instead of -direction
    AmbientMissing,        // "ambient-missing": no ka Ia
    DoubleGamma,           // "double-gamma": sRGB encoding in the shader
    TextureNotApplied,     // "texture-not-applied": kd not multiplied by the texel
    NormalMatrix,          // "normal-matrix": normals by the model (or model-view) 3x3
    NormalNotTransformed,  // "normal-not-transformed": object normals lit as world (or view) ones
    SpaceMismatch,  // "space-mismatch": point and normal in one space, light or eye in another
    NonFinite,      // "non-finite": NaN or Inf in sd_colour (named beside the catalogue)
    Other,          // "other": no catalogued bug explains the probe
};
inline constexpr Finding kFindings[] = {
    Finding::UnnormalisedNormal, Finding::UnclampedDiffuse, Finding::SpecularNotGated,
    Finding::BlinnPhongSwapped,  Finding::ReflectSign,      Finding::ViewVector,
    Finding::NoAttenuation,      Finding::AttenuationForm,  Finding::SpotCutoffUnits,
    Finding::DirectionalSign,    Finding::AmbientMissing,   Finding::DoubleGamma,
    Finding::TextureNotApplied,  Finding::NormalMatrix,     Finding::NormalNotTransformed,
    Finding::SpaceMismatch,      Finding::NonFinite,        Finding::Other};
const char* toString(Finding f);
// One sentence for a student: what the bug is and where to look.
const char* findingAdvice(Finding f);

// A probe fails when its relative error is over kFailRelative or more than
// kFailBadFraction of its covered pixels differ by more than kBadPixel times
// the probe's brightest reference channel, or a pixel is NaN or infinite.
// Measured on llvmpipe: the correct shaders of tests/shaders/ stay under
// 2.4e-5 relative on every probe (phong.frag on specular-high-ns: float pow
// near the peak; the textured probe 4.4e-7, the GL's bilinear filter against
// the model's arithmetic), with no bad pixel: 400x room.
inline constexpr double kFailRelative = 0.01;
inline constexpr double kFailBadFraction = 0.005;
inline constexpr double kBadPixel = 0.02;
// A variant explains a probe when its residual is at most this fraction of
// the error before and of the larger RMS of the user's and the variant's
// images (so that a variant which darkens a probe to almost black does not
// "explain" a black image).
inline constexpr double kExplainedFraction = 0.35;

struct ValidateOptions {
    raster::UserProgram shader;  // the user's fragment (and optional vertex) stage
    // The model the shader implements (Phong or Blinn-Phong; SD_REFLECTION).
    Reflection reflection = Reflection::BlinnPhong;
    bool twoSided = true;
    int probeSize = 64;  // probe images are probeSize x probeSize pixels
    int sceneSize = 96;  // the user's scene: its longer side scaled down to at most this
    raster::Backend backend = raster::Backend::OSMesa;
    bool diagnose = true;  // false: verdicts only
    // A complete program with its bindings (raster/bound_program.h,
    // pipeline/bindings.h) in place of `shader`, drawn in object space;
    // boundShading: where it lights (phong: per fragment, gouraud: per
    // vertex), the mode of its references.
    std::optional<raster::BoundProgram> bound;
    Shading boundShading = Shading::Phong;
    // The light types the program handles: a probe with another is not run
    // (ProbeResult::notRun). Empty: all.
    std::vector<LightType> supports;
    // References rendered before (renderReferences), by probe name: used in
    // place of rendering them again (a class validates every submission
    // against the same ones). A probe without one renders its own.
    std::map<std::string, Frame> references;
    std::function<void(double)> progress;  // finished fraction in [0, 1]
};

// A comparison of a test image against a reference over the pixels the
// reference covers (same coverage in both: same mesh, same positions).
struct ProbeError {
    std::uint64_t covered = 0;    // pixels that hit an object
    std::uint64_t nonFinite = 0;  // test pixels with a NaN or infinite channel (all pixels)
    double relative = 0;          // RMS of test - ref over covered RGB / RMS of the reference there
    double maxAbsolute = 0;       // largest |test - ref| channel, linear units
    double badFraction = 0;       // finite covered pixels over kBadPixel x peak, as a fraction
    double peak = 0;              // the reference's largest covered channel
    // LDR-FLIP (compare/flip.h) of test against ref at the default 67 ppd,
    // its mean over the covered pixels; unset when no pixel is covered or a
    // test pixel is not finite (FLIP's filters would spread it).
    std::optional<double> flipMean;
};

// One explanation: the catalogue ids, the switches that reproduce the
// user's image (diagnosis.glsl variant names) and the error left.
struct Explanation {
    std::vector<Finding> findings;      // one, two (a pair of bugs), or {Other}
    std::vector<std::string> variants;  // e.g. "attenuation-form: kq d instead of kq d^2"
    double residual = 0;                // relative error after the explanation
    // Single variants of other findings that reproduce the probe as closely
    // (the same image: a coarse Gouraud probe can lose its highlight to
    // several mistakes): validate names, among them, the finding other
    // probes name, so that one mistake is not reported as two.
    struct Tie {
        Finding finding;
        std::string variant;
    };
    std::vector<Tie> ties;
};

struct ProbeResult {
    std::string name;         // "ambient", "spot-hard", ..., "scene"
    std::string description;  // what it isolates, one line
    // Why the probe was not run ("your program handles point lights only");
    // empty: it ran. A probe not run passes and has no images.
    std::string notRun;
    Shading mode = Shading::Phong;
    ProbeError error;  // the user's image against the reference
    bool pass = true;
    Explanation explanation;  // empty findings when pass
    Frame reference, test;    // the images (linear RGBA with AOVs)
    Frame explained;          // the nearest variant's image; empty when pass or other
};

struct FindingEvidence {
    Finding finding = Finding::Other;
    struct Probe {
        std::string probe;
        double before = 0, after = 0;  // relative error before and after the explanation
        std::string variant;
    };
    std::vector<Probe> probes;
};

struct ValidateResult {
    std::string sceneName, sceneFile;
    std::string fragmentFile, vertexFile;
    Reflection reflection = Reflection::BlinnPhong;
    Shading mode = Shading::Phong;  // phong (fragment only) or gouraud (with a vertex stage)
    std::string reference;          // what every probe was compared against, in words
    std::vector<ProbeResult> probes;
    std::vector<FindingEvidence> findings;  // every finding named, catalogue order
    std::uint64_t nonFinitePixels = 0;      // over every probe
    bool pass = true;
};

// The probe scenes, by name, in the order validate runs them (the user's
// scene, "scene", comes first).
std::vector<std::string> probeNames();

// The reference of every probe validate(scene, options) runs (the program's
// `supports`, mode and reflection decide which and how), by probe name.
std::map<std::string, Frame> renderReferences(const Scene& scene, const ValidateOptions& options);

// Validates. Throws Error(BadInput) at the user's file and line when the
// shader does not compile or link, Error(Usage) for a reflection other than
// Phong or Blinn-Phong, Error(RenderFailure) when no GL context can be made.
ValidateResult validate(const Scene& scene, const ValidateOptions& options);

// Correct starting points in the interface (pipeline/shaders/): the fragment
// stage, or the Gouraud pair's vertex or fragment stage.
const std::string& shaderTemplate(bool gouraud, bool vertex);

// The diagnosis shader with its switches (pipeline/diagnosis.glsl).
const std::string& diagnosisShader();

// Renders `scene` with `program` in the rasterizer at `width` x `height`,
// with the uint uniform sdx_bugs = `bugs` (0: none).
Frame renderUserProgram(const Scene& scene, const raster::UserProgram& program,
                        const RenderSettings& settings, int width, int height,
                        raster::Backend backend, std::uint32_t bugs = 0);

}  // namespace shadediff::pipeline
