#include "cli/commands.h"

#include <cstdio>
#include <memory>
#include <optional>

#include "pipeline/stability.h"
#include "report/stability_text.h"
#include "src/util/files.h"

namespace shadediff::cli {
namespace {

struct StabilityArgs {
    std::string scene;
    std::string json;
    raster::Backend backend = raster::Backend::OSMesa;
};

int stability(const StabilityArgs& a) {
    // With the JSON on standard output (--json -), stdout is that document
    // alone: the table goes to stderr.
    std::FILE* out = stdout;
    if (!a.json.empty()) {
        const OutputTarget json = resolveOutput(a.json, OutputKind::Text);
        if (json.kind == OutputTarget::Kind::Descriptor && json.descriptor == 1) out = stderr;
    }
    std::optional<Scene> scene;
    if (!a.scene.empty()) scene = loadSceneArgument(a.scene);
    const pipeline::StabilityResult r = pipeline::stability(scene ? &*scene : nullptr, a.backend);
    std::fputs(report::stabilityText(r).c_str(), out);
    if (!a.json.empty()) writeFileAtomically(a.json, pipeline::stabilityJson(r).dump(2) + "\n");
    return 0;
}

}  // namespace

std::vector<Command> registerStabilityCommands(CLI::App& app) {
    auto a = std::make_shared<StabilityArgs>();
    CLI::App* cmd = app.add_subcommand(
        "stability", "The shading model at its extremes in float, double and GLSL, as a table");
    cmd->add_option("SCENE", a->scene, "Also the scene's materials and lights at their extremes");
    cmd->add_option("--json", a->json,
                    "Write the table as JSON (- is stdout, the table then on stderr)");
    addEnumOption(cmd, "--gl-backend", a->backend, raster::kBackends,
                  "GL context for the GLSL column")
        ->default_str("osmesa");
    return {{cmd, [a] { return stability(*a); }}};
}

}  // namespace shadediff::cli
