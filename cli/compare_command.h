// `shadediff compare REF TEST`: two images, their differences, a verdict.
#pragma once

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerCompareCommands(CLI::App& app);

}  // namespace shadediff::cli
