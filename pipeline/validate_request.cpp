#include "pipeline/validate_request.h"

#include <cstdlib>
#include <filesystem>

#include "pipeline/bindings.h"
#include "pipeline/shard.h"
#include "src/image/frame.h"
#include "src/util/error.h"
#include "src/util/files.h"

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;

std::string selfExecutable() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
        throw Error(ExitCode::RenderFailure,
                    "validate: cannot find this executable: " + ec.message());
    return self.string();
}

// The references, once for all: every probe the program runs, as EXR
// (colour and ids) under DIR/references/; returns that folder.
fs::path writeReferences(const ClassRequest& c, const Scene& scene, const Bindings& b,
                         const std::string& dir) {
    ValidateOptions v;
    v.reflection = scene.render.reflection;
    if (b.reflection) v.reflection = *b.reflection;
    if (!c.validate.reflection.empty())
        v.reflection = *parseEnum(c.validate.reflection, kReflections);
    v.bound = raster::BoundProgram{};
    v.boundShading = b.shading;
    v.supports = b.supports;
    v.twoSided = scene.render.twoSided;
    v.probeSize = c.validate.probeSize;
    v.backend = c.validate.backend;
    const fs::path references = fs::absolute(dir) / "references";
    std::error_code ec;
    fs::create_directories(references, ec);
    if (ec)
        throw Error(ExitCode::BadInput,
                    "validate: cannot create " + references.string() + ": " + ec.message());
    for (const auto& [name, frame] : renderReferences(scene, v))
        writeFrame(frame, (references / (name + ".exr")).string());
    return references;
}

// One submission's process: this executable validating its stages against
// the references, writing its row and its report (the command line of
// `shadediff validate` in a class's child: --references, --row,
// --submission-name).
auto childCommand(const ClassRequest& c, const Bindings& b, const fs::path& references) {
    const ValidateRequest& a = c.validate;
    return [a, scene = c.scene, b, references, self = selfExecutable(),
            bindings = fs::absolute(a.bindings).string()](
               const Submission& s, const std::string& rowFile, const std::string& reportDir) {
        std::vector<std::string> argv = {self,
                                         "validate",
                                         scene,
                                         "--bindings",
                                         bindings,
                                         "--vertex",
                                         (fs::path(s.dir) / b.vertexName).string(),
                                         "--fragment",
                                         (fs::path(s.dir) / b.fragmentName).string(),
                                         "-o",
                                         reportDir,
                                         "--references",
                                         references.string(),
                                         "--row",
                                         rowFile,
                                         "--submission-name",
                                         s.name,
                                         "--probe-size",
                                         std::to_string(a.probeSize),
                                         "--gl-backend",
                                         raster::toString(a.backend)};
        if (!a.reflection.empty()) argv.insert(argv.end(), {"--reflection", a.reflection});
        return argv;
    };
}

}  // namespace

void checkValidateRequest(const ValidateRequest& r) {
    if (r.bindings.empty() && r.fragment.empty())
        throw Error(ExitCode::Usage,
                    "validate: --fragment is required (or --bindings for a complete program)");
}

ValidateOptions validateOptions(const Scene& scene, const ValidateRequest& a) {
    ValidateOptions o;
    o.reflection = scene.render.reflection;
    if (!a.bindings.empty()) {
        const Bindings b = loadBindings(a.bindings);
        o.bound = loadProgram(b, a.vertex, a.fragment);
        o.boundShading = b.shading;
        o.supports = b.supports;
        if (b.reflection) o.reflection = *b.reflection;
    } else {
        o.shader.fragment = readTextFile(a.fragment);
        o.shader.fragmentFile = a.fragment;
        if (!a.vertex.empty()) {
            o.shader.vertex = readTextFile(a.vertex);
            o.shader.vertexFile = a.vertex;
        }
    }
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
    if (!a.references.empty())
        for (const std::string& name : probeNames()) {
            const std::string path = a.references + "/" + name + ".exr";
            if (!fileExists(path)) continue;
            Frame f = readFrame(path);
            for (glm::vec4& c : f.rgba) c.w = 1.0f;  // EXR alpha is coverage
            o.references[name] = std::move(f);
        }
    return o;
}

ClassOptions classOptions(const ClassRequest& c) {
    if (c.validate.bindings.empty())
        throw Error(ExitCode::Usage,
                    "validate: --submissions needs --bindings (the names of the "
                    "class's program)");
    ClassOptions o;
    o.dir = c.dir.empty() ? "out/validate-class" : c.dir;
    o.jobs = c.jobs;
    o.timeoutSeconds = c.timeoutSeconds;
    // --shard I/N, else Slurm's array variables (pipeline/shard.h).
    const Shard shard = chooseShard(c.shard);
    o.shardIndex = shard.index;
    o.shardCount = shard.count;
    return o;
}

std::vector<Submission> prepareClass(const Scene& scene, const ClassRequest& c, ClassOptions& o) {
    // The scene and the bindings are the class's: bad ones are exit 4
    // before any submission runs.
    const Bindings b = loadBindings(c.validate.bindings);
    if (b.vertexName.empty() || b.fragmentName.empty())
        throwBadInput({b.file, 0, 0},
                      "--submissions: the bindings must name \"vertex\" and "
                      "\"fragment\", the files each submission folder holds");
    std::vector<Submission> subs = findSubmissions(c.submissions);
    const fs::path references = writeReferences(c, scene, b, o.dir);
    o.command = childCommand(c, b, references);
    // One llvmpipe thread per child: the children are the parallelism.
    setenv("LP_NUM_THREADS", "1", 0);
    return subs;
}

}  // namespace shadediff::pipeline
