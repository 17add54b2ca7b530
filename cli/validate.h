// shadediff validate, shader-template and camera: a user's shader against
// the model, its starting point, and the view for other renderers.
#pragma once

#include <vector>

#include "cli/common.h"

namespace shadediff::cli {

std::vector<Command> registerValidateCommands(CLI::App& app);
std::vector<Command> registerShaderTemplateCommands(CLI::App& app);
std::vector<Command> registerCameraCommands(CLI::App& app);

}  // namespace shadediff::cli
