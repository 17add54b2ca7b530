#include "pipeline/run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "compare/images.h"

#include "src/camera.h"
#include "src/error.h"
#include "src/files.h"
#include "src/frame.h"
#include "src/frame_info.h"

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// The EXR carries what made it (describeFrame: renderer, mode, camera, ids'
// names and Cryptomatte layers); the PNG is for eyes.
RunImage writeImages(const Scene& scene, const RenderJob& job, const Frame& frame,
                     const std::string& dir, const std::string& stem) {
    RunImage image{stem + ".png", stem + ".exr"};
    writeFrame(frame, dir + "/" + image.exr,
               describeFrame(scene, job.render, toString(job.renderer), frame));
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

std::vector<std::pair<Shading, double>> parseModeBounds(const std::vector<std::string>& args,
                                                        const std::vector<Shading>& modes,
                                                        const std::string& option) {
    std::vector<std::pair<Shading, double>> out;
    for (const std::string& a : args) {
        const std::size_t eq = a.find('=');
        const std::string value = eq == std::string::npos ? a : a.substr(eq + 1);
        std::size_t used = 0;
        double t = -1;
        try {
            t = std::stod(value, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != value.size() || !(t >= 0))
            throw Error(ExitCode::Usage,
                        option + ": expected T or MODE=T with T >= 0, got \"" + a + "\"");
        if (eq == std::string::npos) {
            for (Shading m : modes) out.emplace_back(m, t);
            continue;
        }
        const auto mode = parseEnum(a.substr(0, eq), kShadings);
        if (!mode || *mode == Shading::Exact)
            throw Error(ExitCode::Usage, option + ": \"" + a.substr(0, eq) +
                                             "\" is not one of flat, gouraud, phong");
        out.emplace_back(*mode, t);
    }
    return out;
}

int runProgressSteps(const RunOptions& options) { return 3 + 5 * int(options.modes.size()); }

std::string fingerprintText(std::uint64_t f) {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(f));
    return b;
}

namespace {

// The plots of a sweep into `dir` when its sweep.json names this scene's
// fingerprint: a sweep of another scene (or of this one before it changed)
// is not shown.
void findSweep(const std::string& dir, std::uint64_t fingerprint, RunResult& r) {
    const fs::path json = fs::path(dir) / "sweep.json";
    std::error_code ec;
    if (!fs::is_regular_file(json, ec)) return;
    try {
        const nlohmann::json j = nlohmann::json::parse(readFile(json.string()));
        if (j.at("scene").value("fingerprint", "") != fingerprintText(fingerprint)) return;
    } catch (const std::exception&) {
        return;  // not a sweep's JSON: nothing to show
    }
    if (fs::exists(fs::path(dir) / "sweep.svg")) r.sweepPlot = "sweep.svg";
    if (fs::exists(fs::path(dir) / "sweep-convergence.svg"))
        r.convergencePlot = "sweep-convergence.svg";
}

std::string positionsName(const std::vector<glm::vec2>& positions) {
    if (positions.size() == 1 && positions[0] == glm::vec2(0.5f)) return "pixel centres";
    return "the GL's " + std::to_string(positions.size()) + " MSAA positions";
}

double interiorMax(const compare::CompareResult& c) {
    return c.hasIds ? c.regions[int(compare::Region::Interior)].maxError : c.max.value;
}

}  // namespace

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
    r.fingerprint = fingerprint(scene);
    r.failTwin = options.failTwin;
    for (const Object& o : scene.objects)
        r.exactSurfaces.emplace_back(o.name, exactReferenceName(o));

    compare::CompareOptions copt = compareOptionsFor(scene, options.threshold, options.threads);
    RenderJob base;
    base.render = scene.render;
    if (options.msaa > 0) base.render.msaa = options.msaa;
    base.width = r.width;
    base.height = r.height;
    base.threads = options.threads;
    base.backend = options.backend;

    // The raster modes first: their sample positions are the reference's.
    std::vector<RenderOutput> rasters;
    for (Shading mode : options.modes) {
        RenderJob rj = base;
        rj.renderer = Renderer::Raster;
        rj.render.shading = mode;
        rasters.push_back(renderFrame(scene, rj));
        ModeRun e;
        e.mode = mode;
        e.rasterTimings = rasters.back().timings.raster;
        e.raster = writeImages(scene, rj, rasters.back().frame, dir,
                               "raster-" + std::string(toString(mode)));
        r.modes.push_back(std::move(e));
        advance();
    }

    // The references: exact, at those positions (shading error), and
    // supersampled (pixel error).
    RenderJob ref = base;
    ref.renderer = Renderer::Raytrace;
    ref.render.shading = Shading::Exact;
    ref.samplePositions = rasters.empty() ? samplePattern(1) : rasters[0].samplePositions;
    Clock::time_point t = Clock::now();
    const Frame reference = renderFrame(scene, ref).frame;
    r.referenceSeconds = since(t);
    r.referenceSpp = int(ref.samplePositions.size());
    r.referencePositions = positionsName(ref.samplePositions);
    r.reference = writeImages(scene, ref, reference, dir, "reference");
    advance();
    RenderJob pixel = ref;
    pixel.samplePositions.clear();
    pixel.render.spp = options.referenceSpp;
    t = Clock::now();
    const Frame pixelReference = renderFrame(scene, pixel).frame;
    r.pixelReferenceSeconds = since(t);
    r.pixelReferenceSpp = options.referenceSpp;
    r.pixelReference = writeImages(scene, pixel, pixelReference, dir, "reference-supersampled");
    advance();

    for (std::size_t i = 0; i < r.modes.size(); ++i) {
        ModeRun& e = r.modes[i];
        const std::string m = toString(e.mode);
        const Frame& raster = rasters[i].frame;
        if (rasters[i].samplePositions != ref.samplePositions)
            throw Error(ExitCode::RenderFailure,
                        "run: the GL sampled " + m + " at other positions than the first mode");
        // The twin: the ray tracer in the same mode, at the GL's own sample positions.
        RenderJob tj = ref;
        tj.render.shading = e.mode;
        t = Clock::now();
        const Frame twin = renderFrame(scene, tj).frame;
        e.twinSeconds = since(t);
        e.twin = writeImages(scene, tj, twin, dir, "twin-" + m);
        advance();

        copt.testLabel = e.raster.exr;
        copt.referenceLabel = r.reference.exr;
        e.vsReference = compareAndWrite(reference, raster, copt, dir, m + "-vs-reference");
        advance();
        copt.referenceLabel = r.pixelReference.exr;
        e.vsPixelReference =
            compareAndWrite(pixelReference, raster, copt, dir, m + "-vs-supersampled");
        advance();
        copt.referenceLabel = e.twin.exr;
        e.vsTwin = compareAndWrite(twin, raster, copt, dir, m + "-vs-twin");
        advance();

        e.twinInteriorMax = interiorMax(e.vsTwin.result);
        e.referenceInteriorMax = interiorMax(e.vsReference.result);
        e.twinFails = e.twinInteriorMax > options.failTwin;
        for (const auto& [mode, bound] : options.failReference)
            if (mode == e.mode && e.referenceInteriorMax > bound) e.referenceFails = true;
        r.failed = r.failed || e.twinFails || e.referenceFails;
    }
    findSweep(dir, r.fingerprint, r);
    return r;
}

}  // namespace shadediff::pipeline
