#include "cli/render_command.h"

#include <cstdio>
#include <memory>
#include <regex>

#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "cli/progress.h"
#include "src/error.h"
#include "src/frame.h"

namespace shadediff::cli {
namespace {

struct RenderArgs {
    std::string scene;
    std::string output;
    std::string renderer = "raytrace";
    std::string shading, reflection, interpolation, size;
    int spp = 0;   // 0: the scene's
    int msaa = 0;  // 0: the scene's
    std::string backend = "osmesa";
    int threads = 0;
    bool time = false;
};

int render(const RenderArgs& a) {
    checkOutputPath(a.output);
    Scene scene = loadSceneArgument(a.scene);
    RenderSettings settings = scene.render;
    if (!a.shading.empty())
        settings.shading = a.shading == "flat"      ? Shading::Flat
                           : a.shading == "gouraud" ? Shading::Gouraud
                           : a.shading == "phong"   ? Shading::Phong
                                                    : Shading::Exact;
    if (!a.reflection.empty())
        settings.reflection = parseReflection(a.reflection).value_or(settings.reflection);
    if (!a.interpolation.empty())
        settings.interpolation =
            a.interpolation == "screen" ? Interpolation::Screen : Interpolation::Perspective;
    if (a.spp > 0) settings.spp = a.spp;
    if (a.msaa > 0) settings.msaa = a.msaa;
    int width = 0, height = 0;
    if (!a.size.empty()) parseSize(a.size, width, height);

    Frame frame;
    if (a.renderer == "raster") {
        raster::Options options;
        options.render = settings;
        options.width = width;
        options.height = height;
        options.backend = a.backend == "egl" ? raster::Backend::Egl : raster::Backend::OSMesa;
        raster::Timings t;
        frame = raster::render(scene, options, &t);
        writeFrame(frame, a.output);
        if (a.time)
            std::printf(
                "%s\ncontext  %.3f s\nsetup    %.3f s  (program %.3f s%s)\n"
                "draw     %.3f s  (%d samples)\nreadback %.3f s\n",
                t.renderer.c_str(), t.contextSeconds, t.setupSeconds, t.compileSeconds,
                t.programFromCache ? ", from the cache" : ", compiled", t.drawSeconds, t.samples,
                t.readbackSeconds);
    } else {
        raytrace::Options options;
        options.render = settings;
        options.threads = a.threads;
        options.width = width;
        options.height = height;
        ProgressBar bar("raytrace " + scene.name);
        options.progress = [&bar](double f) { bar.update(f); };
        raytrace::Timings t;
        frame = raytrace::render(scene, options, &t);
        writeFrame(frame, a.output);
        if (a.time)
            std::printf("scene build %.3f s\nrender      %.3f s  (%zu rays, %.2f Mrays/s)\n",
                        t.sceneBuildSeconds, t.renderSeconds, t.rays,
                        t.renderSeconds > 0 ? double(t.rays) / t.renderSeconds / 1e6 : 0.0);
    }
    std::printf("wrote %s (%dx%d, %s, %s shading, %s)\n", a.output.c_str(), frame.width,
                frame.height, a.renderer.c_str(), toString(settings.shading),
                toString(settings.reflection));
    return 0;
}

}  // namespace

std::vector<Command> registerRenderCommands(CLI::App& app) {
    auto a = std::make_shared<RenderArgs>();
    CLI::App* cmd =
        app.add_subcommand("render", "Render a scene into an image (EXR with AOVs, or PNG)");
    cmd->add_option("SCENE", a->scene, "Scene file or built-in scene name")->required();
    cmd->add_option("-o,--output", a->output, "Output image: .exr (float + AOVs) or .png (sRGB)")
        ->required();
    cmd->add_option("--renderer", a->renderer, "Renderer")
        ->check(CLI::IsMember({"raytrace", "raster"}))
        ->default_str("raytrace");
    cmd->add_option("--shading", a->shading, "Shading mode (default: the scene's)")
        ->check(CLI::IsMember({"flat", "gouraud", "phong", "exact"}));
    cmd->add_option("--reflection", a->reflection, "Reflection model (default: the scene's)")
        ->check(CLI::IsMember({toString(Reflection::Phong), toString(Reflection::BlinnPhong),
                               toString(Reflection::CookTorrance),
                               toString(Reflection::OrenNayar)}));
    cmd->add_option("--interpolation", a->interpolation,
                    "Gouraud colour interpolation (default: the scene's)")
        ->check(CLI::IsMember({"perspective", "screen"}));
    cmd->add_option("--spp", a->spp, "Ray-traced samples per pixel")->check(CLI::Range(1, 4096));
    cmd->add_option("--msaa", a->msaa, "Raster samples per pixel (default: the scene's)")
        ->check(CLI::IsMember({1, 2, 4, 8, 16}));
    cmd->add_option("--gl-backend", a->backend, "Headless GL for the raster renderer")
        ->check(CLI::IsMember({"osmesa", "egl"}))
        ->default_str("osmesa");
    cmd->add_option("--size", a->size, "Image size WxH (default: the scene's)");
    cmd->add_option("--threads", a->threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    cmd->add_flag("--time", a->time,
                  "Print timings: raytrace scene build / render; raster setup / draw / readback");
    return {{cmd, [a] { return render(*a); }}};
}

}  // namespace shadediff::cli
