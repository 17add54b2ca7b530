// shadediff validate SCENE --fragment F [--vertex F] [--json OUT] [-o DIR]
// [--reflection R]: the user's shader against shadediff's model on the scene
// and the probe scenes (pipeline/validate.h), each failing probe diagnosed;
// --submissions: a class, each submission in its own process
// (pipeline/validate_class.h); validate merge: a class's shards as one.
#include "cli/commands.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "pipeline/validate_request.h"
#include "report/progress.h"
#include "report/validate_class_report.h"
#include "report/validate_files.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::cli {
namespace {

struct ValidateArgs {
    std::string scene;
    pipeline::ValidateRequest request;
    report::ValidateFiles files;    // -o, --json and a class's child's --row
    pipeline::ClassRequest class_;  // --submissions and the options of a class
    std::string junit;
    std::vector<std::string> mergeDirs;
    std::string mergeOut = "out/validate-merged", mergeJunit;
};

int runValidate(const ValidateArgs& a) {
    pipeline::checkValidateRequest(a.request);
    const Scene scene = loadSceneArgument(a.scene);
    pipeline::ValidateOptions o = pipeline::validateOptions(scene, a.request);
    const std::string& json = a.files.json;
    if (!json.empty() && json != "-") checkWritableLocation(json);
    report::ProgressBar bar("validate " + (o.bound ? o.bound->fragmentFile : a.request.fragment));
    o.progress = [&bar](double f) { bar.update(f); };
    const pipeline::ValidateResult r = pipeline::validate(scene, o);
    bar.update(1.0);
    // With --json - the text goes to stderr, leaving stdout to the JSON.
    const std::string text = report::writeValidateFiles(r, a.files, commandLine());
    std::fputs(text.c_str(), json == "-" ? stderr : stdout);
    return r.pass ? 0 : int(ExitCode::Fail);
}

// A class's child: its row whatever happens (a compile error is a row).
int runValidateChild(const ValidateArgs& a) {
    try {
        return runValidate(a);
    } catch (const std::exception& e) {
        const std::string& name = a.files.submissionName;
        writeOutput(a.files.row, pipeline::classRowJson(pipeline::classRowOfError(name, e)));
        throw;
    }
}

// A class: every submission in its own process (pipeline/validate_class.h).
int runValidateClass(const ValidateArgs& a) {
    pipeline::ClassRequest c = a.class_;
    c.scene = a.scene;
    c.validate = a.request;
    c.dir = a.files.dir;
    pipeline::ClassOptions o = pipeline::classOptions(c);
    const Scene scene = loadSceneArgument(a.scene);
    const std::vector<pipeline::Submission> subs = pipeline::prepareClass(scene, c, o);
    report::ProgressBar bar("validate " + std::to_string(subs.size()) + " submissions");
    o.progress = [&bar](std::size_t done, std::size_t total) {
        bar.update(double(done) / double(std::max<std::size_t>(total, 1)));
    };
    if (!a.junit.empty() && a.junit != "-") checkWritableLocation(a.junit);
    const pipeline::ClassResult r = pipeline::validateClass(subs, o);
    bar.update(1.0);
    report::writeClassReport(r, o.dir, commandLine(), a.junit);
    std::fputs(report::classText(r, o.dir).c_str(), a.junit == "-" ? stderr : stdout);
    return r.pass() ? 0 : int(ExitCode::Fail);
}

// validate merge DIR...: the shards of a class as one.
int runValidateMerge(const ValidateArgs& a) {
    const pipeline::ClassResult m =
        pipeline::mergeClasses(report::readClassShards(a.mergeDirs, a.mergeOut));
    report::writeClassReport(m, a.mergeOut, commandLine(), a.mergeJunit);
    std::fputs(report::classSummary(m).c_str(), a.mergeJunit == "-" ? stderr : stdout);
    return m.pass() ? 0 : int(ExitCode::Fail);
}

// --submissions and its options, the child's hidden ones, and `merge`.
CLI::App* addClassOptions(CLI::App* cmd, ValidateArgs& a) {
    namespace opt = pipeline::options;
    add(cmd, opt::kSubmissions, a.class_.submissions);
    add(cmd, opt::kClassJobs, a.class_.jobs);
    addShardOption(cmd, a.class_.shard, "with --submissions; by a hash of each one's name");
    add(cmd, opt::kTimeout, a.class_.timeoutSeconds);
    add(cmd, opt::kClassJunit, a.junit);
    // A class's child process (validate_class.cpp); not for people.
    cmd->add_option("--references", a.request.references)->group("");
    cmd->add_option("--row", a.files.row)->group("");
    cmd->add_option("--submission-name", a.files.submissionName)->group("");
    CLI::App* merge =
        cmd->add_subcommand("merge",
                            "Join the shards of a class (validate --submissions --shard) into one "
                            "class.csv, junit.xml and index.html");
    merge->add_option("DIR", a.mergeDirs, "The shards' output folders")->required();
    add(merge, opt::kOutputFolder, a.mergeOut)->default_str("out/validate-merged");
    add(merge, opt::kJunit, a.mergeJunit);
    return merge;
}

}  // namespace

std::vector<Command> registerValidateCommands(CLI::App& app) {
    auto a = std::make_shared<ValidateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "validate",
        "Check a user's GLSL shader (the sd_* interface, docs/shader-interface.md) against "
        "shadediff's model on the scene and probe scenes, naming each mistake");
    cmd->add_option("SCENE", a->scene, "Scene file or built-in scene name");
    namespace opt = pipeline::options;
    add(cmd, opt::kFragment, a->request.fragment);
    add(cmd, opt::kVertex, a->request.vertex);
    add(cmd, opt::kBindings, a->request.bindings);
    add(cmd, opt::kValidateJson, a->files.json);
    add(cmd, opt::kValidateOutput, a->files.dir);
    add(cmd, opt::kValidateReflection, a->request.reflection)
        ->check(CLI::IsMember({"phong", "blinn-phong"}));
    add(cmd, opt::kProbeSize, a->request.probeSize);
    add(cmd, opt::kGlBackend, a->request.backend, raster::kBackends);
    CLI::App* merge = addClassOptions(cmd, *a);
    cmd->require_subcommand(0, 1);
    return {{cmd, [a, merge] {
                 if (merge->parsed()) return runValidateMerge(*a);
                 if (a->scene.empty())
                     throw Error(ExitCode::Usage,
                                 "validate: a SCENE is needed (or: validate merge DIR...)");
                 if (!a->class_.submissions.empty()) return runValidateClass(*a);
                 if (!a->files.row.empty()) return runValidateChild(*a);
                 return runValidate(*a);
             }}};
}

// shadediff shader-template [--gouraud [--stage vertex|fragment]]: a
// correct, commented starting point in the shader interface.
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
