// shadediff sweep: the command line of pipeline::sweep (docs/sweep.md).
#include "cli/commands.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "pipeline/sweep.h"
#include "pipeline/sweep_axes.h"
#include "report/progress.h"
#include "report/sweep_report.h"
#include "src/util/error.h"

namespace shadediff::cli {
namespace {

struct SweepArgs {
    std::string scene;
    std::vector<std::string> vary;
    std::string size;
    pipeline::SweepOptions options;
    double targetError = -1;  // < 0: none
};

int sweepJob(SweepArgs a) {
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
    namespace fs = std::filesystem;
    std::printf("sweep: %s\n", fs::absolute(fs::path(a.options.dir) / "sweep.json").c_str());
    return r.target && !r.target->best ? 2 : 0;
}

}  // namespace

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
                  "flip_mean column in sweep.csv, \"flip\" in sweep.json (~2 s per Mpixel per "
                  "configuration)");
    cmd->add_option("--repeat", o.repeat, "Timed frames per configuration, after one warm-up")
        ->check(CLI::Range(1, 1000))
        ->default_str("5");
    cmd->add_option("--reference-spp", o.referenceSpp,
                    "Samples per pixel of the pixel-error reference")
        ->check(CLI::Range(1, 256))
        ->default_str("16");
    cmd->add_option("--reference-tessellation", o.referenceTessellation,
                    "Tessellation factor of the references' scene (exact surfaces do not depend "
                    "on it); default 1")
        ->check(positiveNumber());
    cmd->add_option("--silhouette-depth", o.silhouetteDepth,
                    "Neighbouring pixels lie on one surface when their depths differ by at most "
                    "this fraction of the larger (default 0.02): the interior's rule")
        ->check(numberIn(0.0, 0.999999));
    cmd->add_option("--threshold", o.threshold, "Pixel error counted in % over (linear units)")
        ->check(positiveNumber())
        ->default_str("0.01");
    cmd->add_option("--size", a->size, "Image size WxH unless --vary size (default: the scene's)");
    addEnumOption(cmd, "--gl-backend", o.backend, raster::kBackends,
                  "Headless GL for the rasterizer")
        ->default_str("osmesa");
    cmd->add_option("--threads", o.threads, "Ray tracer threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    return {{cmd, [a] { return sweepJob(*a); }}};
}

}  // namespace shadediff::cli
