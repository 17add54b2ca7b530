#include "pipeline/explore.h"

#include <cmath>

#include "compare/flip.h"
#include "compare/images.h"
#include "pipeline/comparison.h"
#include "src/image/png.h"
#include "src/load/scene_loader.h"
#include "src/util/clock.h"
#include "src/util/error.h"

namespace shadediff::pipeline {
namespace {

double msSince(Clock::time_point t) { return 1000.0 * secondsSince(t); }

std::string png(const compare::RgbImage& image, int threads) {
    const std::vector<unsigned char> bytes =
        encodePng(image.pixels.data(), image.width, image.height, 3, {1, threads});
    return std::string(bytes.begin(), bytes.end());
}

glm::vec3 centreOf(const Scene& s) {
    const Bounds b = bounds(s);
    return b.empty() ? glm::vec3(0.0f) : 0.5f * (b.min + b.max);
}

ExploreFigures figuresOf(const compare::SetStats& s) {
    ExploreFigures f;
    f.pixels = s.pixels;
    if (s.finite > 0) f.max = s.maxError, f.rmse = s.rmsError;
    return f;
}

}  // namespace

ExploreParams initialParams(const Scene& scene) {
    ExploreParams p;
    p.shading = scene.render.shading == Shading::Exact ? Shading::Phong : scene.render.shading;
    p.reflection = scene.render.reflection;
    for (const Material& m : scene.materials) p.materials[m.name] = {m.ns, m.roughness};
    for (const Light& l : scene.lights) p.lights.push_back({l.type, l.position});
    return p;
}

ExploreSession::ExploreSession(const Scene& scene, int width, int height, int threads,
                               raster::Backend backend)
    : base_(scene),
      params_(initialParams(scene)),
      width_(width > 0 ? width : scene.image.width),
      height_(height > 0 ? height : scene.image.height),
      threads_(threads),
      backend_(backend) {}

ExploreSession::~ExploreSession() = default;

Bounds ExploreSession::lightBounds() const { return exploreLightBounds(base_); }

Bounds exploreLightBounds(const Scene& scene) {
    const Bounds b = bounds(scene);
    const glm::vec3 c = centreOf(scene);
    const float reach =
        kMaxExploreLightReach * std::max(1.0f, b.empty() ? 1.0f : glm::length(b.max - b.min));
    Bounds out;
    out.add(c - glm::vec3(reach));
    out.add(c + glm::vec3(reach));
    return out;
}

// The scene with the parameters' edits: at tessellation 1 (the reference's)
// or at the parameters' knob (the raster image's). A spot or directional
// light that was moved or changed type aims at the centre of the bounds.
Scene ExploreSession::sceneFor(const ExploreParams& p, bool atKnob) {
    Scene s;
    if (!atKnob || p.tessellation == 1.0) {
        s = base_;
    } else {
        auto it = knobs_.find(p.tessellation);
        if (it == knobs_.end()) {
            if (knobs_.size() >= 8) knobs_.clear();  // a few knobs kept, not every one tried
            LoadOptions lo;
            lo.tessellation = p.tessellation;
            Scene loaded = loadScene(base_.file, withEnvironmentLimits(lo));
            loaded.warnings.clear();
            it = knobs_.emplace(p.tessellation, std::move(loaded)).first;
        }
        s = it->second;
    }
    s.render.reflection = p.reflection;
    for (Material& m : s.materials)
        if (auto e = p.materials.find(m.name); e != p.materials.end())
            m.ns = e->second.ns, m.roughness = e->second.roughness;
    const glm::vec3 centre = centreOf(base_);
    for (std::size_t i = 0; i < s.lights.size() && i < p.lights.size(); ++i) {
        Light& l = s.lights[i];
        const Light& original = base_.lights[i];
        if (p.lights[i].type == original.type && p.lights[i].position == original.position)
            continue;
        l.type = p.lights[i].type;
        l.position = p.lights[i].position;
        const glm::vec3 towards = centre - l.position;
        if (glm::length(towards) > 0.0f) l.direction = glm::normalize(towards);
    }
    return s;
}

ExploreResult ExploreSession::render(const ExploreParams& p) {
    const Clock::time_point start = Clock::now();
    ExploreResult r;
    const Scene atKnob = sceneFor(p, true);
    Clock::time_point t = Clock::now();
    raster::Options ro;
    ro.render = atKnob.render;
    ro.render.shading = p.shading;
    ro.width = width_;
    ro.height = height_;
    ro.backend = backend_;
    ro.programCache = "none";  // explore writes no file
    ro.normals = false;
    ro.liveValues = true;  // a light or material edit reuses the program
    raster::Rasterizer rasterizer(atKnob, ro);
    rendered_ = false;
    flip_.reset();
    raster_ = rasterizer.draw();
    const Frame& raster = raster_;
    r.timings.raster = msSince(t);

    // The reference: exact surfaces at the GL's sample positions, which no
    // tessellation changes; rendered again only when what it shows changed.
    Scene atOne = sceneFor(p, false);
    atOne.render.shading = Shading::Exact;
    const std::uint64_t key = fingerprint(atOne);
    if (!haveReference_ || key != referenceKey_) {
        t = Clock::now();
        RenderJob job;
        job.renderer = Renderer::Raytrace;
        job.render = atOne.render;
        job.width = width_;
        job.height = height_;
        job.threads = threads_;
        job.samplePositions = rasterizer.samplePositions();
        reference_ = renderFrame(atOne, job).frame;
        r.timings.reference = msSince(t);
        const Clock::time_point e = Clock::now();
        referencePng_ = png(compare::frameToRgb(reference_, threads_), threads_);
        r.timings.encode += msSince(e);
        referenceKey_ = key;
        haveReference_ = true;
        r.referenceRendered = true;
    }

    t = Clock::now();
    const compare::CompareOptions copt = compareOptionsFor(atKnob, 0.01, threads_);
    const compare::CompareResult c = compare::compareFrames(reference_, raster, copt);
    r.interior = figuresOf(c.regions[int(compare::Region::Interior)]);
    r.all.pixels = c.pixels;
    if (c.pixels > c.nonFinite.either) r.all.max = c.max.value, r.all.rmse = c.rmsError;
    compare::HeatmapOptions heat;
    heat.threads = threads_;
    const compare::RgbImage heatmap =
        renderPicture(Picture::Heatmap, reference_, raster, c, copt, heat);
    const compare::RgbImage attribution =
        renderPicture(Picture::Attribution, reference_, raster, c, copt, heat);
    r.timings.compare = msSince(t);

    t = Clock::now();
    r.raster = png(compare::frameToRgb(raster, threads_), threads_);
    r.heatmap = png(heatmap, threads_);
    r.attribution = png(attribution, threads_);
    r.reference = referencePng_;
    r.timings.encode += msSince(t);
    params_ = p;
    rendered_ = true;
    r.timings.total = msSince(start);
    return r;
}

const ExploreSession::Flip& ExploreSession::flip() {
    if (flip_) return *flip_;
    const Clock::time_point start = Clock::now();
    Flip f;
    if (rendered_) {
        std::vector<std::uint8_t> mask(reference_.pixelCount(), 0);
        bool finite = true;
        for (std::size_t i = 0; i < mask.size(); ++i) {
            mask[i] = reference_.objectId[i] != kNoHit;
            const glm::vec4& c = raster_.rgba[i];
            finite = finite && std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b);
        }
        compare::FlipOptions o;
        o.mask = mask;
        o.threads = threads_;
        const compare::FlipResult r = compare::flipFrames(reference_, raster_, o);
        f.pixels = r.stats.pixels;
        if (finite && f.pixels > 0) f.mean = r.stats.mean;
    }
    f.ms = msSince(start);
    flip_ = f;
    return *flip_;
}

}  // namespace shadediff::pipeline
