// libFuzzer target: a POST /api/render body of `shadediff explore` through
// its parser (report/explore_api.h), against the built-in teapot's
// parameters and light reach, as the server calls it (no GL, no server).
// BadField, answered with a 400 naming the field, is the expected outcome;
// any other exception, any crash and any sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "pipeline/explore.h"
#include "report/explore_api.h"
#include "src/load/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace shadediff;
    static const Scene scene = loadScene("builtin:teapot.json");
    static const pipeline::ExploreParams current = pipeline::initialParams(scene);
    static const Bounds reach = pipeline::exploreLightBounds(scene);
    const std::string body(reinterpret_cast<const char*>(data), size);
    try {
        const pipeline::ExploreParams p = report::parseExploreBody(body, current, reach);
        (void)p;
    } catch (const report::BadField&) {
        // A bad request: the expected outcome.
    }
    return 0;
}
