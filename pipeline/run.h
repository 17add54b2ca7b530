// shadediff::pipeline — the main job: the reference, every raster mode and
// its ray-traced twin, each compared; the images written into a folder.
// Plain data in and out; progress as a callback; nothing printed. The
// report (report/run_report.h) turns a RunResult into run.json and
// report.html.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "compare/flip.h"
#include "compare/json.h"
#include "pipeline/render.h"
#include "src/scene/scene.h"

namespace shadediff::pipeline {

// The default of RunOptions::failTwin: the largest interior error allowed
// between a raster mode and its ray-traced twin (the same shading at the
// same sample positions), linear units. Measured on llvmpipe over every
// built-in scene and mode at one sample per pixel (tests/pipeline_test.cpp):
// at most 5.5e-5 (float rounding in two evaluation orders, on the brightest
// pixels); 1e-3 is that with 18x room, and a quarter of an 8-bit step.
// With MSAA the interior can differ more (docs/rasterizer.md: the
// GL's per-sample shading).
inline constexpr double kDefaultFailTwin = 1e-3;

// The modes the rasterizer has (run's, sweep's and animate's --modes).
inline constexpr Shading kRasterModes[] = {Shading::Flat, Shading::Gouraud, Shading::Phong};

struct RunOptions {
    std::string dir = "out/run";  // output folder, created if missing
    int width = 0, height = 0;    // pixels; 0 = the scene's image size
    double threshold = 0.01;      // pixel error counted as differing (linear units)
    int threads = 0;              // ray tracer and compare threads; 0 = all cores
    raster::Backend backend = raster::Backend::OSMesa;
    std::vector<Shading> modes = {Shading::Flat, Shading::Gouraud, Shading::Phong};
    int msaa = 0;           // rasterizer samples per pixel; 0 = the scene's
    int referenceSpp = 16;  // samples per pixel of the supersampled (pixel-error) reference
    // The gate (RunResult::failed): a mode fails when its interior error
    // against its twin exceeds failTwin, or, where failReference names the
    // mode, when its interior shading error against the exact reference
    // exceeds that (both: max over the interior, linear units), and when an
    // object covers 1% of the pixels in the raster image and none in its
    // twin or the reference, or the reverse (ModeRun::coverageGaps).
    double failTwin = kDefaultFailTwin;
    std::vector<std::pair<Shading, double>> failReference;
    // Two neighbouring pixels lie on one surface when their depths differ by
    // at most this fraction of the larger (compare/regions.h).
    double silhouetteDepth = compare::kDefaultSilhouetteDepth;
    // HDR-FLIP (compare/flip.h) of each raster mode against the exact
    // reference (ModeRun::flip), and its map per mode. Off by default:
    // HDR-FLIP runs one LDR-FLIP pass per exposure (docs/commands.md says
    // what it costs per frame).
    bool flip = false;
    // Called with the finished fraction in [0, 1]: after the reference,
    // each render and each comparison, and the report (the caller's last step).
    std::function<void(double)> progress;
};

// An image run wrote, by its file names relative to RunOptions::dir.
struct RunImage {
    std::string png, exr;
};

// One comparison and the pictures written beside it (file names relative
// to the folder: STEM.json is written by the report).
struct RunComparison {
    std::string stem;  // "phong-vs-reference"
    compare::CompareResult result;
    compare::OutputFiles files;  // heatmap and attribution map
};

// HDR-FLIP of a raster image against the exact reference (RunOptions::flip):
// the figures of compare/flip.h (the frames are linear float, so HDR, at the
// default ppd, exposures and tone mapper), the per-pixel map left out.
struct RunFlip {
    compare::FlipResult result;  // map and exposureMap empty; stats over every pixel
    // FLIP per region (the shading error's regions: compare/regions.h);
    // hasRegions false when the frames carry no object ids.
    bool hasRegions = false;
    std::array<compare::FlipRegionStats, compare::kRegionCount> regions{};
    std::string map;  // the magma map, relative to the folder: "phong-vs-reference-flip.png"
};

struct ModeRun {
    Shading mode = Shading::Phong;
    RunImage raster, twin;
    raster::Timings rasterTimings;
    double twinSeconds = 0;
    // Shading error: the raster image against the exact reference at its own
    // sample positions (coverage and sampling cancel).
    RunComparison vsReference;
    // Pixel error: against the supersampled exact reference (adds aliasing).
    RunComparison vsPixelReference;
    RunComparison vsTwin;  // the raster image against its ray-traced twin
    // With RunOptions::flip: HDR-FLIP against the exact reference (the
    // shading-error comparison's pair); nullopt without.
    std::optional<RunFlip> flip;
    // The gate for this mode: the interior maxima against the twin and the
    // reference (nullopt: the interior has no finite pixel), and whether
    // either is over its bound. A gated comparison whose interior is empty
    // cannot be decided: `gateError` says so, and the run has failed.
    std::optional<double> twinInteriorMax, referenceInteriorMax;
    bool twinFails = false, referenceFails = false;
    std::string gateError;
    // An object the raster image draws and its twin or the exact reference
    // misses, or the reverse (compare/coverage.h): the interior cannot see
    // it, so the gate fails on it, one sentence per object.
    std::vector<std::string> coverageGaps;
};

// Whether the mode fails the gate, for any of ModeRun's reasons.
bool modeFails(const ModeRun& e);

// Where run()'s time went (seconds of wall time, each part timed by the
// thread that did it). The parts overlap: the supersampled reference renders
// beside the raster modes, and every write and comparison runs as a task
// beside the renders, so the parts sum to more than `total`.
struct RunTimings {
    double total = 0;           // run() from entry to return
    double rasters = 0;         // every raster mode: context, setup, draw, readback
    double reference = 0;       // the exact reference at the GL's positions
    double pixelReference = 0;  // the supersampled reference
    double twins = 0;           // every mode's ray-traced twin
    double compares = 0;        // every comparison: figures, heatmap and attribution map rendered;
                                // with RunOptions::flip, FLIP and its map too
    double writes = 0;          // every EXR and PNG encoded and written (images and maps)
    double waiting = 0;         // the calling thread waiting for the tasks after its renders
};

struct RunResult {
    // The scene as run.
    std::string sceneName, description, sceneFile;
    int width = 0, height = 0;  // pixels
    std::size_t triangles = 0, lights = 0;
    Reflection reflection = Reflection::BlinnPhong;
    double threshold = 0.01;
    // The reference: ray traced, exact shading, at the rasterizer's sample
    // positions (`referencePositions`: "pixel centres" or "the GL's 4 MSAA
    // positions"), so that it gives the shading error...
    RunImage reference;
    double referenceSeconds = 0;
    int referenceSpp = 1;  // its samples per pixel (the rasterizer's)
    std::string referencePositions;
    // ... and supersampled (stratified, box filter), for the pixel error.
    RunImage pixelReference;
    double pixelReferenceSeconds = 0;
    int pixelReferenceSpp = 16;
    // Each object's exact surface in the reference, as exactReferenceName
    // says it: (object name, "analytic sphere", "the mesh itself", ...).
    std::vector<std::pair<std::string, std::string>> exactSurfaces;
    std::uint64_t fingerprint = 0;  // of the scene as run
    // The gate, as RunOptions says: true when any mode fails it.
    double failTwin = kDefaultFailTwin;
    bool failed = false;
    std::vector<ModeRun> modes;
    // Plots of a sweep of the same scene (same fingerprint) run into the
    // same folder, or empty.
    std::string sweepPlot, convergencePlot;
    RunTimings timings;
};

// Runs the job, writing every image, heatmap and attribution map into
// options.dir (created). Throws Error(BadInput) when the folder cannot be
// made, Error(RenderFailure) when a renderer fails.
RunResult run(const Scene& scene, const RunOptions& options);

// RunOptions::failReference from "T" (every mode of `modes`) or "MODE=T"
// texts, as `option` takes them; throws Error(Usage) naming `option`.
std::vector<std::pair<Shading, double>> parseModeBounds(const std::vector<std::string>& args,
                                                        const std::vector<Shading>& modes,
                                                        const std::string& option);

// The number of progress steps run() reports (the report is the last one,
// the caller's): 2 references + 5 per mode + 1, and 1 more per mode with
// RunOptions::flip.
int runProgressSteps(const RunOptions& options);

// A scene fingerprint as run.json and sweep.json write it (16 hex digits).
std::string fingerprintText(std::uint64_t fingerprint);

}  // namespace shadediff::pipeline
