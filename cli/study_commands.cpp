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
    namespace opt = pipeline::options;
    auto a = std::make_shared<RunArgs>();
    pipeline::RunOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "run",
        "The main job: reference + every raster mode and its ray-traced twin, compared, "
        "with DIR/report.html");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->default_str("teapot");
    add(cmd, opt::kOutputFolder, o.dir)->default_str("out/run");
    add(cmd, opt::kSize, a->size);
    add(cmd, opt::kSilhouetteDepth, o.silhouetteDepth);
    add(cmd, opt::kRunThreshold, o.threshold);
    add(cmd, opt::kGlBackend, o.backend, raster::kBackends);
    add(cmd, opt::kThreads, o.threads);
    add(cmd, opt::kModes, o.modes, pipeline::kRasterModes);
    add(cmd, opt::kMsaa, o.msaa)->check(CLI::IsMember({1, 2, 4, 8, 16}));
    add(cmd, opt::kRunSpp, o.referenceSpp);
    add(cmd, opt::kFailTwin, o.failTwin);
    add(cmd, opt::kFailReference, a->failReference);
    add(cmd, opt::kRunFlip, o.flip);
    return {{cmd, [a] { return run(*a); }}};
}

std::vector<Command> registerSweepCommands(CLI::App& app) {
    namespace opt = pipeline::options;
    auto a = std::make_shared<SweepArgs>();
    pipeline::SweepOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "sweep",
        "Speed versus accuracy: render configurations, time them, compare each with exact "
        "references (shading and pixel error); DIR/sweep.csv, sweep.json, sweep.svg/png");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->required();
    add(cmd, opt::kSweepOutput, o.dir)->default_str("out/sweep");
    add(cmd, opt::kVary, a->vary);
    add(cmd, opt::kTargetError, a->targetError);
    add(cmd, opt::kTargetMetric, o.targetMetric, pipeline::kSweepMetrics);
    add(cmd, opt::kSweepFlip, o.flip);
    add(cmd, opt::kRepeat, o.repeat);
    add(cmd, opt::kReferenceSpp, o.referenceSpp);
    add(cmd, opt::kReferenceTessellation, o.referenceTessellation);
    add(cmd, opt::kSilhouetteDepth, o.silhouetteDepth);
    add(cmd, opt::kSweepThreshold, o.threshold);
    add(cmd, opt::kSweepSize, a->size);
    add(cmd, opt::kGlBackend, o.backend, raster::kBackends);
    add(cmd, opt::kThreads, o.threads);
    return {{cmd, [a] { return sweep(*a); }}};
}

}  // namespace shadediff::cli
