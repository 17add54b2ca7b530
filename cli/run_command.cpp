#include "cli/run_command.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/progress.h"
#include "pipeline/run.h"
#include "report/run_report.h"

namespace shadediff::cli {
namespace {

struct RunArgs {
    std::string scene = "teapot";
    std::string size;
    pipeline::RunOptions options;
};

int runJob(const RunArgs& a) {
    Scene scene = loadSceneArgument(a.scene);
    pipeline::RunOptions options = a.options;
    if (!a.size.empty()) parseSize(a.size, options.width, options.height);
    ProgressBar bar("run " + scene.name);
    options.progress = [&bar](double f) { bar.update(f); };
    const pipeline::RunResult r = pipeline::run(scene, options);
    report::writeRunReport(r, options.dir, commandLine());
    bar.update(1.0);

    using report::formatNumber;
    std::printf("%-8s %10s %10s %10s %10s %12s %10s\n", "mode", "RMSE", "p99", "max",
                ("% > " + formatNumber(r.threshold)).c_str(), "max vs twin", "draw ms");
    for (const pipeline::ModeRun& e : r.modes) {
        const compare::CompareResult& c = e.vsReference.result;
        std::printf("%-8s %10s %10s %10s %10s %12s %10s\n", toString(e.mode),
                    formatNumber(c.rmsError).c_str(),
                    formatNumber(c.pixelErrorPercentiles.p99).c_str(),
                    formatNumber(c.max.value).c_str(), formatNumber(c.overFail.percent).c_str(),
                    formatNumber(e.vsTwin.result.max.value).c_str(),
                    formatNumber(1e3 * e.rasterTimings.drawSeconds).c_str());
    }
    namespace fs = std::filesystem;
    std::printf("report: %s\n", fs::absolute(fs::path(options.dir) / "report.html").c_str());
    return 0;
}

}  // namespace

std::vector<Command> registerRunCommands(CLI::App& app) {
    auto a = std::make_shared<RunArgs>();
    pipeline::RunOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "run",
        "The main job: reference + every raster mode and its ray-traced twin, compared, "
        "with DIR/report.html");
    cmd->add_option("SCENE", a->scene, "Scene file or built-in scene name")->default_str("teapot");
    cmd->add_option("-o,--output", o.dir, "Output folder")->default_str("out/run");
    cmd->add_option("--size", a->size, "Image size WxH (default: the scene's)");
    cmd->add_option("--threshold", o.threshold,
                    "Pixel error counted as differing in the summary (linear units)")
        ->check(CLI::PositiveNumber)
        ->default_str("0.01");
    addEnumOption(cmd, "--gl-backend", o.backend, raster::kBackends,
                  "Headless GL for the rasterizer")
        ->default_str("osmesa");
    cmd->add_option("--threads", o.threads, "Ray tracer threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    return {{cmd, [a] { return runJob(*a); }}};
}

}  // namespace shadediff::cli
