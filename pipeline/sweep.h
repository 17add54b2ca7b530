// shadediff::pipeline — speed against accuracy: configurations (the
// cartesian product of the swept values) rendered, timed and compared with
// exact references. Two errors, never mixed (docs/design.md):
// - shading error: against an exact render at the configuration's own
//   sample positions (pixel centres; the GL's MSAA positions; the ray
//   tracer's spp pattern), so coverage and sampling cancel; the interior
//   figures and the convergence slopes use it.
// - pixel error: against a supersampled exact reference (stratified, box
//   filter, SweepOptions::referenceSpp samples); the all-pixel figures use it.
// Plain data in and out; progress as a callback; nothing printed or written
// but the cached references (report/sweep_report.h writes the outputs).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compare/figures.h"
#include "compare/flip.h"
#include "pipeline/render.h"
#include "src/scene/scene.h"

namespace shadediff::pipeline {

// One point of the sweep. Fields a renderer ignores are normalised (msaa 1
// for the ray tracer, spp 1 for the rasterizer) so equal work is one config.
struct SweepConfig {
    Renderer renderer = Renderer::Raster;
    Shading shading = Shading::Phong;
    Reflection reflection = Reflection::BlinnPhong;
    double tessellation = 1.0;  // factor on every primitive's tessellation counts
    int msaa = 1, spp = 1;
    int width = 0, height = 0;  // pixels
};
// "raster gouraud t=2 msaa=4": how tables and the target line name a config.
std::string label(const SweepConfig& c);

// The values swept, per key; an empty list keeps the base configuration's.
struct SweepAxes {
    std::vector<Renderer> renderer;
    std::vector<Shading> shading;
    std::vector<Reflection> reflection;
    std::vector<double> tessellation;  // > 0
    std::vector<int> msaa, spp;        // >= 1
    std::vector<glm::ivec2> size;      // pixels
    bool empty() const;
};
// What a sweep without axes runs: flat, gouraud, phong at tessellation
// 1, 2, 4, 8, 16 (on the built-in scenes, where the shading error's
// convergence order is already the asymptotic one).
SweepAxes defaultSweepAxes();

// The cartesian product in the order renderer, shading, reflection,
// tessellation, msaa, spp, size, the last varying fastest. Raster + exact
// cannot run and is dropped (counted in `skipped`); duplicates after
// normalisation are kept once.
std::vector<SweepConfig> expandSweep(const SweepAxes& axes, const SweepConfig& base, int& skipped);

// The figure --target-error reads, and the Pareto front is drawn for.
enum class SweepMetric {
    Rmse,          // pixel error, all pixels
    MeanAbs,       // pixel error, all pixels
    P99,           // pixel error, all pixels
    Max,           // pixel error, all pixels
    PercentOver,   // pixel error, all pixels
    InteriorRmse,  // shading error, interior
    InteriorP99,   // shading error, interior
    InteriorMax,   // shading error, interior
    FlipMean,      // HDR-FLIP mean against the pixel-error reference, all pixels
                   // (computed only when asked for: SweepOptions::wantsFlip)
};
const char* toString(SweepMetric m);  // "rmse", "mean-abs", ..., "interior-max", "flip-mean"
inline constexpr SweepMetric kSweepMetrics[] = {
    SweepMetric::Rmse,        SweepMetric::MeanAbs,     SweepMetric::P99,
    SweepMetric::Max,         SweepMetric::PercentOver, SweepMetric::InteriorRmse,
    SweepMetric::InteriorP99, SweepMetric::InteriorMax, SweepMetric::FlipMean};

struct SweepOptions {
    std::string dir = "out/sweep";     // output folder; references are cached in DIR/cache
    SweepAxes axes;                    // empty: defaultSweepAxes()
    int width = 0, height = 0;         // pixels unless axes.size; 0 = the scene's
    int repeat = 5;                    // timed frames per configuration, after one warm-up
    int referenceSpp = 16;             // samples per pixel of the pixel-error reference
    double referenceTessellation = 0;  // of the references' scene; 0: 1 (exact surfaces do
                                       // not depend on it; meshes have none)
    double threshold = 0.01;           // pixel error counted in percent-over (linear units)
    // Neighbouring pixels lie on one surface when their depths differ by at
    // most this fraction of the larger (the interior: compare/regions.h).
    double silhouetteDepth = compare::kDefaultSilhouetteDepth;
    raster::Backend backend = raster::Backend::OSMesa;
    int threads = 0;                    // ray tracer threads; 0 = all cores
    std::optional<double> targetError;  // find the cheapest config with metric <= this
    SweepMetric targetMetric = SweepMetric::Rmse;
    // HDR-FLIP (compare/flip.h) of each configuration against the pixel-error
    // reference (SweepMeasured::flip); also when targetMetric is FlipMean.
    // Off by default: ~2 s per Mpixel per configuration (docs/sweep.md).
    bool flip = false;
    bool wantsFlip() const { return flip || targetMetric == SweepMetric::FlipMean; }
    std::function<void(double)> progress;  // finished fraction in [0, 1]
};

struct SweepMeasured {
    std::size_t triangles = 0;
    double setupMs = 0;  // median over the timed frames
    double frameMedianMs = 0, frameMinMs = 0, frameMaxMs = 0;
    double framesTotalMs = 0;  // the timed frames together (what the config's wall is besides)
    double peakRssMiB = 0, rssGrowthMiB = 0;  // VmHWM during the config; growth
    compare::ErrorFigures pixel;              // pixel error over all pixels
    compare::ErrorFigures interior;           // shading error over the interior
    compare::ErrorFigures shading;            // shading error over all pixels
    // SweepOptions::wantsFlip: HDR-FLIP against the supersampled (pixel-error)
    // reference, over all pixels; nullopt otherwise.
    std::optional<compare::FlipStats> flip;
    bool pareto = false;  // on the front of (frame time, rmse)
    // The instruments: the timed frames are the method's own (colour only,
    // no AOV target written or read, no extra AOV ray); the ids and depth the
    // regions need come from one untimed frame of a second pass, whose colour
    // is compared bit for bit with the timed pass's last frame.
    struct Instrument {
        // Raster: the timed pass's AOV targets (Timings::aovTargets) and the
        // AOV values its last frame read back; ray tracer: the pixels whose
        // AOVs its last frame wrote. Empty and 0 where the timed frame is the
        // method's.
        std::vector<std::string> timedAovTargets;
        std::size_t timedAovValues = 0;
        double aovPassMs = 0;          // the AOV pass's frame: what the instruments cost
        bool colourIdentical = false;  // its colour equals the timed colour bit for bit
    } instrument;
};

// One exact reference the sweep compared with.
struct SweepReference {
    std::string kind;  // "pixel" (supersampled) or "shading" (at the configs' positions)
    int width = 0, height = 0;
    Reflection reflection = Reflection::BlinnPhong;
    int samples = 1;          // samples per pixel (pixel: referenceSpp)
    std::string positions;    // "centre", "gl-msaa-4", "spp-4": where the samples are
    double tessellation = 1;  // of the reference scene
    std::string file;         // relative to the folder (DIR/cache/...)
    double seconds = 0;       // what it cost to render (cached: when it was rendered)
    bool cached = false;      // read from DIR/cache
};

// A convergence series: configurations alike but for their tessellation.
struct SweepSeries {
    std::string name;                         // from the fields that vary across the sweep
    std::vector<std::size_t> configs;         // indices, in sweep order
    compare::LogLogFit pixelFit;              // all-pixel pixel-error RMSE against tessellation
    compare::LogLogFit interiorFit;           // interior shading-error RMSE against tessellation
    std::vector<double> localInteriorSlopes;  // between neighbours; NaN where undefined
};

struct SweepTarget {
    SweepMetric metric = SweepMetric::Rmse;
    double error = 0;
    std::optional<std::size_t> best;  // the cheapest config meeting it; none: unmet
    double lowest = 0;                // the lowest metric of any config (when unmet)
    double referenceMs = 0;           // the pixel reference's cost, for the speed-up
    double speedup = 0;               // referenceMs / best's frame time
};

struct SweepResult {
    std::string sceneName, sceneFile;
    std::uint64_t fingerprint = 0;  // of the scene as loaded (tessellation 1)
    std::vector<SweepConfig> configs;
    std::vector<SweepMeasured> measured;  // per config
    std::vector<SweepReference> references;
    std::vector<SweepSeries> series;
    int skipped = 0;  // raster + exact combinations dropped
    int repeat = 5;
    double threshold = 0.01;
    double silhouetteDepth = compare::kDefaultSilhouetteDepth;  // the interior's rule
    int referenceSpp = 16;
    double referenceTessellation = 1;
    std::optional<SweepTarget> target;
    bool flip = false;  // SweepMeasured::flip was computed (SweepOptions::wantsFlip)
};

// NaN for FlipMean when FLIP was not computed.
double metric(const SweepMeasured& m, SweepMetric which);

// Throws Error(Usage) when no configuration can run, Error(BadInput) when
// the folder cannot be made, Error(RenderFailure) when a renderer fails.
SweepResult sweep(const Scene& scene, const SweepOptions& options);

}  // namespace shadediff::pipeline
