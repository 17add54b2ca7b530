// shadediff run (the main job: the reference and every raster mode with its
// ray-traced twin, compared, with a report) and sweep (speed against
// accuracy over configurations: pipeline/sweep.h, docs/sweep.md).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "pipeline/run.h"
#include "pipeline/sweep.h"
#include "pipeline/sweep_axes.h"
#include "report/progress.h"
#include "report/run_report.h"
#include "report/sweep_report.h"
#include "src/util/error.h"
#include "src/util/memory.h"

namespace shadediff::cli {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
    std::string scene = "teapot", size;
    std::vector<std::string> failReference;  // "T" or "MODE=T"
    pipeline::RunOptions options;
};

int run(const RunArgs& a) {
    // A run allocates and frees some 60 buffers of 2.7-13 MB (frames, EXR
    // pixel blocks, encoded files); kept, they are reused (docs/perf-pipeline.md).
    // The process ends with the run, so nothing is held for long.
    keepFreedMemory(std::size_t(1) << 30);
    pipeline::RunOptions options = a.options;
    if (!a.size.empty()) parseSize(a.size, options.width, options.height);
    Scene scene = loadSceneArgument(a.scene);
    options.failReference =
        pipeline::parseModeBounds(a.failReference, options.modes, "--fail-reference");
    report::ProgressBar bar("run " + scene.name);
    options.progress = [&bar](double f) { bar.update(f); };
    const pipeline::RunResult r = pipeline::run(scene, options);
    report::writeRunReport(r, options.dir, commandLine());
    bar.update(1.0);
    std::fputs(report::runSummary(r).c_str(), stdout);
    std::printf("report: %s\n", fs::absolute(fs::path(options.dir) / "report.html").c_str());
    std::fputs(report::runProblems(r).c_str(), stderr);
    return r.failed ? int(ExitCode::Fail) : 0;
}

struct SweepArgs {
    std::string scene, size;
    std::vector<std::string> vary;
    pipeline::SweepOptions options;
    double targetError = -1;  // < 0: none
};

int sweep(SweepArgs a) {
    pipeline::addSweepAxes(a.options.axes, a.vary);
    if (!a.size.empty()) parseSize(a.size, a.options.width, a.options.height);
    if (a.targetError >= 0) a.options.targetError = a.targetError;
    const Scene scene = loadSceneArgument(a.scene);
    report::ProgressBar bar("sweep " + scene.name);
    a.options.progress = [&bar](double f) { bar.update(f); };
    const pipeline::SweepResult r = pipeline::sweep(scene, a.options);
    if (r.skipped)
        std::fprintf(stderr,
                     "shadediff: note: %d configuration(s) skipped: the rasterizer has "
                     "no exact mode\n",
                     r.skipped);
    report::writeSweepReport(r, a.options.dir, commandLine());
    std::fputs(report::sweepTable(r).c_str(), stdout);
    if (r.target) std::printf("%s\n", report::targetLine(r).c_str());
    std::printf("sweep: %s\n", fs::absolute(fs::path(a.options.dir) / "sweep.json").c_str());
    return r.target && !r.target->best ? 2 : 0;
}

}  // namespace

std::vector<Command> registerRunCommands(CLI::App& app) {
    auto a = std::make_shared<RunArgs>();
    pipeline::RunOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "run",
        "The main job: reference + every raster mode and its ray-traced twin, compared, "
        "with DIR/report.html");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->default_str("teapot");
    cmd->add_option("-o,--output", o.dir, "Output folder")->default_str("out/run");
    cmd->add_option("--size", a->size, "Image size WxH (default: the scene's)");
    addSilhouetteDepthOption(cmd, o.silhouetteDepth);
    cmd->add_option("--threshold", o.threshold,
                    "Pixel error counted as differing in the summary (linear units)")
        ->check(positiveNumber())
        ->default_str("0.01");
    addGlBackendOption(cmd, o.backend);
    addThreadsOption(cmd, o.threads);
    addModesOption(cmd, o.modes);
    cmd->add_option("--msaa", o.msaa, "Rasterizer samples per pixel (default: the scene's)")
        ->check(CLI::IsMember({1, 2, 4, 8, 16}));
    cmd->add_option("--spp", o.referenceSpp,
                    "Samples per pixel of the supersampled reference (pixel error)")
        ->check(CLI::Range(1, 1024))
        ->default_str("16");
    cmd->add_option("--fail-twin", o.failTwin,
                    "Exit 2 when a mode's interior max error against its ray-traced twin exceeds "
                    "T (default 1e-3: 7x the largest measured on llvmpipe)")
        ->check(nonNegativeNumber())
        ->default_str("0.001");
    cmd->add_option("--fail-reference", a->failReference,
                    "T or MODE=T (repeatable): exit 2 when a mode's interior max shading error "
                    "against the exact reference exceeds T");
    cmd->add_flag("--flip", o.flip,
                  "Also HDR-FLIP of each mode against the exact reference: a FLIP mean column, "
                  "run.json's vs_reference.flip, MODE-vs-reference-flip.png");
    return {{cmd, [a] { return run(*a); }}};
}

std::vector<Command> registerSweepCommands(CLI::App& app) {
    auto a = std::make_shared<SweepArgs>();
    pipeline::SweepOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "sweep",
        "Speed versus accuracy: render configurations, time them, compare each with exact "
        "references (shading and pixel error); DIR/sweep.csv, sweep.json, sweep.svg/png");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->required();
    cmd->add_option("-o,--output", o.dir, "Output folder (the reference cache is DIR/cache)")
        ->default_str("out/sweep");
    cmd->add_option("--vary", a->vary,
                    "KEY=V1,V2,... (repeatable); keys: renderer (raster, raytrace), shading, "
                    "reflection, tessellation (factor on every primitive's segments), msaa, spp, "
                    "size (WxH). Default: shading=flat,gouraud,phong "
                    "tessellation=1,2,4,8,16 on the rasterizer");
    cmd->add_option("--target-error", a->targetError,
                    "Print the cheapest configuration whose error is at most E (exit 2 if none)")
        ->check(nonNegativeNumber());
    addEnumOption(cmd, "--target-metric", o.targetMetric, pipeline::kSweepMetrics,
                  "The error --target-error reads (rmse...percent-over: pixel error, all "
                  "pixels; interior-*: shading error, interior; flip-mean: HDR-FLIP against the "
                  "supersampled reference, computed only then or with --flip)")
        ->default_str("rmse");
    cmd->add_flag("--flip", o.flip,
                  "Also HDR-FLIP of each configuration against the supersampled reference: a "
                  "flip_mean column in sweep.csv, \"flip\" in sweep.json");
    cmd->add_option("--repeat", o.repeat, "Timed frames per configuration, after one warm-up")
        ->check(CLI::Range(1, 1000))
        ->default_str("5");
    cmd->add_option("--reference-spp", o.referenceSpp,
                    "Samples per pixel of the pixel-error reference")
        ->check(CLI::Range(1, 256))
        ->default_str("16");
    cmd->add_option("--reference-tessellation", o.referenceTessellation,
                    "Tessellation factor of the references' scene (default 1; exact surfaces "
                    "do not depend on it)")
        ->check(positiveNumber());
    addSilhouetteDepthOption(cmd, o.silhouetteDepth);
    cmd->add_option("--threshold", o.threshold, "Pixel error counted in % over (linear units)")
        ->check(positiveNumber())
        ->default_str("0.01");
    cmd->add_option("--size", a->size, "Image size WxH unless --vary size (default: the scene's)");
    addGlBackendOption(cmd, o.backend);
    addThreadsOption(cmd, o.threads);
    return {{cmd, [a] { return sweep(*a); }}};
}

}  // namespace shadediff::cli
