// shadediff validate SCENE --fragment F [--vertex F] [--json OUT] [-o DIR]
// [--reflection R]: the user's shader against shadediff's model on the scene
// and the probe scenes (pipeline/validate.h), each failing probe diagnosed.
#include "cli/validate.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "cli/progress.h"
#include "pipeline/validate.h"
#include "report/validate_report.h"
#include "src/error.h"
#include "src/files.h"

namespace shadediff::cli {
namespace {

struct ValidateArgs {
    std::string scene, fragment, vertex, json, dir, reflection;
    int probeSize = 64;
    raster::Backend backend = raster::Backend::OSMesa;
};

int runValidate(const ValidateArgs& a) {
    const Scene scene = loadSceneArgument(a.scene);
    pipeline::ValidateOptions o;
    o.shader.fragment = readTextFile(a.fragment);
    o.shader.fragmentFile = a.fragment;
    if (!a.vertex.empty()) {
        o.shader.vertex = readTextFile(a.vertex);
        o.shader.vertexFile = a.vertex;
    }
    o.reflection = scene.render.reflection;
    if (!a.reflection.empty()) {
        const auto r = parseEnum(a.reflection, kReflections);
        if (!r) throw Error(ExitCode::Usage, "validate: unknown --reflection " + a.reflection);
        o.reflection = *r;
    }
    if (o.reflection != Reflection::Phong && o.reflection != Reflection::BlinnPhong)
        throw Error(ExitCode::Usage,
                    std::string("validate: the scene's reflection is ") + toString(o.reflection) +
                        "; the shader interface has phong and blinn-phong (--reflection)");
    o.twoSided = scene.render.twoSided;
    o.probeSize = a.probeSize;
    o.backend = a.backend;
    if (!a.json.empty() && a.json != "-") checkWritableLocation(a.json);
    ProgressBar bar("validate " + a.fragment);
    o.progress = [&bar](double f) { bar.update(f); };
    const pipeline::ValidateResult r = pipeline::validate(scene, o);
    if (!a.dir.empty()) report::writeValidateReport(r, a.dir, commandLine());
    bar.update(1.0);
    if (!a.json.empty()) writeOutput(a.json, report::validateJson(r, commandLine(), false));
    // With --json - the summary goes to stderr, leaving stdout to the JSON.
    std::fputs(report::validateSummary(r).c_str(), a.json == "-" ? stderr : stdout);
    if (!a.dir.empty())
        std::fprintf(
            a.json == "-" ? stderr : stdout, "report: %s\n",
            std::filesystem::absolute(std::filesystem::path(a.dir) / "report.html").c_str());
    return r.pass ? 0 : int(ExitCode::Fail);
}

}  // namespace

std::vector<Command> registerValidateCommands(CLI::App& app) {
    auto a = std::make_shared<ValidateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "validate",
        "Check a user's GLSL shader (the sd_* interface, docs/shader-interface.md) against "
        "shadediff's model on the scene and probe scenes, naming each mistake");
    cmd->add_option("SCENE", a->scene, "Scene file or built-in scene name")->required();
    cmd->add_option("--fragment", a->fragment, "The fragment stage (GLSL, you write main())")
        ->required();
    cmd->add_option("--vertex", a->vertex,
                    "A vertex stage (Gouraud-style: validated in gouraud mode)");
    cmd->add_option("--json", a->json, "Write validate.json's content here ('-': stdout)");
    cmd->add_option("-o,--output", a->dir, "Folder for report.html, validate.json and images");
    cmd->add_option("--reflection", a->reflection,
                    "The model the shader implements: phong or blinn-phong (default: the "
                    "scene's)")
        ->check(CLI::IsMember({"phong", "blinn-phong"}));
    cmd->add_option("--probe-size", a->probeSize, "Probe image side in pixels")
        ->check(CLI::Range(16, 512))
        ->default_str("64");
    addEnumOption(cmd, "--gl-backend", a->backend, raster::kBackends,
                  "Headless GL for the rasterizer")
        ->default_str("osmesa");
    return {{cmd, [a] { return runValidate(*a); }}};
}

}  // namespace shadediff::cli
