#include "cli/commands.h"

#include <cstdio>
#include <memory>

#include "pipeline/render.h"
#include "report/progress.h"
#include "report/render_text.h"
#include "src/image/frame.h"
#include "src/scene/frame_info.h"
#include "src/util/error.h"

namespace shadediff::cli {
namespace {

struct RenderArgs {
    std::string scene;
    std::string output;
    std::string size;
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
    addEnumOption(cmd, "--gl-backend", j.backend, raster::kBackends,
                  "Headless GL for the raster renderer")
        ->default_str("osmesa");
    cmd->add_option("--size", a->size, "Image size WxH (default: the scene's)");
    cmd->add_option("--threads", j.threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    cmd->add_flag("--time", a->time,
                  "Print timings: raytrace scene build / render; raster setup / draw / readback");
    return {{cmd, [a] { return render(*a); }}};
}

}  // namespace shadediff::cli
