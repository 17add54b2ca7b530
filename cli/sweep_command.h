// `shadediff sweep SCENE`: speed versus accuracy over configurations (sweep_command.cpp).
#pragma once

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerSweepCommands(CLI::App& app);

}  // namespace shadediff::cli
