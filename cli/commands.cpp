#include "cli/commands.h"

#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <string>

#include "cli/common.h"
#include "cli/compare_command.h"
#include "cli/render_command.h"
#include "cli/run_command.h"
#include "cli/scene_commands.h"
#include "cli/stability_command.h"
#include "cli/suite_command.h"
#include "cli/sweep_command.h"
#include "cli/texture_command.h"
#include "cli/validate.h"

namespace shadediff::cli {
namespace {
std::map<CLI::App*, std::function<int()>>& handlers() {
    static std::map<CLI::App*, std::function<int()>> h;
    return h;
}
}  // namespace

void registerCommands(CLI::App& app) {
    for (auto& [sub, run] : registerSceneCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerRenderCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerCompareCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerRunCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerSweepCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerStabilityCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerTextureCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerValidateCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerShaderTemplateCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerCameraCommands(app)) handlers()[sub] = std::move(run);
    for (auto& [sub, run] : registerSuiteCommands(app)) handlers()[sub] = std::move(run);
}

int runSelected(CLI::App& app) {
    for (CLI::App* sub : app.get_subcommands())
        if (auto it = handlers().find(sub); it != handlers().end()) return it->second();
    return 64;
}

}  // namespace shadediff::cli
