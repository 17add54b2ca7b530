// The subcommands and what every one shares (main.cpp). Each register
// function adds its commands' options to the CLI11 app and returns what runs
// each; main() runs the one the user chose and returns its exit code.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "pipeline/command_options.h"
#include "pipeline/scene_argument.h"
#include "raster/rasterizer.h"
#include "src/load/scene_loader.h"
#include "src/scene/scene.h"

namespace shadediff::cli {

// A registered subcommand and what runs it; the function returns the exit code.
using Command = std::pair<CLI::App*, std::function<int()>>;

// The help text of every SCENE argument: what loadSceneArgument accepts.
inline constexpr const char* kSceneArgumentHelp =
    "Scene file (.json), model file (OBJ, PLY, STL, glTF, GLB) or built-in scene name";

// Loads a scene argument (pipeline::sceneArgumentPath) with `options` and
// the environment's resource limits, printing its warnings to stderr.
// Throws Error(BadInput) when it is neither a scene, a model nor a name.
Scene loadSceneArgument(const std::string& arg, const LoadOptions& options = {});

// The command line as typed (report::commandLineText), which run.json and
// sweep.json record. main() sets it.
void setCommandLine(int argc, char** argv);
const std::string& commandLine();

// The transform of an option that takes one of `names` (in that order):
// anything else, the values' numbers included, is a usage error listing
// the names; --help shows "{flat,gouraud,...}".
CLI::Validator namedValues(const std::vector<std::pair<std::string, long long>>& names);

// namedValues for `values` by toString's names.
template <typename E, std::size_t N>
CLI::Validator enumValues(const E (&values)[N]) {
    std::vector<std::pair<std::string, long long>> names;
    for (E v : values) names.emplace_back(toString(v), static_cast<long long>(v));
    return namedValues(names);
}

// A number option's check against its table entry (CLI11's Range lets nan
// through): a number, not nan, in the entry's range (pipeline::rangeProblem).
CLI::Validator numberIn(const pipeline::OptionSpec& spec);

// The command line's spelling of a table entry (pipeline/command_options.h):
// "--name", "-o,--name" or "-o".
std::string optionName(const pipeline::OptionSpec& spec);

template <typename T>
struct IsNumber : std::is_arithmetic<T> {};
template <typename T>
struct IsNumber<std::optional<T>> : std::is_arithmetic<T> {};

// The option of a table entry into `target`: a flag for a bool; for a
// number its range checked at parse time; the default --help shows.
template <typename T>
CLI::Option* add(CLI::App* cmd, const pipeline::OptionSpec& spec, T& target) {
    if constexpr (std::is_same_v<T, bool>) {
        return cmd->add_flag(optionName(spec), target, spec.help);
    } else {
        CLI::Option* o = cmd->add_option(optionName(spec), target, spec.help);
        if constexpr (IsNumber<T>::value) o->check(numberIn(spec));
        if (spec.shown) o->default_str(spec.shown);
        return o;
    }
}

// A table entry whose value is one of `values`, by toString's names,
// parsed straight into the enum (or a list of them, comma-separated).
template <typename T, typename E, std::size_t N>
CLI::Option* add(CLI::App* cmd, const pipeline::OptionSpec& spec, T& target, const E (&values)[N]) {
    CLI::Option* o = cmd->add_option(optionName(spec), target, spec.help);
    if (spec.shown) o->default_str(spec.shown);
    if constexpr (std::is_same_v<T, std::vector<E>>) o->delimiter(',');
    return o->transform(enumValues(values));
}

// --shard I/N, whose help says what a shard holds (`by`).
void addShardOption(CLI::App* cmd, std::string& shard, const std::string& by);

// --size WxH (pipeline/scene_argument.h).
using pipeline::parseSize;

// The commands, in the order --help lists them:
// scenes, check, scene from|show (scene_commands.cpp).
std::vector<Command> registerSceneCommands(CLI::App& app);
// render: one renderer into an image (render_commands.cpp).
std::vector<Command> registerRenderCommands(CLI::App& app);
// compare REF TEST...: idiff's figures and shadediff's files.
std::vector<Command> registerCompareCommands(CLI::App& app);
// argv[1..] with idiff's single-dash spellings (-fail, -failpercent,
// -hardfail, -warn, -warnpercent, -hardwarn, -abs, -scale, -od) after a
// leading "compare" replaced by compare's long options; every other
// argument as it is (-o, -p, -q and -v are compare's own short options).
std::vector<std::string> translateIdiffFlags(int argc, char** argv);
// run: every raster mode against the reference; sweep: speed versus
// accuracy (study_commands.cpp).
std::vector<Command> registerRunCommands(CLI::App& app);
std::vector<Command> registerSweepCommands(CLI::App& app);
// stability: the shading model at its extremes (render_commands.cpp).
std::vector<Command> registerStabilityCommands(CLI::App& app);
// texture: the procedural textures as image files (scene_commands.cpp).
std::vector<Command> registerTextureCommands(CLI::App& app);
// validate (and validate merge); shader-template (validate.cpp).
std::vector<Command> registerValidateCommands(CLI::App& app);
std::vector<Command> registerShaderTemplateCommands(CLI::App& app);
// camera: the view as matrices and conventions (scene_commands.cpp).
std::vector<Command> registerCameraCommands(CLI::App& app);
// suite (and suite merge), animate (and animate encode): sharded batches
// and their assembly (batch_commands.cpp).
std::vector<Command> registerSuiteCommands(CLI::App& app);
std::vector<Command> registerAnimateCommands(CLI::App& app);
// explore: a live page on a local web server (render_commands.cpp).
std::vector<Command> registerExploreCommands(CLI::App& app);

}  // namespace shadediff::cli
