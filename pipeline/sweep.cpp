#include "pipeline/sweep.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <future>
#include <map>
#include <optional>
#include <set>
#include <tuple>

#include <nlohmann/json.hpp>

#include "src/load/scene_loader.h"
#include "src/scene/camera.h"
#include "src/util/clock.h"
#include "src/util/error.h"
#include "src/util/files.h"
#include "src/util/memory.h"

namespace shadediff::pipeline {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

auto key(const SweepConfig& c) {
    return std::make_tuple(int(c.renderer), int(c.shading), int(c.reflection), c.tessellation,
                           c.msaa, c.spp, c.width, c.height);
}

// Replaces field `member` of every config by each value of `values` in turn.
template <typename T, typename Set>
void product(std::vector<SweepConfig>& configs, const std::vector<T>& values, Set set) {
    if (values.empty()) return;
    std::vector<SweepConfig> next;
    for (const SweepConfig& c : configs)
        for (const T& v : values) {
            SweepConfig d = c;
            set(d, v);
            next.push_back(d);
        }
    configs = std::move(next);
}

// An exact reference render, cached in DIR/cache under a name made of
// everything that decides it (the scene's fingerprint included): a reference
// whose files are there and readable is reused, else rendered and cached.
class References {
public:
    References(const Scene& scene, const SweepOptions& options, double tessellation)
        : scene_(scene), options_(options), tessellation_(tessellation) {}

    // The supersampled reference of a size and reflection model.
    const Frame& pixel(int width, int height, Reflection reflection) {
        return get("pixel", width, height, reflection, {},
                   "spp" + std::to_string(options_.referenceSpp));
    }

    // The exact render at these sample positions (one frame per position
    // set; `positionsName` says where they come from).
    const Frame& shading(int width, int height, Reflection reflection,
                         const std::vector<glm::vec2>& positions, const std::string& name) {
        return get("shading", width, height, reflection, positions, name);
    }

    std::vector<SweepReference> list() const {
        std::vector<SweepReference> out;
        for (const auto& [k, e] : entries_) out.push_back(e.info);
        return out;
    }

private:
    struct Entry {
        SweepReference info;
        Frame frame;
    };

    const Frame& get(const std::string& kind, int width, int height, Reflection reflection,
                     const std::vector<glm::vec2>& positions, const std::string& positionsName) {
        std::uint64_t h = 1469598103934665603ull;  // FNV-1a of the positions' bits
        for (const glm::vec2& p : positions)
            for (float f : {p.x, p.y}) {
                std::uint32_t bits;
                std::memcpy(&bits, &f, 4);
                h = (h ^ bits) * 1099511628211ull;
            }
        const auto k = std::make_tuple(kind, width, height, int(reflection), h);
        if (auto it = entries_.find(k); it != entries_.end()) return it->second.frame;
        Entry& e = entries_[k];
        SweepReference& r = e.info;
        r.kind = kind;
        r.width = width;
        r.height = height;
        r.reflection = reflection;
        r.samples = positions.empty() ? options_.referenceSpp : int(positions.size());
        r.positions = positionsName;
        r.tessellation = tessellation_;
        char name[200];
        std::snprintf(name, sizeof name, "cache/%s-%dx%d-%s-%s-t%g-%016llx-%016llx", kind.c_str(),
                      width, height, toString(reflection), positionsName.c_str(), tessellation_,
                      static_cast<unsigned long long>(fingerprint(scene_)),
                      static_cast<unsigned long long>(h));
        r.file = std::string(name) + ".exr";
        const fs::path exr = fs::path(options_.dir) / r.file,
                       meta = fs::path(options_.dir) / (std::string(name) + ".json");
        std::error_code ec;
        if (fs::is_regular_file(exr, ec) && fs::is_regular_file(meta, ec)) {
            try {
                const json m = json::parse(readTextFile(meta.string()));
                e.frame = readFrame(exr.string());
                if (e.frame.width == width && e.frame.height == height && e.frame.hasIds()) {
                    r.seconds = m.at("seconds").get<double>();
                    r.cached = true;
                    return e.frame;
                }
            } catch (const std::exception&) {
                // An unreadable cache entry is rendered again and replaced.
            }
        }
        RenderJob job;
        job.renderer = Renderer::Raytrace;
        job.render = scene_.render;
        job.render.shading = Shading::Exact;
        job.render.reflection = reflection;
        job.render.spp = options_.referenceSpp;
        job.samplePositions = positions;
        job.width = width;
        job.height = height;
        job.threads = options_.threads;
        RenderOutput out = renderFrame(scene_, job);
        e.frame = std::move(out.frame);
        r.seconds = out.timings.setupSeconds + out.timings.renderSeconds;
        fs::create_directories(exr.parent_path(), ec);
        writeFrame(e.frame, exr.string());
        writeFileAtomically(meta.string(), json{{"seconds", r.seconds},
                                                {"samples", r.samples},
                                                {"positions", positionsName},
                                                {"tessellation", tessellation_},
                                                {"triangles", scene_.triangleCount()}}
                                                   .dump(2) +
                                               "\n");
        return e.frame;
    }

    const Scene& scene_;
    const SweepOptions& options_;
    double tessellation_;
    std::map<std::tuple<std::string, int, int, int, std::uint64_t>, Entry> entries_;
};

// The comparisons' memory, one per comparison of a configuration, kept
// across configurations (fresh, it page-faults in: compare/figures.h).
using Scratch = std::array<compare::SweepScratch, 2>;

// Renders one configuration `repeat` times after a warm-up, colour only
// (the method's own frame: SweepMeasured::Instrument), then once, untimed,
// with the ids and depth the regions need; compares the last timed frame's
// colour, with those AOVs, with the pixel reference and with the exact
// render at its own sample positions. `frame` and `aovFrame` are the
// caller's, kept across configurations: the rasterizer draws into their
// memory when the size is the same, so no configuration page-faults a new
// frame in (~3 ms per MiB on this project's VM). The rasterizer's warm-up is
// a draw clipped to one pixel (Rasterizer::warmUp): the program's first-draw
// cost without a frame's work. On return `aovFrame` holds the timed colour
// with the AOV pass's AOVs.
SweepMeasured measure(const Scene& scene, const SweepConfig& c, const SweepOptions& o,
                      References& refs, Frame& frame, Frame& aovFrame, Scratch& scratch) {
    SweepMeasured m;
    m.triangles = scene.triangleCount();
    const bool peak = resetPeakResident();
    const std::size_t before = residentBytes();
    std::vector<double> frames, setups;
    RenderJob job;
    job.renderer = c.renderer;
    job.render = scene.render;
    job.render.shading = c.shading;
    job.render.reflection = c.reflection;
    job.render.msaa = c.msaa;
    job.render.spp = c.spp;
    job.width = c.width;
    job.height = c.height;
    job.threads = o.threads;
    job.backend = o.backend;
    std::vector<glm::vec2> positions;
    std::string positionsName;
    SweepMeasured::Instrument& instrument = m.instrument;
    // The memory of the timed pass: read before the AOV pass.
    auto memory = [&] {
        const std::size_t high = peakResidentBytes();
        m.peakRssMiB = double(peak ? high : std::max(high, residentBytes())) / 1048576.0;
        m.rssGrowthMiB = (double(high) - double(before)) / 1048576.0;
    };
    if (c.renderer == Renderer::Raster) {
        raster::Options timed = rasterOptions(job);
        timed.aovs = false;
        Clock::time_point t = Clock::now();
        std::optional<raster::Rasterizer> r(std::in_place, scene, timed);
        setups.push_back(secondsSince(t));
        r->warmUp(frame);  // the program's machine code, GL's lazy state, the frame's memory
        for (int i = 0; i < o.repeat; ++i) {
            t = Clock::now();
            r->draw(frame);
            frames.push_back(secondsSince(t));
        }
        positions = r->samplePositions();
        positionsName = c.msaa > 1 ? "gl-msaa-" + std::to_string(r->timings().samples) : "centre";
        instrument.timedAovTargets = r->timings().aovTargets;
        instrument.timedAovValues = r->timings().aovValuesRead;
        memory();
        r.reset();  // its program and targets back to the context's pool
        raster::Options withAovs = rasterOptions(job);
        withAovs.normals = false;  // the regions read ids and depth
        raster::Rasterizer a(scene, withAovs);
        a.warmUp(aovFrame);
        t = Clock::now();
        a.draw(aovFrame);
        instrument.aovPassMs = 1e3 * secondsSince(t);
    } else {
        raytrace::Options ro = raytraceOptions(job);
        ro.aovs = false;
        raytrace::Timings t;
        frame = raytrace::render(scene, ro, &t);  // warm-up
        for (int i = 0; i < o.repeat; ++i) {
            frame = raytrace::render(scene, ro, &t);
            setups.push_back(t.sceneBuildSeconds);
            frames.push_back(t.renderSeconds);
        }
        instrument.timedAovValues = t.aovPixels;
        memory();
        positions = samplePattern(std::max(1, c.spp));
        positionsName = c.spp > 1 ? "spp-" + std::to_string(c.spp) : "centre";
        ro.aovs = true;
        aovFrame = raytrace::render(scene, ro, &t);
        instrument.aovPassMs = 1e3 * t.renderSeconds;
    }
    // The timed colour with the AOV pass's AOVs (both rgba planes kept).
    instrument.colourIdentical = frame.rgba.size() == aovFrame.rgba.size() &&
                                 std::memcmp(frame.rgba.data(), aovFrame.rgba.data(),
                                             frame.rgba.size() * sizeof(glm::vec4)) == 0;
    frame.rgba.swap(aovFrame.rgba);
    m.setupMs = 1e3 * median(setups);
    m.frameMedianMs = 1e3 * median(frames);
    m.frameMinMs = 1e3 * *std::min_element(frames.begin(), frames.end());
    m.frameMaxMs = 1e3 * *std::max_element(frames.begin(), frames.end());
    for (double f : frames) m.framesTotalMs += 1e3 * f;
    // The references first (rendered here when neither cached nor kept;
    // a map's elements stay put as others are added), then the two
    // comparisons side by side: each is single-threaded (~1.6 ms at 480x360).
    const Frame& pixelReference = refs.pixel(c.width, c.height, c.reflection);
    const Frame& shadingReference =
        refs.shading(c.width, c.height, c.reflection, positions, positionsName);
    compare::RegionRule rule;
    rule.silhouetteDepth = o.silhouetteDepth;
    std::future<compare::SweepErrors> pixel = std::async(std::launch::async, [&] {
        return compare::sweepErrors(pixelReference, aovFrame, o.threshold, 3, &scratch[0], rule);
    });
    const compare::SweepErrors s =
        compare::sweepErrors(shadingReference, aovFrame, o.threshold, 3, &scratch[1], rule);
    m.pixel = pixel.get().all;
    m.interior = s.interior;
    m.shading = s.all;
    if (o.wantsFlip()) {
        // The frames are linear float: HDR-FLIP, with the defaults of compare --flip.
        compare::FlipOptions f;
        f.hdr = true;
        f.threads = o.threads;
        m.flip = compare::flipFrames(pixelReference, aovFrame, f).stats;
    }
    return m;
}

// The configurations on the Pareto front of (frame time, error): no other is
// at least as fast and at least as accurate, and better in one.
void markPareto(std::vector<SweepMeasured>& ms, SweepMetric which) {
    for (SweepMeasured& m : ms) {
        m.pareto = true;
        for (const SweepMeasured& o : ms) {
            const double t = m.frameMedianMs, e = metric(m, which);
            const double ot = o.frameMedianMs, oe = metric(o, which);
            if (&o != &m && ot <= t && oe <= e && (ot < t || oe < e)) {
                m.pareto = false;
                break;
            }
        }
    }
}

// Series of the plots: configurations grouped by everything but tessellation,
// named by the fields that vary across the sweep.
std::string seriesName(const SweepConfig& c, const std::vector<SweepConfig>& all) {
    auto varies = [&](auto field) {
        for (const SweepConfig& o : all)
            if (field(o) != field(all[0])) return true;
        return false;
    };
    std::string s;
    auto add = [&](const std::string& part) { s += (s.empty() ? "" : " ") + part; };
    if (varies([](const SweepConfig& x) { return x.renderer; })) add(toString(c.renderer));
    add(toString(c.shading));
    if (varies([](const SweepConfig& x) { return x.reflection; })) add(toString(c.reflection));
    if (varies([](const SweepConfig& x) { return x.msaa; }) && c.renderer == Renderer::Raster)
        add("msaa " + std::to_string(c.msaa));
    if (varies([](const SweepConfig& x) { return x.spp; }) && c.renderer == Renderer::Raytrace)
        add("spp " + std::to_string(c.spp));
    if (varies([](const SweepConfig& x) { return x.width * 100000 + x.height; }))
        add(std::to_string(c.width) + "x" + std::to_string(c.height));
    return s;
}

std::vector<SweepSeries> convergence(const std::vector<SweepConfig>& configs,
                                     const std::vector<SweepMeasured>& measured) {
    std::vector<SweepSeries> out;
    for (std::size_t i = 0; i < configs.size(); ++i) {
        const std::string name = seriesName(configs[i], configs);
        auto it = std::find_if(out.begin(), out.end(),
                               [&](const SweepSeries& s) { return s.name == name; });
        if (it == out.end()) {
            out.push_back({name, {}, {}, {}, {}});
            it = out.end() - 1;
        }
        it->configs.push_back(i);
    }
    for (SweepSeries& s : out) {
        std::vector<glm::dvec2> pixel, interior;
        for (std::size_t i : s.configs) {
            pixel.emplace_back(configs[i].tessellation, measured[i].pixel.rmse);
            interior.emplace_back(configs[i].tessellation, measured[i].interior.rmse);
        }
        s.pixelFit = compare::fitLogLog(pixel);
        s.interiorFit = compare::fitLogLog(interior);
        for (std::size_t k = 1; k < interior.size(); ++k) {
            const double dx = std::log10(interior[k].x / interior[k - 1].x);
            const double dy = std::log10(interior[k].y / interior[k - 1].y);
            s.localInteriorSlopes.push_back(dx != 0 && std::isfinite(dy) ? dy / dx : NAN);
        }
    }
    return out;
}

SweepTarget findTarget(const SweepResult& r, const SweepOptions& o,
                       const std::vector<SweepReference>& refs) {
    SweepTarget t;
    t.metric = o.targetMetric;
    t.error = *o.targetError;
    t.lowest = INFINITY;
    for (std::size_t i = 0; i < r.configs.size(); ++i) {
        const double e = metric(r.measured[i], o.targetMetric);
        t.lowest = std::min(t.lowest, e);
        if (e <= t.error &&
            (!t.best || r.measured[i].frameMedianMs < r.measured[*t.best].frameMedianMs))
            t.best = i;
    }
    if (!t.best) return t;
    const SweepConfig& c = r.configs[*t.best];
    for (const SweepReference& ref : refs)
        if (ref.kind == "pixel" && ref.width == c.width && ref.height == c.height &&
            ref.reflection == c.reflection)
            t.referenceMs = 1e3 * ref.seconds;
    t.speedup = t.referenceMs / r.measured[*t.best].frameMedianMs;
    return t;
}

}  // namespace

std::string label(const SweepConfig& c) {
    char t[32];
    std::snprintf(t, sizeof t, "%g", c.tessellation);
    std::string s = std::string(toString(c.renderer)) + " " + toString(c.shading) + " t=" + t;
    if (c.renderer == Renderer::Raster && c.msaa > 1) s += " msaa=" + std::to_string(c.msaa);
    if (c.renderer == Renderer::Raytrace && c.spp > 1) s += " spp=" + std::to_string(c.spp);
    return s;
}

bool SweepAxes::empty() const {
    return renderer.empty() && shading.empty() && reflection.empty() && tessellation.empty() &&
           msaa.empty() && spp.empty() && size.empty();
}

SweepAxes defaultSweepAxes() {
    SweepAxes a;
    a.shading = {Shading::Flat, Shading::Gouraud, Shading::Phong};
    a.tessellation = {1, 2, 4, 8, 16};
    return a;
}

std::vector<SweepConfig> expandSweep(const SweepAxes& axes, const SweepConfig& base, int& skipped) {
    std::vector<SweepConfig> configs{base};
    product(configs, axes.renderer, [](SweepConfig& c, Renderer v) { c.renderer = v; });
    product(configs, axes.shading, [](SweepConfig& c, Shading v) { c.shading = v; });
    product(configs, axes.reflection, [](SweepConfig& c, Reflection v) { c.reflection = v; });
    product(configs, axes.tessellation, [](SweepConfig& c, double v) { c.tessellation = v; });
    product(configs, axes.msaa, [](SweepConfig& c, int v) { c.msaa = v; });
    product(configs, axes.spp, [](SweepConfig& c, int v) { c.spp = v; });
    product(configs, axes.size, [](SweepConfig& c, glm::ivec2 v) {
        c.width = v.x;
        c.height = v.y;
    });
    std::vector<SweepConfig> out;
    std::set<decltype(key(base))> seen;
    skipped = 0;
    for (SweepConfig c : configs) {
        if (c.renderer == Renderer::Raster && c.shading == Shading::Exact) {
            ++skipped;
            continue;
        }
        if (c.renderer == Renderer::Raster) c.spp = 1;
        if (c.renderer == Renderer::Raytrace) c.msaa = 1;
        if (seen.insert(key(c)).second) out.push_back(c);
    }
    return out;
}

const char* toString(SweepMetric m) {
    switch (m) {
        case SweepMetric::Rmse:
            return "rmse";
        case SweepMetric::MeanAbs:
            return "mean-abs";
        case SweepMetric::P99:
            return "p99";
        case SweepMetric::Max:
            return "max";
        case SweepMetric::PercentOver:
            return "percent-over";
        case SweepMetric::InteriorRmse:
            return "interior-rmse";
        case SweepMetric::InteriorP99:
            return "interior-p99";
        case SweepMetric::InteriorMax:
            return "interior-max";
        case SweepMetric::FlipMean:
            return "flip-mean";
    }
    return "?";
}

double metric(const SweepMeasured& m, SweepMetric which) {
    switch (which) {
        case SweepMetric::Rmse:
            return m.pixel.rmse;
        case SweepMetric::MeanAbs:
            return m.pixel.meanAbs;
        case SweepMetric::P99:
            return m.pixel.p99;
        case SweepMetric::Max:
            return m.pixel.max;
        case SweepMetric::PercentOver:
            return m.pixel.percentOver;
        case SweepMetric::InteriorRmse:
            return m.interior.rmse;
        case SweepMetric::InteriorP99:
            return m.interior.p99;
        case SweepMetric::InteriorMax:
            return m.interior.max;
        case SweepMetric::FlipMean:
            return m.flip ? m.flip->mean : NAN;
    }
    return NAN;
}

SweepResult sweep(const Scene& base, const SweepOptions& o) {
    SweepResult r;
    r.sceneName = base.name;
    r.sceneFile = base.file;
    r.fingerprint = fingerprint(base);
    r.repeat = o.repeat;
    r.threshold = o.threshold;
    r.silhouetteDepth = o.silhouetteDepth;
    r.referenceSpp = o.referenceSpp;
    r.flip = o.wantsFlip();
    if (o.repeat < 1) throw Error(ExitCode::Usage, "sweep: --repeat must be at least 1");

    SweepConfig first;
    first.shading = base.render.shading == Shading::Exact ? Shading::Phong : base.render.shading;
    first.reflection = base.render.reflection;
    first.msaa = base.render.msaa;
    first.spp = base.render.spp;
    first.width = o.width > 0 ? o.width : base.image.width;
    first.height = o.height > 0 ? o.height : base.image.height;
    r.configs = expandSweep(o.axes.empty() ? defaultSweepAxes() : o.axes, first, r.skipped);
    if (r.configs.empty())
        throw Error(ExitCode::Usage,
                    "sweep: no configuration can run (the rasterizer has no exact mode)");

    // The references are exact surfaces (docs/design.md), which no tessellation
    // changes; a mesh has no tessellation knob.
    r.referenceTessellation = o.referenceTessellation > 0 ? o.referenceTessellation : 1.0;

    std::error_code ec;
    fs::create_directories(o.dir, ec);
    if (ec || !fs::is_directory(o.dir))
        throw Error(ExitCode::BadInput,
                    "sweep: cannot create the output folder " + o.dir + ": " + ec.message());
    checkWritableLocation(o.dir + "/sweep.csv");

    // Scenes per tessellation (the base as loaded is tessellation 1).
    std::map<double, Scene> scenes;
    scenes.emplace(1.0, base);
    auto sceneAt = [&](double t) -> const Scene& {
        auto it = scenes.find(t);
        if (it != scenes.end()) return it->second;
        LoadOptions lo;
        lo.tessellation = t;
        return scenes.emplace(t, loadScene(base.file, withEnvironmentLimits(lo))).first->second;
    };
    const Scene& refScene = sceneAt(r.referenceTessellation);
    References refs(refScene, o, r.referenceTessellation);

    const double steps = double(r.configs.size());
    Frame frame, aovFrame;  // every configuration's timed and AOV frames, in turn
    Scratch scratch;
    for (std::size_t i = 0; i < r.configs.size(); ++i) {
        const SweepConfig& c = r.configs[i];
        r.measured.push_back(
            measure(sceneAt(c.tessellation), c, o, refs, frame, aovFrame, scratch));
        if (o.progress) o.progress(double(i + 1) / steps);
    }
    markPareto(r.measured, SweepMetric::Rmse);
    r.series = convergence(r.configs, r.measured);
    r.references = refs.list();
    if (o.targetError) r.target = findTarget(r, o, r.references);
    return r;
}

}  // namespace shadediff::pipeline
