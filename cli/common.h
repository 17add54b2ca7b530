// What every subcommand shares.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "src/scene.h"
#include "src/scene_loader.h"

namespace shadediff::cli {

// A registered subcommand and what runs it; the function returns the exit code.
using Command = std::pair<CLI::App*, std::function<int()>>;

// Loads a scene argument (a path, or the name of a built-in scene), printing
// its warnings to stderr, with `options` and the resource limits the
// environment sets (withEnvironmentLimits). Throws Error(BadInput) when it is
// neither.
Scene loadSceneArgument(const std::string& arg, const LoadOptions& options = {});

// --size WxH (W, H >= 1, W x H at most SHADEDIFF_MAX_IMAGE_PIXELS, default
// 16384 x 16384); throws Error(Usage) for anything else.
void parseSize(const std::string& s, int& width, int& height);

}  // namespace shadediff::cli
