// shadediff: the command line. Parses, calls the modules, prints. The only
// catch of shadediff::Error is here; it maps the error's kind to the exit code.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/idiff_flags.h"
#include "src/error.h"
#include "src/frame.h"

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
    cli::registerCommands(app);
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
        return cli::runSelected(app);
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
