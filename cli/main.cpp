// shadediff: the command line. Parses, calls the modules, prints. The only
// catch of shadediff::Error is here; it maps the error's kind to the exit code.
#include <algorithm>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "src/image/frame.h"
#include "src/util/error.h"

namespace {

using namespace shadediff::cli;

// What runs each subcommand; the function returns the exit code.
using Handlers = std::map<CLI::App*, std::function<int()>>;

void registerCommands(CLI::App& app, Handlers& handlers) {
    // In the order --help lists them.
    for (auto add : {registerSceneCommands, registerRenderCommands, registerCompareCommands,
                     registerRunCommands, registerSweepCommands, registerStabilityCommands,
                     registerTextureCommands, registerValidateCommands,
                     registerShaderTemplateCommands, registerCameraCommands, registerSuiteCommands,
                     registerAnimateCommands, registerExploreCommands})
        for (auto& [sub, run] : add(app)) handlers[sub] = std::move(run);
}

int runSelected(CLI::App& app, const Handlers& handlers) {
    for (CLI::App* sub : app.get_subcommands())
        if (auto it = handlers.find(sub); it != handlers.end()) return it->second();
    return 64;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace shadediff;
    CLI::App app{
        "shadediff: render a scene by ray casting and by rasterization with the same "
        "Phong / Blinn-Phong model, and show where and why they differ."};
    app.name("shadediff");  // argv[0] is not handed to parse below
    app.require_subcommand(1);
    app.set_version_flag("--version", softwareName());  // the CMake project version
    // Option-parser errors read as every other error: one "shadediff: " line.
    app.failure_message([](const CLI::App*, const CLI::Error& e) {
        return "shadediff: " + std::string(e.what()) + " (--help lists the options)\n";
    });
    Handlers handlers;
    registerCommands(app, handlers);
    cli::setCommandLine(argc, argv);
    try {
        try {
            // CLI11 takes the arguments last first.
            std::vector<std::string> args = cli::translateIdiffFlags(argc, argv);
            std::reverse(args.begin(), args.end());
            app.parse(args);
        } catch (const CLI::Success& e) {
            return app.exit(e);
        } catch (const CLI::ParseError& e) {
            app.exit(e);
            return int(ExitCode::Usage);
        }
        return runSelected(app, handlers);
    } catch (const Error& e) {
        std::fflush(stdout);
        std::cerr << "shadediff: " << e.what() << "\n";
        return int(e.code());
    } catch (const std::exception& e) {
        std::fflush(stdout);
        std::cerr << "shadediff: internal error: " << e.what() << "\n";
        return int(ExitCode::RenderFailure);
    }
}
