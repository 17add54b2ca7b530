// shadediff: the command line. Parses, calls the modules, prints. The only
// catch of shadediff::Error is here; it maps the error's kind to the exit
// code. Also what every command shares (cli/commands.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>

#include "cli/commands.h"
#include "report/command_line.h"
#include "src/image/frame.h"
#include "src/util/error.h"

namespace shadediff::cli {

Scene loadSceneArgument(const std::string& arg, const LoadOptions& options) {
    const std::string path = pipeline::sceneArgumentPath(arg);
    Scene scene = loadScene(path, withEnvironmentLimits(options));
    for (const std::string& w : scene.warnings) std::cerr << "shadediff: warning: " << w << "\n";
    return scene;
}

namespace {
std::string storedCommandLine;  // set once, before any command runs
}  // namespace

void setCommandLine(int argc, char** argv) {
    storedCommandLine = report::commandLineText(argc, argv);
}

const std::string& commandLine() { return storedCommandLine; }

CLI::Validator namedValues(const std::vector<std::pair<std::string, long long>>& names) {
    std::string list, description;
    for (const auto& [name, value] : names) {
        list += (list.empty() ? "" : ", ") + name;
        description += (description.empty() ? "{" : ",") + name;
    }
    description += "}";
    return CLI::Validator(
        [names, list](std::string& s) -> std::string {
            for (const auto& [name, value] : names)
                if (s == name) {
                    s = std::to_string(value);  // what CLI11 converts into the enum
                    return {};
                }
            return "\"" + s + "\" is not one of " + list;
        },
        description);
}

CLI::Validator numberIn(const pipeline::OptionSpec& spec) {
    return CLI::Validator(
        [spec](std::string& s) -> std::string {
            const char* begin = s.c_str();
            char* end = nullptr;
            const double x = std::strtod(begin, &end);
            if (s.empty() || end != begin + s.size() ||
                std::isspace(static_cast<unsigned char>(s[0])))
                return "expected a number, got \"" + s + "\"";
            if (std::isnan(x)) return "expected a number, got " + s;
            return pipeline::rangeProblem(spec, x, s);
        },
        pipeline::rangeText(spec));
}

std::string optionName(const pipeline::OptionSpec& spec) {
    const std::string letter = spec.letter ? std::string("-") + spec.letter : "";
    if (!*spec.name) return letter;
    return (letter.empty() ? "" : letter + ",") + "--" + spec.name;
}

void addShardOption(CLI::App* cmd, std::string& shard, const std::string& by) {
    cmd->add_option(
        "--shard", shard,
        "I/N: run shard I of N (1-based; " + by +
            "). Default: SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT when set, else 1/1");
}

}  // namespace shadediff::cli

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
