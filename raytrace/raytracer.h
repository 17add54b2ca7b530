// The reference renderer: Embree ray casting, one primary ray per sample,
// the shading model of src/shading evaluated at each hit (or, for gouraud and
// flat, at the vertices / centroids once per render and interpolated).
#pragma once

#include <functional>
#include <vector>

#include "src/image/frame.h"
#include "src/scene/scene.h"

namespace shadediff::raytrace {

struct Options {
    RenderSettings render;  // shading, reflection, spp, interpolation, twoSided (msaa unused)
    int width = 0;          // pixels; 0 = the scene's image size
    int height = 0;         // pixels; 0 = the scene's image size
    int threads = 0;        // worker threads; 0 = all cores
    // Sample positions inside the pixel (offsets in [0, 1)^2 from its top-left,
    // y down), overriding samplePattern(spp): e.g. the positions the GL reports
    // for its MSAA (raster::Rasterizer::samplePositions), for an exact twin.
    std::vector<glm::vec2> samplePositions;
    // false: colour only: no AOV planes in the frame (Frame::depth, normal and
    // the ids empty) and, off the centre, no extra ray through the pixel
    // centre for them (what sweep times: the method's own frame).
    bool aovs = true;
    // Called with the finished fraction in [0, 1] as tiles complete; calls are
    // serialised but may come from any worker thread.
    std::function<void(double)> progress;
};

struct Timings {
    double sceneBuildSeconds = 0.0;  // Embree device + BVH build + per-vertex/face colours
    double renderSeconds = 0.0;      // casting and shading every pixel
    std::size_t rays = 0;            // primary rays cast
    std::size_t aovPixels = 0;       // pixels whose AOVs (depth, normal, ids) were written
    // exact: samples on a teapot patch where Newton's iteration did not
    // converge (grazing rays at silhouettes), shaded at its iterate nearest
    // the ray instead (within 1e-7 of the patch piece's size).
    std::size_t exactFallbacks = 0;
};

// Renders `scene` into a frame of linear RGBA with every AOV (Options::aovs). Alpha is 1
// (misses show the scene's background; coverage is in the object id). AOVs (depth, normal, ids) are
// those of the ray through the pixel centre. Throws Error(RenderFailure) when Embree fails.
//
// Shading::Exact renders each object's exact surface (Object::exact; meshes,
// planes and cubes as their triangles, which are exact), the hit refined in
// double, shaded with the true normal and the true (u, v). Primitive ids:
// the triangle index on triangles; on an exact surface sphere and torus 0,
// cylinder 0 (side), 1 (cap at object-space +Y), 2 (cap at -Y), teapot the
// patch index 0..31 (makeTeapot's order).
Frame render(const Scene& scene, const Options& options, Timings* timings = nullptr);

}  // namespace shadediff::raytrace
