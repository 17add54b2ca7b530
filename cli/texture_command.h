// `shadediff texture NAME -o FILE`: writes a built-in procedural texture.
#pragma once

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerTextureCommands(CLI::App& app);

}  // namespace shadediff::cli
