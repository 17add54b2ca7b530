// `shadediff stability [SCENE]`: the shading model at its extremes, as a table.
#pragma once

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerStabilityCommands(CLI::App& app);

}  // namespace shadediff::cli
