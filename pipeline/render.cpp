#include "pipeline/render.h"

#include <chrono>

#include "src/scene/camera.h"

namespace shadediff::pipeline {

const char* toString(Renderer r) { return r == Renderer::Raster ? "raster" : "raytrace"; }

raytrace::Options raytraceOptions(const RenderJob& job) {
    raytrace::Options o;
    o.render = job.render;
    o.width = job.width;
    o.height = job.height;
    o.threads = job.threads;
    o.samplePositions = job.samplePositions;
    o.progress = job.progress;
    return o;
}

raster::Options rasterOptions(const RenderJob& job) {
    raster::Options o;
    o.render = job.render;
    o.width = job.width;
    o.height = job.height;
    o.backend = job.backend;
    o.aovs = job.aovs;
    return o;
}

RenderOutput renderFrame(const Scene& scene, const RenderJob& job) {
    RenderOutput out;
    if (job.renderer == Renderer::Raster) {
        raster::Rasterizer rasterizer(scene, rasterOptions(job));
        out.frame = rasterizer.draw();
        out.timings.raster = rasterizer.timings();
        const raster::Timings& t = out.timings.raster;
        out.timings.setupSeconds = t.contextSeconds + t.setupSeconds;
        out.timings.renderSeconds = t.drawSeconds + t.readbackSeconds;
        out.samplePositions = rasterizer.samplePositions();
        return out;
    }
    raytrace::Timings t;
    out.frame = raytrace::render(scene, raytraceOptions(job), &t);
    out.timings.setupSeconds = t.sceneBuildSeconds;
    out.timings.renderSeconds = t.renderSeconds;
    out.timings.rays = t.rays;
    out.samplePositions = job.samplePositions.empty() ? samplePattern(std::max(1, job.render.spp))
                                                      : job.samplePositions;
    return out;
}

compare::CompareOptions compareOptionsFor(const Scene& scene, double threshold, int threads) {
    compare::CompareOptions o;
    o.warnThreshold = o.failThreshold = threshold;
    o.channels = 3;
    o.threads = threads;
    for (const Object& object : scene.objects) {
        o.objectNames.push_back(object.name);
        const std::uint32_t m = object.mesh.materials.empty() ? 0 : object.mesh.materials[0];
        o.objectMaterials.push_back(scene.materials[m].name);
        bool transparent = false;
        for (std::uint32_t id : object.mesh.materials) transparent |= scene.materials[id].d < 1.0f;
        o.transparentObjects.push_back(transparent);
    }
    return o;
}

}  // namespace shadediff::pipeline
