// libFuzzer target: a scene file's text through the scene loader (parse,
// schema, semantic checks, every object's mesh built). Named
// "builtin:fuzz.json", so relative mesh paths resolve to the built-in models
// and nothing on disk is read. Any exception other than shadediff::Error
// (which the CLI would report as an internal error), any crash and any
// sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "src/load/scene_loader.h"
#include "src/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const shadediff::Scene scene = shadediff::loadSceneFromText("builtin:fuzz.json", text);
        (void)scene;
    } catch (const shadediff::Error&) {
        // A bad scene, answered with a message: the expected outcome.
    }
    return 0;
}
