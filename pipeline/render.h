// shadediff::pipeline — one render of a scene by either renderer, and the
// options every job derives from a scene. The one place where a render job
// becomes raytrace::Options or raster::Options.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compare/compare.h"
#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "src/image/frame.h"
#include "src/scene/scene.h"

namespace shadediff::pipeline {

enum class Renderer { Raytrace, Raster };
const char* toString(Renderer r);  // "raytrace", "raster"
inline constexpr Renderer kRenderers[] = {Renderer::Raytrace, Renderer::Raster};

// One render: which renderer, with which settings, at which size.
struct RenderJob {
    Renderer renderer = Renderer::Raytrace;
    // shading, reflection, interpolation, twoSided; spp (ray tracer only),
    // msaa (rasterizer only).
    RenderSettings render;
    int width = 0, height = 0;  // pixels; 0 = the scene's image size
    int threads = 0;            // ray tracer worker threads; 0 = all cores
    raster::Backend backend = raster::Backend::OSMesa;
    bool aovs = true;  // rasterizer: false = colour only (no AOV targets)
    // Ray tracer: sample positions in the pixel (offsets in [0, 1)^2 from its
    // top-left, y down) overriding its spp pattern; e.g. a rasterizer's
    // samplePositions, for its twin at the very same positions.
    std::vector<glm::vec2> samplePositions;
    // Called with the finished fraction in [0, 1] (ray tracer; may come from
    // any worker thread, serialised).
    std::function<void(double)> progress;
};

struct RenderTimings {
    double setupSeconds = 0;   // ray tracer: Embree device + BVH build; rasterizer: context
                               // + program + upload + framebuffers
    double renderSeconds = 0;  // ray tracer: casting and shading; rasterizer: draw + readback
    std::size_t rays = 0;      // ray tracer: primary rays cast
    raster::Timings raster;    // rasterizer: every part, the GL's name and its sample count
};

struct RenderOutput {
    Frame frame;
    RenderTimings timings;
    // Where each pixel was sampled (offsets as RenderJob::samplePositions):
    // the rasterizer's GL-reported positions (its twin takes these), or the
    // ray tracer's pattern.
    std::vector<glm::vec2> samplePositions;
};

raytrace::Options raytraceOptions(const RenderJob& job);
raster::Options rasterOptions(const RenderJob& job);

// Renders `job`. Throws Error(RenderFailure) where a renderer fails (no GL
// context, a shader that does not compile, an Embree error).
RenderOutput renderFrame(const Scene& scene, const RenderJob& job);

// What compare needs to know of a scene: object names, each object's
// material name and whether it is transparent; pixel errors over
// `threshold` (linear units) count as differing; RGB compared.
compare::CompareOptions compareOptionsFor(const Scene& scene, double threshold, int threads);

}  // namespace shadediff::pipeline
