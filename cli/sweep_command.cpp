// shadediff sweep: speed versus accuracy. Renders the configurations named by
// --vary (the cartesian product of their values), times each, compares each
// against one cached, supersampled exact reference of the same size, and
// writes sweep.csv, sweep.json and the plots (docs/sweep.md).
#include "cli/sweep_command.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "compare/figures.h"
#include "raster/rasterizer.h"
#include "raytrace/raytracer.h"
#include "cli/progress.h"
#include "src/error.h"
#include "src/files.h"
#include "src/frame.h"
#include "src/memory.h"
#include "report/plot.h"

namespace shadediff::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

struct SweepArgs {
    std::string scene;
    std::string dir = "out/sweep";
    std::vector<std::string> vary;
    double targetError = -1;  // < 0: none
    std::string targetMetric = "rmse";
    int repeat = 5;
    int referenceSpp = 16;
    double referenceTessellation = 0;  // 0: 4 x the largest swept
    double threshold = 0.01;
    std::string size;
    std::string backend = "osmesa";
    int threads = 0;
};

// One point of the sweep. Fields a renderer ignores are normalised (msaa 1
// for the ray tracer, spp 1 for the rasterizer) so equal work is one config.
struct Config {
    std::string renderer = "raster";  // "raster" or "raytrace"
    Shading shading = Shading::Phong;
    Reflection reflection = Reflection::BlinnPhong;
    double tessellation = 1.0;
    int msaa = 1, spp = 1;
    int width = 0, height = 0;

    auto key() const {
        return std::make_tuple(renderer, int(shading), int(reflection), tessellation, msaa, spp,
                               width, height);
    }
};

struct Measured {
    std::size_t triangles = 0;
    double setupMs = 0, frameMedianMs = 0, frameMinMs = 0, frameMaxMs = 0;
    double peakRssMiB = 0, rssGrowthMiB = 0;
    compare::SweepErrors errors;
    bool pareto = false;
};

struct Reference {
    std::string file;  // relative to DIR
    double seconds = 0;
    bool cached = false;
    Frame frame;
};

const char* const kKeys[] = {"renderer", "shading", "reflection", "tessellation",
                             "msaa",     "spp",     "size"};

double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string num(double v, const char* format = "%.4g") {
    if (std::isnan(v)) return "nan";
    char b[32];
    std::snprintf(b, sizeof b, format, v);
    return b;
}

[[noreturn]] void usage(const std::string& what) { throw Error(ExitCode::Usage, "sweep: " + what); }

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) out.push_back(item);
    if (!s.empty() && s.back() == ',') out.push_back("");
    return out;
}

double positiveNumber(const std::string& key, const std::string& v) {
    std::size_t used = 0;
    double d = 0;
    try {
        d = std::stod(v, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != v.size() || !(d > 0) || !std::isfinite(d))
        usage("--vary " + key + ": \"" + v + "\" is not a positive number");
    return d;
}

int positiveInt(const std::string& key, const std::string& v, int max) {
    const double d = positiveNumber(key, v);
    if (d != std::floor(d) || d > max)
        usage("--vary " + key + ": \"" + v + "\" is not a whole number in 1.." +
              std::to_string(max));
    return int(d);
}

Shading shadingValue(const std::string& v) {
    if (v == "flat") return Shading::Flat;
    if (v == "gouraud") return Shading::Gouraud;
    if (v == "phong") return Shading::Phong;
    if (v == "exact") return Shading::Exact;
    usage("--vary shading: \"" + v + "\" is not one of flat, gouraud, phong, exact");
}

Reflection reflectionValue(const std::string& v) {
    if (std::optional<Reflection> r = parseReflection(v)) return *r;
    usage("--vary reflection: \"" + v + "\" is not one of " + reflectionNames());
}

// --vary KEY=V1,V2,... -> KEY -> values (still text, validated).
std::map<std::string, std::vector<std::string>> parseVary(const std::vector<std::string>& vary) {
    std::map<std::string, std::vector<std::string>> axes;
    for (const std::string& v : vary) {
        const std::size_t eq = v.find('=');
        if (eq == std::string::npos) usage("--vary \"" + v + "\": expected KEY=V1,V2,...");
        const std::string key = v.substr(0, eq);
        if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
            usage("--vary \"" + v + "\": unknown key \"" + key +
                  "\" (keys: renderer, shading, reflection, tessellation, msaa, spp, size)");
        if (axes.count(key)) usage("--vary " + key + " given twice");
        std::vector<std::string> values = splitList(v.substr(eq + 1));
        if (values.empty()) usage("--vary " + key + ": no values");
        for (const std::string& x : values) {
            if (x.empty()) usage("--vary " + key + ": an empty value in \"" + v + "\"");
            if (key == "renderer" && x != "raster" && x != "raytrace")
                usage("--vary renderer: \"" + x + "\" is not one of raster, raytrace");
            if (key == "shading") shadingValue(x);
            if (key == "reflection") reflectionValue(x);
            if (key == "tessellation") positiveNumber(key, x);
            if (key == "msaa") positiveInt(key, x, 16);
            if (key == "spp") positiveInt(key, x, 256);
            if (key == "size") {
                int w, h;
                parseSize(x, w, h);
            }
        }
        axes[key] = values;
    }
    return axes;
}

// The cartesian product of the axes, in the order of kKeys, the last key
// varying fastest. Combinations that cannot run (raster + exact) are
// dropped and counted in `skipped`; duplicates after normalisation too.
std::vector<Config> expand(const std::map<std::string, std::vector<std::string>>& axes,
                           const Config& base, int& skipped) {
    std::vector<Config> configs{base};
    for (const char* key : kKeys) {
        auto it = axes.find(key);
        if (it == axes.end()) continue;
        std::vector<Config> next;
        for (const Config& c : configs)
            for (const std::string& v : it->second) {
                Config d = c;
                const std::string k = key;
                if (k == "renderer") d.renderer = v;
                if (k == "shading") d.shading = shadingValue(v);
                if (k == "reflection") d.reflection = reflectionValue(v);
                if (k == "tessellation") d.tessellation = positiveNumber(k, v);
                if (k == "msaa") d.msaa = positiveInt(k, v, 16);
                if (k == "spp") d.spp = positiveInt(k, v, 256);
                if (k == "size") parseSize(v, d.width, d.height);
                next.push_back(d);
            }
        configs = std::move(next);
    }
    std::vector<Config> out;
    std::set<decltype(base.key())> seen;
    skipped = 0;
    for (Config c : configs) {
        if (c.renderer == "raster" && c.shading == Shading::Exact) {
            ++skipped;
            continue;
        }
        if (c.renderer == "raster") c.spp = 1;
        if (c.renderer == "raytrace") c.msaa = 1;
        if (seen.insert(c.key()).second) out.push_back(c);
    }
    return out;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double metric(const Measured& m, const std::string& name) {
    const compare::ErrorFigures& a = m.errors.all;
    const compare::ErrorFigures& i = m.errors.interior;
    if (name == "rmse") return a.rmse;
    if (name == "mean-abs") return a.meanAbs;
    if (name == "p99") return a.p99;
    if (name == "max") return a.max;
    if (name == "percent-over") return a.percentOver;
    if (name == "interior-rmse") return i.rmse;
    if (name == "interior-p99") return i.p99;
    return i.max;  // "interior-max"
}

std::string label(const Config& c) {
    std::string s = c.renderer + " " + toString(c.shading) + " t=" + num(c.tessellation, "%g");
    if (c.renderer == "raster" && c.msaa > 1) s += " msaa=" + std::to_string(c.msaa);
    if (c.renderer == "raytrace" && c.spp > 1) s += " spp=" + std::to_string(c.spp);
    return s;
}

json figuresJson(const compare::ErrorFigures& f) {
    return {{"pixels", f.pixels},
            {"rmse", f.rmse},
            {"mean_abs", f.meanAbs},
            {"p99", f.p99},
            {"max", f.max},
            {"percent_over", f.percentOver},
            {"non_finite", f.nonFinite}};
}

// The reference of one (size, reflection): from DIR/cache when a file made
// from the same scene fingerprint and options is there, else rendered and
// cached.
Reference reference(const Scene& refScene, const Config& c, const SweepArgs& a,
                    double tessellation) {
    char name[160];
    std::snprintf(name, sizeof name, "cache/reference-%dx%d-%s-spp%d-t%g-%016llx", c.width,
                  c.height, toString(c.reflection), a.referenceSpp, tessellation,
                  static_cast<unsigned long long>(fingerprint(refScene)));
    Reference r;
    r.file = std::string(name) + ".exr";
    const fs::path exr = fs::path(a.dir) / r.file,
                   meta = fs::path(a.dir) / (std::string(name) + ".json");
    std::error_code ec;
    if (fs::is_regular_file(exr, ec) && fs::is_regular_file(meta, ec)) {
        try {
            const json m = json::parse(readFile(meta.string()));
            r.frame = readFrame(exr.string());
            if (r.frame.width == c.width && r.frame.height == c.height && r.frame.hasIds()) {
                r.seconds = m.at("seconds").get<double>();
                r.cached = true;
                return r;
            }
        } catch (const std::exception&) {
            // An unreadable cache entry is rendered again and replaced.
        }
    }
    raytrace::Options o;
    o.render = refScene.render;
    o.render.shading = Shading::Exact;
    o.render.reflection = c.reflection;
    o.render.spp = a.referenceSpp;
    o.width = c.width;
    o.height = c.height;
    o.threads = a.threads;
    raytrace::Timings t;
    r.frame = raytrace::render(refScene, o, &t);
    r.seconds = t.sceneBuildSeconds + t.renderSeconds;
    fs::create_directories(exr.parent_path(), ec);
    writeFrame(r.frame, exr.string());
    writeFileAtomically(meta.string(), json{{"seconds", r.seconds},
                                            {"spp", a.referenceSpp},
                                            {"tessellation", tessellation},
                                            {"triangles", refScene.triangleCount()}}
                                               .dump(2) +
                                           "\n");
    return r;
}

// Renders one configuration `repeat` times after a warm-up and compares the
// last frame with the reference.
Measured measure(const Scene& scene, const Config& c, const SweepArgs& a, const Frame& ref) {
    Measured m;
    m.triangles = scene.triangleCount();
    const bool peak = resetPeakResident();
    const std::size_t before = residentBytes();
    std::vector<double> frames, setups;
    Frame frame;
    if (c.renderer == "raster") {
        raster::Options o;
        o.render = scene.render;
        o.render.shading = c.shading;
        o.render.reflection = c.reflection;
        o.render.msaa = c.msaa;
        o.width = c.width;
        o.height = c.height;
        o.backend = a.backend == "egl" ? raster::Backend::Egl : raster::Backend::OSMesa;
        Clock::time_point t = Clock::now();
        raster::Rasterizer r(scene, o);
        setups.push_back(since(t));
        r.draw(frame);  // warm-up: first-touch of the frame and GL's lazy state
        for (int i = 0; i < a.repeat; ++i) {
            t = Clock::now();
            r.draw(frame);
            frames.push_back(since(t));
        }
    } else {
        raytrace::Options o;
        o.render = scene.render;
        o.render.shading = c.shading;
        o.render.reflection = c.reflection;
        o.render.spp = c.spp;
        o.width = c.width;
        o.height = c.height;
        o.threads = a.threads;
        raytrace::Timings t;
        frame = raytrace::render(scene, o, &t);  // warm-up
        for (int i = 0; i < a.repeat; ++i) {
            frame = raytrace::render(scene, o, &t);
            setups.push_back(t.sceneBuildSeconds);
            frames.push_back(t.renderSeconds);
        }
    }
    m.setupMs = 1e3 * median(setups);
    m.frameMedianMs = 1e3 * median(frames);
    m.frameMinMs = 1e3 * *std::min_element(frames.begin(), frames.end());
    m.frameMaxMs = 1e3 * *std::max_element(frames.begin(), frames.end());
    const std::size_t high = peakResidentBytes();
    m.peakRssMiB = (peak ? high : std::max(high, residentBytes())) / 1048576.0;
    m.rssGrowthMiB = (double(high) - double(before)) / 1048576.0;
    m.errors = compare::sweepErrors(ref, frame, a.threshold);
    return m;
}

// The configurations on the Pareto front of (frame time, error): no other is
// at least as fast and at least as accurate, and better in one.
void markPareto(std::vector<Measured>& ms, const std::string& metricName) {
    for (Measured& m : ms) {
        m.pareto = true;
        for (const Measured& o : ms) {
            const double t = m.frameMedianMs, e = metric(m, metricName);
            const double ot = o.frameMedianMs, oe = metric(o, metricName);
            if (&o != &m && ot <= t && oe <= e && (ot < t || oe < e)) {
                m.pareto = false;
                break;
            }
        }
    }
}

// Series of the plots: configurations grouped by everything but tessellation,
// named by the fields that vary across the sweep.
std::string groupName(const Config& c, const std::vector<Config>& all) {
    auto varies = [&](auto field) {
        for (const Config& o : all)
            if (field(o) != field(all[0])) return true;
        return false;
    };
    std::string s;
    auto add = [&](const std::string& part) { s += (s.empty() ? "" : " ") + part; };
    if (varies([](const Config& x) { return x.renderer; })) add(c.renderer);
    add(toString(c.shading));
    if (varies([](const Config& x) { return int(x.reflection); })) add(toString(c.reflection));
    if (varies([](const Config& x) { return x.msaa; }) && c.renderer == "raster")
        add("msaa " + std::to_string(c.msaa));
    if (varies([](const Config& x) { return x.spp; }) && c.renderer == "raytrace")
        add("spp " + std::to_string(c.spp));
    if (varies([](const Config& x) { return x.width * 100000 + x.height; }))
        add(std::to_string(c.width) + "x" + std::to_string(c.height));
    return s;
}

std::string csvField(double v) { return num(v, "%.6g"); }

void writeCsv(const std::string& path, const std::vector<Config>& cs,
              const std::vector<Measured>& ms) {
    std::string out =
        "renderer,shading,reflection,tessellation,msaa,spp,width,height,triangles,setup_ms,"
        "frame_ms_median,frame_ms_min,frame_ms_max,peak_rss_mib,rss_growth_mib,rmse,mean_abs,p99,"
        "max,percent_over,interior_pixels,interior_rmse,interior_mean_abs,interior_p99,"
        "interior_max,interior_percent_over,pareto\n";
    for (std::size_t i = 0; i < cs.size(); ++i) {
        const Config& c = cs[i];
        const Measured& m = ms[i];
        const compare::ErrorFigures &a = m.errors.all, &n = m.errors.interior;
        out += c.renderer + "," + toString(c.shading) + "," + toString(c.reflection) + "," +
               csvField(c.tessellation) + "," + std::to_string(c.msaa) + "," +
               std::to_string(c.spp) + "," + std::to_string(c.width) + "," +
               std::to_string(c.height) + "," + std::to_string(m.triangles) + "," +
               csvField(m.setupMs) + "," + csvField(m.frameMedianMs) + "," +
               csvField(m.frameMinMs) + "," + csvField(m.frameMaxMs) + "," +
               csvField(m.peakRssMiB) + "," + csvField(m.rssGrowthMiB) + "," + csvField(a.rmse) +
               "," + csvField(a.meanAbs) + "," + csvField(a.p99) + "," + csvField(a.max) + "," +
               csvField(a.percentOver) + "," + std::to_string(n.pixels) + "," + csvField(n.rmse) +
               "," + csvField(n.meanAbs) + "," + csvField(n.p99) + "," + csvField(n.max) + "," +
               csvField(n.percentOver) + "," + (m.pareto ? "1" : "0") + "\n";
    }
    writeFileAtomically(path, out);
}

int sweepJob(const SweepArgs& a, const std::string& commandLine) {
    if (a.repeat < 1) usage("--repeat must be at least 1");
    auto axes = parseVary(a.vary);
    if (a.vary.empty()) {
        axes["shading"] = {"flat", "gouraud", "phong"};
        axes["tessellation"] = {"0.25", "0.5", "1", "2", "4"};
    }

    Scene base = loadSceneArgument(a.scene);
    Config first;
    first.shading = base.render.shading == Shading::Exact ? Shading::Phong : base.render.shading;
    first.reflection = base.render.reflection;
    first.msaa = base.render.msaa;
    first.spp = base.render.spp;
    first.width = base.image.width;
    first.height = base.image.height;
    if (!a.size.empty()) parseSize(a.size, first.width, first.height);
    int skipped = 0;
    std::vector<Config> configs = expand(axes, first, skipped);
    if (configs.empty()) usage("no configuration can run (the rasterizer has no exact mode)");
    if (skipped)
        std::fprintf(stderr,
                     "shadediff: note: %d configuration(s) skipped: the rasterizer has "
                     "no exact mode\n",
                     skipped);

    double maxTess = 0;
    for (const Config& c : configs) maxTess = std::max(maxTess, c.tessellation);
    const double refTess =
        a.referenceTessellation > 0 ? a.referenceTessellation : std::max(1.0, 4 * maxTess);

    std::error_code ec;
    fs::create_directories(a.dir, ec);
    if (ec || !fs::is_directory(a.dir))
        throw Error(ExitCode::BadInput,
                    "sweep: cannot create the output folder " + a.dir + ": " + ec.message());
    checkWritableLocation(a.dir + "/sweep.csv");

    // Scenes per tessellation, the reference scene, references per (size, reflection).
    std::map<double, Scene> scenes;
    scenes.emplace(1.0, base);  // as written: already loaded
    auto sceneAt = [&](double t) -> const Scene& {
        auto it = scenes.find(t);
        if (it != scenes.end()) return it->second;
        LoadOptions lo;
        lo.tessellation = t;
        return scenes.emplace(t, loadScene(base.file, withEnvironmentLimits(lo))).first->second;
    };
    std::map<std::tuple<int, int, int>, Reference> refs;
    for (const Config& c : configs) refs[{c.width, c.height, int(c.reflection)}];

    ProgressBar bar("sweep " + base.name);
    const double steps = double(refs.size() + configs.size());
    int done = 0;
    {
        LoadOptions lo;
        lo.tessellation = refTess;
        const Scene refScene = loadScene(base.file, withEnvironmentLimits(lo));
        for (auto& [key, r] : refs) {
            Config c;
            std::tie(c.width, c.height, std::ignore) = key;
            c.reflection = Reflection(std::get<2>(key));
            r = reference(refScene, c, a, refTess);
            bar.update(++done / steps);
        }
    }

    std::vector<Measured> measured;
    for (const Config& c : configs) {
        const Reference& r = refs.at({c.width, c.height, int(c.reflection)});
        measured.push_back(measure(sceneAt(c.tessellation), c, a, r.frame));
        bar.update(++done / steps);
    }
    markPareto(measured, "rmse");

    // Convergence: error against tessellation per group.
    std::map<std::string, std::vector<std::size_t>> groups;
    std::vector<std::string> groupOrder;
    for (std::size_t i = 0; i < configs.size(); ++i) {
        const std::string g = groupName(configs[i], configs);
        if (!groups.count(g)) groupOrder.push_back(g);
        groups[g].push_back(i);
    }
    json convergence = json::array();
    std::map<std::string, std::pair<plot::LogLogFit, plot::LogLogFit>> fits;
    for (const std::string& g : groupOrder) {
        std::vector<plot::Point> all, interior;
        for (std::size_t i : groups[g]) {
            all.push_back({configs[i].tessellation, measured[i].errors.all.rmse, ""});
            interior.push_back({configs[i].tessellation, measured[i].errors.interior.rmse, ""});
        }
        const plot::LogLogFit fa = plot::fitLogLog(all), fi = plot::fitLogLog(interior);
        fits[g] = {fa, fi};
        json local = json::array();
        for (std::size_t k = 1; k < interior.size(); ++k) {
            const double dx = std::log10(interior[k].x / interior[k - 1].x);
            const double dy = std::log10(interior[k].y / interior[k - 1].y);
            local.push_back(dx != 0 && std::isfinite(dy) ? json(dy / dx) : json(nullptr));
        }
        auto slope = [](const plot::LogLogFit& f) {
            return std::isfinite(f.slope) ? json(f.slope) : json(nullptr);
        };
        convergence.push_back({{"series", g},
                               {"slope_rmse", slope(fa)},
                               {"slope_interior_rmse", slope(fi)},
                               {"local_slopes_interior_rmse", local},
                               {"points", fi.points}});
    }

    // Outputs.
    writeCsv(a.dir + "/sweep.csv", configs, measured);
    json out;
    out["schema"] = "shadediff-sweep/1";
    out["command"] = commandLine;
    out["scene"] = {{"name", base.name}, {"file", base.file}};
    out["threshold"] = a.threshold;
    out["repeat"] = a.repeat;
    out["references"] = json::array();
    for (const auto& [key, r] : refs)
        out["references"].push_back({{"width", std::get<0>(key)},
                                     {"height", std::get<1>(key)},
                                     {"reflection", toString(Reflection(std::get<2>(key)))},
                                     {"spp", a.referenceSpp},
                                     {"tessellation", refTess},
                                     {"file", r.file},
                                     {"seconds", r.seconds},
                                     {"cached", r.cached}});
    out["configurations"] = json::array();
    for (std::size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        const Measured& m = measured[i];
        out["configurations"].push_back(
            {{"renderer", c.renderer},
             {"shading", toString(c.shading)},
             {"reflection", toString(c.reflection)},
             {"tessellation", c.tessellation},
             {"msaa", c.msaa},
             {"spp", c.spp},
             {"width", c.width},
             {"height", c.height},
             {"triangles", m.triangles},
             {"setup_ms", m.setupMs},
             {"frame_ms",
              {{"median", m.frameMedianMs}, {"min", m.frameMinMs}, {"max", m.frameMaxMs}}},
             {"peak_rss_mib", m.peakRssMiB},
             {"rss_growth_mib", m.rssGrowthMiB},
             {"error", figuresJson(m.errors.all)},
             {"interior", figuresJson(m.errors.interior)},
             {"pareto", m.pareto}});
    }
    out["convergence"] = convergence;

    // Plot 1: error against frame time, one series per group, the Pareto front.
    plot::Plot p;
    p.title = base.name + ": error against frame time";
    p.xLabel = "frame time, ms (median of " + std::to_string(a.repeat) + ")";
    p.yLabel = "RMSE against the reference (all pixels)";
    for (const std::string& g : groupOrder) {
        plot::Series s;
        s.name = g;
        for (std::size_t i : groups[g])
            s.points.push_back({measured[i].frameMedianMs, measured[i].errors.all.rmse,
                                "t=" + num(configs[i].tessellation, "%g")});
        p.series.push_back(s);
    }
    {
        std::vector<std::size_t> front;
        for (std::size_t i = 0; i < configs.size(); ++i)
            if (measured[i].pareto) front.push_back(i);
        std::sort(front.begin(), front.end(), [&](std::size_t x, std::size_t y) {
            return measured[x].frameMedianMs < measured[y].frameMedianMs;
        });
        plot::Series s;
        s.name = "Pareto front";
        s.connect = true;
        s.markers = false;
        s.dashed = true;
        s.color = "#000000";
        for (std::size_t i : front)
            s.points.push_back({measured[i].frameMedianMs, measured[i].errors.all.rmse, ""});
        p.series.push_back(s);
    }
    const Reference& ref0 = refs.begin()->second;
    p.notes.push_back("reference: raytrace exact, spp " + std::to_string(a.referenceSpp) +
                      ", t=" + num(refTess, "%g"));
    p.notes.push_back("reference cost: " + num(1e3 * ref0.seconds, "%.0f") + " ms");
    plot::writePlot(p, a.dir + "/sweep");
    out["plots"] = {"sweep.svg", "sweep.png"};

    // Plot 2: error against tessellation, the fitted slopes in the legend.
    std::set<double> tessValues;
    for (const Config& c : configs) tessValues.insert(c.tessellation);
    if (tessValues.size() > 1) {
        plot::Plot q;
        q.title = base.name + ": convergence with tessellation";
        q.xLabel = "tessellation factor (x the scene's segments)";
        q.yLabel = "RMSE against the reference";
        for (const std::string& g : groupOrder) {
            std::vector<std::size_t> idx = groups[g];
            std::sort(idx.begin(), idx.end(), [&](std::size_t x, std::size_t y) {
                return configs[x].tessellation < configs[y].tessellation;
            });
            plot::Series interior, all;
            interior.name = g + " interior, slope " + num(fits[g].second.slope, "%.2f");
            all.name = g + " all, slope " + num(fits[g].first.slope, "%.2f");
            interior.connect = all.connect = true;
            all.dashed = true;
            for (std::size_t i : idx) {
                interior.points.push_back(
                    {configs[i].tessellation, measured[i].errors.interior.rmse, ""});
                all.points.push_back({configs[i].tessellation, measured[i].errors.all.rmse, ""});
            }
            q.series.push_back(interior);
            q.series.push_back(all);
        }
        // Matching colours per group: interior solid, all pixels dashed.
        static const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                               "#E69F00", "#56B4E9", "#000000"};
        for (std::size_t i = 0; i < q.series.size(); ++i)
            q.series[i].color = kColours[(i / 2) % std::size(kColours)];
        q.notes.push_back("slope: least squares on log-log");
        q.notes.push_back("solid: interior, dashed: all pixels");
        plot::writePlot(q, a.dir + "/sweep-convergence");
        out["plots"].push_back("sweep-convergence.svg");
        out["plots"].push_back("sweep-convergence.png");
    }

    // The cheapest configuration that meets --target-error.
    int exitCode = 0;
    std::string targetLine;
    if (a.targetError >= 0) {
        std::optional<std::size_t> best;
        for (std::size_t i = 0; i < configs.size(); ++i)
            if (metric(measured[i], a.targetMetric) <= a.targetError &&
                (!best || measured[i].frameMedianMs < measured[*best].frameMedianMs))
                best = i;
        json target = {{"metric", a.targetMetric}, {"error", a.targetError}};
        if (best) {
            const Config& c = configs[*best];
            const Measured& m = measured[*best];
            const Reference& r = refs.at({c.width, c.height, int(c.reflection)});
            const double ratio = 1e3 * r.seconds / m.frameMedianMs;
            target["configuration"] = *best;
            target["frame_ms"] = m.frameMedianMs;
            target["reference_ms"] = 1e3 * r.seconds;
            target["speedup"] = ratio;
            targetLine = "target " + a.targetMetric + " <= " + num(a.targetError) + ": " +
                         label(c) + " (" + a.targetMetric + " " + num(metric(m, a.targetMetric)) +
                         ", " + num(m.frameMedianMs) + " ms/frame, " + std::to_string(m.triangles) +
                         " triangles): " + num(ratio, "%.3g") + "x cheaper than the reference (" +
                         num(1e3 * r.seconds, "%.0f") + " ms)";
        } else {
            double lowest = INFINITY;
            for (const Measured& m : measured) lowest = std::min(lowest, metric(m, a.targetMetric));
            target["configuration"] = nullptr;
            targetLine = "target " + a.targetMetric + " <= " + num(a.targetError) +
                         ": no configuration meets it (lowest " + num(lowest) + ")";
            exitCode = 2;
        }
        out["target"] = target;
    }
    writeFileAtomically(a.dir + "/sweep.json", out.dump(2) + "\n");

    std::printf("%-8s %-7s %-11s %6s %4s %4s %9s %9s %10s %10s %10s %10s %9s %s\n", "renderer",
                "shading", "reflection", "tess", "msaa", "spp", "size", "triangles", "setup ms",
                "frame ms", "RMSE", "int. RMSE", "% over", "pareto");
    for (std::size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        const Measured& m = measured[i];
        std::printf("%-8s %-7s %-11s %6g %4d %4d %9s %9zu %10.3g %10.3g %10.3g %10.3g %9.3g %s\n",
                    c.renderer.c_str(), toString(c.shading), toString(c.reflection), c.tessellation,
                    c.msaa, c.spp,
                    (std::to_string(c.width) + "x" + std::to_string(c.height)).c_str(), m.triangles,
                    m.setupMs, m.frameMedianMs, m.errors.all.rmse, m.errors.interior.rmse,
                    m.errors.all.percentOver, m.pareto ? "*" : "");
    }
    for (const json& c : convergence)
        std::printf(
            "convergence %s: slope %s (interior), %s (all pixels)\n",
            c["series"].get<std::string>().c_str(),
            c["slope_interior_rmse"].is_null()
                ? "n/a"
                : num(c["slope_interior_rmse"].get<double>(), "%.2f").c_str(),
            c["slope_rmse"].is_null() ? "n/a" : num(c["slope_rmse"].get<double>(), "%.2f").c_str());
    for (const auto& [key, r] : refs)
        std::printf("reference %dx%d %s: %s, %.0f ms%s\n", std::get<0>(key), std::get<1>(key),
                    toString(Reflection(std::get<2>(key))), r.file.c_str(), 1e3 * r.seconds,
                    r.cached ? " (cached)" : "");
    if (!targetLine.empty()) std::printf("%s\n", targetLine.c_str());
    std::printf("sweep: %s\n", fs::absolute(fs::path(a.dir) / "sweep.json").string().c_str());
    return exitCode;
}

}  // namespace

std::vector<Command> registerSweepCommands(CLI::App& app) {
    auto a = std::make_shared<SweepArgs>();
    CLI::App* cmd = app.add_subcommand(
        "sweep",
        "Speed versus accuracy: render configurations, time them, compare each with a cached "
        "supersampled exact reference; DIR/sweep.csv, sweep.json, sweep.svg/png");
    cmd->add_option("SCENE", a->scene, "Scene file or built-in scene name")->required();
    cmd->add_option("-o,--output", a->dir, "Output folder (the reference cache is DIR/cache)")
        ->default_str("out/sweep");
    cmd->add_option("--vary", a->vary,
                    "KEY=V1,V2,... (repeatable); keys: renderer (raster, raytrace), shading, "
                    "reflection, tessellation (factor on every primitive's segments), msaa, spp, "
                    "size (WxH). Default: shading=flat,gouraud,phong "
                    "tessellation=0.25,0.5,1,2,4 on the rasterizer");
    cmd->add_option("--target-error", a->targetError,
                    "Print the cheapest configuration whose error is at most E (exit 2 if none)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--target-metric", a->targetMetric, "The error --target-error reads")
        ->check(CLI::IsMember({"rmse", "mean-abs", "p99", "max", "percent-over", "interior-rmse",
                               "interior-p99", "interior-max"}))
        ->default_str("rmse");
    cmd->add_option("--repeat", a->repeat, "Timed frames per configuration, after one warm-up")
        ->check(CLI::Range(1, 1000))
        ->default_str("5");
    cmd->add_option("--reference-spp", a->referenceSpp, "Samples per pixel of the reference")
        ->check(CLI::Range(1, 256))
        ->default_str("16");
    cmd->add_option("--reference-tessellation", a->referenceTessellation,
                    "Tessellation factor of the reference (analytic spheres are exact at any); "
                    "default 4 x the largest swept")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--threshold", a->threshold, "Pixel error counted in % over (linear units)")
        ->check(CLI::PositiveNumber)
        ->default_str("0.01");
    cmd->add_option("--size", a->size, "Image size WxH unless --vary size (default: the scene's)");
    cmd->add_option("--gl-backend", a->backend, "Headless GL for the rasterizer")
        ->check(CLI::IsMember({"osmesa", "egl"}))
        ->default_str("osmesa");
    cmd->add_option("--threads", a->threads, "Ray tracer threads (default: all cores)")
        ->check(CLI::Range(1, 1024));
    return {{cmd, [a] {
                 std::string line = "shadediff sweep " + a->scene + " -o " + a->dir;
                 for (const std::string& v : a->vary) line += " --vary " + v;
                 return sweepJob(*a, line);
             }}};
}

}  // namespace shadediff::cli
