#include "pipeline/run.h"

#include <chrono>
#include <filesystem>

#include "compare/images.h"
#include "src/error.h"
#include "src/frame.h"

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

RunImage writeImages(const Frame& frame, const std::string& dir, const std::string& stem) {
    RunImage image{stem + ".png", stem + ".exr"};
    writeFrame(frame, dir + "/" + image.exr);
    writeFrame(frame, dir + "/" + image.png);
    return image;
}

// Compares, and writes the heatmap and the attribution map of the comparison.
RunComparison compareAndWrite(const Frame& ref, const Frame& test,
                              const compare::CompareOptions& options, const std::string& dir,
                              const std::string& stem) {
    RunComparison c;
    c.stem = stem;
    c.result = compare::compareFrames(ref, test, options);
    compare::HeatmapOptions heat;
    heat.threads = options.threads;
    c.files.heatmap = stem + "-heatmap.png";
    c.files.colormap = compare::toString(heat.colormap);
    c.files.heatmapScale = compare::heatmapScale(c.result, heat);
    compare::writeImage(compare::renderHeatmap(ref, test, c.result, heat),
                        dir + "/" + c.files.heatmap);
    c.files.attribution = stem + "-attribution.png";
    compare::writeImage(compare::renderAttributionMap(ref, test, c.result, options),
                        dir + "/" + c.files.attribution);
    return c;
}

}  // namespace

int runProgressSteps(const RunOptions& options) { return 2 + 4 * int(options.modes.size()); }

RunResult run(const Scene& scene, const RunOptions& options) {
    const std::string& dir = options.dir;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw Error(ExitCode::BadInput,
                    "run: cannot create the output folder " + dir + ": " + ec.message());
    const double steps = runProgressSteps(options);
    int step = 0;
    auto advance = [&] {
        if (options.progress) options.progress(++step / steps);
    };

    RunResult r;
    r.sceneName = scene.name;
    r.description = scene.description;
    r.sceneFile = scene.file;
    r.width = options.width > 0 ? options.width : scene.image.width;
    r.height = options.height > 0 ? options.height : scene.image.height;
    r.triangles = scene.triangleCount();
    r.lights = scene.lights.size();
    r.reflection = scene.render.reflection;
    r.threshold = options.threshold;

    compare::CompareOptions copt = compareOptionsFor(scene, options.threshold, options.threads);

    // The reference: ray traced, exact.
    RenderJob ref;
    ref.renderer = Renderer::Raytrace;
    ref.render = scene.render;
    ref.render.shading = Shading::Exact;
    ref.width = r.width;
    ref.height = r.height;
    ref.threads = options.threads;
    Clock::time_point t = Clock::now();
    const Frame reference = renderFrame(scene, ref).frame;
    r.referenceSeconds = since(t);
    r.referenceSpp = std::max(1, ref.render.spp);
    r.reference = writeImages(reference, dir, "reference");
    advance();

    for (Shading mode : options.modes) {
        const std::string m = toString(mode);
        ModeRun e;
        e.mode = mode;
        RenderJob rj = ref;
        rj.renderer = Renderer::Raster;
        rj.render.shading = mode;
        rj.backend = options.backend;
        RenderOutput raster = renderFrame(scene, rj);
        e.rasterTimings = raster.timings.raster;
        e.raster = writeImages(raster.frame, dir, "raster-" + m);
        advance();

        // The twin: the ray tracer in the same mode, at the GL's own sample positions.
        RenderJob tj = ref;
        tj.render.shading = mode;
        tj.samplePositions = raster.samplePositions;
        t = Clock::now();
        const Frame twin = renderFrame(scene, tj).frame;
        e.twinSeconds = since(t);
        e.twin = writeImages(twin, dir, "twin-" + m);
        advance();

        copt.referenceLabel = r.reference.exr;
        copt.testLabel = e.raster.exr;
        e.vsReference = compareAndWrite(reference, raster.frame, copt, dir, m + "-vs-reference");
        advance();
        copt.referenceLabel = e.twin.exr;
        e.vsTwin = compareAndWrite(twin, raster.frame, copt, dir, m + "-vs-twin");
        advance();
        r.modes.push_back(std::move(e));
    }
    // A sweep run into the same folder (shadediff sweep SCENE -o DIR): its plots join the report.
    if (fs::exists(fs::path(dir) / "sweep.svg")) r.sweepPlot = "sweep.svg";
    if (fs::exists(fs::path(dir) / "sweep-convergence.svg"))
        r.convergencePlot = "sweep-convergence.svg";
    return r;
}

}  // namespace shadediff::pipeline
