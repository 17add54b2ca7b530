// `shadediff render`: one scene, one renderer, one image.
#pragma once

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerRenderCommands(CLI::App& app);

}  // namespace shadediff::cli
