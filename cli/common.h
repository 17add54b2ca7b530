// What every subcommand shares.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "src/scene.h"
#include "src/scene_loader.h"

namespace shadediff::cli {

// A registered subcommand and what runs it; the function returns the exit code.
using Command = std::pair<CLI::App*, std::function<int()>>;

// Loads a scene argument (a scene file, a model file loadScene builds a scene
// for, or the name of a built-in scene), printing
// its warnings to stderr, with `options` and the resource limits the
// environment sets (withEnvironmentLimits). Throws Error(BadInput) when it is
// neither.
// The help text of every SCENE argument: what loadSceneArgument accepts.
inline constexpr const char* kSceneArgumentHelp =
    "Scene file (.json), model file (OBJ, PLY, STL, glTF, GLB) or built-in scene name";

Scene loadSceneArgument(const std::string& arg, const LoadOptions& options = {});

// The command line as typed (argv joined, arguments with spaces or quotes
// single-quoted): what run.json and sweep.json record. main() sets it.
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

// --size WxH (W, H >= 1, W x H at most SHADEDIFF_MAX_IMAGE_PIXELS, default
// 16384 x 16384, and the image's memory estimate within SHADEDIFF_MAX_MEMORY,
// imageMemoryProblem); throws Error(Usage) for anything else. Commands call
// it before they load or render anything.
void parseSize(const std::string& s, int& width, int& height);

}  // namespace shadediff::cli
