// shadediff render (one renderer into an image), stability (the shading
// model at its extremes) and explore (a live page on a local web server:
// serve/explore_server.h, docs/explore.md).
#include <cstdio>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "pipeline/render.h"
#include "pipeline/stability.h"
#include "report/progress.h"
#include "report/render_text.h"
#include "report/stability_text.h"
#include "serve/explore_server.h"
#include "src/image/frame.h"
#include "src/scene/frame_info.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::cli {
namespace {

struct RenderArgs {
    std::string scene, output, size;
    pipeline::RenderJob job;
    // Set where the option was given; otherwise the scene's value stays.
    CLI::Option *shading = nullptr, *reflection = nullptr, *interpolation = nullptr;
    CLI::Option *spp = nullptr, *msaa = nullptr;
    bool time = false;
};

int render(const RenderArgs& a) {
    checkOutputPath(a.output);
    std::fputs(report::ignoredFlagsText(a.job, a.msaa->count(), a.spp->count()).c_str(), stderr);
    pipeline::RenderJob job = a.job;
    if (!a.size.empty()) parseSize(a.size, job.width, job.height);
    Scene scene = loadSceneArgument(a.scene);
    const RenderSettings given = job.render;
    job.render = scene.render;
    if (a.shading->count()) job.render.shading = given.shading;
    if (a.reflection->count()) job.render.reflection = given.reflection;
    if (a.interpolation->count()) job.render.interpolation = given.interpolation;
    if (a.spp->count()) job.render.spp = given.spp;
    if (a.msaa->count()) job.render.msaa = given.msaa;
    report::ProgressBar bar(std::string(toString(job.renderer)) + " " + scene.name);
    if (job.renderer == pipeline::Renderer::Raytrace)
        job.progress = [&bar](double f) { bar.update(f); };
    const pipeline::RenderOutput out = pipeline::renderFrame(scene, job);
    writeFrame(out.frame, a.output,
               describeFrame(scene, job.render, toString(job.renderer), out.frame));
    std::fputs(report::renderText(a.output, job, out, a.time).c_str(), stdout);
    return 0;
}

struct StabilityArgs {
    std::string scene, json;
    raster::Backend backend = raster::Backend::OSMesa;
};

int stability(const StabilityArgs& a) {
    // With the JSON on standard output (--json -), stdout is that document
    // alone: the table goes to stderr.
    std::FILE* out = stdout;
    if (!a.json.empty()) {
        const OutputTarget json = resolveOutput(a.json, OutputKind::Text);
        if (json.kind == OutputTarget::Kind::Descriptor && json.descriptor == 1) out = stderr;
    }
    std::optional<Scene> scene;
    if (!a.scene.empty()) scene = loadSceneArgument(a.scene);
    const pipeline::StabilityResult r = pipeline::stability(scene ? &*scene : nullptr, a.backend);
    std::fputs(report::stabilityText(r).c_str(), out);
    if (!a.json.empty()) writeFileAtomically(a.json, pipeline::stabilityJson(r).dump(2) + "\n");
    return 0;
}

struct ExploreArgs {
    std::string scene = "teapot", size = "320x240";
    serve::ExploreServerOptions options;
};

// Serves until SIGINT or SIGTERM, then returns 0.
int explore(const ExploreArgs& a) {
    // Before anything starts a thread (the scene loader, TBB, llvmpipe).
    const sigset_t signals = serve::prepareExploreProcess();
    const Scene scene = loadSceneArgument(a.scene);
    serve::ExploreServerOptions o = a.options;
    parseSize(a.size, o.width, o.height);
    o.listening = [&](int port) {
        std::printf("explore %s: http://%s:%d/  (Ctrl-C stops it)\n", scene.name.c_str(),
                    o.host.c_str(), port);
        std::fflush(stdout);
    };
    serve::serveExplore(scene, o, signals);
    std::printf("explore: stopped\n");
    return 0;
}

}  // namespace

std::vector<Command> registerRenderCommands(CLI::App& app) {
    auto a = std::make_shared<RenderArgs>();
    pipeline::RenderJob& j = a->job;
    CLI::App* cmd =
        app.add_subcommand("render", "Render a scene into an image (EXR with AOVs, or PNG)");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->required();
    cmd->add_option("-o,--output", a->output,
                    "Output image by extension: .exr (float, AOVs, metadata), .png/.bmp (8-bit "
                    "sRGB RGBA), .jpg/.jpeg (8-bit sRGB RGB), .tif/.tiff (float RGBA), .hdr "
                    "(RGBE RGB); anything else is a usage error")
        ->required();
    addEnumOption(cmd, "--renderer", j.renderer, pipeline::kRenderers, "Renderer")
        ->default_str("raytrace");
    a->shading = addEnumOption(cmd, "--shading", j.render.shading, kShadings,
                               "Shading mode (default: the scene's)");
    a->reflection = addEnumOption(cmd, "--reflection", j.render.reflection, kReflections,
                                  "Reflection model (default: the scene's)");
    a->interpolation =
        addEnumOption(cmd, "--interpolation", j.render.interpolation, kInterpolations,
                      "Gouraud colour interpolation (default: the scene's)");
    a->spp = cmd->add_option("--spp", j.render.spp, "Ray-traced samples per pixel")
                 ->check(CLI::Range(1, 4096));
    a->msaa =
        cmd->add_option("--msaa", j.render.msaa, "Raster samples per pixel (default: the scene's)")
            ->check(CLI::IsMember({1, 2, 4, 8, 16}));
    addGlBackendOption(cmd, j.backend);
    cmd->add_option("--size", a->size, "Image size WxH (default: the scene's)");
    addThreadsOption(cmd, j.threads);
    cmd->add_flag("--time", a->time,
                  "Print timings: raytrace scene build / render; raster setup / draw / readback");
    return {{cmd, [a] { return render(*a); }}};
}

std::vector<Command> registerStabilityCommands(CLI::App& app) {
    auto a = std::make_shared<StabilityArgs>();
    CLI::App* cmd = app.add_subcommand(
        "stability", "The shading model at its extremes in float, double and GLSL, as a table");
    cmd->add_option("SCENE", a->scene, "Also the scene's materials and lights at their extremes");
    cmd->add_option("--json", a->json,
                    "Write the table as JSON (- is stdout, the table on stderr)");
    addGlBackendOption(cmd, a->backend);
    return {{cmd, [a] { return stability(*a); }}};
}

std::vector<Command> registerExploreCommands(CLI::App& app) {
    auto a = std::make_shared<ExploreArgs>();
    serve::ExploreServerOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "explore",
        "A local web page: change the shading mode, tessellation, a material or a light and "
        "see the raster image, the reference, the heatmap and the figures (docs/explore.md)");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->default_str("teapot");
    cmd->add_option("--port", o.port, "TCP port (0: any free port)")
        ->check(CLI::Range(0, 65535))
        ->default_str("8765");
    cmd->add_option("--host", o.host, "Address to listen on (another lets other machines in)")
        ->default_str("127.0.0.1");
    cmd->add_option("--size", a->size, "Image size WxH")->default_str("320x240");
    addThreadsOption(cmd, o.threads);
    addGlBackendOption(cmd, o.backend);
    return {{cmd, [a] { return explore(*a); }}};
}

}  // namespace shadediff::cli
