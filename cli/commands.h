// The subcommands and what every one shares (common.cpp). Each register
// function adds its commands' options to the CLI11 app and returns what runs
// each (its file: cli/NAME_command.cpp); main() runs the one the user chose
// and returns its exit code.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "pipeline/scene_argument.h"
#include "src/load/scene_loader.h"
#include "src/scene/scene.h"

namespace shadediff::cli {

// A registered subcommand and what runs it; the function returns the exit code.
using Command = std::pair<CLI::App*, std::function<int()>>;

// The help text of every SCENE argument: what loadSceneArgument accepts.
inline constexpr const char* kSceneArgumentHelp =
    "Scene file (.json), model file (OBJ, PLY, STL, glTF, GLB) or built-in scene name";

// Loads a scene argument (a scene file, a model file loadScene builds a scene
// for, or the name of a built-in scene), printing its warnings to stderr,
// with `options` and the resource limits the environment sets
// (withEnvironmentLimits). Throws Error(BadInput) when it is neither.
Scene loadSceneArgument(const std::string& arg, const LoadOptions& options = {});

// The command line as typed (report::commandLineText): what run.json and
// sweep.json record. main() sets it.
void setCommandLine(int argc, char** argv);
const std::string& commandLine();

// The transform of an option that takes one of `names` (in that order) and
// stores its value: anything else, the values' numbers included, is a usage
// error listing the names; --help shows "{flat,gouraud,...}".
CLI::Validator namedValues(const std::vector<std::pair<std::string, long long>>& names);

// namedValues for `values` by toString's names.
template <typename E, std::size_t N>
CLI::Validator enumValues(const E (&values)[N]) {
    std::vector<std::pair<std::string, long long>> names;
    for (E v : values) names.emplace_back(toString(v), static_cast<long long>(v));
    return namedValues(names);
}

// An option whose value is one of `values`, by toString's names, parsed
// straight into the enum (an unknown name is a usage error listing them).
template <typename E, std::size_t N>
CLI::Option* addEnumOption(CLI::App* cmd, const std::string& name, E& target, const E (&values)[N],
                           const std::string& help) {
    return cmd->add_option(name, target, help)->transform(enumValues(values));
}

// A number option's check, where CLI11's Range, PositiveNumber and
// NonNegativeNumber let nan through (every comparison with it is false):
// the value must be a number, not nan, finite unless `allowInfinity`, and
// lo <= x <= hi (lo < x when `openLow`). Refused: a usage error at parse
// time, before anything is read or rendered.
CLI::Validator numberIn(double lo, double hi, bool openLow = false, bool allowInfinity = false);
// x > 0, finite.
CLI::Validator positiveNumber();
// x >= 0, finite unless `allowInfinity` ("no limit").
CLI::Validator nonNegativeNumber(bool allowInfinity = false);
// Any finite number.
CLI::Validator finiteNumber();

// --size WxH (pipeline/scene_argument.h).
using pipeline::parseSize;

// scenes, check, scene from|show (scene_commands.cpp).
std::vector<Command> registerSceneCommands(CLI::App& app);
// render: one renderer into an image.
std::vector<Command> registerRenderCommands(CLI::App& app);
// compare REF TEST...: idiff's figures and shadediff's files.
std::vector<Command> registerCompareCommands(CLI::App& app);
// argv[1..] with idiff's single-dash spellings (-fail, -failpercent,
// -hardfail, -warn, -warnpercent, -hardwarn, -abs, -scale, -od) after a
// leading "compare" replaced by compare's long options, with idiff's
// meanings; every other argument as it is (-o, -p, -q and -v are compare's
// own short options).
std::vector<std::string> translateIdiffFlags(int argc, char** argv);
// run: the main job, every raster mode against the reference.
std::vector<Command> registerRunCommands(CLI::App& app);
// sweep: speed versus accuracy over configurations.
std::vector<Command> registerSweepCommands(CLI::App& app);
// stability: the shading model at its extremes.
std::vector<Command> registerStabilityCommands(CLI::App& app);
// texture: the procedural textures as image files (scene_commands.cpp).
std::vector<Command> registerTextureCommands(CLI::App& app);
// validate (and validate merge): a user's shader against the model (validate.cpp).
std::vector<Command> registerValidateCommands(CLI::App& app);
// shader-template: a correct starting point in the shader interface (validate.cpp).
std::vector<Command> registerShaderTemplateCommands(CLI::App& app);
// camera: the view as matrices and conventions (scene_commands.cpp).
std::vector<Command> registerCameraCommands(CLI::App& app);
// suite (and suite merge): a regression suite.
std::vector<Command> registerSuiteCommands(CLI::App& app);
// animate (and animate encode): a sequence, its figures and a video.
std::vector<Command> registerAnimateCommands(CLI::App& app);
// explore: a live page on a local web server.
std::vector<Command> registerExploreCommands(CLI::App& app);

}  // namespace shadediff::cli
