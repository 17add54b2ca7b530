// shadediff shader-template [--gouraud [--stage vertex|fragment]]: a
// correct, commented starting point in the shader interface.
#include <cstdio>
#include <memory>

#include "cli/validate.h"
#include "pipeline/validate.h"

namespace shadediff::cli {

std::vector<Command> registerShaderTemplateCommands(CLI::App& app) {
    struct Args {
        bool gouraud = false;
        std::string stage = "fragment";
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "shader-template",
        "Print a correct, commented shader for `shadediff validate` (docs/shader-interface.md)");
    cmd->add_flag("--gouraud", a->gouraud, "The Gouraud pair (per-vertex shading)");
    cmd->add_option("--stage", a->stage, "With --gouraud: which stage to print")
        ->check(CLI::IsMember({"vertex", "fragment"}))
        ->default_str("fragment");
    return {{cmd, [a] {
                 std::fputs(pipeline::shaderTemplate(a->gouraud, a->stage == "vertex").c_str(),
                            stdout);
                 return 0;
             }}};
}

}  // namespace shadediff::cli
