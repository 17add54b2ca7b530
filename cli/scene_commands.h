// `shadediff scenes` and `shadediff check`.
#pragma once

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerSceneCommands(CLI::App& app);

}  // namespace shadediff::cli
