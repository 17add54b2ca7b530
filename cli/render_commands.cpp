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
    namespace opt = pipeline::options;
    auto a = std::make_shared<RenderArgs>();
    pipeline::RenderJob& j = a->job;
    CLI::App* cmd =
        app.add_subcommand("render", "Render a scene into an image (EXR with AOVs, or PNG)");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->required();
    add(cmd, opt::kRenderOutput, a->output)->required();
    add(cmd, opt::kRenderer, j.renderer, pipeline::kRenderers);
    a->shading = add(cmd, opt::kShading, j.render.shading, kShadings);
    a->reflection = add(cmd, opt::kReflection, j.render.reflection, kReflections);
    a->interpolation = add(cmd, opt::kInterpolation, j.render.interpolation, kInterpolations);
    a->spp = add(cmd, opt::kRenderSpp, j.render.spp);
    a->msaa = add(cmd, opt::kMsaa, j.render.msaa)->check(CLI::IsMember({1, 2, 4, 8, 16}));
    add(cmd, opt::kGlBackend, j.backend, raster::kBackends);
    add(cmd, opt::kSize, a->size);
    add(cmd, opt::kThreads, j.threads);
    add(cmd, opt::kTime, a->time);
    return {{cmd, [a] { return render(*a); }}};
}

std::vector<Command> registerStabilityCommands(CLI::App& app) {
    auto a = std::make_shared<StabilityArgs>();
    CLI::App* cmd = app.add_subcommand(
        "stability", "The shading model at its extremes in float, double and GLSL, as a table");
    cmd->add_option("SCENE", a->scene, "Also the scene's materials and lights at their extremes");
    add(cmd, pipeline::options::kStabilityJson, a->json);
    add(cmd, pipeline::options::kGlBackend, a->backend, raster::kBackends);
    return {{cmd, [a] { return stability(*a); }}};
}

std::vector<Command> registerExploreCommands(CLI::App& app) {
    namespace opt = pipeline::options;
    auto a = std::make_shared<ExploreArgs>();
    serve::ExploreServerOptions& o = a->options;
    CLI::App* cmd = app.add_subcommand(
        "explore",
        "A local web page: change the shading mode, tessellation, a material or a light and "
        "see the raster image, the reference, the heatmap and the figures (docs/explore.md)");
    cmd->add_option("SCENE", a->scene, kSceneArgumentHelp)->default_str("teapot");
    add(cmd, opt::kPort, o.port);
    add(cmd, opt::kHost, o.host);
    cmd->add_option("--size", a->size, "Image size WxH")->default_str("320x240");
    add(cmd, opt::kThreads, o.threads);
    add(cmd, opt::kGlBackend, o.backend, raster::kBackends);
    return {{cmd, [a] { return explore(*a); }}};
}

}  // namespace shadediff::cli
