#include "report/render_text.h"

#include "report/appendf.h"

namespace shadediff::report {

std::string ignoredFlagsText(const pipeline::RenderJob& job, bool msaaGiven, bool sppGiven) {
    std::string text;
    const bool raytrace = job.renderer == pipeline::Renderer::Raytrace;
    if (raytrace && msaaGiven)
        text +=
            "shadediff: warning: --msaa does nothing for --renderer raytrace (it sets the "
            "rasterizer's samples; the ray tracer's are --spp)\n";
    if (job.renderer == pipeline::Renderer::Raster && sppGiven)
        text +=
            "shadediff: warning: --spp does nothing for --renderer raster (it sets the ray "
            "tracer's samples; the rasterizer's are --msaa)\n";
    if (raytrace && job.backend != raster::Backend::OSMesa)
        text += "shadediff: warning: --gl-backend does nothing for --renderer raytrace\n";
    return text;
}

std::string renderText(const std::string& path, const pipeline::RenderJob& job,
                       const pipeline::RenderOutput& out, bool timings) {
    std::string text;
    const pipeline::RenderTimings& t = out.timings;
    const bool raster = job.renderer == pipeline::Renderer::Raster;
    if (timings && raster) {
        const raster::Timings& r = t.raster;
        appendf(text,
                "%s\ncontext  %.3f s\nsetup    %.3f s  (program %.3f s%s)\n"
                "draw     %.3f s  (%d sample%s per pixel)\nreadback %.3f s\n",
                r.renderer.c_str(), r.contextSeconds, r.setupSeconds, r.compileSeconds,
                r.programFromCache ? ", from the cache" : ", compiled", r.drawSeconds, r.samples,
                r.samples == 1 ? "" : "s", r.readbackSeconds);
    } else if (timings) {
        appendf(text, "scene build %.3f s\nrender      %.3f s  (%zu rays, %.2f Mrays/s)\n",
                t.setupSeconds, t.renderSeconds, t.rays,
                t.renderSeconds > 0 ? double(t.rays) / t.renderSeconds / 1e6 : 0.0);
    }
    const int samples = raster ? t.raster.samples : int(out.samplePositions.size());
    appendf(text, "wrote %s (%dx%d, %s, shading %s, reflection %s, %d sample%s per pixel)\n",
            path.c_str(), out.frame.width, out.frame.height, toString(job.renderer),
            toString(job.render.shading), toString(job.render.reflection), samples,
            samples == 1 ? "" : "s");
    return text;
}

}  // namespace shadediff::report
