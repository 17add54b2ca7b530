// shadediff::pipeline — the main job: the reference, every raster mode and
// its ray-traced twin, each compared; the images written into a folder.
// Plain data in and out; progress as a callback; nothing printed. The
// report (report/run_report.h) turns a RunResult into run.json and
// report.html.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "compare/compare.h"
#include "compare/json.h"
#include "pipeline/render.h"
#include "src/scene.h"

namespace shadediff::pipeline {

struct RunOptions {
    std::string dir = "out/run";  // output folder, created if missing
    int width = 0, height = 0;    // pixels; 0 = the scene's image size
    double threshold = 0.01;      // pixel error counted as differing (linear units)
    int threads = 0;              // ray tracer and compare threads; 0 = all cores
    raster::Backend backend = raster::Backend::OSMesa;
    std::vector<Shading> modes = {Shading::Flat, Shading::Gouraud, Shading::Phong};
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

struct ModeRun {
    Shading mode = Shading::Phong;
    RunImage raster, twin;
    raster::Timings rasterTimings;
    double twinSeconds = 0;
    RunComparison vsReference;  // the raster image against the exact reference
    RunComparison vsTwin;       // the raster image against its ray-traced twin
};

struct RunResult {
    // The scene as run.
    std::string sceneName, description, sceneFile;
    int width = 0, height = 0;  // pixels
    std::size_t triangles = 0, lights = 0;
    Reflection reflection = Reflection::BlinnPhong;
    double threshold = 0.01;
    // The reference: ray traced, exact shading.
    RunImage reference;
    double referenceSeconds = 0;
    int referenceSpp = 1;
    std::vector<ModeRun> modes;
    // Plots of a sweep run into the same folder, or empty.
    std::string sweepPlot, convergencePlot;
};

// Runs the job, writing every image, heatmap and attribution map into
// options.dir (created). Throws Error(BadInput) when the folder cannot be
// made, Error(RenderFailure) when a renderer fails.
RunResult run(const Scene& scene, const RunOptions& options);

// The number of progress steps run() reports (the report is the last one,
// the caller's): 1 + 4 per mode + 1.
int runProgressSteps(const RunOptions& options);

}  // namespace shadediff::pipeline
