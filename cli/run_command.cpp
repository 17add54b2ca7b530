#include "cli/commands.h"

#include <cstdio>
#include <filesystem>
#include <memory>

#include "pipeline/run.h"
#include "report/progress.h"
#include "report/run_report.h"
#include "src/util/error.h"
#include "src/util/memory.h"

namespace shadediff::cli {
namespace {

struct RunArgs {
    std::string scene = "teapot";
    std::string size;
    std::vector<std::string> failReference;  // "T" or "MODE=T"
    pipeline::RunOptions options;
};

int runJob(const RunArgs& a) {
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
    namespace fs = std::filesystem;
    std::printf("report: %s\n", fs::absolute(fs::path(options.dir) / "report.html").c_str());
    std::fputs(report::runProblems(r).c_str(), stderr);
    return r.failed ? int(ExitCode::Fail) : 0;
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
    cmd->add_option("--silhouette-depth", o.silhouetteDepth,
                    "Neighbouring pixels lie on one surface when their depths differ by at most "
                    "this fraction of the larger (default 0.02)")
        ->check(numberIn(0.0, 0.999999));
    cmd->add_option("--threshold", o.threshold,
                    "Pixel error counted as differing in the summary (linear units)")
        ->check(positiveNumber())
        ->default_str("0.01");
    addEnumOption(cmd, "--gl-backend", o.backend, raster::kBackends,
                  "Headless GL for the rasterizer")
        ->default_str("osmesa");
    cmd->add_option("--threads", o.threads, "Ray tracer threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    static constexpr Shading kRasterModes[] = {Shading::Flat, Shading::Gouraud, Shading::Phong};
    cmd->add_option("--modes", o.modes, "Raster modes to run (default: flat,gouraud,phong)")
        ->delimiter(',')
        ->transform(enumValues(kRasterModes));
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
                  "run.json's vs_reference.flip, MODE-vs-reference-flip.png (costs ~2 s per "
                  "Mpixel per mode: docs/commands.md)");
    return {{cmd, [a] { return runJob(*a); }}};
}

}  // namespace shadediff::cli
