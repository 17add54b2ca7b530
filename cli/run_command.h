// `shadediff run`: the main job. The reference, every raster mode and its
// ray-traced twin, every comparison, and DIR/report.html.
#pragma once

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerRunCommands(CLI::App& app);

}  // namespace shadediff::cli
