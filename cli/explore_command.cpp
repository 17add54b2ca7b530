// `shadediff explore SCENE`: a local web server and one page over a
// pipeline::ExploreSession (serve/explore_server.h; the JSON API is
// docs/explore.md). SIGINT and SIGTERM stop it; the command then returns 0.
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "serve/explore_server.h"

namespace shadediff::cli {
namespace {

struct ExploreArgs {
    std::string scene = "teapot";
    std::string size = "320x240";
    serve::ExploreServerOptions options;
};

int exploreJob(const ExploreArgs& a) {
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
    cmd->add_option("--host", o.host,
                    "Address to listen on; another than 127.0.0.1 lets other machines in")
        ->default_str("127.0.0.1");
    cmd->add_option("--size", a->size, "Image size WxH")->default_str("320x240");
    cmd->add_option("--threads", o.threads, "Ray tracer threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    addEnumOption(cmd, "--gl-backend", o.backend, raster::kBackends,
                  "Headless GL for the rasterizer")
        ->default_str("osmesa");
    return {{cmd, [a] { return exploreJob(*a); }}};
}

}  // namespace shadediff::cli
