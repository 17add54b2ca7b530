// shadediff::report — what `shadediff render` prints: warnings on flags the
// renderer ignores; with --time, the renderer's timings (ray tracer: scene
// build and render; rasterizer: its parts), then the file written and how.
#pragma once

#include <string>

#include "pipeline/render.h"

namespace shadediff::report {

// A warning on each flag the chosen renderer ignores (--msaa, --spp given
// or --gl-backend other than osmesa): the image would otherwise silently be
// what the user did not ask for. Empty when none is.
std::string ignoredFlagsText(const pipeline::RenderJob& job, bool msaaGiven, bool sppGiven);

// The timings of `out` (when `timings`) and the "wrote PATH (...)" line.
std::string renderText(const std::string& path, const pipeline::RenderJob& job,
                       const pipeline::RenderOutput& out, bool timings);

}  // namespace shadediff::report
